//! What a drone knows of itself.

use crate::math::{Vec3, is_finite3};
use crate::real::Real;

/// The drone's own navigation state, as its estimator gives it (inertial frame, z up).
///
/// The same struct serves every plant: for point-mass fixed-wing models the
/// attitude is `(bank phi, flight-path gamma, heading chi)`, for quadrotors the
/// Euler angles `(roll, pitch, yaw)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OwnState<T: Real> {
    /// position `p_i` [m]
    pub position: Vec3<T>,
    /// velocity `v_i = dp_i/dt` [m/s]
    pub velocity: Vec3<T>,
    /// attitude angles (roll/bank, pitch/flight-path, yaw/heading) [rad]
    pub attitude: Vec3<T>,
    /// body angular rates (p, q, r) [rad/s]; zero for point-mass plants
    pub angular_rate: Vec3<T>,
}

impl<T: Real> OwnState<T> {
    /// A state at `position` moving with `velocity`, level and not rotating.
    pub fn new(position: Vec3<T>, velocity: Vec3<T>) -> Self {
        Self { position, velocity, attitude: Vec3::zeros(), angular_rate: Vec3::zeros() }
    }

    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        is_finite3(&self.position)
            && is_finite3(&self.velocity)
            && is_finite3(&self.attitude)
            && is_finite3(&self.angular_rate)
    }
}
