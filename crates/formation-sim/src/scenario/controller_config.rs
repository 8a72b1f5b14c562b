//! The `[controller.<kind>]` section: the on-board controller every drone runs.

use formation_core::control::{DisturbanceSign, SaturationScope};
use formation_core::observer::EsoParams;
use formation_core::potential::BarrierParams;
use formation_core::saturation::AntiWindupParams;
use serde::{Deserialize, Serialize};

/// The controller, as `[controller.collision_free_formation]` (more kinds come with P1 to P4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerConfig {
    /// P0: ESO + saturation with anti-windup + barrier potentials + delayed consensus
    CollisionFreeFormation(CollisionFreeFormationConfig),
    /// P4: dual-loop (position, attitude) cascade PID with loop delays, uncompensated
    CascadePid(super::quadrotor_control_config::CascadePidConfig),
    /// P4: synchronisation on delayed errors with delay compensation
    DelaySynchronization(super::quadrotor_control_config::DelaySynchronizationConfig),
}

/// Which model the on-board feedback linearisation compensates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OnboardModelChoice {
    /// the model of the simulated plant (fixed-wing terms on a fixed-wing plant)
    #[default]
    Plant,
    /// the double integrator of the proofs, whatever the plant
    DoubleIntegrator,
}

/// P0's controller parameters (Table 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionFreeFormationConfig {
    /// saturation limit `F_max` [N]
    pub max_force: f64,
    /// what `F_max` bounds: `manoeuvre` (beyond trim, default) or `total` (as printed)
    #[serde(default)]
    pub saturation_scope: SaturationScope,
    /// formation gain `k_i2` [-]
    pub formation_gain: f64,
    /// `oppose` (`-d_hat`, default) or `as_printed` (`+d_hat` outside `R^-1`)
    #[serde(default)]
    pub disturbance_sign: DisturbanceSign,
    /// model compensated on board
    #[serde(default)]
    pub onboard_model: OnboardModelChoice,
    /// start the ESO at the drone's own position and velocity instead of zero
    #[serde(default)]
    pub warm_start_observer: bool,
    /// extended state observer (`delta`, `l`, `gain_form`)
    pub eso: EsoParams<f64>,
    /// anti-windup compensator (`gain` = `k_i1`, `initial` = `xi_i(0)`)
    pub anti_windup: AntiWindupParams<f64>,
    /// barrier potential (`gain` = `K_a`, `safety_distance` = `d_ij`)
    pub barrier: BarrierParams<f64>,
}

impl ControllerConfig {
    /// The controller's name in logs and messages.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerConfig::CollisionFreeFormation(_) => "collision_free_formation",
            ControllerConfig::CascadePid(_) => "cascade_pid",
            ControllerConfig::DelaySynchronization(_) => "delay_synchronization",
        }
    }

    /// The key of this controller's table under `[controller]`.
    pub fn key(&self) -> String {
        format!("controller.{}", self.name())
    }

    /// The safety distance the controller keeps between drones, if it has one [m].
    pub fn safety_distance(&self) -> Option<f64> {
        match self {
            ControllerConfig::CollisionFreeFormation(c) => Some(c.barrier.safety_distance),
            ControllerConfig::CascadePid(_) | ControllerConfig::DelaySynchronization(_) => None,
        }
    }

    /// The bound on the controller's effort (`Controller::effort`), if it has one.
    pub fn command_limit(&self) -> Option<f64> {
        match self {
            ControllerConfig::CollisionFreeFormation(c) => Some(c.max_force),
            ControllerConfig::CascadePid(_) | ControllerConfig::DelaySynchronization(_) => None,
        }
    }

    /// Whether the controller's guarantees need a strongly connected graph.
    pub fn needs_strong_connectivity(&self) -> bool {
        match self {
            ControllerConfig::CollisionFreeFormation(_) => true,
            ControllerConfig::CascadePid(_) | ControllerConfig::DelaySynchronization(_) => false,
        }
    }
}
