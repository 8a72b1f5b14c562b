//! P2, P4: a quadrotor realises an acceleration by tilting its thrust: the attitude
//! setpoint (roll, pitch at the given yaw) and the collective thrust for `a + g e_z`.

use crate::math::{Vec3, clamp, cst};
use crate::real::Real;

/// An acceleration command turned into an attitude setpoint and a thrust.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrustVector<T: Real> {
    /// (roll, pitch, yaw) setpoint [rad]
    pub attitude: Vec3<T>,
    /// collective thrust [N]
    pub thrust: T,
    /// the acceleration actually asked for after the tilt and thrust limits [m/s^2]
    pub acceleration: Vec3<T>,
    /// a limit cut the command
    pub saturated: bool,
}

/// `a` [m/s^2] (inertial, z up) at yaw `yaw` [rad] for a drone of `mass` [kg] now at
/// `attitude`, with tilt at most `max_tilt` [rad] and thrust in `[0, max_thrust]` [N].
/// Euler ZYX: body z in the inertial frame is `(c psi s th c ph + s psi s ph, s psi s th c ph - c psi s ph, c th c ph)`.
pub fn thrust_vector<T: Real>(
    a: Vec3<T>,
    yaw: T,
    attitude: &Vec3<T>,
    mass: T,
    gravity: T,
    max_tilt: T,
    max_thrust: T,
) -> ThrustVector<T> {
    let mut saturated = false;
    // vertical: at least 0.2 g of upward specific force, so the tilt stays defined
    let min_up = gravity * cst(0.2);
    let mut up = gravity + a.z;
    if up < min_up {
        up = min_up;
        saturated = true;
    }
    let mut horizontal = Vec3::new(a.x, a.y, T::zero());
    let limit = up * max_tilt.tan();
    let h = horizontal.norm();
    if h > limit {
        horizontal *= limit / h;
        saturated = true;
    }
    let (s, c) = (yaw.sin(), yaw.cos());
    let ax_b = horizontal.x * c + horizontal.y * s;
    let ay_b = -horizontal.x * s + horizontal.y * c;
    let pitch = ax_b.atan2(up);
    let roll = (-ay_b * pitch.cos()).atan2(up);
    let tilt = clamp(attitude.x.cos() * attitude.y.cos(), cst(0.5), T::one());
    let mut thrust = mass * up / tilt;
    if thrust > max_thrust {
        thrust = max_thrust;
        saturated = true;
    }
    ThrustVector {
        attitude: Vec3::new(roll, pitch, yaw),
        thrust,
        acceleration: Vec3::new(horizontal.x, horizontal.y, up - gravity),
        saturated,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tilted_thrust_points_along_the_asked_acceleration() {
        let a = Vec3::new(1.0_f64, -2.0, 0.5);
        let tv = thrust_vector(a, 0.7, &Vec3::zeros(), 1.0, 9.81, 1.0, 100.0);
        let (ph, th, ps) = (tv.attitude.x, tv.attitude.y, tv.attitude.z);
        let z = Vec3::new(
            ps.cos() * th.sin() * ph.cos() + ps.sin() * ph.sin(),
            ps.sin() * th.sin() * ph.cos() - ps.cos() * ph.sin(),
            th.cos() * ph.cos(),
        );
        let f = Vec3::new(a.x, a.y, a.z + 9.81);
        assert!((z - f.normalize()).norm() < 1e-12, "{z} vs {}", f.normalize());
        assert!(!tv.saturated);
    }

    #[test]
    fn tilt_and_thrust_limits_cut_the_command() {
        let tv = thrust_vector(Vec3::new(50.0_f32, 0.0, 0.0), 0.0, &Vec3::zeros(), 1.0, 9.81, 0.5, 100.0);
        assert!(tv.saturated && (tv.attitude.y - 0.5).abs() < 1e-5);
        let tv = thrust_vector(Vec3::new(0.0, 0.0, 30.0_f64), 0.0, &Vec3::zeros(), 1.0, 9.81, 0.5, 20.0);
        assert!(tv.saturated && tv.thrust == 20.0);
    }
}
