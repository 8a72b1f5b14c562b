//! P1's passivity-based sliding-mode control on the kinematic fixed-wing (`[controller.pbsmc]`).

use formation_core::ParamError;
use formation_core::control::{Pbsmc, PbsmcParams};
use formation_core::model::KinematicLimits;

use super::controller_kind::AgentContext;
use super::kinematic_law::KinematicLaw;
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

super::kinematic_law::kinematic_kind!(PbsmcConfig, "pbsmc");
