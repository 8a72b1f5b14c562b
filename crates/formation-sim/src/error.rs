//! Errors of the simulator.

use crate::ConfigError;
use crate::record::RecordError;
use crate::scenario::ScenarioError;

/// Why a simulation could not be built or run to its end.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// the scenario file is unusable
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// a configuration value is refused
    #[error("invalid scenario: {0}")]
    Config(ConfigError),
    /// a drone's state left the model's envelope or stopped being finite
    #[error("the run diverged at t = {time:.3} s: agent {agent}: {reason}")]
    Diverged {
        /// simulated time [s]
        time: f64,
        /// the agent
        agent: usize,
        /// what happened
        reason: String,
    },
    /// the integrator gave up
    #[error("integration failed at t = {time:.6} s: {reason}")]
    Integration {
        /// simulated time [s]
        time: f64,
        /// why
        reason: String,
    },
    /// commands given to `step_with` that the plant cannot take
    #[error("invalid commands: {0}")]
    Commands(String),
    /// the log could not be written
    #[error(transparent)]
    Record(#[from] RecordError),
}

/// The message already says all of the configuration error, so it is not also the error's
/// `source` (a printed chain would repeat it).
impl From<ConfigError> for SimError {
    fn from(e: ConfigError) -> Self {
        SimError::Config(e)
    }
}
