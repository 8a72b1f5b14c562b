//! P4's synchronisation on delayed errors with delay compensation (`[controller.delay_synchronization]`).

use formation_core::ParamError;
use formation_core::control::DelaySynchronization;

use super::controller_kind::{AgentContext, ControllerKind, FilterPoint};
use super::quadrotor_law::{DELAY_CAPACITY, QuadrotorLaw, build_quadrotor_law};
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::quadrotor_control_config::{Airframe, DelaySynchronizationConfig};

impl QuadrotorLaw for DelaySynchronizationConfig {
    type Controller = DelaySynchronization<f64, DELAY_CAPACITY>;

    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError> {
        self.params(i, n, air).and_then(DelaySynchronization::new)
    }
}

impl ControllerKind for DelaySynchronizationConfig {
    fn name(&self) -> &str {
        "delay_synchronization"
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
