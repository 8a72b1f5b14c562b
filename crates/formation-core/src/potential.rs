//! Artificial potentials: value and analytic gradient.

pub mod barrier;
pub mod collision_connectivity;
pub mod obstacle;

pub use barrier::{BarrierGradient, BarrierParams, BarrierPotential};
pub use collision_connectivity::{CollisionConnectivity, CollisionConnectivityParams, PairGradient, PairPotentialForm};
pub use obstacle::{ObstaclePotential, ObstaclePotentialParams, ObstacleTerm};
