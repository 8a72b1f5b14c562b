//! Artificial potentials: value and analytic gradient.

pub mod barrier;

pub use barrier::{BarrierGradient, BarrierParams, BarrierPotential};
