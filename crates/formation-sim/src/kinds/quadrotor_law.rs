//! What P4's two quadrotor kinds share: the airframe a thrust-and-torque law needs, their
//! parameter errors at the scenario's keys, and the builds (plain and filtered) out of line.

use formation_core::ParamError;
use formation_core::safety::FilteredTick;

use super::controller_kind::AgentContext;
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::FilteredQuadrotor;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::PlantConfig;
use crate::scenario::quadrotor_control_config::{Airframe, key_of};

/// Capacity of every loop-delay ring of the P4 controllers [control periods].
pub const DELAY_CAPACITY: usize = 1024;

/// A P4 controller's scenario section: drone `i` of `n`'s core controller from it.
pub(crate) trait QuadrotorLaw {
    /// The core controller it configures.
    type Controller: FilteredTick<f64> + Send + 'static;
    /// Drone `i` of `n`'s controller on airframe `air`.
    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError>;
}

/// Drone `ctx.index`'s P4 controller, boxed as it is, or behind the filter when `settings`
/// is given. Built out of line: the delay rings are hundreds of kB built by value, and their
/// temporaries should occupy the stack only while one controller is built.
#[inline(never)]
pub(crate) fn build_quadrotor_law<L: QuadrotorLaw>(
    law: &L,
    ctx: &AgentContext<'_>,
    settings: Option<ResolvedSafety>,
) -> Result<Box<dyn AgentController>, ConfigError> {
    let air = quadrotor_airframe(ctx)?;
    let ctrl = law.controller(ctx.index, ctx.agents.len(), air).map_err(|e| quadrotor_param_error(ctx, e))?;
    let Some(settings) = settings else { return Ok(Box::new(ctrl)) };
    let filtered = FilteredQuadrotor::new(ctrl, ctx.index, ctx.agent().mass, air.gravity, settings)
        .map_err(crate::safety::safety_param_error)?;
    Ok(Box::new(filtered))
}

/// Mass, gravity, thrust limit and period for a thrust-and-torque controller: needs `[plant.quadrotor]`.
pub(crate) fn quadrotor_airframe(ctx: &AgentContext<'_>) -> Result<Airframe, ConfigError> {
    let mass = ctx.agent().mass;
    match ctx.plant {
        PlantConfig::Quadrotor(q) => {
            Ok(Airframe { mass, gravity: q.gravity, max_thrust: q.max_thrust(mass), period: ctx.period })
        }
        other => Err(ConfigError::new(
            "plant",
            format!(
                "`{}` commands thrust and torques, which only `[plant.quadrotor]` realises (got `{}`)",
                ctx.key.trim_start_matches("controller."),
                other.name()
            ),
        )),
    }
}

/// A P4 controller's parameter error at its scenario key.
pub(crate) fn quadrotor_param_error(ctx: &AgentContext<'_>, e: ParamError) -> ConfigError {
    let i = ctx.index;
    let key = match e.parameter() {
        "mass" => format!("agents[{i}].mass"),
        "gravity" | "max_thrust" => "plant.quadrotor".to_string(),
        name => format!("{}.{}", ctx.key, key_of(name)),
    };
    let hint = match e {
        ParamError::OutOfRange { name: "position_delay" | "attitude_delay", .. } => format!(
            ": longer than the {DELAY_CAPACITY} control periods of history the controller keeps (period {} s)",
            ctx.period
        ),
        _ => String::new(),
    };
    ConfigError::new(key, format!("{e}{hint} (agent {i})"))
}

/// The `ControllerKind` of a P4 law named `$name`: built through [`build_quadrotor_law`],
/// filtered on the desired acceleration of its position loop.
macro_rules! quadrotor_kind {
    ($config:ty, $name:literal) => {
        $crate::kinds::law_kind::law_kind!($config, $name, $crate::kinds::quadrotor_law::build_quadrotor_law, {
            fn filter_point(&self) -> $crate::kinds::FilterPoint {
                let gain = self.attitude.angle_gain;
                $crate::kinds::FilterPoint::QuadrotorAcceleration {
                    max_tilt_deg: self.max_tilt_deg,
                    attitude_rate: gain[0].min(gain[1]),
                }
            }

            fn figures(&self) -> $crate::kinds::FigureSet {
                $crate::kinds::FigureSet::SetpointTracking
            }
        });
    };
}
pub(crate) use quadrotor_kind;
