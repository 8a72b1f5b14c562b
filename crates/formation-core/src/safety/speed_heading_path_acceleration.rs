//! P1 section 2.1 and Table 1 for the safety filter: the inertial accelerations P1's
//! kinematic fixed-wing reaches this control period through its first-order lags and limits,
//! as a box of six half-spaces in the path frame `[e_V, e_chi, e_gamma]` (docs/safety.md,
//! "P1's kinematic fixed-wing").
//!
//! With `v = V [cos(gamma) cos(chi), cos(gamma) sin(chi), sin(gamma)]`,
//! `a = v' = V' e_V + V cos(gamma) chi' e_chi + V gamma' e_gamma` exactly, and the lag
//! inversion `KinematicLimits::command_for` realises `(V', chi', gamma')` at the command instant
//! when `|V'| <= a_max`, `V + V'/k_V in [V_min, V_max]`, `|chi'| <= omega_max`,
//! `|gamma'| <= omega_max` and `gamma + gamma'/k_gamma in [gamma_min, gamma_max]`. Each is an
//! interval of one path-frame component of `a`, so the box is exact (neither inner nor outer)
//! at the command instant; over the period the lags decay towards the held command, which is
//! not part of the box (measured in `tests/safety_p1.rs`).

use crate::math::{Vec3, clamp, is_finite3};
use crate::model::{KinematicLimits, path_frame};
use crate::real::Real;
use crate::safety::input_polytope::InputPolytope;
use crate::state::OwnState;

/// The box of accelerations [m/s^2] the lag inversion realises from `own` (speed `|v|`
/// clamped to `[V_min, V_max]` as `command_for` does, heading `attitude.z`, path angle
/// `attitude.y`): rows `±e_V`, `±e_chi`, `±e_gamma`. `None` when the state is not finite or a
/// path angle outside its limits leaves an empty interval.
pub fn speed_heading_path_polytope<T: Real>(
    limits: &KinematicLimits<T>,
    own: &OwnState<T>,
) -> Option<InputPolytope<T>> {
    if !(is_finite3(&own.velocity) && own.attitude.y.is_finite() && own.attitude.z.is_finite()) {
        return None;
    }
    let l = limits;
    let (heading, path) = (own.attitude.z, own.attitude.y);
    let speed = clamp(own.velocity.norm(), l.min_speed, l.max_speed);
    let [e_v, e_chi, e_gamma] = path_frame(heading, path);
    // along the path: V' = k_V (V^c - V), V^c in [V_min, V_max], |V'| <= a_max
    let faster = l.max_acceleration.min(l.k_speed * (l.max_speed - speed));
    let slower = l.max_acceleration.min(l.k_speed * (speed - l.min_speed));
    // laterally: V cos(gamma) chi', |chi'| <= omega_max
    let lateral = l.max_rate * speed * path.cos();
    // normally: V gamma', |gamma'| <= omega_max, gamma^c in [gamma_min, gamma_max]
    let up = speed * l.max_rate.min(l.k_path * (l.max_path_angle - path));
    let down = speed * l.max_rate.min(l.k_path * (path - l.min_path_angle));
    if up + down < T::zero() || faster + slower < T::zero() {
        return None;
    }
    let mut p = InputPolytope::empty();
    p.push(e_v, faster);
    p.push(-e_v, slower);
    p.push(e_chi, lateral);
    p.push(-e_chi, lateral);
    p.push(e_gamma, up);
    p.push(-e_gamma, down);
    (p.len() == 6).then_some(p)
}

/// Bound on the acceleration of any aircraft of these limits [m/s^2] (the delay margin's
/// `A`): `|a|^2 = V'^2 + (V cos(gamma) chi')^2 + (V gamma')^2 <= a_max^2 + 2 (omega_max V_max)^2`.
pub fn speed_heading_path_max_acceleration<T: Real>(limits: &KinematicLimits<T>) -> T {
    let turn = limits.max_rate * limits.max_speed;
    (limits.max_acceleration * limits.max_acceleration + (turn * turn) * (T::one() + T::one())).sqrt()
}

/// The box's inradius around zero acceleration at `own` [m/s^2]: the acceleration the
/// aircraft can produce in every direction this period (0 at `V_min`, `V_max` or a path-angle
/// limit, where one side of the box is closed).
pub fn speed_heading_path_inradius<T: Real>(limits: &KinematicLimits<T>, own: &OwnState<T>) -> Option<T> {
    let p = speed_heading_path_polytope(limits, own)?;
    Some(p.rows().fold(limits.max_acceleration, |m, (_, c)| m.min(*c)).max(T::zero()))
}

/// `a` in the path frame of `own`, `[e_V^T a, e_chi^T a, e_gamma^T a]` [m/s^2].
pub fn path_frame_components<T: Real>(own: &OwnState<T>, a: &Vec3<T>) -> Vec3<T> {
    let [t, n, b] = path_frame(own.attitude.z, own.attitude.y);
    Vec3::new(t.dot(a), n.dot(a), b.dot(a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{velocity_of, wrap_angle};

    fn own(v: f64, chi: f64, gamma: f64) -> OwnState<f64> {
        let mut s = OwnState::new(Vec3::zeros(), velocity_of(v, chi, gamma));
        s.attitude = Vec3::new(0.0, gamma, chi);
        s
    }

    /// `(V', chi', gamma')` the plant's lags give from `(V, chi, gamma)` under `u` (P1 section 2.1,
    /// the clamps of Table 1 as in the simulator's plant).
    fn rates(l: &KinematicLimits<f64>, v: f64, chi: f64, g: f64, u: Vec3<f64>) -> Vec3<f64> {
        let vt = u.x.clamp(l.min_speed, l.max_speed);
        let gt = u.z.clamp(l.min_path_angle, l.max_path_angle);
        Vec3::new(
            (l.k_speed * (vt - v)).clamp(-l.max_acceleration, l.max_acceleration),
            (l.k_heading * wrap_angle(u.y - chi)).clamp(-l.max_rate, l.max_rate),
            (l.k_path * (gt - g)).clamp(-l.max_rate, l.max_rate),
        )
    }

    #[test]
    fn every_acceleration_of_the_box_is_commanded_within_table_1_and_realised() {
        let l = KinematicLimits::<f64>::default();
        let mut state = 7u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        // cruise, both speed limits, both path-angle limits, a turn in a climb
        let states = [
            (27.0, 1.5, 0.0),
            (20.0, -0.3, 0.1),
            (50.0, 3.0, -0.2),
            (35.0, 0.0, core::f64::consts::FRAC_PI_4),
            (35.0, 2.0, -core::f64::consts::FRAC_PI_4),
            (44.0, -2.5, 0.6),
        ];
        for (v, chi, g) in states {
            let s = own(v, chi, g);
            let p = speed_heading_path_polytope(&l, &s).unwrap();
            let mut inside = 0;
            for _ in 0..4000 {
                let a = Vec3::new(next(), next(), next()) * 12.0;
                if p.violation(&a) > 0.0 {
                    continue;
                }
                inside += 1;
                let c = l.command_for(v, chi, g, &a);
                assert!(!c.saturated, "{a:?} at {v}, {chi}, {g}: cut");
                let u = c.command;
                assert!(u.x >= l.min_speed && u.x <= l.max_speed, "{u:?}");
                assert!(u.z >= l.min_path_angle && u.z <= l.max_path_angle, "{u:?}");
                // the plant's rates at the command instant, every clamp inactive
                let r = rates(&l, v, chi, g, u);
                assert!(r.x.abs() <= l.max_acceleration && r.y.abs() <= l.max_rate && r.z.abs() <= l.max_rate);
                let back = {
                    let [t, n, b] = path_frame(chi, g);
                    t * r.x + n * (v * g.cos() * r.y) + b * (v * r.z)
                };
                assert!((back - a).norm() < 1e-9, "{a:?} -> {back:?}");
                // and the velocity's change over a short step, to first order
                let h = 1e-6;
                let dv = (velocity_of(v + r.x * h, chi + r.y * h, g + r.z * h) - velocity_of(v, chi, g)) / h;
                assert!((dv - a).norm() < 1e-3 * (1.0 + a.norm()), "{a:?} -> {dv:?}");
            }
            assert!(inside > 50, "{inside} at {v}, {chi}, {g}");
        }
    }

    #[test]
    fn the_closed_sides_at_the_limits() {
        let l = KinematicLimits::<f64>::default();
        // at V_min no deceleration along the path, at gamma_max no climb
        let slow = own(20.0, 0.0, core::f64::consts::FRAC_PI_4);
        let p = speed_heading_path_polytope(&l, &slow).unwrap();
        let a = path_frame_components(&slow, &Vec3::zeros());
        assert_eq!(a, Vec3::zeros());
        let [t, _, b] = path_frame(0.0, core::f64::consts::FRAC_PI_4);
        assert!(p.violation(&(-t * 0.01)) > 0.0 && p.violation(&(b * 0.01)) > 0.0);
        // the open sides (points on the closed faces are still inside, violation 0)
        assert!(p.violation(&(t * 0.01)) <= 0.0 && p.violation(&(-b * 0.01)) <= 0.0);
        assert_eq!(speed_heading_path_inradius(&l, &slow), Some(0.0));
        // at cruise the inradius is the smallest half-width: omega_max V cos(gamma) = 5.4 m/s^2
        let cruise = own(27.0, 0.0, 0.0);
        assert!((speed_heading_path_inradius(&l, &cruise).unwrap() - 5.4).abs() < 1e-12);
        assert!((speed_heading_path_max_acceleration(&l) - (49.0_f64 + 200.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn unusable_states_give_none() {
        let l = KinematicLimits::<f64>::default();
        let mut s = own(27.0, 0.0, 0.0);
        s.velocity.x = f64::NAN;
        assert!(speed_heading_path_polytope(&l, &s).is_none());
        // a path angle far beyond gamma_max: descending faster than omega_max would be needed
        let s = own(27.0, 0.0, 1.4);
        assert!(speed_heading_path_polytope(&l, &s).is_none());
        let f = KinematicLimits::<f32>::default();
        let mut s32 = OwnState::new(Vec3::zeros(), velocity_of(30.0_f32, 0.2, 0.0));
        s32.attitude = Vec3::new(0.0, 0.0, 0.2);
        assert!(speed_heading_path_polytope(&f, &s32).is_some());
    }
}
