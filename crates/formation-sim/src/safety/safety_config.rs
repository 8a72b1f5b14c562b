//! The `[safety]` section resolved against the scenario: the parameters of the CBF safety
//! filter around every drone's controller.

use formation_core::safety::{CbfFilterParams, InputPolytope, RightHandRule};

use formation_core::model::{FixedWingParams, KinematicLimits, ThrustLoadBankModel};

pub use crate::scenario::safety_config::{FilterKind, SafetyConfig, SolverKind};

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
