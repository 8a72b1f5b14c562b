//! P3's kind: cooperative target fencing with collision, obstacle avoidance and connectivity
//! (`[controller.target_fencing]`, eq. (22)).

use super::controller_kind::{AgentContext, ControllerKind};
use super::figure_set::FigureSet;
use crate::ConfigError;
use crate::agent::AgentController;
use crate::scenario::{MarginOn, Scenario, TargetFencingConfig};

impl ControllerKind for TargetFencingConfig {
    fn name(&self) -> &str {
        "target_fencing"
    }

    fn figures(&self) -> FigureSet {
        FigureSet::TargetFencing
    }

    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError> {
        Ok(Box::new(self.controller(ctx.agent(), ctx.index, ctx.plant, ctx.target)?))
    }

    /// P3 Assumption 2: every pair starts beyond `2 r_in`.
    fn start_separation(&self) -> Option<f64> {
        Some(2.0 * self.body_radius)
    }

    fn body_radius(&self) -> f64 {
        self.body_radius
    }

    fn sensing_range(&self) -> Option<f64> {
        Some(self.sensing_range)
    }

    /// P3 eq. (20) read as `chi (r_in + r_o)`: the obstacles sensed enlarged by `chi`.
    fn obstacle_inflation(&self) -> f64 {
        match self.obstacle.margin_on {
            MarginOn::Body => 1.0,
            MarginOn::BodyAndObstacle => self.obstacle.margin,
        }
    }

    fn check(&self, s: &Scenario) -> Result<(), ConfigError> {
        if s.target.is_none() {
            return Err(ConfigError::new("target", "`target_fencing` fences a target: add a `[target]` section"));
        }
        Ok(())
    }
}
