//! P1 Table 3's baseline: distributed MPC, one clarabel QP per drone and period (`[controller.dmpc]`).

use formation_core::ParamError;
use formation_core::model::KinematicLimits;

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use super::kinematic_law::{KinematicLaw, build_kinematic_law};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::safety_config::ResolvedSafety;

impl KinematicLaw for crate::dmpc::DmpcConfig {
    type Controller = crate::dmpc::Dmpc;

    fn controller(&self, ctx: &AgentContext<'_>, limits: KinematicLimits<f64>) -> Result<Self::Controller, ParamError> {
        crate::dmpc::Dmpc::new(self, limits, ctx.agent().offset(), ctx.period)
    }
}

impl ControllerKind for crate::dmpc::DmpcConfig {
    fn name(&self) -> &str {
        "dmpc"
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
