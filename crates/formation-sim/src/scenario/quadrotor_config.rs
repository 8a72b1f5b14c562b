//! The `[plant.quadrotor]` table: the airframe shared by all quadrotors (masses per agent).

use serde::{Deserialize, Serialize};

use super::simulation_settings::positive;
use crate::ConfigError;

/// A quadrotor airframe (P4 Table 3 gives the inertia).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuadrotorConfig {
    /// principal moments of inertia `(I_xx, I_yy, I_zz)` [kg m^2]
    pub inertia: [f64; 3],
    /// rotor arm length [m]
    pub arm_length: f64,
    /// largest collective thrust over the weight `m g` [-]
    #[serde(default = "thrust_to_weight")]
    pub thrust_to_weight: f64,
    /// largest yaw torque [N m]
    pub max_yaw_torque: f64,
    /// gravity [m/s^2]
    #[serde(default = "gravity")]
    pub gravity: f64,
    /// the run stops as diverged above this speed [m/s]
    #[serde(default = "max_speed")]
    pub max_speed: f64,
    /// the run stops as diverged beyond this roll or pitch [deg]
    #[serde(default = "max_tilt_deg")]
    pub max_tilt_deg: f64,
}

fn thrust_to_weight() -> f64 {
    2.0
}
fn gravity() -> f64 {
    9.81
}
fn max_speed() -> f64 {
    200.0
}
fn max_tilt_deg() -> f64 {
    80.0
}

impl QuadrotorConfig {
    /// The largest thrust of an agent of `mass` [kg] [N].
    pub fn max_thrust(&self, mass: f64) -> f64 {
        self.thrust_to_weight * mass * self.gravity
    }

    /// Checks values; paths are relative to this table.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (k, v) in self.inertia.iter().enumerate() {
            positive(&format!("inertia[{k}]"), *v)?;
        }
        positive("arm_length", self.arm_length)?;
        positive("max_yaw_torque", self.max_yaw_torque)?;
        positive("gravity", self.gravity)?;
        positive("max_speed", self.max_speed)?;
        if !(self.thrust_to_weight.is_finite() && self.thrust_to_weight > 1.0) {
            return Err(ConfigError::new("thrust_to_weight", "must be finite and above 1 (else it cannot hover)"));
        }
        if !(self.max_tilt_deg > 0.0 && self.max_tilt_deg < 90.0) {
            return Err(ConfigError::new("max_tilt_deg", "must lie strictly between 0 and 90 degrees"));
        }
        Ok(())
    }
}
