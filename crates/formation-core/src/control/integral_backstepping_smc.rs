//! P2, sections 2.3.1-2.3.5: the integral backstepping sliding-mode law of one channel
//! `y'' = f + g u + d`, on the prescribed-performance transformed error.
//!
//! With `e = r - y`, `xi = T^-1(e / rho)`, `xi_0 = int xi`:
//! `beta = r' - (rho'/rho) e + (K0 xi_0 + K1 xi) / E` (virtual control, reconstructed so that
//! `V_1 = K0 xi_0^2/2 + K1 xi^2/2` decreases; P2's printed sign of the `rho'` term does not close the proof),
//! `e_2 = beta - y'`, `s = K2 xi + e_2`, `s' = s - h` (auxiliary system),
//! `u = (K2 xi' + beta' - f - d_hat + K_h h + K3 s' + K4 sw(s')) / g` with `sw = tanh(. / mu)`,
//! which gives `s'' = -K3 s' - K4 sw(s') - (d - d_hat)`. `beta'` is a filtered backward difference.
//! Without an envelope the channel is a plain (integral) backstepping SMC on `xi = e`.

use crate::error::{ParamError, non_negative, positive};
use crate::math::cst;
use crate::performance::{Envelope, ErrorSide, transform_error};
use crate::real::Real;
use crate::saturation::BoundaryLayer;

/// P2 Table 3: `[K0, K1, K2, K3, K4]` of one subsystem.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct IbsmcGains<T: Real> {
    /// `[K0, K1, K2, K3, K4]`
    pub k: [T; 5],
}

impl<T: Real> IbsmcGains<T> {
    /// `K0 >= 0` (integral), `K1..K4 > 0` except `K4 >= 0`.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("k0", self.k[0])?;
        positive("k1", self.k[1])?;
        positive("k2", self.k[2])?;
        positive("k3", self.k[3])?;
        non_negative("k4", self.k[4])?;
        Ok(())
    }
}

/// What the channel knows of its model and disturbance this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelInput<T: Real> {
    /// time [s]
    pub time: T,
    /// reference `r` and its rate
    pub reference: (T, T),
    /// output `y` and its rate
    pub output: (T, T),
    /// drift `f` [unit/s^2]
    pub drift: T,
    /// input gain `g` [unit/s^2 per input unit]
    pub gain: T,
    /// disturbance estimate `d_hat` [unit/s^2]
    pub disturbance: T,
    /// auxiliary state `h` [unit/s]
    pub aux: T,
    /// `K_h` of the auxiliary system (0 without it) [1/s]
    pub aux_gain: T,
}

/// One channel's command with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelOutput<T: Real> {
    /// the input `u`
    pub u: T,
    /// tracking error `e = r - y`
    pub error: T,
    /// upper edge of the envelope (`+inf` without one)
    pub upper: T,
    /// lower edge of the envelope (`-inf` without one)
    pub lower: T,
    /// transformed error `xi`
    pub xi: T,
    /// sliding variable `s' = s - h`
    pub sliding: T,
    /// the error reached the envelope's edge (held just inside for the law)
    pub breached: bool,
}

/// The IBSMC(+IPPC) of one channel.
#[derive(Clone, Copy, Debug)]
pub struct IbsmcChannel<T: Real> {
    gains: IbsmcGains<T>,
    envelope: Option<Envelope<T>>,
    switching: BoundaryLayer<T>,
    integral: bool,
    filter: T,
    side: Option<ErrorSide>,
    xi_0: T,
    /// `xi dt` of the last step (taken back by `hold`)
    integral_step: T,
    /// time the envelope's clock was held [s] (`hold`, `wait_for_the_error`)
    held_time: T,
    /// the envelope's clock waits for the error (`wait_for_the_error`)
    waiting: bool,
    beta_prev: Option<T>,
    beta_dot: T,
}

impl<T: Real> IbsmcChannel<T> {
    /// A channel with `gains`, an optional envelope, the switching function, the integral
    /// action on or off, and the time constant `filter` [s] of the `beta'` difference.
    pub fn new(
        gains: IbsmcGains<T>,
        envelope: Option<Envelope<T>>,
        switching: BoundaryLayer<T>,
        integral: bool,
        filter: T,
    ) -> Result<Self, ParamError> {
        gains.validate()?;
        switching.validate()?;
        non_negative("derivative_filter", filter)?;
        Ok(Self {
            gains,
            envelope,
            switching,
            integral,
            filter,
            side: None,
            xi_0: T::zero(),
            integral_step: T::zero(),
            held_time: T::zero(),
            waiting: false,
            beta_prev: None,
            beta_dot: T::zero(),
        })
    }

    /// One control period of `dt`.
    pub fn step(&mut self, input: &ChannelInput<T>, dt: T) -> ChannelOutput<T> {
        let [k0, k1, k2, k3, k4] = self.gains.k;
        let (r, r_dot) = input.reference;
        let (y, y_dot) = input.output;
        let e = r - y;
        let e_dot = r_dot - y_dot;
        let side = *self.side.get_or_insert(ErrorSide::of(e));
        let (xi, e_term, xi_dot, rho, rho_dot, upper, lower, breached) = match &self.envelope {
            Some(env) => {
                let mut clock = input.time - self.held_time;
                if self.waiting {
                    let latest =
                        env.latest_time_containing(clock, e, side == ErrorSide::Positive, cst(WAITING_FRACTION));
                    // a non-finite clock or error leaves the held time as it was
                    if latest.is_finite() && clock.is_finite() {
                        self.held_time += clock - latest;
                        clock = latest;
                    }
                }
                let v = env.at(clock, e, e_dot);
                let d = env.delta();
                let t = transform_error(e, e_dot, v.rho, v.rho_dot, d, side);
                let (up, lo) = match side {
                    ErrorSide::Positive => (v.rho, -d * v.rho),
                    ErrorSide::Negative => (d * v.rho, -v.rho),
                };
                (t.xi, t.e_term, t.xi_dot, v.rho, v.rho_dot, up, lo, t.breached)
            }
            None => (
                e,
                T::one(),
                e_dot,
                T::one(),
                T::zero(),
                T::max_value().unwrap_or(T::one()),
                T::min_value().unwrap_or(-T::one()),
                false,
            ),
        };
        if self.integral {
            self.integral_step = xi * dt;
            self.xi_0 += self.integral_step;
        }
        let rho_term = if self.envelope.is_some() { rho_dot / rho * e } else { T::zero() };
        let beta = r_dot - rho_term + (k0 * self.xi_0 + k1 * xi) / e_term;
        let raw = match self.beta_prev {
            Some(b) if dt > T::zero() => (beta - b) / dt,
            _ => T::zero(),
        };
        self.beta_prev = Some(beta);
        let a = if self.filter > T::zero() { dt / (self.filter + dt) } else { T::one() };
        self.beta_dot += (raw - self.beta_dot) * a;
        let e2 = beta - y_dot;
        let s = k2 * xi + e2 - input.aux;
        let num = k2 * xi_dot + self.beta_dot - input.drift - input.disturbance
            + input.aux_gain * input.aux
            + k3 * s
            + k4 * self.switching.apply(s);
        let gain = if input.gain.abs() > T::default_epsilon() { input.gain } else { T::default_epsilon() };
        let mut u = num / gain;
        if !u.is_finite() {
            u = T::zero();
        }
        ChannelOutput { u, error: e, upper, lower, xi, sliding: s, breached }
    }

    /// The integral `xi_0` of the transformed error.
    pub fn integral(&self) -> T {
        self.xi_0
    }

    /// From now on the envelope's clock waits for the error: at each step it goes back (at most
    /// to 0) as far as needed to hold the error within `WAITING_FRACTION` of the envelope's edge,
    /// so a drone a safety filter displaced meets a wider envelope instead of its edge
    /// (docs/safety.md, "P2's slung load"). Not in P2; off until called.
    pub fn wait_for_the_error(&mut self) {
        self.waiting = true;
    }

    /// A safety filter held the last step's command back from the reference (docs/safety.md,
    /// "P2's slung load"): that step of `dt` is not counted on the envelope's clock, so `rho`
    /// does not shrink while the filter keeps the error up, and the integral gives back the step
    /// it took (conditional integration). P2 has no such hold: its envelope assumes the law's
    /// command is applied, and when the error reaches the edge the transformed error's gain
    /// `E` grows as `1 / margin` (about 10^4 here).
    pub fn hold(&mut self, dt: T) {
        if dt.is_finite() && dt > T::zero() {
            self.held_time += dt;
        }
        self.xi_0 -= self.integral_step;
        self.integral_step = T::zero();
    }
}

/// The share of the envelope's edge a waiting channel keeps its error within (`wait_for_the_error`).
pub const WAITING_FRACTION: f64 = 0.9;

/// The default time constant of the `beta'` filter [s].
pub fn default_filter<T: Real>() -> T {
    cst(0.02)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::performance::{EnvelopeKind, EnvelopeParams};

    fn envelope() -> Envelope<f64> {
        let p = EnvelopeParams {
            rho_0: 0.5,
            rho_inf: 0.3,
            alpha: 0.5,
            gamma_1: 5.0,
            gamma_2: 2.0,
            gamma_3: 2.0,
            delta: 0.8,
        };
        Envelope::new(p, EnvelopeKind::Adaptive).expect("valid")
    }

    /// A double integrator with a step and a sinusoidal disturbance the law does not know,
    /// tracking a moving reference from an initial error of 0.25.
    fn run(channel: &mut IbsmcChannel<f64>, known: bool) -> (f64, bool) {
        let (dt, sub) = (0.005, 10);
        let (mut y, mut v) = (0.0_f64, 0.0_f64);
        let dist = |t: f64| if t > 5.0 { 1.5 } else { 0.0 } + 0.5 * (0.7 * t).sin();
        let mut worst_late = 0.0_f64;
        let mut inside = true;
        for k in 0..8000 {
            let t = k as f64 * dt;
            let (r, r_dot) = (0.25 + 0.5 * (0.3 * t).sin(), 0.15 * (0.3 * t).cos());
            let input = ChannelInput {
                time: t,
                reference: (r, r_dot),
                output: (y, v),
                drift: 0.0,
                gain: 0.5,
                disturbance: if known { dist(t) } else { 0.0 },
                aux: 0.0,
                aux_gain: 0.0,
            };
            let out = channel.step(&input, dt);
            inside &= out.error < out.upper && out.error > out.lower && !out.breached;
            for j in 0..sub {
                let tj = t + j as f64 * dt / sub as f64;
                let a = 0.5 * out.u + dist(tj);
                v += a * dt / sub as f64;
                y += v * dt / sub as f64;
            }
            if t > 30.0 {
                worst_late = worst_late.max(out.error.abs());
            }
        }
        (worst_late, inside)
    }

    #[test]
    fn the_error_never_leaves_the_envelope_under_an_unknown_disturbance() {
        let gains = IbsmcGains { k: [0.2, 0.1, 0.1, 1.0, 2.0] };
        let mut c =
            IbsmcChannel::new(gains, Some(envelope()), BoundaryLayer::Tanh { width: 0.05 }, true, 0.02).expect("valid");
        let (late, inside) = run(&mut c, false);
        assert!(inside, "the error left its envelope");
        assert!(late < 0.3, "{late}");
    }

    #[test]
    fn with_the_disturbance_compensated_the_error_converges() {
        let gains = IbsmcGains { k: [0.2, 0.1, 0.1, 1.0, 2.0] };
        let mut c =
            IbsmcChannel::new(gains, Some(envelope()), BoundaryLayer::Tanh { width: 0.05 }, true, 0.02).expect("valid");
        let (late, inside) = run(&mut c, true);
        assert!(inside && late < 0.02, "{late}");
    }

    #[test]
    fn a_held_channel_keeps_its_envelope_and_gives_its_integral_back() {
        let gains = IbsmcGains { k: [0.2, 0.1, 0.1, 1.0, 2.0] };
        let new = || {
            IbsmcChannel::new(gains, Some(envelope()), BoundaryLayer::Tanh { width: 0.05 }, true, 0.02).expect("valid")
        };
        let (mut held, mut free) = (new(), new());
        let dt = 0.01;
        // the error stays at 0.2 (a filter keeps the drone where it is) for 3 s
        let input = |k: usize| ChannelInput {
            time: k as f64 * dt,
            reference: (0.2, 0.0),
            output: (0.0, 0.0),
            drift: 0.0,
            gain: 1.0,
            disturbance: 0.0,
            aux: 0.0,
            aux_gain: 0.0,
        };
        let first = held.step(&input(0), dt);
        held.hold(dt);
        free.step(&input(0), dt);
        let (mut h, mut f) = (first, first);
        for k in 1..300 {
            h = held.step(&input(k), dt);
            held.hold(dt);
            f = free.step(&input(k), dt);
        }
        // the held clock stays at 0: the same envelope as at the start; the free one has shrunk
        assert!((h.upper - first.upper).abs() < 1e-12, "{} against {}", h.upper, first.upper);
        assert!(f.upper < first.upper - 0.02, "{} against {}", f.upper, first.upper);
        // every step's integral was given back; the free channel integrated 3 s of its error
        assert_eq!(held.integral(), 0.0);
        assert!(free.integral() > 1.0, "{}", free.integral());
        // a hold with a bad period leaves the clock alone
        held.hold(f64::NAN);
        assert_eq!(held.step(&input(300), dt).upper, h.upper);
    }

    #[test]
    fn bad_gains_are_refused() {
        let c =
            IbsmcChannel::<f32>::new(IbsmcGains { k: [0.2, 0.0, 0.1, 1.0, 2.0] }, None, BoundaryLayer::Sign, true, 0.0);
        assert_eq!(c.unwrap_err().parameter(), "k1");
    }
}
