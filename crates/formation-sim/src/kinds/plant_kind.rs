//! A plant kind: how one `[plant.<name>]` section becomes the simulated vehicles of every drone.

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

    /// The plant's checks against the other sections of `s` (the drones' start states in
    /// its envelope, the disturbances it can feel, the controllers that fly it), errors
    /// keyed from the document root.
    fn check(&self, _s: &Scenario) -> Result<(), ConfigError> {
        Ok(())
    }
}
