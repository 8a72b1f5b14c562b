//! Goldfarb-Idnani dual active-set method (Math. Programming 27, 1983) for the
//! projection QP of a safety filter: `min 1/2 |x - x_0|^2` s.t. `a_j^T x <= b_j`,
//! `x` in `R^n` with `n <= 4`, at most `M` half-spaces, a fixed iteration budget.
//!
//! The Hessian is the identity, so the factor `J` of Goldfarb and Idnani starts as the
//! identity and stays orthogonal; `R` is the triangular factor of the active normals.
//! Every step either adds the most violated constraint or drops one that blocks it, so
//! the method ends in finitely many steps; the budget only guards degenerate rounding.

// the factor updates read as the matrix algebra they are: rows and columns by index
#![allow(clippy::needless_range_loop)]

use crate::real::Real;

/// Largest number of variables.
pub const MAX_VARS: usize = 4;

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpStatus {
    /// every constraint holds within tolerance at the returned minimiser
    Solved,
    /// no point satisfies all constraints (a violated constraint cannot be reached)
    Infeasible,
    /// the iteration budget ran out; the point is the last iterate (not feasible)
    IterationLimit,
}

/// The result of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpSolution<T: Real> {
    /// the minimiser (first `n` entries meaningful)
    pub x: [T; MAX_VARS],
    /// how the solve ended
    pub status: QpStatus,
    /// add and drop steps taken
    pub iterations: u16,
    /// constraints active at the solution, as a bit mask over the constraint indices (up to 64)
    pub active_mask: u64,
    /// number of active constraints
    pub active: u8,
}

/// At most `M` half-spaces `a_j^T x <= b_j` in `R^n`, stored with unit normals.
#[derive(Clone, Copy, Debug)]
pub struct HalfSpaces<T: Real, const M: usize> {
    n: usize,
    normals: [[T; MAX_VARS]; M],
    bounds: [T; M],
    len: usize,
}

impl<T: Real, const M: usize> HalfSpaces<T, M> {
    /// An empty set in `R^n` (`n` clamped to `1..=4`).
    pub fn new(n: usize) -> Self {
        Self { n: n.clamp(1, MAX_VARS), normals: [[T::zero(); MAX_VARS]; M], bounds: [T::zero(); M], len: 0 }
    }

    /// Number of variables.
    pub fn dimension(&self) -> usize {
        self.n
    }

    /// Number of stored half-spaces.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when none is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Removes every half-space.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Adds `a^T x <= b` (entries of `a` beyond `n` ignored). Returns false, storing nothing,
    /// when the set is full, `a` is (numerically) zero or anything is not finite.
    pub fn push(&mut self, a: &[T], b: T) -> bool {
        if self.len >= M || !b.is_finite() {
            return false;
        }
        let mut row = [T::zero(); MAX_VARS];
        let mut norm2 = T::zero();
        for k in 0..self.n.min(a.len()) {
            if !a[k].is_finite() {
                return false;
            }
            row[k] = a[k];
            norm2 += a[k] * a[k];
        }
        let norm = norm2.sqrt();
        if !norm.is_finite() || norm <= T::default_epsilon() {
            return false;
        }
        for r in row.iter_mut() {
            *r /= norm;
        }
        self.normals[self.len] = row;
        self.bounds[self.len] = b / norm;
        self.len += 1;
        true
    }

    /// The unit normal and bound of half-space `j`.
    pub fn get(&self, j: usize) -> Option<([T; MAX_VARS], T)> {
        (j < self.len).then(|| (self.normals[j], self.bounds[j]))
    }

    /// Largest violation `a_j^T x - b_j` over all half-spaces (0 when all hold).
    pub fn max_violation(&self, x: &[T; MAX_VARS]) -> T {
        let mut worst = T::zero();
        for j in 0..self.len {
            let v = self.residual(j, x);
            if v > worst {
                worst = v;
            }
        }
        worst
    }

    #[inline]
    fn residual(&self, j: usize, x: &[T; MAX_VARS]) -> T {
        let a = &self.normals[j];
        let mut s = -self.bounds[j];
        for k in 0..self.n {
            s += a[k] * x[k];
        }
        s
    }

    /// Solves `min 1/2 |x - x0|^2` s.t. every stored half-space, in at most `budget` steps.
    pub fn project(&self, x0: &[T; MAX_VARS], budget: u16) -> QpSolution<T> {
        Solver::<T, M>::new(self, x0).run(budget)
    }
}

/// The directions of one step toward a violated constraint.
#[derive(Clone, Copy, Debug)]
struct StepDirections<T: Real> {
    /// the constraint's normal `n_p = -a_p`
    normal: [T; MAX_VARS],
    /// `J^T n_p`
    d: [T; MAX_VARS],
    /// primal direction `z = J_2 d_2`
    primal: [T; MAX_VARS],
    /// dual direction `r = R^-1 d_1`
    dual: [T; MAX_VARS],
}

/// Working state of one solve (all on the stack).
struct Solver<'a, T: Real, const M: usize> {
    set: &'a HalfSpaces<T, M>,
    n: usize,
    x: [T; MAX_VARS],
    /// orthogonal factor: columns `0..q` span the active normals, the rest their complement
    j: [[T; MAX_VARS]; MAX_VARS],
    /// upper-triangular factor of the active normals, `N = J[:, 0..q] R`
    r: [[T; MAX_VARS]; MAX_VARS],
    active: [usize; MAX_VARS],
    /// Lagrange multipliers of the active constraints
    u: [T; MAX_VARS],
    q: usize,
    tol: T,
}

impl<'a, T: Real, const M: usize> Solver<'a, T, M> {
    fn new(set: &'a HalfSpaces<T, M>, x0: &[T; MAX_VARS]) -> Self {
        let mut j = [[T::zero(); MAX_VARS]; MAX_VARS];
        for (k, row) in j.iter_mut().enumerate() {
            row[k] = T::one();
        }
        let mut x = [T::zero(); MAX_VARS];
        x[..set.n].copy_from_slice(&x0[..set.n]);
        let mut scale = T::one();
        for k in 0..set.n {
            scale = scale.max(x[k].abs());
        }
        for b in &set.bounds[..set.len] {
            scale = scale.max(b.abs());
        }
        let eps = T::default_epsilon();
        Self {
            set,
            n: set.n,
            x,
            j,
            r: [[T::zero(); MAX_VARS]; MAX_VARS],
            active: [0; MAX_VARS],
            u: [T::zero(); MAX_VARS],
            q: 0,
            tol: eps * crate::math::cst(256.0) * scale,
        }
    }

    fn is_active(&self, c: usize) -> bool {
        self.active[..self.q].contains(&c)
    }

    fn solution(&self, status: QpStatus, iterations: u16) -> QpSolution<T> {
        let mut mask = 0u64;
        for &c in &self.active[..self.q] {
            if c < 64 {
                mask |= 1 << c;
            }
        }
        QpSolution { x: self.x, status, iterations, active_mask: mask, active: self.q as u8 }
    }

    fn run(mut self, budget: u16) -> QpSolution<T> {
        let mut iterations: u16 = 0;
        loop {
            // step 1: the most violated inactive constraint
            let Some(p) = self.most_violated() else {
                return self.solution(QpStatus::Solved, iterations);
            };
            // step 2: move towards satisfying p, dropping blocking constraints
            let mut u_p = T::zero();
            loop {
                if iterations >= budget {
                    return self.solution(QpStatus::IterationLimit, iterations);
                }
                iterations += 1;
                let dir = self.directions(p);
                let blocking = self.blocking(&dir.dual);
                let Some(t2) = self.full_step(p, &dir) else {
                    // no primal step: drop the blocking constraint, or p cannot be reached
                    let Some((drop, t1)) = blocking else {
                        return self.solution(QpStatus::Infeasible, iterations);
                    };
                    for k in 0..self.q {
                        self.u[k] -= t1 * dir.dual[k];
                    }
                    u_p += t1;
                    self.drop_active(drop);
                    continue;
                };
                // the full step unless a multiplier reaches zero first
                let (drop, t) = match blocking {
                    Some((_, t1)) if t2 <= t1 => (None, t2),
                    Some((drop, t1)) => (Some(drop), t1),
                    None => (None, t2),
                };
                for k in 0..self.n {
                    self.x[k] += t * dir.primal[k];
                }
                for k in 0..self.q {
                    self.u[k] -= t * dir.dual[k];
                }
                u_p += t;
                match drop {
                    None => {
                        self.add_active(p, u_p, dir.d);
                        break;
                    }
                    Some(drop) => self.drop_active(drop),
                }
            }
        }
    }

    /// The inactive constraint violated the most beyond the tolerance (step 1).
    #[inline]
    fn most_violated(&self) -> Option<usize> {
        let mut p = None;
        let mut worst = self.tol;
        for c in 0..self.set.len {
            if self.is_active(c) {
                continue;
            }
            let s = self.set.residual(c, &self.x);
            if s > worst {
                worst = s;
                p = Some(c);
            }
        }
        p
    }

    /// The step directions toward satisfying constraint `p` (step 2(a)).
    #[inline]
    fn directions(&self, p: usize) -> StepDirections<T> {
        // constraints here are `-a^T x >= -b`: normal n_p = -a_p
        let mut normal = [T::zero(); MAX_VARS];
        for (k, v) in normal.iter_mut().enumerate().take(self.n) {
            *v = -self.set.normals[p][k];
        }
        let mut d = [T::zero(); MAX_VARS];
        for (k, dk) in d.iter_mut().enumerate().take(self.n) {
            for (i, npi) in normal.iter().enumerate().take(self.n) {
                *dk += self.j[i][k] * *npi;
            }
        }
        // primal direction z = J2 d2, dual direction r = R^-1 d1
        let mut primal = [T::zero(); MAX_VARS];
        for k in self.q..self.n {
            for (i, zi) in primal.iter_mut().enumerate().take(self.n) {
                *zi += self.j[i][k] * d[k];
            }
        }
        let mut dual = [T::zero(); MAX_VARS];
        for row in (0..self.q).rev() {
            let mut s = d[row];
            for col in row + 1..self.q {
                s -= self.r[row][col] * dual[col];
            }
            dual[row] = s / self.r[row][row];
        }
        StepDirections { normal, d, primal, dual }
    }

    /// The partial (dual) step: the first active multiplier to reach zero along `dual`, with
    /// the step length that zeroes it.
    #[inline]
    fn blocking(&self, dual: &[T; MAX_VARS]) -> Option<(usize, T)> {
        let mut first: Option<(usize, T)> = None;
        for k in 0..self.q {
            if dual[k] > T::zero() {
                let t = self.u[k] / dual[k];
                if first.is_none_or(|(_, t1)| t < t1) {
                    first = Some((k, t));
                }
            }
        }
        first
    }

    /// The full (primal) step: the length that makes `p` hold with equality, when the primal
    /// direction is not (numerically) zero and reduces its violation.
    #[inline]
    fn full_step(&self, p: usize, dir: &StepDirections<T>) -> Option<T> {
        let mut zn = T::zero();
        let mut zz = T::zero();
        for k in 0..self.n {
            zn += dir.primal[k] * dir.normal[k];
            zz += dir.primal[k] * dir.primal[k];
        }
        let violation = self.set.residual(p, &self.x);
        (zz > self.tol * self.tol && zn > T::zero()).then(|| violation / zn)
    }

    /// Appends constraint `c` with multiplier `u`; `d = J^T n_c`.
    fn add_active(&mut self, c: usize, u: T, mut d: [T; MAX_VARS]) {
        let q = self.q;
        if q >= self.n {
            return;
        }
        // rotate d[q..n] onto d[q], applying the rotations to J's columns
        for k in (q + 1..self.n).rev() {
            let (a, b) = (d[k - 1], d[k]);
            if b == T::zero() {
                continue;
            }
            let h = (a * a + b * b).sqrt();
            let (cs, sn) = (a / h, b / h);
            d[k - 1] = h;
            d[k] = T::zero();
            for i in 0..self.n {
                let (x, y) = (self.j[i][k - 1], self.j[i][k]);
                self.j[i][k - 1] = cs * x + sn * y;
                self.j[i][k] = -sn * x + cs * y;
            }
        }
        for row in 0..=q {
            self.r[row][q] = d[row];
        }
        self.active[q] = c;
        self.u[q] = u;
        self.q += 1;
    }

    /// Removes the `k`-th active constraint and restores `R` to triangular form.
    fn drop_active(&mut self, k: usize) {
        let q = self.q;
        for col in k..q - 1 {
            for row in 0..self.n {
                self.r[row][col] = self.r[row][col + 1];
            }
            self.active[col] = self.active[col + 1];
            self.u[col] = self.u[col + 1];
        }
        for row in 0..self.n {
            self.r[row][q - 1] = T::zero();
        }
        for jj in k..q - 1 {
            let (a, b) = (self.r[jj][jj], self.r[jj + 1][jj]);
            if b == T::zero() {
                continue;
            }
            let h = (a * a + b * b).sqrt();
            let (cs, sn) = (a / h, b / h);
            for col in jj..q - 1 {
                let (x, y) = (self.r[jj][col], self.r[jj + 1][col]);
                self.r[jj][col] = cs * x + sn * y;
                self.r[jj + 1][col] = -sn * x + cs * y;
            }
            for i in 0..self.n {
                let (x, y) = (self.j[i][jj], self.j[i][jj + 1]);
                self.j[i][jj] = cs * x + sn * y;
                self.j[i][jj + 1] = -sn * x + cs * y;
            }
        }
        self.q -= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve<const M: usize>(set: &HalfSpaces<f64, M>, x0: [f64; 4]) -> QpSolution<f64> {
        set.project(&x0, 100)
    }

    #[test]
    fn an_interior_point_is_its_own_projection() {
        let mut s = HalfSpaces::<f64, 4>::new(3);
        assert!(s.push(&[1.0, 0.0, 0.0], 5.0));
        let r = solve(&s, [1.0, 2.0, 3.0, 0.0]);
        assert_eq!(r.status, QpStatus::Solved);
        assert_eq!(&r.x[..3], &[1.0, 2.0, 3.0]);
        assert_eq!(r.active, 0);
    }

    #[test]
    fn one_violated_plane_projects_orthogonally() {
        let mut s = HalfSpaces::<f32, 4>::new(3);
        s.push(&[1.0, 1.0, 0.0], 0.0);
        let r = s.project(&[1.0, 1.0, 2.0, 0.0], 50);
        assert_eq!(r.status, QpStatus::Solved);
        assert!(r.x[0].abs() < 1e-6 && r.x[1].abs() < 1e-6 && (r.x[2] - 2.0).abs() < 1e-6);
        assert_eq!(r.active_mask, 1);
    }

    #[test]
    fn a_box_corner_is_reached_through_three_active_faces() {
        let mut s = HalfSpaces::<f64, 6>::new(3);
        for k in 0..3 {
            let mut a = [0.0; 3];
            a[k] = 1.0;
            s.push(&a, 1.0);
            a[k] = -1.0;
            s.push(&a, 1.0);
        }
        let r = solve(&s, [5.0, -7.0, 3.0, 0.0]);
        assert_eq!(r.status, QpStatus::Solved);
        assert_eq!(&r.x[..3], &[1.0, -1.0, 1.0]);
        assert_eq!(r.active, 3);
    }

    #[test]
    fn a_constraint_added_early_is_dropped_when_it_stops_binding() {
        // x0 violates both; the first one added (most violated) is not active at the optimum
        let mut s = HalfSpaces::<f64, 4>::new(2);
        s.push(&[1.0, 0.0], 0.0); // x <= 0
        s.push(&[-1.0, -3.0], -3.0); // x + 3y >= 3
        let r = solve(&s, [4.0, -1.0, 0.0, 0.0]);
        assert_eq!(r.status, QpStatus::Solved);
        assert!(s.max_violation(&r.x) < 1e-12);
        // KKT by hand: optimum (0, 1)
        assert!((r.x[0]).abs() < 1e-9 && (r.x[1] - 1.0).abs() < 1e-9, "{:?}", r.x);
    }

    #[test]
    fn contradictory_half_spaces_are_reported_infeasible() {
        let mut s = HalfSpaces::<f64, 4>::new(3);
        s.push(&[1.0, 0.0, 0.0], -1.0);
        s.push(&[-1.0, 0.0, 0.0], -1.0);
        assert_eq!(solve(&s, [0.0; 4]).status, QpStatus::Infeasible);
    }

    #[test]
    fn non_finite_or_zero_rows_are_refused_and_the_set_is_bounded() {
        let mut s = HalfSpaces::<f64, 2>::new(3);
        assert!(!s.push(&[0.0, 0.0, 0.0], 1.0));
        assert!(!s.push(&[f64::NAN, 0.0, 0.0], 1.0));
        assert!(!s.push(&[1.0, 0.0, 0.0], f64::INFINITY));
        assert!(s.push(&[1.0, 0.0, 0.0], 1.0) && s.push(&[0.0, 1.0, 0.0], 1.0));
        assert!(!s.push(&[0.0, 0.0, 1.0], 1.0));
        assert_eq!(s.len(), 2);
    }

    #[test]
    fn a_zero_budget_stops_at_the_start() {
        let mut s = HalfSpaces::<f64, 2>::new(1);
        s.push(&[1.0], 0.0);
        let r = s.project(&[1.0, 0.0, 0.0, 0.0], 0);
        assert_eq!(r.status, QpStatus::IterationLimit);
    }
}
