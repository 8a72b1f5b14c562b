//! Every drone's controller, built through its kind: the scenario's facts handed to the
//! kind as an agent context, and the kind's controller behind the filter when `[safety]`
//! asks for one.

use super::controller_kind::{AgentContext, ControllerKind};
use super::registry::controller_kind;
use super::safety_bound::resolve_safety;
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::Scenario;

/// What drone `index` of `s` is built from (`key`: the controller's table key).
pub fn agent_context<'a>(s: &'a Scenario, key: &'a str, index: usize) -> AgentContext<'a> {
    AgentContext {
        index,
        agents: &s.agents,
        plant: &s.plant,
        period: s.simulation.control_period,
        leader: s.leader.as_ref(),
        target: s.target.as_ref(),
        key,
    }
}

/// Drone `i`'s controller as its kind builds it, without the safety filter.
pub fn build_controller(s: &Scenario, i: usize) -> Result<Box<dyn AgentController>, ConfigError> {
    let kind = controller_kind(&s.controller)?;
    let key = s.controller.key();
    kind.build(&agent_context(s, &key, i))
}

/// The resolved `[safety]` for `kind` (`None`: no section, or `filter = "none"`); errors under `safety`.
pub fn safety_settings(s: &Scenario, kind: &dyn ControllerKind) -> Result<Option<ResolvedSafety>, ConfigError> {
    let Some(section) = &s.safety else { return Ok(None) };
    resolve_safety(section, s, kind).map_err(|e| e.within("safety"))
}

/// Every drone's controller, behind the safety filter when the scenario asks for one.
pub fn build_agent_controllers(s: &Scenario) -> Result<Vec<Box<dyn AgentController>>, ConfigError> {
    let kind = controller_kind(&s.controller)?;
    let settings = safety_settings(s, &*kind)?;
    let key = s.controller.key();
    (0..s.agents.len())
        .map(|i| {
            let ctx = agent_context(s, &key, i);
            match settings {
                Some(settings) => kind.build_filtered(&ctx, settings),
                None => kind.build(&ctx),
            }
        })
        .collect()
}
