//! Consensus terms over the communication graph.

pub mod consensus;

pub use consensus::{ConsensusTerm, velocity_consensus};
