//! P1 Table 3's baseline: leader-following consensus control (`[controller.consensus_formation]`).

use formation_core::ParamError;
use formation_core::control::{ConsensusFormation, ConsensusFormationParams};
use formation_core::model::KinematicLimits;

use super::controller_kind::AgentContext;
use super::kinematic_law::KinematicLaw;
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

super::kinematic_law::kinematic_kind!(ConsensusFormationConfig, "consensus_formation");
