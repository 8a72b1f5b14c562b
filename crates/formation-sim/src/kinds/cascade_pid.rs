//! P4's uncompensated dual-loop cascade PID with loop delays (`[controller.cascade_pid]`).

use formation_core::ParamError;
use formation_core::control::CascadePid;

use super::quadrotor_law::{DELAY_CAPACITY, QuadrotorLaw};
use crate::scenario::quadrotor_control_config::{Airframe, CascadePidConfig};

impl QuadrotorLaw for CascadePidConfig {
    type Controller = CascadePid<f64, DELAY_CAPACITY>;

    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError> {
        self.params(i, n, air).and_then(CascadePid::new)
    }
}

super::quadrotor_law::quadrotor_kind!(CascadePidConfig, "cascade_pid");
