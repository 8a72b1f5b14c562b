//! A plant kind: how one `[plant.<name>]` section becomes the simulated vehicles of every drone.

use crate::plant::AnyPlant;
use crate::scenario::AgentConfig;

/// One plant kind, implemented by its scenario section.
pub trait PlantKind {
    /// The vehicles of `agents`, each at its initial state.
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant;
}
