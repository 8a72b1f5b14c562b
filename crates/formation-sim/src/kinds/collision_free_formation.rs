//! P0's kind: ESO, saturation with anti-windup, barrier potentials and delayed consensus
//! (`[controller.collision_free_formation]`).

use formation_core::control::{AntiWindupLaw, CollisionFreeFormation, CollisionFreeFormationParams, SaturationScope};
use formation_core::model::OnboardModel;
use formation_core::observer::Eso;
use formation_core::potential::BarrierPotential;
use formation_core::saturation::{AntiWindup, AuxiliaryAntiWindup};
use formation_core::{OwnState, ParamError};

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::scenario::{CollisionFreeFormationConfig, OnboardModelChoice, PlantConfig};

impl ControllerKind for CollisionFreeFormationConfig {
    fn name(&self) -> &str {
        "collision_free_formation"
    }

    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError> {
        Ok(Box::new(controller(self, ctx)?))
    }

    fn effort_unit(&self) -> &'static str {
        "N"
    }

    fn safety_distance(&self) -> Option<f64> {
        Some(self.barrier.safety_distance)
    }

    fn command_limit(&self) -> Option<f64> {
        Some(self.max_force)
    }

    fn needs_strong_connectivity(&self) -> bool {
        true
    }

    fn filter_point(&self) -> FilterPoint {
        FilterPoint::WindAxisForce { around_trim: self.saturation_scope == SaturationScope::Manoeuvre }
    }
}

/// Drone `ctx.index`'s P0 parameters (the on-board model chosen by `onboard_model`), unchecked.
pub fn params(c: &CollisionFreeFormationConfig, ctx: &AgentContext<'_>) -> CollisionFreeFormationParams<f64> {
    let agent = ctx.agent();
    let model = match (c.onboard_model, ctx.plant) {
        (OnboardModelChoice::Plant, PlantConfig::FixedWingPointMass(p)) => {
            OnboardModel::FixedWing(p.airframe(agent.mass))
        }
        _ => OnboardModel::DoubleIntegrator { mass: agent.mass },
    };
    CollisionFreeFormationParams {
        model,
        eso: c.eso,
        max_force: c.max_force,
        saturation_scope: c.saturation_scope,
        anti_windup: c.anti_windup.params(),
        anti_windup_law: c.anti_windup.law,
        anti_windup_threshold: c.anti_windup.threshold,
        formation_gain: c.formation_gain,
        barrier: c.barrier,
        disturbance_sign: c.disturbance_sign,
    }
}

/// Drone `ctx.index`'s P0 controller, its parameters checked block by block.
pub fn controller(
    c: &CollisionFreeFormationConfig,
    ctx: &AgentContext<'_>,
) -> Result<CollisionFreeFormation<f64>, ConfigError> {
    if matches!(ctx.plant, PlantConfig::Quadrotor(_)) {
        return Err(ConfigError::new(
            "plant",
            "`collision_free_formation` commands forces, which `[plant.quadrotor]` cannot realise",
        ));
    }
    let agent = ctx.agent();
    let params = params(c, ctx);
    let key = ctx.key;
    Eso::new(c.eso, agent.mass).map_err(|e| param_error(ctx, &format!("{key}.eso"), e))?;
    match c.anti_windup.law {
        AntiWindupLaw::PrintedDirection => AntiWindup::new(c.anti_windup.params()).map(|_| ()),
        AntiWindupLaw::Auxiliary => {
            AuxiliaryAntiWindup::new(c.anti_windup.gain, c.anti_windup.threshold, c.anti_windup.initial).map(|_| ())
        }
    }
    .map_err(|e| param_error(ctx, &format!("{key}.anti_windup"), e))?;
    BarrierPotential::new(c.barrier).map_err(|e| param_error(ctx, &format!("{key}.barrier"), e))?;
    let mut ctrl = CollisionFreeFormation::new(params).map_err(|e| match e.parameter() {
        "mass" => param_error(ctx, &format!("agents[{}]", ctx.index), e),
        "max_force" | "formation_gain" => param_error(ctx, key, e),
        _ => param_error(ctx, "plant.fixed_wing_point_mass", e),
    })?;
    if c.warm_start_observer {
        ctrl.warm_start(&OwnState::new(agent.initial_position(), agent.initial_velocity()));
    }
    Ok(ctrl)
}

/// A core parameter error as a scenario error at `section.<parameter>`.
fn param_error(ctx: &AgentContext<'_>, section: &str, e: ParamError) -> ConfigError {
    let parameter = match e {
        ParamError::EsoNotHurwitz { .. } | ParamError::NotPositive { name: "l1" | "l2" | "l3" } => "l",
        _ => e.parameter(),
    };
    ConfigError::new(
        format!("{section}.{parameter}"),
        format!("{e} (agent {}, m = {} kg)", ctx.index, ctx.agent().mass),
    )
}
