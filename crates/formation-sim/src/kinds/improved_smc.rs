//! P1 Table 3's baseline: improved sliding-mode control (`[controller.improved_smc]`).

use formation_core::ParamError;
use formation_core::control::{ImprovedSmc, ImprovedSmcParams};
use formation_core::model::KinematicLimits;

use super::controller_kind::AgentContext;
use super::kinematic_law::KinematicLaw;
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

super::kinematic_law::kinematic_kind!(ImprovedSmcConfig, "improved_smc");
