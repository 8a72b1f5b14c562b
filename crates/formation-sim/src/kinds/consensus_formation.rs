//! P1 Table 3's baseline: leader-following consensus control (`[controller.consensus_formation]`).

use formation_core::ParamError;
use formation_core::control::{ConsensusFormation, ConsensusFormationParams};
use formation_core::model::KinematicLimits;

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use super::kinematic_law::{KinematicLaw, build_kinematic_law};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::controller_config::ConsensusFormationConfig;

impl KinematicLaw for ConsensusFormationConfig {
    type Controller = ConsensusFormation<f64>;

    fn controller(&self, ctx: &AgentContext<'_>, limits: KinematicLimits<f64>) -> Result<Self::Controller, ParamError> {
        let params = ConsensusFormationParams {
            limits,
            estimator: self.estimator,
            offset: ctx.agent().offset(),
            position_gain: self.position_gain,
            velocity_gain: self.velocity_gain,
            leader_weight: self.leader_weight,
        };
        ConsensusFormation::new(params)
    }
}

impl ControllerKind for ConsensusFormationConfig {
    fn name(&self) -> &str {
        "consensus_formation"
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
