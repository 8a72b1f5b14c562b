//! What P1's four kinds share (PBSMC, consensus, ISMC, DMPC, all on the kinematic
//! fixed-wing's lag inversion): the plant's limits, their parameter errors at the scenario's
//! keys, and the build, plain or with the filter inside the tick.

use formation_core::ParamError;
use formation_core::model::KinematicLimits;
use formation_core::safety::FilteredTick;

use super::controller_kind::AgentContext;
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::filtered_kinematic::filtered_kinematic;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::PlantConfig;

/// A P1 controller's scenario section: drone `ctx.index`'s core controller from it.
pub(crate) trait KinematicLaw {
    /// The core controller it configures.
    type Controller: FilteredTick<f64> + Send + 'static;
    /// Drone `ctx.index`'s controller within the plant's `limits`.
    fn controller(&self, ctx: &AgentContext<'_>, limits: KinematicLimits<f64>) -> Result<Self::Controller, ParamError>;
}

/// Drone `ctx.index`'s P1 controller, boxed as it is, or behind the filter when `settings` is given.
#[inline(never)]
pub(crate) fn build_kinematic_law<L: KinematicLaw>(
    law: &L,
    ctx: &AgentContext<'_>,
    settings: Option<ResolvedSafety>,
) -> Result<Box<dyn AgentController>, ConfigError> {
    let limits = kinematic_limits(ctx)?;
    let ctrl = law.controller(ctx, limits).map_err(|e| kinematic_param_error(ctx, e))?;
    match settings {
        None => Ok(Box::new(ctrl)),
        Some(settings) => filtered_kinematic(ctrl, ctx.index, ctx.agent().mass, settings),
    }
}

/// The lags and limits of the kinematic plant, which P1's controllers respect.
fn kinematic_limits(ctx: &AgentContext<'_>) -> Result<KinematicLimits<f64>, ConfigError> {
    match ctx.plant {
        PlantConfig::KinematicFixedWing(l) => Ok(*l),
        other => Err(ConfigError::new(
            "plant",
            format!(
                "`{}` commands speed, heading and path angle: it needs `[plant.kinematic_fixed_wing]`, not `{}`",
                ctx.key.trim_start_matches("controller."),
                other.name()
            ),
        )),
    }
}

/// A P1 controller's parameter error at its key (estimator keys under `.estimator`, limits under the plant).
fn kinematic_param_error(ctx: &AgentContext<'_>, e: ParamError) -> ConfigError {
    let key = ctx.key;
    let name = e.parameter();
    let path = match name {
        "kappa" | "gain" => format!("{key}.estimator.{name}"),
        "width" => format!("{key}.boundary_layer.width"),
        "offset" => format!("agents[{}].formation_offset", ctx.index),
        n if n.starts_with("k_") || n.contains("speed") || n.contains("path_angle") || n.starts_with("max_") => {
            format!("plant.kinematic_fixed_wing.{n}")
        }
        n => format!("{key}.{n}"),
    };
    ConfigError::new(path, format!("{e} (agent {})", ctx.index))
}

/// The `ControllerKind` of a P1 law named `$name`: built through [`build_kinematic_law`],
/// following the virtual leader, filtered on its desired acceleration.
macro_rules! kinematic_kind {
    ($config:ty, $name:literal) => {
        $crate::kinds::law_kind::law_kind!($config, $name, $crate::kinds::kinematic_law::build_kinematic_law, {
            fn follows_leader(&self) -> bool {
                true
            }

            fn filter_point(&self) -> $crate::kinds::FilterPoint {
                $crate::kinds::FilterPoint::KinematicAcceleration
            }

            fn figures(&self) -> $crate::kinds::FigureSet {
                $crate::kinds::FigureSet::KinematicFormation
            }
        });
    };
}
pub(crate) use kinematic_kind;
