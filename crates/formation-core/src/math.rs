//! Fixed-size aliases and the few helpers every block needs.

use crate::real::Real;

/// A 3-vector of the scalar `T`.
pub type Vec3<T> = nalgebra::Vector3<T>;
/// A 3x3 matrix of the scalar `T`.
pub type Mat3<T> = nalgebra::Matrix3<T>;

/// The constant `x` in the scalar `T` (exact for the literals used in this crate).
#[inline]
pub fn cst<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// True when every component of `v` is finite.
#[inline]
pub fn is_finite3<T: Real>(v: &Vec3<T>) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// `v` where it is finite, zero otherwise (the defined value of a non-finite input).
#[inline]
pub fn finite_or_zero3<T: Real>(v: Vec3<T>) -> Vec3<T> {
    if is_finite3(&v) { v } else { Vec3::zeros() }
}

/// `v` scaled down so that `|v| <= limit`; unchanged when already inside.
#[inline]
pub fn clamp_norm3<T: Real>(v: Vec3<T>, limit: T) -> Vec3<T> {
    let n = v.norm();
    if n > limit && n > T::zero() { v * (limit / n) } else { v }
}

/// `x` clamped to `[lo, hi]` (NaN maps to `lo`).
#[inline]
pub fn clamp<T: Real>(x: T, lo: T, hi: T) -> T {
    if x >= hi {
        hi
    } else if x >= lo {
        x
    } else {
        lo
    }
}

/// Sign of `x` with `sign(0) = 0` (the signum of sliding-mode laws).
#[inline]
pub fn sign<T: Real>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp_norm_keeps_direction_and_caps_length() {
        let v = Vec3::new(3.0_f64, 4.0, 0.0);
        let c = clamp_norm3(v, 1.0);
        assert!((c.norm() - 1.0).abs() < 1e-12);
        assert!((c.x / c.y - 0.75).abs() < 1e-12);
        assert_eq!(clamp_norm3(v, 10.0), v);
    }

    #[test]
    fn clamp_maps_nan_to_lower_bound() {
        assert_eq!(clamp(f64::NAN, -1.0, 1.0), -1.0);
        assert_eq!(clamp(2.0_f32, -1.0, 1.0), 1.0);
    }

    #[test]
    fn non_finite_vectors_become_zero() {
        assert_eq!(finite_or_zero3(Vec3::new(1.0, f64::NAN, 0.0)), Vec3::zeros());
        assert_eq!(finite_or_zero3(Vec3::new(1.0_f32, 2.0, 3.0)), Vec3::new(1.0, 2.0, 3.0));
    }
}
