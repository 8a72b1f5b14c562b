//! P3 eq. (1)-(2) for the safety filter: the inertial accelerations P3's fixed-wing can
//! produce at its current velocity with `T in [T_min, T_max]`, `n in [n_min, n_max]`,
//! `|phi| <= phi_max`, inner-approximated by six half-spaces.
//!
//! With `G = a + g e_z` and the wind axes `e_V, e_psi, e_gamma`: `e_V^T G = (T - D(V, n)) / m`
//! and `(e_psi^T G, e_gamma^T G) = g n (sin(phi), cos(phi))`. In the normal plane the inputs
//! with `n >= 0` reach the sector of radius `g n_max` and half-angle `phi_max` around
//! `e_gamma`; its inner polygon `0, A, B, C` (A, C the sector's corners, B its tip) gives
//! four rows. Along the path, `D(V, 0) <= D <= D(V, n_max)` gives the inner thrust rows
//! `(T_min - D(V, 0)) / m <= e_V^T G <= (T_max - D(V, n_max)) / m`.

use crate::math::{Vec3, cst, is_finite3};
use crate::model::{ThrustLoadBankModel, wind_axes};
use crate::real::Real;
use crate::safety::input_polytope::InputPolytope;

/// The inner polytope of accelerations reachable at `velocity` [m/s^2]. `None` when the
/// wind axes are undefined, `n_min > 0` (the reachable set then excludes zero lift and is
/// not approximated here), or `phi_max` is not below 90 degrees. The second value is false
/// when the drag spread leaves no thrust interval (`T_max - D(n_max) < T_min - D(0)`): the
/// thrust rows then use the drag at `n = 1` and are not an inner bound.
pub fn thrust_load_bank_polytope<T: Real>(
    model: &ThrustLoadBankModel<T>,
    velocity: &Vec3<T>,
) -> Option<(InputPolytope<T>, bool)> {
    let axes = wind_axes(velocity)?;
    let l = &model.limits;
    let (m, g) = (model.airframe.mass, model.airframe.gravity);
    if l.load_factor[0] > T::zero() || !(l.bank > T::zero() && l.bank < T::frac_pi_2()) {
        return None;
    }
    let e_v = axes.e_v;
    let e_psi = axes.rotation.column(1).into_owned();
    let e_gamma = axes.rotation.column(2).into_owned();
    // rows in G = a + g e_z: w^T G <= c  ->  w^T a <= c - g w_z
    let mut p = InputPolytope::empty();
    let mut row = |w: Vec3<T>, c: T| p.push(w, c - g * w.z);
    let (mut upper, mut lower) = (
        (l.thrust[1] - model.drag(axes.speed, l.load_factor[1])) / m,
        (l.thrust[0] - model.drag(axes.speed, T::zero())) / m,
    );
    let inner = upper >= lower;
    if !inner {
        let d = model.drag(axes.speed, T::one());
        upper = (l.thrust[1] - d) / m;
        lower = (l.thrust[0] - d) / m;
    }
    row(e_v, upper);
    row(-e_v, -lower);
    let (s, c) = (l.bank.sin(), l.bank.cos());
    let half = l.bank * cst(0.5);
    let (sh, ch) = (half.sin(), half.cos());
    let reach = g * l.load_factor[1].max(T::zero());
    // the sector's sides through the origin, then the chords A-B and B-C
    row(e_psi * c - e_gamma * s, T::zero());
    row(-e_psi * c - e_gamma * s, T::zero());
    row(e_psi * sh + e_gamma * ch, reach * ch);
    row(-e_psi * sh + e_gamma * ch, reach * ch);
    (p.len() == 6 && p.rows().all(|(w, b)| is_finite3(w) && b.is_finite())).then_some((p, inner))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_acceleration_of_the_polytope_is_realised_inside_the_bounds() {
        let model = ThrustLoadBankModel::<f64>::p3();
        let l = model.limits;
        for v in [Vec3::new(65.0, 0.0, 0.0), Vec3::new(50.0, 30.0, -4.0), Vec3::new(-40.0, 40.0, 6.0)] {
            let (p, inner) = thrust_load_bank_polytope(&model, &v).unwrap();
            assert!(inner);
            let mut state = 99u64;
            let mut next = || {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            };
            let mut inside = 0;
            for _ in 0..4000 {
                let a = Vec3::new(next(), next(), next()) * 20.0;
                if p.violation(&a) > 0.0 {
                    continue;
                }
                inside += 1;
                let c = model.inputs(&a, &v);
                assert!(!c.saturated.iter().any(|s| *s), "{a:?} -> {c:?}");
                let back = model.acceleration(&c.input, &v);
                assert!((back - a).norm() < 1e-9, "{a:?} -> {back:?}");
                let (t, n, phi) = (c.input.x, c.input.y, c.input.z);
                assert!(t >= l.thrust[0] && t <= l.thrust[1] && n >= l.load_factor[0] && n <= l.load_factor[1]);
                assert!(phi.abs() <= l.bank);
            }
            assert!(inside > 100, "{inside}");
            // level flight at constant speed is inside when cruising
            if v.z == 0.0 {
                assert!(p.violation(&Vec3::zeros()) < 0.0);
            }
        }
    }

    #[test]
    fn unusable_cases_give_none() {
        let mut model = ThrustLoadBankModel::<f64>::p3();
        assert!(thrust_load_bank_polytope(&model, &Vec3::zeros()).is_none());
        model.limits.load_factor = [0.5, 2.0];
        assert!(thrust_load_bank_polytope(&model, &Vec3::x()).is_none());
    }
}
