//! The `[controller.<kind>]` section: the on-board controller every drone runs.

use formation_core::control::{AntiWindupLaw, DEFAULT_AUXILIARY_THRESHOLD, DisturbanceSign, SaturationScope};
use formation_core::observer::EsoParams;
use formation_core::observer::LeaderEstimatorParams;
use formation_core::potential::BarrierParams;
use formation_core::saturation::{AntiWindupParams, BoundaryLayer};
use serde::{Deserialize, Serialize};

use super::dmpc_config::DmpcConfig;

super::controller_section::controller_sections! {
    /// P0: ESO + saturation with anti-windup + barrier potentials + delayed consensus
    CollisionFreeFormation(CollisionFreeFormationConfig) = "collision_free_formation",
    /// P4: dual-loop (position, attitude) cascade PID with loop delays, uncompensated
    CascadePid(super::quadrotor_control_config::CascadePidConfig) = "cascade_pid",
    /// P4: synchronisation on delayed errors with delay compensation
    DelaySynchronization(super::quadrotor_control_config::DelaySynchronizationConfig) = "delay_synchronization",
    /// P1: passivity-based sliding-mode control on the kinematic fixed-wing
    Pbsmc(PbsmcConfig) = "pbsmc",
    /// P1 Table 3 baseline: leader-following consensus control (CC)
    ConsensusFormation(ConsensusFormationConfig) = "consensus_formation",
    /// P1 Table 3 baseline: improved sliding-mode control (ISMC)
    ImprovedSmc(ImprovedSmcConfig) = "improved_smc",
    /// P1 Table 3 baseline: distributed MPC, one clarabel QP per drone and control period
    Dmpc(DmpcConfig) = "dmpc",
    /// P2: IPPC + integral backstepping SMC + EDO for the slung-load team (and its Table 4 baselines)
    SlungLoadTransport(super::slung_load_control_config::SlungLoadTransportConfig) = "slung_load_transport",
    /// P3: cooperative target fencing with collision, obstacle avoidance and connectivity (eq. (22))
    TargetFencing(super::target_fencing_config::TargetFencingConfig) = "target_fencing",
}

/// A `[controller.<name>]` table whose name is not a shipped kind: the registry parses it.
#[derive(Clone, Debug, PartialEq)]
pub struct RegisteredSection {
    /// the table's name under `[controller]`
    pub name: String,
    /// the table as written
    pub table: toml::Table,
}

fn sign_layer() -> BoundaryLayer<f64> {
    BoundaryLayer::Sign
}

/// P1's PBSMC gains (section 5.1); lags and limits come from `[plant.kinematic_fixed_wing]`,
/// offsets from each agent's `formation_offset`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PbsmcConfig {
    /// leader consensus estimator (`kappa`, `gain`, `propagate`)
    pub estimator: LeaderEstimatorParams<f64>,
    /// sliding-surface gain `K` (diagonal) [s]
    pub k: [f64; 3],
    /// `K_p` (diagonal: 3 position rows [1/s^2], 3 velocity rows [1/s])
    pub kp: [f64; 6],
    /// `K_d` (diagonal: 3 position rows [1/s], 3 velocity rows [-])
    pub kd: [f64; 6],
    /// `K_s` (diagonal) [m/s^2]
    pub ks: [f64; 3],
    /// `{ kind = "sign" }` (as printed, default), `{ kind = "saturation", width = phi }` or `{ kind = "tanh", width = phi }`
    #[serde(default = "sign_layer")]
    pub boundary_layer: BoundaryLayer<f64>,
}

/// CC gains (P1 gives none: ours, docs/papers.md (P1)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConsensusFormationConfig {
    /// leader estimator (broadcast and logged errors only)
    #[serde(default)]
    pub estimator: LeaderEstimatorParams<f64>,
    /// position consensus gain `k_q` [1/s^2]
    pub position_gain: f64,
    /// velocity consensus gain `k_v` [1/s]
    pub velocity_gain: f64,
    /// weight `kappa` of a pinned drone's leader link [-]
    pub leader_weight: f64,
}

/// ISMC gains (P1 gives none: ours, docs/papers.md (P1)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImprovedSmcConfig {
    /// leader consensus estimator
    pub estimator: LeaderEstimatorParams<f64>,
    /// surface slope `lambda` [1/s]
    pub lambda: f64,
    /// exponential reaching gain `k_1` [1/s]
    pub reaching_gain: f64,
    /// switching gain `k_2` [m/s^2]
    pub switching_gain: f64,
    /// switching function (default: saturation of width 1 m/s)
    #[serde(default = "ismc_layer")]
    pub boundary_layer: BoundaryLayer<f64>,
}

fn ismc_layer() -> BoundaryLayer<f64> {
    BoundaryLayer::Saturation { width: 1.0 }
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
    /// anti-windup compensator (`gain` = `k_i1`, `initial` = `xi_i(0)`, `law`, `threshold`)
    pub anti_windup: AntiWindupConfig,
    /// barrier potential (`gain` = `K_a`, `safety_distance` = `d_ij`)
    pub barrier: BarrierParams<f64>,
}

/// P0's anti-windup compensator (`[controller.collision_free_formation.anti_windup]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AntiWindupConfig {
    /// gain `k_i1` [1/s]
    pub gain: f64,
    /// initial state `xi_i(0)` [N] (P0 Table 1: `[1, 1, 1]`; zero keeps the auxiliary law heading-free)
    pub initial: [f64; 3],
    /// regularisation floor of `|xi|^2` [N^2] of the printed law
    #[serde(default = "default_floor")]
    pub floor: f64,
    /// `printed_direction` (reading R7, default) or `auxiliary` (driven by the deficiency, R9)
    #[serde(default)]
    pub law: AntiWindupLaw,
    /// radius `mu` [N] of the auxiliary law's ball (default 0.1)
    #[serde(default = "default_threshold")]
    pub threshold: f64,
}

fn default_floor() -> f64 {
    AntiWindupParams::<f64>::default().floor
}

fn default_threshold() -> f64 {
    DEFAULT_AUXILIARY_THRESHOLD
}

impl AntiWindupConfig {
    /// The core parameters of either law.
    pub fn params(&self) -> AntiWindupParams<f64> {
        AntiWindupParams { gain: self.gain, initial: self.initial, floor: self.floor }
    }
}

impl ControllerConfig {
    /// The key of this controller's table under `[controller]`.
    pub fn key(&self) -> String {
        format!("controller.{}", self.name())
    }
}
