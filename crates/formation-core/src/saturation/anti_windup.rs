//! P0, section 3.1: the anti-windup compensator
//! `xi' = xi/|xi|^2 * v^T(-k1 xi + R dF)`.
//!
//! The law only rescales `xi` along its own direction, so it is integrated exactly in
//! `r = |xi|^2` with the scalar `s = v^T(-k1 xi + R dF)` held over `dt` (`r' = 2 s`).
//! Near `xi = 0` the division is regularised: `|xi|^2` is replaced by
//! `max(|xi|^2, floor)`, so that `r' = 2 s r / floor` there: `xi` decays or grows
//! exponentially instead of reaching the singular point in finite time, and `|xi|^2`
//! never drops below `floor * 1e-12`, so that `xi` can always grow back.

use crate::error::{ParamError, positive};
use crate::math::{Vec3, cst, is_finite3};
use crate::real::Real;

/// Parameters of the anti-windup compensator (P0 Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct AntiWindupParams<T: Real> {
    /// gain `k_i1` [1/s]
    pub gain: T,
    /// initial state `xi_i(0)` [N]
    pub initial: [T; 3],
    /// regularisation floor of `|xi|^2` [N^2]
    #[cfg_attr(feature = "serde", serde(default = "default_floor"))]
    pub floor: T,
}

#[cfg(feature = "serde")]
fn default_floor<T: Real>() -> T {
    cst(1e-3)
}

impl<T: Real> Default for AntiWindupParams<T> {
    /// P0 Table 1: `k1 = 0.5`, `xi(0) = [1, 1, 1]`.
    fn default() -> Self {
        Self { gain: cst(0.5), initial: [T::one(); 3], floor: cst(1e-3) }
    }
}

/// The compensator state `xi_i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AntiWindup<T: Real> {
    gain: T,
    floor: T,
    xi: Vec3<T>,
}

impl<T: Real> AntiWindup<T> {
    /// A compensator started at `params.initial`.
    pub fn new(params: AntiWindupParams<T>) -> Result<Self, ParamError> {
        positive("gain", params.gain)?;
        positive("floor", params.floor)?;
        let xi = Vec3::from(params.initial);
        if !is_finite3(&xi) {
            return Err(ParamError::NotFinite { name: "initial" });
        }
        Ok(Self { gain: params.gain, floor: params.floor, xi })
    }

    /// The state `xi_i` [N].
    pub fn state(&self) -> Vec3<T> {
        self.xi
    }

    /// The compensation term `k_i1 xi_i` the control law adds [N].
    pub fn compensation(&self) -> Vec3<T> {
        self.xi * self.gain
    }

    /// Advances `xi` by `dt` from the velocity `v` [m/s] and the inertial-frame
    /// deficiency `R dF` [N]. Returns false (state kept) on a non-finite input.
    pub fn update(&mut self, velocity: &Vec3<T>, deficiency: &Vec3<T>, dt: T) -> bool {
        let s = velocity.dot(&(deficiency - self.xi * self.gain));
        // `xi` is finite, so a finite `s` proves both inputs finite (a non-finite component
        // makes its product, hence the sum, infinite or NaN): the exact test runs only when
        // `s` is not finite. `0 < dt < inf` is false for a NaN `dt`.
        let infinity = cst::<T>(f64::INFINITY);
        let inputs_finite = s.abs() < infinity || (is_finite3(velocity) && is_finite3(deficiency));
        if !(inputs_finite && dt > T::zero() && dt < infinity) {
            return false;
        }
        let r = self.xi.norm_squared();
        if r <= T::zero() {
            return true; // no direction to move along: xi stays at the origin
        }
        let r_min = self.floor * cst(1e-12);
        let r_next = self.advance_squared_norm(r, s, dt).max(r_min);
        if r_next.is_finite() {
            self.xi *= (r_next / r).sqrt();
        }
        true
    }

    /// Exact solution over `dt` of `r' = 2 s r / max(r, floor)` with `s` constant.
    fn advance_squared_norm(&self, r: T, s: T, dt: T) -> T {
        let two = cst::<T>(2.0);
        let floor = self.floor;
        if s >= T::zero() {
            if r >= floor {
                return r + two * s * dt;
            }
            // exponential growth until the floor, linear after it
            let rate = two * s / floor;
            if rate <= T::zero() {
                return r;
            }
            let to_floor = (floor / r).ln() / rate;
            if to_floor >= dt { r * (rate * dt).exp() } else { floor + two * s * (dt - to_floor) }
        } else {
            if r <= floor {
                return r * (two * s * dt / floor).exp();
            }
            let to_floor = (r - floor) / (-two * s);
            if to_floor >= dt { r + two * s * dt } else { floor * (two * s * (dt - to_floor) / floor).exp() }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compensator() -> AntiWindup<f64> {
        AntiWindup::new(AntiWindupParams::default()).unwrap()
    }

    #[test]
    fn the_energy_balance_of_p0_holds_away_from_the_origin() {
        // d/dt (|xi|^2 / 2) = v^T(-k1 xi + R dF): the cancellation P0's Lyapunov proof uses
        let mut aw = compensator();
        let v = Vec3::new(2.0, -1.0, 0.5);
        let d = Vec3::new(10.0, 4.0, -3.0);
        let before = aw.state().norm_squared() / 2.0;
        let s = v.dot(&(d - aw.state() * 0.5));
        aw.update(&v, &d, 1e-4);
        let after = aw.state().norm_squared() / 2.0;
        assert!(((after - before) / 1e-4 - s).abs() < 1e-3 * s.abs().max(1.0));
    }

    #[test]
    fn direction_never_changes() {
        let mut aw = compensator();
        let dir = aw.state().normalize();
        for k in 0..1000 {
            let v = Vec3::new((k as f64).sin() * 50.0, 30.0, -5.0);
            aw.update(&v, &Vec3::new(100.0, -20.0, 7.0), 0.01);
            let n = aw.state().norm();
            assert!(n > 0.0 && (aw.state() / n - dir).norm() < 1e-9);
        }
    }

    #[test]
    fn near_zero_the_state_decays_smoothly_and_stays_finite() {
        let mut aw = compensator();
        // v aligned with xi and no deficiency: s = -k1 v.xi < 0 drives |xi| to the origin
        let v = Vec3::new(60.0, 60.0, 60.0);
        for _ in 0..10_000 {
            assert!(aw.update(&v, &Vec3::zeros(), 0.01));
            assert!(aw.state().iter().all(|x| x.is_finite()));
        }
        assert!(aw.state().norm() < 1e-6 && aw.state().norm() > 0.0);
        assert!(aw.state().x > 0.0, "xi never crosses through the singular origin");
    }

    #[test]
    fn non_finite_inputs_are_refused() {
        let mut aw = compensator();
        assert!(!aw.update(&Vec3::new(f64::NAN, 0.0, 0.0), &Vec3::zeros(), 0.01));
        assert_eq!(aw.state(), Vec3::new(1.0, 1.0, 1.0));
        assert!(AntiWindup::new(AntiWindupParams { gain: 0.0, ..AntiWindupParams::<f64>::default() }).is_err());
    }

    #[test]
    fn finite_inputs_whose_power_overflows_are_not_refused() {
        // `s = v . (dF - k xi)` overflows to infinity in f32 from finite inputs: the fast
        // test fails, the exact one accepts the inputs (the state then stays finite)
        let mut aw = AntiWindup::new(AntiWindupParams::<f32>::default()).unwrap();
        assert!(aw.update(&Vec3::new(3.0e38, 3.0e38, 0.0), &Vec3::new(3.0e38, 3.0e38, 0.0), 0.01));
        assert!(aw.state().iter().all(|x| x.is_finite()));
        assert!(!aw.update(&Vec3::zeros(), &Vec3::new(0.0, f32::INFINITY, 0.0), 0.01));
        assert!(!aw.update(&Vec3::zeros(), &Vec3::zeros(), f32::NAN));
        assert!(!aw.update(&Vec3::zeros(), &Vec3::zeros(), f32::INFINITY));
    }
}
