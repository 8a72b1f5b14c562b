//! P0, section 3.1: `F = sat(u) = min(F_max, |u|) u/|u|`, and the deficiency `dF = u - F`.

use crate::math::{Vec3, is_finite3};
use crate::real::Real;

/// The result of a norm saturation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormSaturation<T: Real> {
    /// the bounded command `F` (`|F| <= F_max`)
    pub output: Vec3<T>,
    /// the control deficiency `dF = u - F`
    pub deficiency: Vec3<T>,
    /// true when `|u| > F_max`
    pub saturated: bool,
}

/// Saturates `u` to the ball of radius `max_norm`, keeping its direction.
///
/// A non-finite `u` has no direction: the output is then zero and the whole of `u`
/// is not reported as a deficiency (it is zero too); callers flag the input.
pub fn saturate_norm<T: Real>(u: Vec3<T>, max_norm: T) -> NormSaturation<T> {
    let n = u.norm();
    // a finite norm proves every component finite; the exact test runs only when it is not
    let surely_finite = n < crate::math::cst(f64::INFINITY);
    if !surely_finite && !is_finite3(&u) {
        return NormSaturation { output: Vec3::zeros(), deficiency: Vec3::zeros(), saturated: true };
    }
    if n > max_norm {
        let output = u * (max_norm / n);
        NormSaturation { output, deficiency: u - output, saturated: true }
    } else {
        NormSaturation { output: u, deficiency: Vec3::zeros(), saturated: false }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_the_ball_nothing_changes() {
        let s = saturate_norm(Vec3::new(3.0_f64, 0.0, 4.0), 5.0);
        assert_eq!(s.output, Vec3::new(3.0, 0.0, 4.0));
        assert_eq!(s.deficiency, Vec3::zeros());
        assert!(!s.saturated);
    }

    #[test]
    fn outside_the_ball_the_norm_is_capped_and_the_deficiency_closes_the_gap() {
        let u = Vec3::new(30.0_f32, -40.0, 0.0);
        let s = saturate_norm(u, 50.0 / 5.0);
        assert!((s.output.norm() - 10.0).abs() < 1e-5);
        assert!((s.output + s.deficiency - u).norm() < 1e-4);
        assert!(s.output.dot(&u) > 0.0);
        assert!(s.saturated);
    }

    #[test]
    fn non_finite_input_gives_a_zero_bounded_output() {
        let s = saturate_norm(Vec3::new(f64::NAN, 1.0, 1.0), 50.0);
        assert_eq!(s.output, Vec3::zeros());
        assert!(s.saturated);
    }

    #[test]
    fn a_finite_input_whose_norm_overflows_is_scaled_not_refused() {
        // |u| overflows to infinity in f32 from finite components: the fast test fails,
        // the exact one accepts u, which is then scaled by F_max / inf = 0
        let u = Vec3::new(3.0e38_f32, 3.0e38, 0.0);
        let s = saturate_norm(u, 50.0);
        assert!(s.saturated);
        assert_eq!(s.output, Vec3::zeros());
        assert_eq!(s.deficiency, u);
    }
}
