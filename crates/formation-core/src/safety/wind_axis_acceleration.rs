//! P0 section 1.1 for the safety filter: the inertial acceleration a wind-axis force
//! command `F = [T, L sin(phi), L cos(phi)]` produces on the fixed-wing point mass,
//! `m a = R F - D(V, L) e_V - m g e_z` with `L = |(F_2, F_3)|`, its exact inverse, and the
//! controller's bound `|F_k - c_k| <= b` (a box around the trim `c` in wind axes) as
//! half-spaces in `a`.
//!
//! Inverse: with `G = m (a + g e_z)`, `F_2 = e_chi^T G`, `F_3 = e_gamma^T G` (no drag along
//! those axes), then `L = |(F_2, F_3)|` and `F_1 = e_V^T G + D(V, L)`. The lateral and normal
//! bounds are linear in `a`; the thrust bound `|e_V^T G + D(V, L) - c_1| <= b` is not (induced
//! drag), and is replaced by the inner bounds `D(V, L_min) <= D <= D(V, L_max)` over the lifts
//! the other two bounds allow.

use crate::math::{Vec3, is_finite3};
use crate::model::{FixedWingParams, WindAxes, wind_axes};
use crate::real::Real;
use crate::safety::input_polytope::InputPolytope;

/// The inertial acceleration of `force` (wind axes) at `velocity` [m/s^2]; `None` when the
/// wind axes are undefined (speed below 1e-6 m/s) or anything is not finite.
pub fn wind_axis_to_acceleration<T: Real>(
    airframe: &FixedWingParams<T>,
    velocity: &Vec3<T>,
    force: &Vec3<T>,
) -> Option<Vec3<T>> {
    if !is_finite3(force) {
        return None;
    }
    let axes = wind_axes(velocity)?;
    let lift = (force.y * force.y + force.z * force.z).sqrt();
    let a = (axes.rotation * force + airframe.known_force(&axes, lift)) / airframe.mass;
    is_finite3(&a).then_some(a)
}

/// The wind-axis force that produces the inertial acceleration `a` at `velocity` [N]
/// (the exact inverse of [`wind_axis_to_acceleration`]).
pub fn acceleration_to_wind_axis<T: Real>(
    airframe: &FixedWingParams<T>,
    velocity: &Vec3<T>,
    a: &Vec3<T>,
) -> Option<Vec3<T>> {
    if !is_finite3(a) {
        return None;
    }
    let axes = wind_axes(velocity)?;
    let g = (a + Vec3::z() * airframe.gravity) * airframe.mass;
    let local = axes.rotation.transpose() * g;
    let lift = (local.y * local.y + local.z * local.z).sqrt();
    let f = Vec3::new(local.x + airframe.drag(axes.speed, lift), local.y, local.z);
    is_finite3(&f).then_some(f)
}

/// The trim of P0's controller at `velocity` with lift `lift`: the wind-axis force that
/// cancels drag and weight, `R^T (D e_V + m g e_z)` [N].
pub fn wind_axis_trim<T: Real>(airframe: &FixedWingParams<T>, velocity: &Vec3<T>, lift: T) -> Option<Vec3<T>> {
    let axes = wind_axes(velocity)?;
    Some(axes.rotation.transpose() * -airframe.known_force(&axes, lift))
}

/// The bound `|F_k - center_k| <= half_width` on the wind-axis force, as an inner polytope of
/// inertial accelerations at `velocity`. The second value is false when the induced-drag
/// spread leaves no room on the thrust axis (`2 b < D(L_max) - D(L_min)`): the thrust rows
/// then use the drag at the centre's lift and are no longer an inner bound.
pub fn wind_axis_input_polytope<T: Real>(
    airframe: &FixedWingParams<T>,
    velocity: &Vec3<T>,
    center: &Vec3<T>,
    half_width: T,
) -> Option<(InputPolytope<T>, bool)> {
    if !(is_finite3(center) && half_width.is_finite() && half_width >= T::zero()) {
        return None;
    }
    let axes: WindAxes<T> = wind_axes(velocity)?;
    let (m, g, b) = (airframe.mass, airframe.gravity, half_width);
    let e = [
        axes.rotation.column(0).into_owned(),
        axes.rotation.column(1).into_owned(),
        axes.rotation.column(2).into_owned(),
    ];
    // lifts inside the lateral/normal box [c_2 +- b] x [c_3 +- b]
    let nearest = |c: T| {
        if c - b > T::zero() {
            c - b
        } else if c + b < T::zero() {
            c + b
        } else {
            T::zero()
        }
    };
    let (n2, n3) = (nearest(center.y), nearest(center.z));
    let (f2, f3) = (center.y.abs() + b, center.z.abs() + b);
    let (l_min, l_max) = ((n2 * n2 + n3 * n3).sqrt(), (f2 * f2 + f3 * f3).sqrt());
    let (mut d_low, mut d_high) = (airframe.drag(axes.speed, l_min), airframe.drag(axes.speed, l_max));
    let inner = d_high - d_low <= b + b;
    if !inner {
        let l_c = (center.y * center.y + center.z * center.z).sqrt();
        d_low = airframe.drag(axes.speed, l_c);
        d_high = d_low;
    }
    // rows in a: e_k^T a <= (upper_k - m g e_k,z) / m and -e_k^T a <= -(lower_k - m g e_k,z) / m,
    // where e_k^T G lies in [lower_k, upper_k]
    let lower = [center.x - b - d_low, center.y - b, center.z - b];
    let upper = [center.x + b - d_high, center.y + b, center.z + b];
    let mut p = InputPolytope::empty();
    for k in 0..3 {
        let weight = m * g * e[k].z;
        p.push(e[k], (upper[k] - weight) / m);
        p.push(-e[k], -(lower[k] - weight) / m);
    }
    (p.len() == 6).then_some((p, inner))
}

/// How far `force` is outside the box `|F_k - center_k| <= half_width` (<= 0 inside) [N].
pub fn wind_axis_box_excess<T: Real>(force: &Vec3<T>, center: &Vec3<T>, half_width: T) -> T {
    let d = force - center;
    d.x.abs().max(d.y.abs()).max(d.z.abs()) - half_width
}

#[cfg(test)]
mod tests {
    use super::*;

    fn airframe() -> FixedWingParams<f64> {
        FixedWingParams::default()
    }

    #[test]
    fn the_inverse_recovers_the_command() {
        let v = Vec3::new(55.0, 12.0, -3.0);
        for f in [Vec3::new(200.0, 30.0, 2000.0), Vec3::new(-50.0, -400.0, 1500.0), Vec3::new(0.0, 0.0, 0.0)] {
            let a = wind_axis_to_acceleration(&airframe(), &v, &f).unwrap();
            let back = acceleration_to_wind_axis(&airframe(), &v, &a).unwrap();
            assert!((back - f).norm() < 1e-9 * (1.0 + f.norm()), "{f:?} -> {a:?} -> {back:?}");
        }
    }

    #[test]
    fn the_trim_holds_level_flight() {
        let v = Vec3::new(60.0, 0.0, 0.0);
        let af = airframe();
        let trim = wind_axis_trim(&af, &v, af.mass * af.gravity).unwrap();
        let a = wind_axis_to_acceleration(&af, &v, &trim).unwrap();
        assert!(a.norm() < 1e-9, "{a:?}");
    }

    #[test]
    fn every_acceleration_of_the_polytope_maps_inside_the_force_box() {
        let af = airframe();
        let b = 50.0 / 3f64.sqrt();
        for v in [Vec3::new(60.0, 0.0, 0.0), Vec3::new(40.0, -30.0, 5.0), Vec3::new(-20.0, 50.0, -8.0)] {
            let c = wind_axis_trim(&af, &v, af.mass * af.gravity).unwrap();
            let (p, inner) = wind_axis_input_polytope(&af, &v, &c, b).unwrap();
            assert!(inner);
            // the vertices of the rotated box, shrunk a hair, and random points inside
            let mut rng = 12345u64;
            let mut next = || {
                rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((rng >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            };
            let mut inside = 0;
            for _ in 0..2000 {
                let a = Vec3::new(next(), next(), next()) * 0.3;
                if p.violation(&a) > 0.0 {
                    continue;
                }
                inside += 1;
                let f = acceleration_to_wind_axis(&af, &v, &a).unwrap();
                assert!(wind_axis_box_excess(&f, &c, b) <= 1e-9, "{a:?} -> {f:?} (trim {c:?})");
            }
            assert!(inside > 100, "{inside}");
            // the trim's own acceleration (zero) is inside
            assert!(p.violation(&Vec3::zeros()) < 0.0);
        }
    }

    #[test]
    fn no_room_for_the_drag_spread_is_reported() {
        let af = airframe();
        // at 20 m/s the induced drag over lifts 1000..3162 N spans 2700 N > 2 b
        let v = Vec3::new(20.0, 0.0, 0.0);
        let (_, inner) = wind_axis_input_polytope(&af, &v, &Vec3::new(100.0, 0.0, 2000.0), 1000.0).unwrap();
        assert!(!inner);
        assert!(wind_axis_input_polytope(&af, &Vec3::zeros(), &Vec3::zeros(), 1.0).is_none());
        assert!(acceleration_to_wind_axis(&af, &Vec3::x(), &Vec3::new(f64::NAN, 0.0, 0.0)).is_none());
    }
}
