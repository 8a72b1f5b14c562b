//! P3's kind: cooperative target fencing with collision, obstacle avoidance and connectivity
//! (`[controller.target_fencing]`, eq. (22)).

use super::controller_kind::{AgentContext, ControllerKind};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::scenario::TargetFencingConfig;

impl ControllerKind for TargetFencingConfig {
    fn name(&self) -> &str {
        "target_fencing"
    }

    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError> {
        Ok(Box::new(self.controller(ctx.agent(), ctx.index, ctx.plant, ctx.target)?))
    }
}
