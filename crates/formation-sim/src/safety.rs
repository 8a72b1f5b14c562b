//! The safety layer around every controller: `[safety] filter = "cbf"` wraps each drone's
//! controller in formation-core's CBF filter (docs/safety.md); clarabel solves the same QP
//! as a reference.

pub mod clarabel_projection;
pub mod filter_in_tick;
pub mod filtered_controller;
pub mod filtered_kinematic;
pub mod filtered_quadrotor;
pub mod safety_compare;
pub mod safety_config;
pub mod safety_summary;

pub use clarabel_projection::{ProjectionStatus, project_with_clarabel};
pub use filtered_controller::{FilteredController, InfeasibleEvent, SafetyStats};
pub use filtered_kinematic::FilteredKinematic;
pub use filtered_quadrotor::FilteredQuadrotor;
pub use safety_compare::SafetyRow;
pub use safety_config::{FilterKind, SafetyConfig, SolverKind};
pub use safety_summary::SafetySummary;

use crate::ConfigError;
use crate::controllers::{AgentController, build_controller};
use crate::scenario::Scenario;
use crate::scenario::quadrotor_control_config::Airframe;
use formation_core::ParamError;
use formation_core::safety::FilteredTick;

/// Drone `i`'s controller, behind the safety filter when the scenario asks for one.
pub fn build_agent_controller(s: &Scenario, i: usize) -> Result<Box<dyn AgentController>, ConfigError> {
    let inner = build_controller(s, i)?;
    let Some(section) = &s.safety else { return Ok(inner) };
    let Some(settings) = section.resolve(s).map_err(|e| e.within("safety"))? else { return Ok(inner) };
    if settings.quadrotor.is_some() || settings.slung_load.is_some() {
        return build_filtered_quadrotor(s, i, settings);
    }
    if settings.kinematic.is_some() {
        let wrap = filtered_kinematic::WithKinematicFilter { agent: i, mass: s.agents[i].mass, settings };
        return crate::controllers::build_kinematic_controller(s, i, wrap);
    }
    let wrapped = FilteredController::new(inner, i, s.agents[i].mass, settings).map_err(safety_param_error)?;
    Ok(Box::new(wrapped))
}

/// P4's or P2's controller of drone `i` with the filter in its tick (`FilteredTick`); P4's are
/// built out of line by `build_p4_controller` (their delay rings are hundreds of kB).
fn build_filtered_quadrotor(
    s: &Scenario,
    i: usize,
    settings: safety_config::ResolvedSafety,
) -> Result<Box<dyn AgentController>, ConfigError> {
    use crate::controllers::build_p4_controller;
    use crate::scenario::ControllerConfig;
    let mass = s.agents[i].mass;
    match &s.controller {
        ControllerConfig::CascadePid(c) => build_p4_controller(s, i, c, with_quadrotor_filter(i, mass, settings)),
        ControllerConfig::DelaySynchronization(c) => {
            build_p4_controller(s, i, c, with_quadrotor_filter(i, mass, settings))
        }
        ControllerConfig::SlungLoadTransport(c) => {
            // `resolve` sets `slung_load` for this controller; the gravity only serves the lag margin,
            // which is refused on this plant
            let gravity = settings.slung_load.map_or(0.0, |b| b.gravity);
            Ok(Box::new(
                FilteredQuadrotor::new(c.controller(s, i)?, i, mass, gravity, settings).map_err(safety_param_error)?,
            ))
        }
        // `SafetyConfig::resolve` sets `quadrotor` or `slung_load` only for these three
        other => Err(ConfigError::new("safety.filter", format!("no quadrotor filter for `{}`", other.name()))),
    }
}

/// Wraps a P4 controller of drone `agent` (`mass` [kg]) in the filter, for `build_p4_controller`.
fn with_quadrotor_filter<C: FilteredTick<f64> + Send + 'static>(
    agent: usize,
    mass: f64,
    settings: safety_config::ResolvedSafety,
) -> impl FnOnce(C, Airframe) -> Result<Box<dyn AgentController>, ConfigError> {
    move |ctrl, air| {
        let filtered = FilteredQuadrotor::new(ctrl, agent, mass, air.gravity, settings).map_err(safety_param_error)?;
        Ok(Box::new(filtered))
    }
}

/// A filter parameter's error at its `[safety]` key.
pub(crate) fn safety_param_error(e: ParamError) -> ConfigError {
    ConfigError::new(format!("safety.{}", e.parameter()), e.to_string())
}
