//! P1 Table 3's baseline: improved sliding-mode control (`[controller.improved_smc]`).

use formation_core::ParamError;
use formation_core::control::{ImprovedSmc, ImprovedSmcParams};
use formation_core::model::KinematicLimits;

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use super::kinematic_law::{KinematicLaw, build_kinematic_law};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::controller_config::ImprovedSmcConfig;

impl KinematicLaw for ImprovedSmcConfig {
    type Controller = ImprovedSmc<f64>;

    fn controller(&self, ctx: &AgentContext<'_>, limits: KinematicLimits<f64>) -> Result<Self::Controller, ParamError> {
        let params = ImprovedSmcParams {
            limits,
            estimator: self.estimator,
            offset: ctx.agent().offset(),
            lambda: self.lambda,
            reaching_gain: self.reaching_gain,
            switching_gain: self.switching_gain,
            boundary_layer: self.boundary_layer,
        };
        ImprovedSmc::new(params)
    }
}

impl ControllerKind for ImprovedSmcConfig {
    fn name(&self) -> &str {
        "improved_smc"
    }

    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError> {
        build_kinematic_law(self, ctx, None)
    }

    fn build_filtered(
        &self,
        ctx: &AgentContext<'_>,
        settings: ResolvedSafety,
    ) -> Result<Box<dyn AgentController>, ConfigError> {
        build_kinematic_law(self, ctx, Some(settings))
    }

    fn follows_leader(&self) -> bool {
        true
    }

    fn filter_point(&self) -> FilterPoint {
        FilterPoint::KinematicAcceleration
    }
}
