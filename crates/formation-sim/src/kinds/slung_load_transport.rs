//! P2's kind: improved prescribed performance, integral backstepping SMC and the extended
//! disturbance observer for the slung-load team (`[controller.slung_load_transport]`).

use formation_core::formation::load_trajectory::LoadTrajectoryParams;

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use super::figure_set::FigureSet;
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::FilteredQuadrotor;
use crate::safety::safety_config::{ResolvedSafety, SafetyBound};
use crate::scenario::slung_load_control_config::SlungLoadTransportConfig;

impl ControllerKind for SlungLoadTransportConfig {
    fn name(&self) -> &str {
        "slung_load_transport"
    }

    fn figures(&self) -> FigureSet {
        FigureSet::SlungLoad
    }

    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError> {
        Ok(Box::new(self.controller(ctx.agent(), ctx.index, ctx.plant)?))
    }

    fn load_reference(&self) -> Option<LoadTrajectoryParams<f64>> {
        Some(self.load_trajectory)
    }

    fn build_filtered(
        &self,
        ctx: &AgentContext<'_>,
        settings: ResolvedSafety,
    ) -> Result<Box<dyn AgentController>, ConfigError> {
        let ctrl = self.controller(ctx.agent(), ctx.index, ctx.plant)?;
        // the gravity only serves the attitude-lag margin, which is refused on this plant
        let gravity = match settings.bound {
            SafetyBound::SlungLoad(b) => b.gravity,
            _ => 0.0,
        };
        let filtered = FilteredQuadrotor::new(ctrl, ctx.index, ctx.agent().mass, gravity, settings)
            .map_err(crate::safety::safety_param_error)?;
        Ok(Box::new(filtered))
    }

    fn filter_point(&self) -> FilterPoint {
        FilterPoint::SlungLoadAcceleration { max_tilt_deg: self.max_tilt_deg }
    }

    fn effort_unit(&self) -> &'static str {
        "|(U1..U4)| (N, N m)"
    }
}
