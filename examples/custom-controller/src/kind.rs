//! The spring-consensus law as a controller kind of the simulator, registered from here:
//! its TOML table, its build from an agent context, and what the safety filter and the
//! metrics need of it.

use formation_sim::ConfigError;
use formation_sim::agent::AgentController;
use formation_sim::kinds::{AgentContext, ControllerKind, register_controller, section};
use formation_sim::scenario::PlantConfig;

use crate::spring_consensus::{SpringConsensus, SpringConsensusParams};

/// The kind's name: scenarios select it with `[controller.spring_consensus]`.
pub const NAME: &str = "spring_consensus";

/// `[controller.spring_consensus]`, read and checked.
struct SpringConsensusKind(SpringConsensusParams);

impl ControllerKind for SpringConsensusKind {
    fn name(&self) -> &str {
        NAME
    }

    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError> {
        let PlantConfig::DoubleIntegrator(_) = ctx.plant else {
            return Err(ConfigError::new(
                "plant",
                "`spring_consensus` commands forces: it needs `[plant.double_integrator]`",
            ));
        };
        let agent = ctx.agent();
        Ok(Box::new(SpringConsensus::new(self.0, agent.mass, agent.offset())))
    }

    fn effort_unit(&self) -> &'static str {
        "N"
    }

    fn safety_distance(&self) -> Option<f64> {
        Some(self.0.safety_distance)
    }

    fn command_limit(&self) -> Option<f64> {
        Some(self.0.max_force)
    }
}

/// Registers the kind with the simulator (call once, before loading a scenario that uses it).
pub fn register() -> Result<(), ConfigError> {
    register_controller(NAME, |table| {
        let params: SpringConsensusParams = section(NAME, table)?;
        if let Some(bad) = params.invalid() {
            return Err(ConfigError::new(format!("controller.{NAME}.{bad}"), "must be finite and positive"));
        }
        Ok(Box::new(SpringConsensusKind(params)))
    })
}
