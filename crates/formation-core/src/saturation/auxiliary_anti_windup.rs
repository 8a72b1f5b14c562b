//! P0, section 3.1, read as the auxiliary system of the input-saturation literature P0's
//! compensator builds on (docs/papers.md, P0, reading R9):
//!
//! `xi' = -k1 xi - (|v^T R dF| + 1/2 |R dF|^2) / |xi|^2 xi + R dF`  for `|xi| >= mu`,
//! `xi' = -k1 xi + R dF`                                        for `|xi| <  mu`,
//!
//! with `xi(0) = 0`. It is driven by the saturation deficiency `R dF` itself, so it is zero
//! while nothing saturates, decays to zero at the rate `k1` once saturation ends, and turns
//! with the world (every term is a vector of the inertial frame). Its radial correction
//! makes `d/dt |xi|^2 / 2` absorb `|v^T R dF| + |R dF|^2 / 2`, the terms of P0's Lyapunov
//! derivative the printed law cancels exactly. Inside the ball of radius `mu` the correction
//! is off (the literature's `xi' = 0` there would hold `xi(0) = 0` for ever).
//!
//! Discretisation, `dF` held over `dt`: the linear part by the trapezoidal rule (A-stable,
//! second order), then the radial correction exactly (`|xi|^2` falls at the rate
//! `2 (|v^T R dF| + |R dF|^2 / 2)` and stops at the ball, never crossing the origin).

use crate::error::{ParamError, positive};
use crate::math::{Vec3, cst, is_finite3};
use crate::real::Real;

/// The auxiliary anti-windup state `xi_i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AuxiliaryAntiWindup<T: Real> {
    gain: T,
    threshold: T,
    xi: Vec3<T>,
}

impl<T: Real> AuxiliaryAntiWindup<T> {
    /// A compensator with the gain `k1 > 0` [1/s], the ball radius `mu > 0` [N] and the
    /// initial state `xi(0)` [N] (zero keeps the law free of any fixed axis).
    pub fn new(gain: T, threshold: T, initial: [T; 3]) -> Result<Self, ParamError> {
        positive("gain", gain)?;
        positive("threshold", threshold)?;
        let xi = Vec3::from(initial);
        if !is_finite3(&xi) {
            return Err(ParamError::NotFinite { name: "initial" });
        }
        Ok(Self { gain, threshold, xi })
    }

    /// The state `xi_i` [N].
    pub fn state(&self) -> Vec3<T> {
        self.xi
    }

    /// The compensation term `k_i1 xi_i` the control law adds [N].
    pub fn compensation(&self) -> Vec3<T> {
        self.xi * self.gain
    }

    /// Advances `xi` by `dt` from the velocity `v` [m/s] and the inertial-frame deficiency
    /// `R dF` [N]. Returns false (state kept) on a non-finite input.
    pub fn update(&mut self, velocity: &Vec3<T>, deficiency: &Vec3<T>, dt: T) -> bool {
        let infinity = cst::<T>(f64::INFINITY);
        if !(is_finite3(velocity) && is_finite3(deficiency) && dt > T::zero() && dt < infinity) {
            return false;
        }
        let half = cst::<T>(0.5);
        let k_dt = self.gain * dt * half;
        let linear = (self.xi * (T::one() - k_dt) + deficiency * dt) / (T::one() + k_dt);
        let r = linear.norm_squared();
        let mu2 = self.threshold * self.threshold;
        if !(r.is_finite() && r >= mu2) {
            // inside the ball (or overflowed, then the state is kept)
            if r.is_finite() {
                self.xi = linear;
            }
            return true;
        }
        let absorbed = velocity.dot(deficiency).abs() + half * deficiency.norm_squared();
        let r_next = (r - cst::<T>(2.0) * absorbed * dt).max(mu2);
        if r_next.is_finite() {
            self.xi = linear * (r_next / r).sqrt();
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compensator() -> AuxiliaryAntiWindup<f64> {
        AuxiliaryAntiWindup::new(0.5, 0.1, [0.0; 3]).unwrap()
    }

    #[test]
    fn without_deficiency_the_state_stays_at_zero_and_decays_from_elsewhere() {
        let mut aw = compensator();
        for _ in 0..100 {
            assert!(aw.update(&Vec3::new(60.0, 0.0, 0.0), &Vec3::zeros(), 0.01));
        }
        assert_eq!(aw.state(), Vec3::zeros());
        let mut aw = AuxiliaryAntiWindup::new(0.5, 0.1, [10.0, -5.0, 2.0]).unwrap();
        for _ in 0..4000 {
            aw.update(&Vec3::new(60.0, 0.0, 0.0), &Vec3::zeros(), 0.01);
        }
        // e^{-0.5 * 40} |xi(0)|
        assert!(aw.state().norm() < 1e-7, "{:?}", aw.state());
    }

    #[test]
    fn a_held_deficiency_gives_a_bounded_state_along_it() {
        let mut aw = compensator();
        let d = Vec3::new(0.0, 30.0, 0.0);
        for _ in 0..10_000 {
            aw.update(&Vec3::new(60.0, 0.0, 0.0), &d, 0.01);
        }
        let xi = aw.state();
        // d/dt |xi|^2/2 <= -k |xi|^2 + |d| |xi| - |d|^2/2 <= 0 for k = 1/2 (zero only at
        // |xi| = |d|): once at the ball the correction holds |xi| there
        assert!(xi.norm() <= 0.1 + 1e-9 && xi.y > 0.0, "{xi:?}");
    }

    #[test]
    fn the_law_turns_with_the_world() {
        let (c, s) = (0.6_f64, 0.8_f64);
        let turn = |v: Vec3<f64>| Vec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z);
        let (mut a, mut b) = (compensator(), compensator());
        for k in 0..500 {
            let t = k as f64 * 0.01;
            let v = Vec3::new(60.0 * t.cos(), 10.0, 1.0);
            let d = Vec3::new(40.0 * t.sin(), -3.0 * t, 5.0);
            a.update(&v, &d, 0.01);
            b.update(&turn(v), &turn(d), 0.01);
        }
        assert!((turn(a.state()) - b.state()).norm() < 1e-9 * a.state().norm().max(1.0));
    }

    #[test]
    fn non_finite_inputs_and_bad_parameters_are_refused() {
        let mut aw = compensator();
        assert!(!aw.update(&Vec3::new(f64::NAN, 0.0, 0.0), &Vec3::zeros(), 0.01));
        assert!(!aw.update(&Vec3::zeros(), &Vec3::new(0.0, f64::INFINITY, 0.0), 0.01));
        assert!(!aw.update(&Vec3::zeros(), &Vec3::zeros(), f64::NAN));
        assert_eq!(aw.state(), Vec3::zeros());
        assert!(AuxiliaryAntiWindup::new(0.0, 0.1, [0.0; 3]).is_err());
        assert!(AuxiliaryAntiWindup::new(0.5, 0.0, [0.0; 3]).is_err());
        assert!(AuxiliaryAntiWindup::new(0.5, 0.1, [f64::NAN, 0.0, 0.0]).is_err());
    }
}
