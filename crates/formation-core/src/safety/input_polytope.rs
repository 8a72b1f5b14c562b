//! The input bound of the safety filter as at most six half-spaces `g_k^T a <= c_k` in the
//! drone's inertial acceleration: an axis-aligned box (double integrator) or a box of the
//! actuator's own axes rotated to inertial and shifted by the forces it does not command
//! (fixed-wing wind axes, `wind_axis_acceleration`).

use crate::math::{Vec3, clamp, is_finite3};
use crate::real::Real;

/// Most half-spaces of an input bound.
pub const MAX_BOUND_ROWS: usize = 6;

/// A convex polytope of accelerations, `g_k^T a <= c_k` for `k < len` [m/s^2].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputPolytope<T: Real> {
    normals: [Vec3<T>; MAX_BOUND_ROWS],
    bounds: [T; MAX_BOUND_ROWS],
    len: usize,
    /// `Some((lower, upper))` when the polytope is the axis-aligned box `lower <= a <= upper`
    aligned: Option<(Vec3<T>, Vec3<T>)>,
}

impl<T: Real> InputPolytope<T> {
    /// No bound at all.
    pub fn empty() -> Self {
        Self { normals: [Vec3::zeros(); MAX_BOUND_ROWS], bounds: [T::zero(); MAX_BOUND_ROWS], len: 0, aligned: None }
    }

    /// The box `lower <= a <= upper`, as the rows `a_k <= upper_k`, `-a_k <= -lower_k` per axis.
    pub fn from_box(lower: &Vec3<T>, upper: &Vec3<T>) -> Self {
        let mut p = Self::empty();
        for k in 0..3 {
            let mut e = Vec3::zeros();
            e[k] = T::one();
            p.push(e, upper[k]);
            p.push(-e, -lower[k]);
        }
        p.aligned = Some((*lower, *upper));
        p
    }

    /// Adds `normal^T a <= bound`; false (nothing stored) when full or not finite.
    pub fn push(&mut self, normal: Vec3<T>, bound: T) -> bool {
        if self.len >= MAX_BOUND_ROWS || !is_finite3(&normal) || !bound.is_finite() {
            return false;
        }
        self.normals[self.len] = normal;
        self.bounds[self.len] = bound;
        self.len += 1;
        self.aligned = None;
        true
    }

    /// The rows `(normal, bound)`.
    pub fn rows(&self) -> impl Iterator<Item = (&Vec3<T>, &T)> {
        self.normals[..self.len].iter().zip(self.bounds[..self.len].iter())
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there is no row.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The polytope moved by `offset`: `a` is inside the result iff `a - offset` is inside
    /// this one (rows `g_k^T a <= c_k + g_k^T offset`; an aligned box stays aligned).
    pub fn translated(&self, offset: &Vec3<T>) -> Self {
        let mut p = *self;
        for k in 0..self.len {
            p.bounds[k] = self.bounds[k] + self.normals[k].dot(offset);
        }
        p.aligned = self.aligned.map(|(lo, hi)| (lo + offset, hi + offset));
        p
    }

    /// The box, when the polytope is one.
    pub fn aligned_box(&self) -> Option<(Vec3<T>, Vec3<T>)> {
        self.aligned
    }

    /// Largest violation `max_k (g_k^T a - c_k)` in the rows' own units (<= 0 inside).
    pub fn violation(&self, a: &Vec3<T>) -> T {
        self.rows().fold(T::min_value().unwrap_or(-T::one()), |m, (g, c)| m.max(g.dot(a) - *c))
    }

    /// `a` clamped to the box when the polytope is one (rounding of the QP), else `a`.
    pub fn clamp_aligned(&self, a: Vec3<T>) -> Vec3<T> {
        match self.aligned {
            Some((lo, hi)) => Vec3::new(clamp(a.x, lo.x, hi.x), clamp(a.y, lo.y, hi.y), clamp(a.z, lo.z, hi.z)),
            None => a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_translated_polytope_holds_the_moved_points() {
        let p = InputPolytope::<f64>::from_box(&Vec3::new(-1.0, -2.0, -3.0), &Vec3::new(1.0, 2.0, 3.0));
        let d = Vec3::new(0.5, -1.0, 2.0);
        let q = p.translated(&d);
        for a in [Vec3::new(0.9, 1.9, -2.9), Vec3::new(1.1, 0.0, 0.0), Vec3::new(0.0, -2.5, 3.5)] {
            assert!((q.violation(&(a + d)) - p.violation(&a)).abs() < 1e-12, "{a}");
        }
        assert_eq!(q.aligned_box(), Some((Vec3::new(-0.5, -3.0, -1.0), Vec3::new(1.5, 1.0, 5.0))));
    }

    #[test]
    fn a_box_has_six_rows_and_clamps() {
        let p = InputPolytope::<f64>::from_box(&Vec3::new(-1.0, -2.0, -3.0), &Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(p.len(), 6);
        assert!(p.violation(&Vec3::new(0.5, -1.9, 2.9)) < 0.0);
        assert!((p.violation(&Vec3::new(1.5, 0.0, 0.0)) - 0.5).abs() < 1e-12);
        assert_eq!(p.clamp_aligned(Vec3::new(5.0, -5.0, 0.0)), Vec3::new(1.0, -2.0, 0.0));
    }

    #[test]
    fn pushed_rows_make_it_general_and_bad_rows_are_refused() {
        let mut p = InputPolytope::<f32>::empty();
        assert!(p.is_empty());
        assert!(p.push(Vec3::new(1.0, 1.0, 0.0), 1.0));
        assert!(!p.push(Vec3::new(f32::NAN, 0.0, 0.0), 1.0));
        assert_eq!(p.aligned_box(), None);
        assert_eq!(p.clamp_aligned(Vec3::new(9.0, 9.0, 9.0)), Vec3::new(9.0, 9.0, 9.0));
        for _ in 0..10 {
            p.push(Vec3::x(), 1.0);
        }
        assert_eq!(p.len(), MAX_BOUND_ROWS);
    }
}
