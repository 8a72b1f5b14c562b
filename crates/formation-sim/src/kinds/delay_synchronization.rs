//! P4's synchronisation on delayed errors with delay compensation (`[controller.delay_synchronization]`).

use formation_core::ParamError;
use formation_core::control::DelaySynchronization;

use super::quadrotor_law::{DELAY_CAPACITY, QuadrotorLaw};
use crate::scenario::quadrotor_control_config::{Airframe, DelaySynchronizationConfig};

impl QuadrotorLaw for DelaySynchronizationConfig {
    type Controller = DelaySynchronization<f64, DELAY_CAPACITY>;

    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError> {
        self.params(i, n, air).and_then(DelaySynchronization::new)
    }
}

super::quadrotor_law::quadrotor_kind!(DelaySynchronizationConfig, "delay_synchronization");
