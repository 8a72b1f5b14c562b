//! P1's passivity-based sliding-mode control on the kinematic fixed-wing (`[controller.pbsmc]`).

use formation_core::ParamError;
use formation_core::control::{Pbsmc, PbsmcParams};
use formation_core::model::KinematicLimits;

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use super::kinematic_law::{KinematicLaw, build_kinematic_law};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::controller_config::PbsmcConfig;

impl KinematicLaw for PbsmcConfig {
    type Controller = Pbsmc<f64>;

    fn controller(&self, ctx: &AgentContext<'_>, limits: KinematicLimits<f64>) -> Result<Self::Controller, ParamError> {
        let params = PbsmcParams {
            limits,
            estimator: self.estimator,
            offset: ctx.agent().offset(),
            k: self.k,
            kp: self.kp,
            kd: self.kd,
            ks: self.ks,
            boundary_layer: self.boundary_layer,
        };
        Pbsmc::new(params)
    }
}

impl ControllerKind for PbsmcConfig {
    fn name(&self) -> &str {
        "pbsmc"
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
