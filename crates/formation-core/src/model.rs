//! Model terms a controller needs on board.

pub mod fixed_wing_point_mass;
pub mod onboard;

pub use fixed_wing_point_mass::{FixedWingParams, WindAxes, wind_axes};
pub use onboard::OnboardModel;
