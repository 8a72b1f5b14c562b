//! Safety filter: exponential control-barrier-function constraints for neighbours and
//! obstacles, the input bounds, and an allocation-free QP that keeps the command closest
//! to the nominal one (docs/safety.md).

pub mod acceleration_filter;
pub mod attitude_lag_margin;
pub mod barrier_constraint;
pub mod braking_barrier;
pub mod cbf_filter;
pub mod deadlock_perturbation;
pub mod half_space_qp;
pub mod input_polytope;
pub mod slung_load_polytope;
pub mod speed_heading_path_acceleration;
pub mod thrust_load_bank_acceleration;
pub mod tilt_thrust_polytope;
pub mod wind_axis_acceleration;

pub use acceleration_filter::{AccelerationFilter, FilteredTick, Unfiltered};
pub use attitude_lag_margin::{OwnMotionMargin, attitude_lag_margin, realised_acceleration, thrust_axis};
pub use barrier_constraint::{BarrierConstraint, EcbfGains, RelativeReading, barrier_constraint};
pub use braking_barrier::{box_braking_acceleration, braking_barrier_constraint};
pub use cbf_filter::{BarrierKind, CbfFilter, CbfFilterParams, InfeasibleFallback, SafetyCommand, SafetyStatus};
pub use deadlock_perturbation::RightHandRule;
pub use half_space_qp::{HalfSpaces, MAX_VARS, QpSolution, QpStatus};
pub use input_polytope::{InputPolytope, MAX_BOUND_ROWS};
pub use slung_load_polytope::{slung_load_braking_acceleration, slung_load_polytope};
pub use speed_heading_path_acceleration::{
    path_frame_components, speed_heading_path_inradius, speed_heading_path_max_acceleration,
    speed_heading_path_polytope,
};
pub use thrust_load_bank_acceleration::thrust_load_bank_polytope;
pub use tilt_thrust_polytope::{tilt_thrust_braking_acceleration, tilt_thrust_polytope};
pub use wind_axis_acceleration::{
    acceleration_to_wind_axis, wind_axis_box_excess, wind_axis_input_polytope, wind_axis_to_acceleration,
    wind_axis_trim,
};
