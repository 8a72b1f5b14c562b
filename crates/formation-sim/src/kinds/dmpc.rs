//! P1 Table 3's baseline: distributed MPC, one clarabel QP per drone and period (`[controller.dmpc]`).

use formation_core::ParamError;
use formation_core::model::KinematicLimits;

use super::controller_kind::AgentContext;
use super::kinematic_law::KinematicLaw;

impl KinematicLaw for crate::dmpc::DmpcConfig {
    type Controller = crate::dmpc::Dmpc;

    fn controller(&self, ctx: &AgentContext<'_>, limits: KinematicLimits<f64>) -> Result<Self::Controller, ParamError> {
        crate::dmpc::Dmpc::new(self, limits, ctx.agent().offset(), ctx.period)
    }
}

super::kinematic_law::kinematic_kind!(crate::dmpc::DmpcConfig, "dmpc");
