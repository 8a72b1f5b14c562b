//! A plant kind: how one `[plant.<name>]` section becomes the simulated vehicles of every drone.

use formation_core::model::KinematicLimits;

use super::command_box::CommandBounds;
use crate::ConfigError;
use crate::plant::AnyPlant;
use crate::scenario::{AgentConfig, Scenario};

/// Which table `formation compare` tabulates a plant's runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareTable {
    /// convergence time, effort, error bound, chattering of the commands (P1 Table 3)
    Formation,
    /// the slung load's tracking indices, envelopes and cable tension (P2 Table 4)
    SlungLoad,
}

/// One plant kind, implemented by its scenario section.
pub trait PlantKind {
    /// The vehicles of `agents`, each at its initial state.
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant;

    /// The table `formation compare` gives this plant's runs.
    fn compare_table(&self) -> CompareTable {
        CompareTable::Formation
    }

    /// P3's fixed-wing input bounds `[T_min, T_max]`, `[n_min, n_max]`, `phi_max`, where the
    /// plant has them (counted by the fencing metrics).
    fn input_bounds(&self) -> Option<([f64; 2], [f64; 2], f64)> {
        None
    }

    /// P3's fixed-wing envelope `[V_min, V_max]` [m/s], `[gamma_min, gamma_max]` [rad],
    /// counted, not enforced.
    fn speed_envelope(&self) -> Option<([f64; 2], [f64; 2])> {
        None
    }

    /// The length of the cables of a slung load, where the plant carries one [m].
    fn cable_length(&self) -> Option<f64> {
        None
    }

    /// The speed, path-angle and turn-rate limits of a kinematic plant (P1's Table 1).
    fn kinematic_limits(&self) -> Option<KinematicLimits<f64>> {
        None
    }

    /// Drone `agent`'s box of commands from outside the simulator, given the controller's
    /// force bound; `None` when the plant takes no command from outside.
    fn command_box(&self, _agent: &AgentConfig, _force_limit: Option<f64>) -> Option<CommandBounds> {
        None
    }

    /// The plant's checks against the other sections of `s` (the drones' start states in
    /// its envelope, the disturbances it can feel, the controllers that fly it), errors
    /// keyed from the document root.
    fn check(&self, _s: &Scenario) -> Result<(), ConfigError> {
        Ok(())
    }
}
