//! P4, eq. for `p_i`: the super-elliptic formation
//! `x_i = a(t) sgn(cos a_i)|cos a_i|^m(t)`, `y_i = b(t) sgn(sin a_i)|sin a_i|^m(t)` about the centre,
//! with `alpha_i(t) = alpha_i0 + omega t`, semi-axes `a(t), b(t)` and exponent `m(t)` that change
//! over time (m = 1: ellipse; m < 1: towards a rectangle; m > 1: towards a star).

use crate::error::ParamError;
use crate::math::{Vec3, cst};
use crate::real::Real;
use crate::signal::Schedule;

/// The shape and this drone's place on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuperEllipseParams<T: Real> {
    /// semi-axis `a(t)` along x [m], > 0 at every keyframe
    pub a: Schedule<T>,
    /// semi-axis `b(t)` along y [m], > 0 at every keyframe
    pub b: Schedule<T>,
    /// shape exponent `m(t)` [-], > 0 at every keyframe
    pub exponent: Schedule<T>,
    /// this drone's phase `alpha_i(0)` [rad]
    pub phase: T,
    /// phase rate `d alpha_i / dt` (the formation turning on itself) [rad/s]
    pub phase_rate: T,
}

/// A validated super-ellipse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuperEllipse<T: Real> {
    params: SuperEllipseParams<T>,
    a0: T,
    b0: T,
}

impl<T: Real> SuperEllipse<T> {
    /// Refuses a non-positive semi-axis or exponent at any keyframe (linear interpolation
    /// keeps them positive in between).
    pub fn new(params: SuperEllipseParams<T>) -> Result<Self, ParamError> {
        for (name, s) in [("a", &params.a), ("b", &params.b), ("exponent", &params.exponent)] {
            if !s.min().is_finite() || s.min() <= T::zero() {
                return Err(ParamError::NotPositive { name });
            }
        }
        for (name, x) in [("phase", params.phase), ("phase_rate", params.phase_rate)] {
            if !x.is_finite() {
                return Err(ParamError::NotFinite { name });
            }
        }
        Ok(Self { a0: params.a.eval(T::zero()).0, b0: params.b.eval(T::zero()).0, params })
    }

    /// Offset of this drone's slot from the centre at `t` [m] (z = 0: the shape is horizontal).
    pub fn offset(&self, t: T) -> Vec3<T> {
        let p = &self.params;
        let alpha = p.phase + p.phase_rate * t;
        let m = p.exponent.eval(t).0;
        let lame = |s: T| {
            let mag = s.abs().powf(m);
            if s < T::zero() { -mag } else { mag }
        };
        Vec3::new(p.a.eval(t).0 * lame(alpha.cos()), p.b.eval(t).0 * lame(alpha.sin()), T::zero())
    }

    /// Offset, its rate and its acceleration at `t` (central differences, step 0.01 s).
    pub fn offset_derivatives(&self, t: T) -> (Vec3<T>, Vec3<T>, Vec3<T>) {
        let h: T = cst(0.01);
        let (m, o, p) = (self.offset(t - h), self.offset(t), self.offset(t + h));
        (o, (p - m) / (h + h), (p - o * cst::<T>(2.0) + m) / (h * h))
    }

    /// P4's `c_i` (reading R3, docs/papers.md (P4)): `diag(a(0)/a(t), b(0)/b(t), 1)` and its rate.
    pub fn scaling(&self, t: T) -> (Vec3<T>, Vec3<T>) {
        let (a, da) = self.params.a.eval(t);
        let (b, db) = self.params.b.eval(t);
        (
            Vec3::new(self.a0 / a, self.b0 / b, T::one()),
            Vec3::new(-self.a0 * da / (a * a), -self.b0 * db / (b * b), T::zero()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ellipse(phase: f64) -> SuperEllipseParams<f64> {
        SuperEllipseParams {
            a: Schedule::constant(30.0),
            b: Schedule::constant(20.0),
            exponent: Schedule::constant(1.0),
            phase,
            phase_rate: 0.0,
        }
    }

    #[test]
    fn exponent_one_is_the_ellipse() {
        let s = SuperEllipse::new(ellipse(core::f64::consts::FRAC_PI_3)).unwrap();
        let o = s.offset(0.0);
        assert!(((o.x / 30.0).powi(2) + (o.y / 20.0).powi(2) - 1.0).abs() < 1e-12);
        assert_eq!(s.scaling(5.0), (Vec3::new(1.0, 1.0, 1.0), Vec3::zeros()));
    }

    #[test]
    fn a_shrinking_axis_gives_a_growing_scale() {
        let mut p = ellipse(0.0);
        p.a = Schedule::new("a", &[[0.0, 30.0], [10.0, 15.0]]).unwrap();
        let s = SuperEllipse::new(p).unwrap();
        let (c, dc) = s.scaling(5.0);
        assert!((c.x - 30.0 / 22.5).abs() < 1e-12 && dc.x > 0.0);
        assert!((s.offset(10.0).x - 15.0).abs() < 1e-12);
    }

    #[test]
    fn a_non_positive_semi_axis_is_refused() {
        let mut p = ellipse(0.0);
        p.b = Schedule::new("b", &[[0.0, 10.0], [5.0, 0.0]]).unwrap();
        assert_eq!(SuperEllipse::new(p).unwrap_err(), ParamError::NotPositive { name: "b" });
    }
}
