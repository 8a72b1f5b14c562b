//! formation-sim
