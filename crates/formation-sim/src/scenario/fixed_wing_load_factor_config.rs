//! `[plant.fixed_wing_load_factor]`: P3's aircraft (eq. (1), (38) and the bounds of section 4).

use formation_core::model::{FixedWingParams, ThrustLoadBankLimits, ThrustLoadBankModel};
use serde::{Deserialize, Serialize};

use crate::ConfigError;

fn one() -> f64 {
    1.0
}

/// `[plant.fixed_wing_load_factor]`: P3's aircraft (masses per agent).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedWingLoadFactorConfig {
    /// wing area `S_w` [m^2]
    pub wing_area: f64,
    /// `C_D0` [-]
    pub cd0: f64,
    /// induced-drag coefficient `k_d` [-]
    pub kd: f64,
    /// load-factor effectiveness `k_n` [-]
    #[serde(default = "one")]
    pub load_factor_effectiveness: f64,
    /// air density [kg/m^3]
    #[serde(default = "air_density")]
    pub air_density: f64,
    /// gravity [m/s^2]
    #[serde(default = "gravity")]
    pub gravity: f64,
    /// `[T_min, T_max]` [N]
    pub thrust: [f64; 2],
    /// `[n_min, n_max]` [-]
    pub load_factor: [f64; 2],
    /// `phi_max` [deg]
    pub bank_deg: f64,
    /// `[V_min, V_max]` [m/s]: counted, a point mass cannot enforce it
    pub speed: [f64; 2],
    /// `[gamma_min, gamma_max]` [deg]: counted
    pub path_angle_deg: [f64; 2],
    /// the run stops below this speed [m/s]
    pub stall_speed: f64,
    /// the run stops as diverged above this speed [m/s]
    pub max_speed: f64,
}

fn air_density() -> f64 {
    1.225
}
fn gravity() -> f64 {
    9.81
}

impl FixedWingLoadFactorConfig {
    /// The on-board and plant model for a drone of mass `mass`.
    pub fn model(&self, mass: f64) -> ThrustLoadBankModel<f64> {
        ThrustLoadBankModel {
            airframe: FixedWingParams {
                mass,
                wing_area: self.wing_area,
                cd0: self.cd0,
                kd: self.kd,
                air_density: self.air_density,
                gravity: self.gravity,
            },
            load_factor_effectiveness: self.load_factor_effectiveness,
            limits: ThrustLoadBankLimits {
                thrust: self.thrust,
                load_factor: self.load_factor,
                bank: self.bank_deg.to_radians(),
            },
        }
    }

    /// Checks the airframe and bounds; paths relative to `[plant.fixed_wing_load_factor]`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.model(1.0).validate().map_err(|e| {
            let key = match e.parameter() {
                "thrust_min" => "thrust",
                "load_factor_min" => "load_factor",
                "bank" => "bank_deg",
                k => k,
            };
            ConfigError::new(key, e.to_string())
        })?;
        for (key, b) in [("speed", self.speed), ("path_angle_deg", self.path_angle_deg)] {
            if !(b[0].is_finite() && b[1].is_finite() && b[0] < b[1]) {
                return Err(ConfigError::new(key, "must be `[min, max]` with min < max"));
            }
        }
        if !(self.stall_speed > 0.0 && self.stall_speed < self.max_speed && self.max_speed.is_finite()) {
            return Err(ConfigError::new("stall_speed", "must be positive and below `max_speed`"));
        }
        Ok(())
    }
}
