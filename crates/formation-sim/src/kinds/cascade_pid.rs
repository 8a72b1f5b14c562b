//! P4's uncompensated dual-loop cascade PID with loop delays (`[controller.cascade_pid]`).

use formation_core::ParamError;
use formation_core::control::CascadePid;

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use super::quadrotor_law::{DELAY_CAPACITY, QuadrotorLaw, build_quadrotor_law};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::quadrotor_control_config::{Airframe, CascadePidConfig};

impl QuadrotorLaw for CascadePidConfig {
    type Controller = CascadePid<f64, DELAY_CAPACITY>;

    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError> {
        self.params(i, n, air).and_then(CascadePid::new)
    }
}

impl ControllerKind for CascadePidConfig {
    fn name(&self) -> &str {
        "cascade_pid"
    }

    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError> {
        build_quadrotor_law(self, ctx, None)
    }

    fn build_filtered(
        &self,
        ctx: &AgentContext<'_>,
        settings: ResolvedSafety,
    ) -> Result<Box<dyn AgentController>, ConfigError> {
        build_quadrotor_law(self, ctx, Some(settings))
    }

    fn filter_point(&self) -> FilterPoint {
        let gain = self.attitude.angle_gain;
        FilterPoint::QuadrotorAcceleration { max_tilt_deg: self.max_tilt_deg, attitude_rate: gain[0].min(gain[1]) }
    }
}
