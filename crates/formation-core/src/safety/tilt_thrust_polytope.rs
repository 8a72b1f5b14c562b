//! The accelerations a quadrotor's thrust vector reaches (P2, P4: `thrust_vector`), bounded
//! from inside by six half-spaces: a square pyramid inscribed in the tilt cone
//! `|a_h| <= (a_z + g) tan(max_tilt)`, capped so that the thrust stays below `max_thrust`
//! at the pyramid's corners, and floored at the least upward specific force `thrust_vector`
//! keeps (`0.2 g`). docs/safety.md, "Quadrotors".

use crate::math::{Vec3, cst};
use crate::real::Real;

use super::input_polytope::InputPolytope;

/// Least upward specific force `thrust_vector` commands, as a fraction of g [-].
pub const MIN_UPWARD_FRACTION: f64 = 0.2;

/// The inner polytope for a drone whose thrust vector has tilt at most `max_tilt` [rad] and
/// specific thrust at most `max_thrust_per_mass` [m/s^2], under `gravity` [m/s^2]. With
/// `u = a_z + g` and `k = tan(max_tilt)/sqrt(2)`: `±a_x <= k u`, `±a_y <= k u` (the square
/// whose corners touch the cone), `u <= (T/m) cos(max_tilt)` (at a corner `|a + g e_z| = u / cos(max_tilt)`),
/// `u >= 0.2 g`. `None` when the bounds are not finite, the tilt not in `(0, 90°)`, or the
/// thrust cannot hold `0.2 g` at full tilt.
pub fn tilt_thrust_polytope<T: Real>(gravity: T, max_tilt: T, max_thrust_per_mass: T) -> Option<InputPolytope<T>> {
    let half_pi = cst::<T>(core::f64::consts::FRAC_PI_2);
    if !(gravity.is_finite() && max_tilt.is_finite() && max_thrust_per_mass.is_finite()) {
        return None;
    }
    if !(gravity > T::zero() && max_tilt > T::zero() && max_tilt < half_pi) {
        return None;
    }
    let min_up = gravity * cst(MIN_UPWARD_FRACTION);
    let max_up = max_thrust_per_mass * max_tilt.cos();
    if max_up <= min_up {
        return None;
    }
    let k = max_tilt.tan() / cst::<T>(2.0).sqrt();
    let mut p = InputPolytope::empty();
    // k (a_z + g) - (±a_x) >= 0, i.e. (±e_x - k e_z)^T a <= k g
    for n in [Vec3::x(), -Vec3::x(), Vec3::y(), -Vec3::y()] {
        p.push(n - Vec3::z() * k, k * gravity);
    }
    p.push(Vec3::z(), max_up - gravity);
    p.push(-Vec3::z(), gravity - min_up);
    Some(p)
}

/// Radius of the largest ball around hover (`a = 0`) inside the polytope [m/s^2]: an
/// acceleration the drone can produce in every direction (the braking barrier's `a_i`).
pub fn tilt_thrust_braking_acceleration<T: Real>(gravity: T, max_tilt: T, max_thrust_per_mass: T) -> Option<T> {
    let p = tilt_thrust_polytope(gravity, max_tilt, max_thrust_per_mass)?;
    // distance from 0 to each face g_k^T a = c_k is c_k / |g_k|
    let r = p.rows().fold(T::max_value().unwrap_or(T::one()), |m, (g, c)| m.min(*c / g.norm()));
    (r > T::zero()).then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::thrust_vector;

    #[test]
    fn points_inside_pass_thrust_vector_unchanged_within_the_thrust_limit() {
        // P4: 35 deg, thrust-to-weight 2
        let (g, tilt, t) = (9.81_f64, 35f64.to_radians(), 2.0 * 9.81);
        let p = tilt_thrust_polytope(g, tilt, t).unwrap();
        assert_eq!(p.len(), 6);
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut inside = 0;
        for _ in 0..20000 {
            let a = Vec3::new(next() * 12.0, next() * 12.0, next() * 12.0);
            if p.violation(&a) > 0.0 {
                continue;
            }
            inside += 1;
            // at the commanded attitude (steady state) the thrust is m |a + g e_z|
            let tv = thrust_vector(a, 0.3, &Vec3::zeros(), 1.0, g, tilt, t);
            assert!(!tv.saturated, "{a} was cut");
            assert!((tv.acceleration - a).norm() < 1e-9);
            let thrust_steady = (a + Vec3::z() * g).norm();
            assert!(thrust_steady <= t * (1.0 + 1e-12), "{a}: {thrust_steady} > {t}");
        }
        assert!(inside > 1000, "{inside}");
    }

    #[test]
    fn the_braking_acceleration_is_the_inradius_and_bad_bounds_are_refused() {
        let (g, tilt) = (9.81_f32, 35f32.to_radians());
        let r = tilt_thrust_braking_acceleration(g, tilt, 2.0 * g).unwrap();
        let k = tilt.tan() / 2f32.sqrt();
        assert!((r - k * g / (1.0 + k * k).sqrt()).abs() < 1e-5, "{r}");
        let p = tilt_thrust_polytope(g, tilt, 2.0 * g).unwrap();
        for d in [Vec3::x(), -Vec3::y(), Vec3::z(), -Vec3::z(), Vec3::new(1.0, 1.0, -1.0).normalize()] {
            assert!(p.violation(&(d * r * 0.999)) <= 0.0);
        }
        assert!(tilt_thrust_polytope(g, 0.0, 2.0 * g).is_none());
        assert!(tilt_thrust_polytope(g, 2.0, 2.0 * g).is_none());
        assert!(tilt_thrust_polytope(g, tilt, 0.1 * g).is_none());
        assert!(tilt_thrust_polytope(f32::NAN, tilt, 2.0 * g).is_none());
    }
}
