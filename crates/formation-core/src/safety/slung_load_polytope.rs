//! The accelerations P2's transport controller may ask of its thrust within P2's input limits:
//! the channels' command `a = (u_x/m, u_y/m, c U1/m - g)` (section 2.3.4's gains `1/m`, `c/m`,
//! `c = cos(theta) cos(phi)`), realised by the tilt of section 2.3.6 (`attitude_reference`).
//! The tilt and thrust polytope of `tilt_thrust_polytope` with its cap at `U1 <= limit_u1`:
//! `a_z + g <= c limit_u1 / m`. docs/safety.md, "P2's slung load".

use crate::real::Real;

use super::input_polytope::InputPolytope;
use super::tilt_thrust_polytope::{tilt_thrust_braking_acceleration, tilt_thrust_polytope};

/// The inner polytope of the commands `a` with `U1 = m (a_z + g) / c` in `[0.2 m g / c, limit_u1]`
/// and the horizontal part inside the pyramid of half-angle `max_tilt` [rad] around the thrust
/// (`thrust_limit_per_mass` = `limit_u1 / m` [m/s^2], `tilt_cosine` = `c` of the drone's attitude
/// as the controller models it). `None` when `c limit_u1 / m` cannot hold `0.2 g` or a bound is
/// not finite or out of range (see `tilt_thrust_polytope`).
pub fn slung_load_polytope<T: Real>(
    gravity: T,
    max_tilt: T,
    thrust_limit_per_mass: T,
    tilt_cosine: T,
) -> Option<InputPolytope<T>> {
    // tilt_thrust_polytope caps `a_z + g` at `T/m cos(max_tilt)`: choose `T/m` so the cap is `c limit / m`
    tilt_thrust_polytope(gravity, max_tilt, tilt_cosine * thrust_limit_per_mass / max_tilt.cos())
}

/// Radius of the largest ball around hover inside the level drone's polytope (`c = 1`) [m/s^2]:
/// the braking barrier's default `a_i` on P2's plant.
pub fn slung_load_braking_acceleration<T: Real>(gravity: T, max_tilt: T, thrust_limit_per_mass: T) -> Option<T> {
    tilt_thrust_braking_acceleration(gravity, max_tilt, thrust_limit_per_mass / max_tilt.cos())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::tanh_saturation;
    use crate::math::Vec3;
    use crate::model::attitude_reference;

    #[test]
    fn points_inside_give_a_thrust_within_the_limit_and_a_reference_within_the_tilt() {
        // P2's drone: 1.8 kg, U1 <= 60 N, 35 deg
        let (g, tilt, m, limit) = (9.81_f64, 35f64.to_radians(), 1.8, 60.0);
        let mut state = 777u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut inside = 0;
        for c in [1.0, 0.95, tilt.cos()] {
            let p = slung_load_polytope(g, tilt, limit / m, c).unwrap();
            for _ in 0..5000 {
                let a = Vec3::new(next() * 15.0, next() * 15.0, next() * 25.0);
                if p.violation(&a) > 0.0 {
                    continue;
                }
                inside += 1;
                let u1 = m * (a.z + g) / c;
                assert!(u1 <= limit * (1.0 + 1e-12) && u1 > 0.0, "{a}: U1 = {u1}");
                // the reference of the unsaturated thrust stays within the tilt limit
                let r = attitude_reference(m * a.x, m * a.y, u1, 0.0, tilt);
                assert!(!r.clamped, "{a} with c = {c}");
            }
        }
        assert!(inside > 1000, "{inside}");
        // through tanh near the cap the reference can reach the limit: the polytope does not cover that
        let p = slung_load_polytope(g, tilt, limit / m, 1.0).unwrap();
        let k = tilt.tan() / 2f64.sqrt();
        let u = limit / m - 1e-9;
        let corner = Vec3::new(k * u, k * u, u - g);
        assert!(p.violation(&corner) <= 1e-9);
        let r = attitude_reference(m * corner.x, m * corner.y, tanh_saturation(m * u, limit), 0.0, tilt);
        assert!(r.clamped);
    }

    #[test]
    fn the_braking_acceleration_is_the_level_inradius() {
        let (g, tilt) = (9.81_f32, 35f32.to_radians());
        let r = slung_load_braking_acceleration(g, tilt, 60.0 / 1.8).unwrap();
        let k = tilt.tan() / 2f32.sqrt();
        assert!((r - k * g / (1.0 + k * k).sqrt()).abs() < 1e-5, "{r}");
        assert!(slung_load_polytope(g, tilt, 0.5 * g, 0.2).is_none());
    }
}
