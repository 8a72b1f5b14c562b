//! The safety layer around every controller: `[safety] filter = "cbf"` wraps each drone's
//! controller in formation-core's CBF filter (docs/safety.md); clarabel solves the same QP
//! as a reference.

pub mod clarabel_projection;
pub mod filter_in_tick;
pub mod filtered_controller;
pub mod filtered_kinematic;
pub mod filtered_quadrotor;
pub mod safety_config;
pub mod safety_summary;

pub use crate::agent::{InfeasibleEvent, SafetyStats};
pub use clarabel_projection::{ProjectionStatus, project_with_clarabel};
pub use filtered_controller::FilteredController;
pub use filtered_kinematic::FilteredKinematic;
pub use filtered_quadrotor::FilteredQuadrotor;
pub use safety_config::{FilterKind, SafetyConfig, SolverKind};
pub use safety_summary::SafetySummary;

use formation_core::ParamError;

use crate::ConfigError;

/// A filter parameter's error at its `[safety]` key.
pub(crate) fn safety_param_error(e: ParamError) -> ConfigError {
    ConfigError::new(format!("safety.{}", e.parameter()), e.to_string())
}
