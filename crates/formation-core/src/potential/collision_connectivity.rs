//! P3 eqs. (16)-(17): the collision-avoidance and connectivity potential
//! `Psi_c(d) = int_{r_in + D_s}^{d} phi_c(s) ds`, `grad_{p_i} Psi_c = phi_c(|p_ij|) p_ij / |p_ij|`,
//! `phi_c = 0` beyond `mu`, with one of two readings of eq. (17) on `(2 r_in, mu)` (docs/papers.md, P3):
//!
//! - [`PairPotentialForm::ExponentOfRatio`] (as printed, oriented as the text):
//!   `phi_c(d) = 1 - exp[(d - r_in - D_s) / ((d - mu) (d - 2 r_in)^2)]`; `Psi_c` is infinite at
//!   `2 r_in`, the attraction is bounded by 1 and steps to 0 at `mu`;
//! - [`PairPotentialForm::RatioOfExponential`] (the earlier reconstruction):
//!   `phi_c(d) = (exp(d - r_in - D_s) - 1) / ((mu - d) (d - 2 r_in)^2)`; `Psi_c` is infinite at
//!   both `2 r_in` and `mu`.
//!
//! Both give `phi_c < 0` (repulsion) on `(2 r_in, r_in + D_s)` and `> 0` (attraction) on
//! `(r_in + D_s, mu)`. At or inside `2 r_in` (a breach) and near `mu` the value of `phi_c` at a
//! floor distance is used and the breach flagged.

use crate::error::{ParamError, positive};
use crate::math::{Vec3, cst, is_finite3};
use crate::real::Real;

/// Largest exponent of the printed form: keeps `phi_c` finite in `f32` near `2 r_in`.
const MAX_EXPONENT: f64 = 60.0;

/// Below this `|x|`, `exp(x) - 1` is taken from its series (no cancellation).
const SERIES_BELOW: f64 = 1e-3;

/// Which reading of eq. (17) (docs/papers.md, P3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum PairPotentialForm {
    /// `1 - exp[(d - r_in - D_s) / ((d - mu) (d - 2 r_in)^2)]`: the printed token order
    #[default]
    ExponentOfRatio,
    /// `(exp(d - r_in - D_s) - 1) / ((mu - d) (d - 2 r_in)^2)`: the earlier reconstruction
    RatioOfExponential,
}

/// `exp(x) - 1` without cancellation near 0.
fn exp_m1<T: Real>(x: T) -> T {
    if x.abs() < cst(SERIES_BELOW) { x * (T::one() + x * cst(0.5)) } else { x.exp() - T::one() }
}

/// Parameters of eqs. (16)-(17).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct CollisionConnectivityParams<T: Real> {
    /// body radius `r_in` [m]
    pub body_radius: T,
    /// collision-avoidance radius `D_s` (repulsion below `r_in + D_s`) [m]
    pub avoidance_radius: T,
    /// sensing range `mu` [m]
    pub sensing_range: T,
    /// keep the attractive branch (`false`: the ablation of P3 Figure 20b)
    pub attraction: bool,
    /// the reading of eq. (17)
    #[cfg_attr(feature = "serde", serde(default))]
    pub form: PairPotentialForm,
}

/// The gradient of one pair's potential.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairGradient<T: Real> {
    /// `grad_{p_i} Psi_c(p_ij)`
    pub gradient: Vec3<T>,
    /// the pair was at or inside `2 r_in` (or the input was not finite)
    pub breached: bool,
}

/// The potential of eqs. (16)-(17).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionConnectivity<T: Real> {
    inner: T,
    rest: T,
    mu: T,
    attraction: bool,
    form: PairPotentialForm,
    floor: T,
}

impl<T: Real> CollisionConnectivity<T> {
    /// Checks `r_in > 0`, `D_s > r_in` (so `2 r_in < r_in + D_s`) and `mu > r_in + D_s`.
    pub fn new(params: CollisionConnectivityParams<T>) -> Result<Self, ParamError> {
        let r = positive("body_radius", params.body_radius)?;
        let ds = positive("avoidance_radius", params.avoidance_radius)?;
        let mu = positive("sensing_range", params.sensing_range)?;
        if ds <= r {
            return Err(ParamError::NotBelow { name: "body_radius", other: "avoidance_radius" });
        }
        if r + ds >= mu {
            return Err(ParamError::NotBelow { name: "avoidance_radius", other: "sensing_range" });
        }
        let inner = r + r;
        Ok(Self {
            inner,
            rest: r + ds,
            mu,
            attraction: params.attraction,
            form: params.form,
            floor: (mu - inner) * cst(1e-6),
        })
    }

    /// `r_in + D_s`, where `phi_c = 0` [m].
    pub fn rest_distance(&self) -> T {
        self.rest
    }

    /// `phi_c(d)` of eq. (17), evaluated at the floor distances near `2 r_in` and `mu`.
    pub fn phi(&self, d: T) -> T {
        if d.partial_cmp(&self.mu) != Some(core::cmp::Ordering::Less) {
            return T::zero();
        }
        let lo = self.inner + self.floor;
        let hi = self.mu - self.floor;
        let d = if d < lo {
            lo
        } else if d > hi {
            hi
        } else {
            d
        };
        if d > self.rest && !self.attraction {
            return T::zero();
        }
        let x = d - self.rest;
        let gap = d - self.inner;
        match self.form {
            PairPotentialForm::ExponentOfRatio => {
                let y = x / ((d - self.mu) * gap * gap);
                let cap = cst(MAX_EXPONENT);
                -exp_m1(if y > cap { cap } else { y })
            }
            PairPotentialForm::RatioOfExponential => exp_m1(x) / ((self.mu - d) * gap * gap),
        }
    }

    /// `Psi_c(d)` of eq. (16) by composite Simpson quadrature (for tests and metrics, not a tick).
    pub fn value(&self, d: T) -> T {
        const N: usize = 2000;
        let (a, b) = (self.rest, d);
        let h = (b - a) / cst(N as f64);
        let mut sum = self.phi(a) + self.phi(b);
        for k in 1..N {
            let w: T = if k % 2 == 1 { cst(4.0) } else { cst(2.0) };
            sum += w * self.phi(a + h * cst(k as f64));
        }
        sum * h / cst(3.0)
    }

    /// `grad_{p_i} Psi_c(p_ij)`; zero beyond `mu`.
    pub fn gradient(&self, p_ij: &Vec3<T>) -> PairGradient<T> {
        if !is_finite3(p_ij) {
            return PairGradient { gradient: Vec3::zeros(), breached: true };
        }
        let d = p_ij.norm();
        let breached = d <= self.inner;
        if d <= T::zero() {
            return PairGradient { gradient: Vec3::zeros(), breached };
        }
        PairGradient { gradient: *p_ij * (self.phi(d) / d), breached }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p3() -> CollisionConnectivity<f64> {
        CollisionConnectivity::new(CollisionConnectivityParams {
            body_radius: 10.0,
            avoidance_radius: 20.0,
            sensing_range: 100.0,
            attraction: true,
            form: PairPotentialForm::RatioOfExponential,
        })
        .unwrap()
    }

    #[test]
    fn gradient_matches_finite_differences_of_the_integral() {
        let w = p3();
        for p in [Vec3::new(22.0, 3.0, -1.0), Vec3::new(-31.0, 2.0, 0.5), Vec3::new(40.0, -50.0, 5.0)] {
            let g = w.gradient(&p).gradient;
            for axis in 0..3 {
                let h = 1e-4;
                let (mut plus, mut minus) = (p, p);
                plus[axis] += h;
                minus[axis] -= h;
                let fd = (w.value(plus.norm()) - w.value(minus.norm())) / (2.0 * h);
                assert!((fd - g[axis]).abs() < 1e-5 * g.norm().max(1e-9), "axis {axis}: {fd} vs {}", g[axis]);
            }
        }
    }

    #[test]
    fn repels_inside_the_rest_distance_and_attracts_beyond() {
        let w = p3();
        assert!(w.phi(25.0) < 0.0 && w.phi(35.0) > 0.0);
        assert!(w.phi(30.0).abs() < 1e-12);
        assert!(w.phi(20.0001) < -1e3 && w.phi(99.9999) > 1e3);
        assert_eq!(w.phi(100.0), 0.0);
        // -grad pushes p_i away from p_j when close
        assert!(w.gradient(&Vec3::new(25.0, 0.0, 0.0)).gradient.x < 0.0);
        let breach = w.gradient(&Vec3::new(15.0, 0.0, 0.0));
        assert!(breach.breached && breach.gradient.x < 0.0 && breach.gradient.x.is_finite());
    }

    fn printed(avoidance_radius: f64) -> CollisionConnectivity<f64> {
        CollisionConnectivity::new(CollisionConnectivityParams {
            body_radius: 10.0,
            avoidance_radius,
            sensing_range: 100.0,
            attraction: true,
            form: PairPotentialForm::ExponentOfRatio,
        })
        .unwrap()
    }

    #[test]
    fn the_printed_form_is_a_wall_at_two_body_radii_and_a_bounded_pull() {
        let w = printed(30.0);
        assert_eq!(w.rest_distance(), 40.0);
        assert!(w.phi(30.0) < 0.0 && w.phi(60.0) > 0.0 && w.phi(40.0) == 0.0);
        // repulsion: negligible until the last metre, then unbounded (capped finite)
        assert!(w.phi(25.0) > -0.01 && w.phi(20.1) < -1e9 && w.phi(20.1).is_finite());
        // attraction below 1 everywhere, tending to 1 at mu, 0 beyond
        for d in [41.0, 62.0, 90.0, 99.9999] {
            assert!(w.phi(d) > 0.0 && w.phi(d) <= 1.0, "d {d}: {}", w.phi(d));
        }
        assert_eq!(w.phi(100.0), 0.0);
        let f32_form = CollisionConnectivity::new(CollisionConnectivityParams {
            body_radius: 10.0_f32,
            avoidance_radius: 30.0,
            sensing_range: 100.0,
            attraction: true,
            form: PairPotentialForm::ExponentOfRatio,
        })
        .unwrap();
        let breach = f32_form.gradient(&Vec3::new(19.0, 0.0, 0.0));
        assert!(breach.breached && breach.gradient.x < 0.0 && breach.gradient.x.is_finite());
    }

    #[test]
    fn the_printed_form_matches_finite_differences_of_the_integral() {
        let w = printed(30.0);
        for d in [21.0, 30.0, 45.0, 80.0] {
            let h = 1e-4;
            let fd = (w.value(d + h) - w.value(d - h)) / (2.0 * h);
            assert!((fd - w.phi(d)).abs() < 1e-6 * w.phi(d).abs().max(1e-9), "d {d}: {fd} vs {}", w.phi(d));
        }
    }

    #[test]
    fn without_attraction_distant_pairs_feel_nothing() {
        let w = CollisionConnectivity::new(CollisionConnectivityParams {
            body_radius: 10.0_f32,
            avoidance_radius: 20.0,
            sensing_range: 100.0,
            attraction: false,
            form: PairPotentialForm::RatioOfExponential,
        })
        .unwrap();
        assert_eq!(w.phi(60.0), 0.0);
        assert!(w.phi(25.0) < 0.0);
        assert!(w.gradient(&Vec3::new(f32::NAN, 0.0, 0.0)).breached);
    }

    #[test]
    fn inconsistent_radii_are_refused() {
        let base = CollisionConnectivityParams {
            body_radius: 10.0_f64,
            avoidance_radius: 20.0,
            sensing_range: 100.0,
            attraction: true,
            form: PairPotentialForm::RatioOfExponential,
        };
        let e = CollisionConnectivity::new(CollisionConnectivityParams { sensing_range: 25.0, ..base }).unwrap_err();
        assert_eq!(e.parameter(), "avoidance_radius");
        let e = CollisionConnectivity::new(CollisionConnectivityParams { avoidance_radius: 5.0, ..base }).unwrap_err();
        assert_eq!(e.parameter(), "body_radius");
    }
}
