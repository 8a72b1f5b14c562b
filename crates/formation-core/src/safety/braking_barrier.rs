//! Bound-aware braking barrier of Wang, Ames and Egerstedt (IEEE T-RO 2017, the barrier for
//! double integrators with bounded acceleration):
//! `h = sqrt(2 alpha (|p| - D)) + n^T v`, `alpha = a_i + a_j` the braking accelerations the
//! input bounds give the two drones. `h >= 0` says that braking at `alpha` along the line of
//! sight stops the closing motion before `|p| = D`; the condition `h' >= -rate h`
//! (a linear class-K function) keeps it so, and is linear in the drones' accelerations:
//!
//! `h' = alpha n^T v / sqrt(2 alpha (|p| - D)) + |v_perp|^2 / |p| + n^T (a_i - a_j)`, so
//! `-n^T (a_i - a_j) <= rate h + alpha n^T v / sqrt(2 alpha (|p| - D)) + |v_perp|^2 / |p|`.
//!
//! Drone `i` takes the share `s_i` of the right-hand side, as for the exponential barrier.
//! At `h = 0` the right-hand side is `-alpha + |v_perp|^2/|p|`, so a share `1/2` asks each
//! drone for at most `alpha / 2` along the line of sight: within its bound by construction.

use crate::math::{Vec3, cst, is_finite3};
use crate::real::Real;
use crate::safety::barrier_constraint::{BarrierConstraint, RelativeReading};

/// The braking-barrier half-space for keeping `|position| >= distance`: `braking` is the
/// pair's combined braking acceleration `alpha` (the drone's alone for a static obstacle),
/// `rate` the class-K slope, `share` this drone's part of the right-hand side.
/// The reading's uncertainty is taken at its worst: closer by `position_error`, closing
/// faster by `velocity_error` (in every direction). `None` when the reading is not finite
/// or the two centres coincide. The constraint's `barrier` is the distance margin
/// `|p| - D - e_p` [m], as for the exponential barrier.
pub fn braking_barrier_constraint<T: Real>(
    reading: &RelativeReading<T>,
    distance: T,
    braking: T,
    rate: T,
    share: T,
) -> Option<BarrierConstraint<T>> {
    if !(is_finite3(&reading.position) && is_finite3(&reading.velocity) && braking.is_finite()) {
        return None;
    }
    let r = reading.position.norm();
    if !r.is_finite() || r <= T::default_epsilon() {
        return None;
    }
    let n = reading.position / r;
    let margin = r - distance - reading.position_error;
    let closing = n.dot(&reading.velocity);
    let r_dot = closing - reading.velocity_error;
    // |v_perp| shrinks by at most the velocity error; over the largest distance the reading allows
    let v_perp = (reading.velocity - n * closing).norm();
    let v_perp = (v_perp - reading.velocity_error).max(T::zero());
    let curvature = v_perp * v_perp / (r + reading.position_error);
    let two = T::one() + T::one();
    // how many times alpha the braking term may ask for: it grows without bound as a closing
    // pair reaches the margin, where the constraint is infeasible anyway
    let cap: T = cst(1.0e3);
    let root = (two * braking * margin.max(T::zero())).sqrt();
    let h = root + r_dot;
    // alpha r' / sqrt(2 alpha (|p| - D)): at or inside the margin (root = 0) the limit for a
    // closing pair is braking at alpha; a separating pair's term is >= 0 and is dropped
    // (its value over the reading's distance interval can be arbitrarily close to 0)
    let braking_term = if r_dot >= T::zero() {
        T::zero()
    } else if root > T::default_epsilon() {
        (braking * r_dot / root).max(-braking * cap)
    } else {
        -braking * cap
    };
    let rhs = rate * h + braking_term + curvature;
    Some(BarrierConstraint { normal: -n, bound: share * rhs, barrier: margin })
}

/// The braking acceleration an input box `|a_k| <= bound` guarantees in every direction:
/// the radius of its inscribed ball, `bound` [m/s^2].
pub fn box_braking_acceleration<T: Real>(lower: &Vec3<T>, upper: &Vec3<T>) -> T {
    let mut b = T::max_value().unwrap_or(T::one());
    for k in 0..3 {
        b = b.min(-lower[k]).min(upper[k]);
    }
    b.max(T::zero())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(p: [f64; 3], v: [f64; 3]) -> RelativeReading<f64> {
        RelativeReading { position: Vec3::from(p), velocity: Vec3::from(v), position_error: 0.0, velocity_error: 0.0 }
    }

    #[test]
    fn matches_the_hand_computed_half_space() {
        // |p| = 10, D = 2, alpha = 2: root = sqrt(2 * 2 * 8) = sqrt(32); closing at 3 m/s
        let c = braking_barrier_constraint(&reading([10.0, 0.0, 0.0], [-3.0, 0.0, 0.0]), 2.0, 2.0, 1.0, 0.5).unwrap();
        let root = 32f64.sqrt();
        let rhs = (root - 3.0) + 2.0 * -3.0 / root;
        assert!((c.bound - 0.5 * rhs).abs() < 1e-12, "{} vs {}", c.bound, 0.5 * rhs);
        assert_eq!(c.normal, Vec3::new(-1.0, 0.0, 0.0));
        assert!((c.barrier - 8.0).abs() < 1e-12);
    }

    #[test]
    fn on_the_braking_curve_each_drone_is_asked_for_half_the_pair_braking() {
        // h = 0: closing speed sqrt(2 alpha (|p| - D)); head-on, no curvature
        let (alpha, d, r): (f64, f64, f64) = (4.0, 2.0, 6.0);
        let speed = (2.0 * alpha * (r - d)).sqrt();
        let c = braking_barrier_constraint(&reading([0.0, r, 0.0], [0.0, -speed, 0.0]), d, alpha, 1.0, 0.5).unwrap();
        // -n^T a_i <= -alpha / 2: a_y >= 2
        assert!((c.bound + alpha / 2.0).abs() < 1e-9, "{}", c.bound);
    }

    #[test]
    fn sideways_motion_loosens_and_uncertainty_tightens() {
        let base = braking_barrier_constraint(&reading([8.0, 0.0, 0.0], [-2.0, 0.0, 0.0]), 2.0, 2.0, 1.0, 1.0).unwrap();
        let side = braking_barrier_constraint(&reading([8.0, 0.0, 0.0], [-2.0, 3.0, 0.0]), 2.0, 2.0, 1.0, 1.0).unwrap();
        assert!((side.bound - base.bound - 9.0 / 8.0).abs() < 1e-12);
        let blurred = braking_barrier_constraint(
            &RelativeReading { position_error: 0.5, velocity_error: 0.5, ..reading([8.0, 0.0, 0.0], [-2.0, 0.0, 0.0]) },
            2.0,
            2.0,
            1.0,
            1.0,
        )
        .unwrap();
        assert!(blurred.bound < base.bound);
        assert!((blurred.barrier - 5.5).abs() < 1e-12);
    }

    #[test]
    fn inside_the_margin_and_closing_asks_for_more_than_the_braking() {
        let c = braking_barrier_constraint(&reading([1.5, 0.0, 0.0], [-1.0, 0.0, 0.0]), 2.0, 2.0, 1.0, 1.0).unwrap();
        assert!(c.bound.is_finite() && c.bound < -2.0);
        assert!(c.barrier < 0.0);
        let away = braking_barrier_constraint(&reading([1.5, 0.0, 0.0], [1.0, 0.0, 0.0]), 2.0, 2.0, 1.0, 1.0).unwrap();
        assert!((away.bound - 1.0).abs() < 1e-12);
    }

    #[test]
    fn non_finite_or_coincident_readings_give_none_and_f32_works() {
        assert!(braking_barrier_constraint(&reading([0.0; 3], [1.0, 0.0, 0.0]), 1.0, 1.0, 1.0, 0.5).is_none());
        assert!(braking_barrier_constraint(&reading([f64::NAN, 0.0, 0.0], [0.0; 3]), 1.0, 1.0, 1.0, 0.5).is_none());
        let r = RelativeReading {
            position: Vec3::new(5.0_f32, 0.0, 0.0),
            velocity: Vec3::zeros(),
            position_error: 0.0,
            velocity_error: 0.0,
        };
        let c = braking_barrier_constraint(&r, 1.0, 2.0, 1.0, 0.5).unwrap();
        assert!((c.bound - 0.5 * 4.0).abs() < 1e-5);
    }

    #[test]
    fn the_box_guarantees_its_smallest_half_width() {
        let lo = Vec3::new(-2.0, -1.0, -3.0);
        let hi = Vec3::new(2.0, 4.0, 0.5);
        assert_eq!(box_braking_acceleration(&lo, &hi), 0.5);
    }
}
