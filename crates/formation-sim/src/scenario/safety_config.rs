//! The `[safety]` section: the CBF safety filter around every drone's controller, as the
//! scenario gives it (the resolution against the scenario is `crate::safety::safety_config`).

use formation_core::safety::{BarrierKind, InfeasibleFallback};
use serde::{Deserialize, Serialize};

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
