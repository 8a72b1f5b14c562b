//! Model terms a controller needs on board.

pub mod fixed_wing_point_mass;
pub mod onboard;
pub mod quadrotor_attitude;

pub use fixed_wing_point_mass::{FixedWingParams, WindAxes, wind_axes};
pub use onboard::OnboardModel;
pub use quadrotor_attitude::{ThrustVector, thrust_vector};
