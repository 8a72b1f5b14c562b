//! A margin for the quadrotor's attitude lag (P4's plant; docs/safety.md, "Quadrotors",
//! "The attitude-lag margin"). The filter bounds the *commanded* acceleration; the drone
//! realises `a_r = (T/m) z_b - g e_z` along its *current* body axis `z_b`. `thrust_vector`
//! divides the thrust by the current tilt, so the vertical part is realised and the gap
//! `|a_r - a_cmd|` is the horizontal error of pointing the thrust, at most
//! `(T/m) |tilt error|`. P4's attitude loop is a P loop on the angle (gain `k`, Table 1)
//! around a rate loop: read as a first-order lag with time constant `tau = 1/k`, the gap
//! `G` now costs at most `G tau` of velocity and `G tau^2 / 2` of position over the coming
//! `tau` (as the delay margin does with a neighbour's acceleration bound). The filter lowers
//! each barrier's reading by these, divided by the drone's share of a pair (its own lag is
//! its own to cover).

use crate::math::{Vec3, clamp, cst, is_finite3};
use crate::real::Real;

/// Distance and closing speed the drone's own motion may differ from what the filter assumes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OwnMotionMargin<T: Real> {
    /// position [m]
    pub position: T,
    /// velocity [m/s]
    pub velocity: T,
}

impl<T: Real> OwnMotionMargin<T> {
    /// No margin (the commanded acceleration is realised at once).
    pub fn zero() -> Self {
        Self { position: T::zero(), velocity: T::zero() }
    }
}

/// Body z axis (the thrust direction) in the inertial frame for Euler ZYX `(roll, pitch, yaw)`.
pub fn thrust_axis<T: Real>(attitude: &Vec3<T>) -> Vec3<T> {
    let (sph, cph) = (attitude.x.sin(), attitude.x.cos());
    let (sth, cth) = (attitude.y.sin(), attitude.y.cos());
    let (sps, cps) = (attitude.z.sin(), attitude.z.cos());
    Vec3::new(cps * sth * cph + sps * sph, sps * sth * cph - cps * sph, cth * cph)
}

/// The acceleration the drone realises now at `attitude` when `thrust_vector` was asked for
/// `commanded` [m/s^2]: thrust `m (a_z + g) / cos(tilt)` (the tilt clamped to `[0.5, 1]` as
/// there) along the current thrust axis. The thrust limit is not applied.
pub fn realised_acceleration<T: Real>(commanded: &Vec3<T>, attitude: &Vec3<T>, gravity: T) -> Vec3<T> {
    let up = (commanded.z + gravity).max(gravity * cst(0.2));
    let z = thrust_axis(attitude);
    let tilt = clamp(attitude.x.cos() * attitude.y.cos(), cst(0.5), T::one());
    z * (up / tilt) - Vec3::z() * gravity
}

/// The margin for a drone now at `attitude` whose attitude loop follows `commanded` (the
/// acceleration last applied) with time constant `time_constant` [s]: gap
/// `G = |a_r - commanded|`, margin `(G tau^2 / 2, G tau)`. Zero for non-finite inputs
/// (the filter flags those itself).
pub fn attitude_lag_margin<T: Real>(
    commanded: &Vec3<T>,
    attitude: &Vec3<T>,
    gravity: T,
    time_constant: T,
) -> (T, OwnMotionMargin<T>) {
    if !(is_finite3(commanded) && is_finite3(attitude) && gravity.is_finite() && time_constant.is_finite()) {
        return (T::zero(), OwnMotionMargin::zero());
    }
    let tau = time_constant.max(T::zero());
    let gap = (realised_acceleration(commanded, attitude, gravity) - commanded).norm();
    (gap, OwnMotionMargin { position: gap * tau * tau * cst(0.5), velocity: gap * tau })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::thrust_vector;

    #[test]
    fn at_the_commanded_attitude_there_is_no_gap() {
        let a = Vec3::new(2.0_f64, -1.0, 0.5);
        let tv = thrust_vector(a, 0.3, &Vec3::zeros(), 0.25, 9.81, 0.6, 100.0);
        let (gap, m) = attitude_lag_margin(&a, &tv.attitude, 9.81, 0.5);
        assert!(gap < 1e-12, "{gap}");
        assert!(m.position.abs() < 1e-12 && m.velocity.abs() < 1e-12);
    }

    #[test]
    fn a_level_drone_asked_to_accelerate_sideways_lags_by_the_whole_command() {
        // level, asked for 3 m/s^2 along x: it realises 0 horizontally, gap 3 m/s^2
        let a = Vec3::new(3.0_f32, 0.0, 0.0);
        let (gap, m) = attitude_lag_margin(&a, &Vec3::zeros(), 9.81, 0.5);
        assert!((gap - 3.0).abs() < 1e-5, "{gap}");
        assert!((m.velocity - 1.5).abs() < 1e-5 && (m.position - 0.375).abs() < 1e-5);
        // the gap is at most (T/m) times the tilt error
        let up = 9.81_f32;
        let tilt_error = (3.0_f32 / up).atan();
        assert!(gap <= (3.0 * 3.0 + up * up).sqrt() * tilt_error + 1e-4);
    }

    #[test]
    fn non_finite_inputs_give_no_margin() {
        let (gap, m) = attitude_lag_margin(&Vec3::new(f64::NAN, 0.0, 0.0), &Vec3::zeros(), 9.81, 0.5);
        assert_eq!((gap, m), (0.0, OwnMotionMargin::zero()));
    }
}
