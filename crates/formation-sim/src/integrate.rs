//! Time integration of a plant over one control period with the inputs held (zero-order hold).

pub mod dormand_prince;
pub mod rk4;

use formation_core::Actuation;
use serde::Serialize;

use crate::plant::{Environment, Plant};
pub use crate::scenario::integrator_kind::IntegratorKind;
pub use dormand_prince::DormandPrince;
pub use rk4::Rk4;

/// An integration that could not complete.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegrationError {
    /// time reached [s]
    pub time: f64,
    /// why it stopped
    pub reason: String,
}

/// Counters of the work done.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct IntegrationStats {
    /// accepted steps
    pub steps: u64,
    /// rejected steps (adaptive only)
    pub rejected: u64,
    /// right-hand-side evaluations
    pub evaluations: u64,
    /// smallest accepted step [s]
    pub min_step: f64,
}

/// Either integrator, with its work buffers.
#[derive(Clone, Debug)]
pub enum Integrator {
    /// fixed step
    Rk4(Rk4),
    /// adaptive
    Dopri5(DormandPrince),
}

impl Integrator {
    /// Advances `x` from `t` to `t + dt` with `inputs` held.
    pub fn advance<P: Plant, E: Environment>(
        &mut self,
        plant: &P,
        t: f64,
        x: &mut [f64],
        inputs: &[Actuation<f64>],
        env: &E,
        dt: f64,
    ) -> Result<(), IntegrationError> {
        match self {
            Integrator::Rk4(i) => {
                i.advance(plant, t, x, inputs, env, dt);
                Ok(())
            }
            Integrator::Dopri5(i) => i.advance(plant, t, x, inputs, env, dt),
        }
    }

    /// Work counters so far.
    pub fn stats(&self) -> IntegrationStats {
        match self {
            Integrator::Rk4(i) => i.stats,
            Integrator::Dopri5(i) => i.stats,
        }
    }
}
