//! The `[plant.<kind>]` section: which vehicle model the simulator integrates.

use formation_core::model::{FixedWingParams, KinematicLimits};
use serde::{Deserialize, Serialize};

use super::simulation_settings::positive;
use crate::ConfigError;

/// The plant, as `[plant.fixed_wing_point_mass]`, `[plant.double_integrator]` or `[plant.kinematic_fixed_wing]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PlantConfig {
    /// P0's fixed-wing point mass (input: wind-axis force)
    FixedWingPointMass(FixedWingConfig),
    /// `m v' = F + d`, the model of the papers' proofs (input: inertial force)
    DoubleIntegrator(DoubleIntegratorConfig),
    /// P2, P4: quadrotor rigid body (input: thrust and body torques)
    Quadrotor(super::quadrotor_config::QuadrotorConfig),
    /// P1's kinematic fixed-wing: lags `k_V, k_chi, k_gamma` and Table 1 limits
    /// (input: `[V^c, chi^c, gamma^c]`; the world's forces act as input disturbances)
    KinematicFixedWing(KinematicLimits<f64>),
    /// P2: quadrotors carrying a point-mass load on rigid cables (input: thrust and body torques)
    QuadrotorSlungLoad(Box<super::slung_load_config::SlungLoadPlantConfig>),
    /// P3's fixed-wing point mass (input: thrust, load factor, bank; bounds enforced)
    FixedWingLoadFactor(super::fixed_wing_load_factor_config::FixedWingLoadFactorConfig),
}

/// Airframe shared by all fixed-wing agents (their masses are per agent).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedWingConfig {
    /// wing area `S` [m^2]
    pub wing_area: f64,
    /// zero-lift drag coefficient `C_D0` [-]
    pub cd0: f64,
    /// induced-drag factor `k_d` [-]
    pub kd: f64,
    /// air density [kg/m^3]
    #[serde(default = "air_density")]
    pub air_density: f64,
    /// gravity [m/s^2]
    #[serde(default = "gravity")]
    pub gravity: f64,
    /// the run stops when an aircraft's speed falls below this [m/s]
    #[serde(default = "min_speed")]
    pub min_speed: f64,
    /// the run stops as diverged above this speed [m/s]
    #[serde(default = "max_speed")]
    pub max_speed: f64,
}

/// Options of the double integrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DoubleIntegratorConfig {
    /// the run stops as diverged above this speed [m/s]
    #[serde(default = "max_speed")]
    pub max_speed: f64,
}

fn air_density() -> f64 {
    1.225
}
fn gravity() -> f64 {
    9.81
}
fn min_speed() -> f64 {
    5.0
}
fn max_speed() -> f64 {
    1000.0
}

impl FixedWingConfig {
    /// The airframe of an agent of `mass` [kg].
    pub fn airframe(&self, mass: f64) -> FixedWingParams<f64> {
        FixedWingParams {
            mass,
            wing_area: self.wing_area,
            cd0: self.cd0,
            kd: self.kd,
            air_density: self.air_density,
            gravity: self.gravity,
        }
    }
}

impl PlantConfig {
    /// Checks values; paths are relative to `[plant]`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            PlantConfig::FixedWingPointMass(c) => {
                let at = |k: &str| format!("fixed_wing_point_mass.{k}");
                positive(&at("wing_area"), c.wing_area)?;
                for (k, v) in [("cd0", c.cd0), ("kd", c.kd), ("gravity", c.gravity)] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(ConfigError::new(at(k), format!("must be finite and not negative, got {v}")));
                    }
                }
                positive(&at("air_density"), c.air_density)?;
                positive(&at("min_speed"), c.min_speed)?;
                positive(&at("max_speed"), c.max_speed)?;
                if c.min_speed >= c.max_speed {
                    return Err(ConfigError::new(at("min_speed"), "must be below `max_speed`"));
                }
                Ok(())
            }
            PlantConfig::DoubleIntegrator(c) => positive("double_integrator.max_speed", c.max_speed),
            PlantConfig::Quadrotor(c) => c.validate().map_err(|e| e.within("quadrotor")),
            PlantConfig::KinematicFixedWing(l) => l
                .validate()
                .map_err(|e| ConfigError::new(format!("kinematic_fixed_wing.{}", e.parameter()), e.to_string())),
            PlantConfig::QuadrotorSlungLoad(c) => c.validate().map_err(|e| e.within("quadrotor_slung_load")),
            PlantConfig::FixedWingLoadFactor(c) => c.validate().map_err(|e| e.within("fixed_wing_load_factor")),
        }
    }

    /// The plant's name in logs and messages.
    pub fn name(&self) -> &'static str {
        match self {
            PlantConfig::FixedWingPointMass(_) => "fixed_wing_point_mass",
            PlantConfig::DoubleIntegrator(_) => "double_integrator",
            PlantConfig::Quadrotor(_) => "quadrotor",
            PlantConfig::KinematicFixedWing(_) => "kinematic_fixed_wing",
            PlantConfig::QuadrotorSlungLoad(_) => "quadrotor_slung_load",
            PlantConfig::FixedWingLoadFactor(_) => "fixed_wing_load_factor",
        }
    }
}
