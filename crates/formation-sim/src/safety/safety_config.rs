//! The `[safety]` section: the CBF safety filter around every drone's controller.

use formation_core::safety::{BarrierKind, CbfFilterParams, InfeasibleFallback, InputPolytope, RightHandRule};
use serde::{Deserialize, Serialize};

use formation_core::model::{FixedWingParams, KinematicLimits, ThrustLoadBankModel};

/// Which filter runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterKind {
    /// no filter: the controller's command is applied as it is (for `formation compare`)
    None,
    /// the exponential-CBF quadratic-programme filter (docs/safety.md)
    Cbf,
}

/// Which QP solver the filter uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// formation-core's allocation-free Goldfarb-Idnani solver (what firmware runs)
    #[default]
    Core,
    /// clarabel, on the constraints the core filter built (reference; allocates)
    Clarabel,
}

/// `[safety]`: `filter = "cbf"` wraps every drone's controller in the safety filter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafetyConfig {
    /// `"cbf"` or `"none"`
    pub filter: FilterKind,
    /// distance kept between drone centres [m]; default: the controller's safety distance
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety_distance: Option<f64>,
    /// distance kept from obstacle surfaces [m]
    #[serde(default = "one")]
    pub obstacle_clearance: f64,
    /// both ECBF poles at `-rate` (`k0 = rate^2`, `k1 = 2 rate`) [1/s]
    #[serde(default = "one")]
    pub rate: f64,
    /// this drone's share of each pair's constraint [-] (1/2: equal responsibility)
    #[serde(default = "half")]
    pub share: f64,
    /// per-axis input bound of the filtered force, `|F_k| <= max_force` [N];
    /// default: the controller's `F_max / sqrt(3)` (the box inside its ball)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_force: Option<f64>,
    /// bound on a neighbour's acceleration for the delay margin [m/s^2];
    /// default: `sqrt(3) max_force` over the lightest drone's mass
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub neighbour_max_acceleration: Option<f64>,
    /// `"slack"` (barriers relaxed by a heavily weighted slack) or `"brake"`
    #[serde(default)]
    pub fallback: InfeasibleFallback,
    /// weight of the squared slack [-]
    #[serde(default = "slack_weight")]
    pub slack_weight: f64,
    /// `"core"` (allocation-free, default) or `"clarabel"`
    #[serde(default)]
    pub solver: SolverKind,
    /// iteration budget of the core QP solver [-]
    #[serde(default = "max_iterations")]
    pub max_iterations: u16,
    /// `"exponential"` (default: the second-order ECBF) or `"braking"` (Wang, Ames and
    /// Egerstedt's bound-aware `sqrt(2 (a_i + a_j)(|p| - D)) + n^T v`, `h' >= -rate h`)
    #[serde(default)]
    pub barrier: BarrierKind,
    /// braking acceleration each drone's bound guarantees, `a_i` of the braking barrier
    /// [m/s^2]; default: `max_force` over the heaviest drone's mass
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub braking_acceleration: Option<f64>,
    /// quadrotors: lower every barrier by what the attitude loop's lag can cost
    /// (`attitude_lag_margin`, docs/safety.md "The attitude-lag margin"); default off
    #[serde(default, skip_serializing_if = "is_false")]
    pub attitude_lag_margin: bool,
    /// quadrotors: right-hand-rule bias added to the nominal acceleration of a drone the
    /// filter holds up [m/s^2] (`deadlock_perturbation`); 0 (default): off
    #[serde(default, skip_serializing_if = "is_zero")]
    pub deadlock_bias: f64,
    /// quadrotors: progress along the nominal direction below which a filtered drone counts
    /// as stalled, for `deadlock_bias` [m/s]
    #[serde(default = "stall_speed", skip_serializing_if = "is_default_stall_speed")]
    pub deadlock_stall_speed: f64,
}

fn is_false(b: &bool) -> bool {
    !*b
}
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}
fn stall_speed() -> f64 {
    0.5
}
fn is_default_stall_speed(x: &f64) -> bool {
    *x == stall_speed()
}

fn one() -> f64 {
    1.0
}
fn half() -> f64 {
    0.5
}
fn slack_weight() -> f64 {
    1.0e4
}
fn max_iterations() -> u16 {
    64
}

/// The filter parameters of one run, resolved against the scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolvedSafety {
    /// the core filter's parameters (accelerations in m/s^2)
    pub params: CbfFilterParams<f64>,
    /// the solver
    pub solver: SolverKind,
    /// the input set the filtered command must stay in
    pub bound: SafetyBound,
    /// on the quadrotor with `attitude_lag_margin`: the attitude loop's time constant
    /// `1 / angle_gain` (the slower of roll and pitch) [s]
    pub attitude_lag_time_constant: Option<f64>,
    /// on the quadrotor with `deadlock_bias > 0`: the right-hand rule
    pub deadlock: Option<RightHandRule<f64>>,
}

/// The input set the filter holds, the plant's where the controller's command enters it.
// one per drone, copied once into its wrapper: the size difference does not matter
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SafetyBound {
    /// the double integrator: `|F_k| <= max_force` on each axis [N]
    ForceBox {
        /// per-axis force bound [N]
        max_force: f64,
    },
    /// P0's fixed-wing point mass: the wind-axis force bound mapped to inertial acceleration
    WindAxis {
        /// the airframe and whether the bound is around trim
        plant: WindAxisBound,
        /// per-axis force bound [N]
        max_force: f64,
    },
    /// P3's fixed-wing (`[plant.fixed_wing_load_factor]`): its model and `T, n, phi` bounds
    /// (mass: the first drone's; each wrapper sets its own)
    ThrustLoadBank(ThrustLoadBankModel<f64>),
    /// `[plant.quadrotor]` under P4's controllers: the inner polytope of the accelerations the
    /// tilt and thrust limits reach (the same for every drone: thrust-to-weight is common)
    Quadrotor(InputPolytope<f64>),
    /// P1's `[plant.kinematic_fixed_wing]`: the lags and Table 1 limits, whose box in the path
    /// frame is rebuilt from each drone's state every tick
    Kinematic(KinematicLimits<f64>),
    /// `[plant.quadrotor_slung_load]` (P2's controller): the limits of its polytope, built per
    /// tick from the drone's attitude and shifted by the EDO's estimate (docs/safety.md, "P2's slung load")
    SlungLoad(SlungLoadBound),
}

/// P2's input limits as the filter bounds them: `U1 <= thrust_limit` and the tilt limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlungLoadBound {
    /// gravity [m/s^2]
    pub gravity: f64,
    /// the controller's largest roll or pitch reference `max_tilt_deg` [rad]
    pub max_tilt: f64,
    /// P2's tanh limit of `U1` (`input_limits[0]`) [N]
    pub thrust_limit: f64,
}

/// The fixed-wing point mass's input, for filtering in inertial acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindAxisBound {
    /// the airframe (mass: the first drone's; each wrapper sets its own)
    pub airframe: FixedWingParams<f64>,
    /// true: `|F_k - trim_k| <= max_force`; false: `|F_k| <= max_force`
    pub around_trim: bool,
}

/// Constraints the simulator's filter holds: 6 input bounds, 1 slack bound, 57 barriers.
pub const FILTER_CAPACITY: usize = 64;
