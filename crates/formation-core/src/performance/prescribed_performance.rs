//! P2 eq. (IPPF): the improved prescribed performance function
//! `rho(t, e) = (rho_0 - rho_inf) / (1 + gamma_1 exp(-gamma_2 |e|^gamma_3)) exp(-alpha t) + rho_inf`,
//! whose error-adaptive factor widens the envelope while the error is large, and the
//! traditional fixed boundary `rho(t) = (rho_0 - rho_inf) exp(-alpha t) + rho_inf` of P2's baseline.

use crate::error::{ParamError, non_negative, positive};
use crate::math::cst;
use crate::real::Real;

/// Which performance function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum EnvelopeKind {
    /// P2's improved function with the error-adaptive factor
    #[default]
    Adaptive,
    /// the traditional exponential boundary (the PPC+SMC baseline of P2 Table 4)
    Fixed,
}

/// One row of P2 Table 2.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct EnvelopeParams<T: Real> {
    /// initial width `rho_0` [unit of the error]
    pub rho_0: T,
    /// final width `rho_inf` [unit of the error]
    pub rho_inf: T,
    /// decay rate `alpha` [1/s]
    pub alpha: T,
    /// `gamma_1` of the adaptive factor [-]
    pub gamma_1: T,
    /// `gamma_2` of the adaptive factor [1/unit^gamma_3]
    pub gamma_2: T,
    /// `gamma_3` of the adaptive factor [-]
    pub gamma_3: T,
    /// asymmetry `delta` in (0, 1]: the far side of the envelope is `delta rho` [-]
    pub delta: T,
}

impl<T: Real> EnvelopeParams<T> {
    /// Checks `0 < rho_inf <= rho_0`, `alpha, gamma_k >= 0`, `delta in (0, 1]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("rho_0", self.rho_0)?;
        positive("rho_inf", self.rho_inf)?;
        if self.rho_inf > self.rho_0 {
            return Err(ParamError::NotBelow { name: "rho_inf", other: "rho_0" });
        }
        non_negative("alpha", self.alpha)?;
        non_negative("gamma_1", self.gamma_1)?;
        non_negative("gamma_2", self.gamma_2)?;
        positive("gamma_3", self.gamma_3)?;
        if !(self.delta.is_finite() && self.delta > T::zero() && self.delta <= T::one()) {
            return Err(ParamError::OutOfRange { name: "delta", min: 0.0, max: 1.0 });
        }
        Ok(())
    }
}

/// The envelope now: its width and its rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopeValue<T: Real> {
    /// `rho(t, e)` [unit of the error]
    pub rho: T,
    /// `d rho / dt` along the error's motion [unit/s]
    pub rho_dot: T,
}

/// A validated performance function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Envelope<T: Real> {
    params: EnvelopeParams<T>,
    kind: EnvelopeKind,
}

impl<T: Real> Envelope<T> {
    /// Checks the parameters.
    pub fn new(params: EnvelopeParams<T>, kind: EnvelopeKind) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params, kind })
    }

    /// The parameters.
    pub fn params(&self) -> &EnvelopeParams<T> {
        &self.params
    }

    /// The adaptive factor `1 / (1 + gamma_1 exp(-gamma_2 |e|^gamma_3))` and its derivative in `|e|`
    /// (1 and 0 for the fixed boundary).
    fn factor(&self, e: T) -> (T, T) {
        let p = &self.params;
        if self.kind == EnvelopeKind::Fixed {
            return (T::one(), T::zero());
        }
        let a = e.abs();
        let pw = if a > T::zero() { a.powf(p.gamma_3) } else { T::zero() };
        let ex = (-p.gamma_2 * pw).exp();
        let den = T::one() + p.gamma_1 * ex;
        let f = T::one() / den;
        // d pw / d a = gamma_3 a^(gamma_3 - 1), finite for gamma_3 >= 1 and a > 0
        let dpw = if a > T::zero() { p.gamma_3 * pw / a } else { T::zero() };
        let df = p.gamma_1 * p.gamma_2 * ex * dpw / (den * den);
        (f, if df.is_finite() { df } else { T::zero() })
    }

    /// `rho(t, e)` and its rate for the error `e` moving at `e_dot`.
    pub fn at(&self, t: T, e: T, e_dot: T) -> EnvelopeValue<T> {
        let p = &self.params;
        let decay = (-p.alpha * t).exp();
        let span = p.rho_0 - p.rho_inf;
        let (f, df) = self.factor(e);
        let rho = span * f * decay + p.rho_inf;
        let sign = if e >= T::zero() { T::one() } else { -T::one() };
        let rho_dot = -p.alpha * span * f * decay + span * decay * df * sign * e_dot;
        EnvelopeValue { rho, rho_dot }
    }

    /// Widest the envelope can be at `t` (the adaptive factor tends to 1 for large errors).
    pub fn widest(&self, t: T) -> T {
        let p = &self.params;
        (p.rho_0 - p.rho_inf) * (-p.alpha * t).exp() + p.rho_inf
    }

    /// The latest time `t' <= t` at which the envelope holds `e` within `fraction` of its edge
    /// (`|e| <= fraction w rho(t', e)`, `w` = 1 on the wide side `wide_side`, `delta` on the other):
    /// `t` itself when it already does; `t' = ln(span f / (r - rho_inf)) / alpha` with
    /// `r = |e| / (fraction w)` otherwise, and 0 when even `rho(0, e)` is too narrow. Closed form.
    pub fn latest_time_containing(&self, t: T, e: T, wide_side: bool, fraction: T) -> T {
        let p = &self.params;
        let on_wide = (e >= T::zero()) == wide_side;
        let w = if on_wide { T::one() } else { p.delta } * fraction;
        let needed = e.abs() / w;
        if !(needed.is_finite() && t.is_finite()) || needed <= self.at(t, e, T::zero()).rho {
            return t;
        }
        let excess = needed - p.rho_inf;
        let reach = (p.rho_0 - p.rho_inf) * self.factor(e).0;
        if p.alpha <= T::zero() || excess >= reach {
            return T::zero().min(t);
        }
        let latest = (reach / excess).ln() / p.alpha;
        if latest.is_finite() { latest.max(T::zero()).min(t) } else { t }
    }

    /// The asymmetry `delta`.
    pub fn delta(&self) -> T {
        self.params.delta
    }

    /// True when `e` lies strictly inside the envelope at `t` on the side chosen by `positive_side`
    /// (`-delta rho < e < rho` when the initial error was positive, `-rho < e < delta rho` otherwise).
    pub fn contains(&self, t: T, e: T, positive_side: bool) -> bool {
        let rho = self.at(t, e, T::zero()).rho;
        let d = self.params.delta;
        if positive_side { e < rho && e > -d * rho } else { e > -rho && e < d * rho }
    }
}

/// P2 Table 2, row `x, y`.
pub fn table2_xy<T: Real>() -> EnvelopeParams<T> {
    EnvelopeParams {
        rho_0: cst(0.5),
        rho_inf: cst(0.3),
        alpha: cst(0.5),
        gamma_1: cst(5.0),
        gamma_2: cst(2.0),
        gamma_3: cst(2.0),
        delta: cst(0.8),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_latest_time_containing_an_error_puts_it_on_the_fraction_of_the_edge() {
        let env = Envelope::new(table2_xy::<f64>(), EnvelopeKind::Adaptive).expect("valid");
        let d = env.delta();
        // inside at t = 10 s: t itself
        assert_eq!(env.latest_time_containing(10.0, 0.1, true, 0.9), 10.0);
        for (e, wide) in [(0.29, true), (-0.23, true), (0.23, false), (-0.29, false)] {
            let t = env.latest_time_containing(10.0, e, wide, 0.9);
            assert!(t > 0.0 && t < 10.0, "{e}: {t}");
            let w = if (e >= 0.0) == wide { 1.0 } else { d };
            let edge = 0.9 * w * env.at(t, e, 0.0).rho;
            assert!((e.abs() - edge).abs() < 1e-9, "{e}: |e| {} against {edge}", e.abs());
        }
        // wider than the envelope ever is: the start
        assert_eq!(env.latest_time_containing(10.0, 5.0, true, 0.9), 0.0);
        assert_eq!(env.latest_time_containing(10.0, f64::NAN, true, 0.9), 10.0);
    }

    #[test]
    fn the_adaptive_envelope_widens_with_the_error_and_stays_between_its_limits() {
        let env = Envelope::new(table2_xy::<f64>(), EnvelopeKind::Adaptive).expect("valid");
        let small = env.at(0.0, 0.0, 0.0).rho;
        let large = env.at(0.0, 2.0, 0.0).rho;
        assert!((small - (0.2 / 6.0 + 0.3)).abs() < 1e-12, "{small}");
        assert!(large > small && large < 0.5 + 1e-12);
        for k in 0..200 {
            let t = k as f64 * 0.1;
            let r = env.at(t, (t * 0.7).sin(), 0.0).rho;
            assert!((0.3..=0.5).contains(&r));
        }
        assert!((env.at(100.0, 1.0, 0.0).rho - 0.3).abs() < 1e-9);
    }

    #[test]
    fn the_rate_matches_a_finite_difference_along_a_moving_error() {
        let env = Envelope::new(table2_xy::<f64>(), EnvelopeKind::Adaptive).expect("valid");
        let e = |t: f64| 0.4 * (1.3 * t).sin() + 0.05;
        let e_dot = |t: f64| 0.52 * (1.3 * t).cos();
        let h = 1e-6;
        for t in [0.1, 0.7, 2.0, 3.3] {
            let fd = (env.at(t + h, e(t + h), 0.0).rho - env.at(t - h, e(t - h), 0.0).rho) / (2.0 * h);
            let an = env.at(t, e(t), e_dot(t)).rho_dot;
            assert!((fd - an).abs() < 1e-6, "t {t}: {fd} vs {an}");
        }
    }

    #[test]
    fn the_fixed_boundary_ignores_the_error() {
        let env = Envelope::new(table2_xy::<f32>(), EnvelopeKind::Fixed).expect("valid");
        assert_eq!(env.at(0.0, 0.0, 0.0).rho, env.at(0.0, 3.0, 1.0).rho);
        assert!((env.at(0.0, 0.0, 0.0).rho - 0.5).abs() < 1e-6);
    }

    #[test]
    fn bad_rows_are_refused_by_name() {
        let p = table2_xy::<f64>();
        let e = EnvelopeParams { rho_inf: 0.6, ..p }.validate().unwrap_err();
        assert_eq!(e.parameter(), "rho_inf");
        assert_eq!(EnvelopeParams { delta: 0.0, ..p }.validate().unwrap_err().parameter(), "delta");
        assert_eq!(EnvelopeParams { delta: 1.2, ..p }.validate().unwrap_err().parameter(), "delta");
        assert!(EnvelopeParams { delta: 1.0, ..p }.validate().is_ok());
    }
}
