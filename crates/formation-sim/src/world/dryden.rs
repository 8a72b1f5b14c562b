//! Dryden continuous turbulence after MIL-F-8785C (3.7, atmospheric disturbances): intensities and scale
//! lengths from the altitude, shaping filters, and their exact discretisation.
//!
//! Model, for each component with standard deviation `sigma`, scale length `L`, airspeed `V`
//! (Taylor's frozen-field hypothesis: a spatial lag `xi` is the time lag `xi / V`):
//! - `H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u/V) s)`,
//!   autocorrelation `R_u(tau) = sigma_u^2 exp(-V |tau| / L_u)`;
//! - `H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v/V) s) / (1 + (L_v/V) s)^2`,
//!   autocorrelation `R_v(tau) = sigma_v^2 (1 - V|tau| / (2 L_v)) exp(-V |tau| / L_v)`;
//! - `H_w(s)`: the form of `H_v` with `sigma_w`, `L_w`.
//!
//! The spec drives these with white noise of unit power spectral density, one-sided in
//! `omega` [rad/s] (so `integral_0^inf |H|^2 d omega = sigma^2`). We realise each filter as
//! a linear SDE and sample it *exactly* at the period `T` (the transition matrix and the
//! integrated noise covariance of the continuous system, not Euler or Tustin), and start it
//! from its stationary distribution: the held samples have variance `sigma^2` and the
//! continuous autocorrelation at every multiple of `T`, whatever `T`.
//!
//! Axes (our simplification, honest about it): the standard gives `u, v, w` along the
//! body/wind axes; here they are generated directly in the inertial frame, `u -> x`,
//! `v -> y`, `w -> z` (up). Each agent has its own independent stream (per-agent independent
//! turbulence, not a spatially correlated field).

use core::f64::consts::SQRT_2;

use nalgebra::Vector3;

use crate::ConfigError;
use crate::rng::Rng;
pub use crate::scenario::dryden_config::{DrydenConfig, TurbulenceIntensity};

/// One foot [m].
pub const FOOT: f64 = 0.3048;
/// One knot [m/s].
pub const KNOT: f64 = 1852.0 / 3600.0;
/// Random streams of turbulence are `TURBULENCE_STREAM_BASE + agent` of the run's seed
/// (other users of [`Rng`] pick other bases, so no stream is shared).
pub const TURBULENCE_STREAM_BASE: u64 = 0x5455_5242 << 32; // "TURB"

impl TurbulenceIntensity {
    /// MIL-F-8785C low-altitude model: wind speed at 20 ft, `W20` [m/s].
    pub fn wind_speed_at_20ft(self) -> f64 {
        KNOT * match self {
            Self::Light => 15.0,
            Self::Moderate => 30.0,
            Self::Severe => 45.0,
        }
    }

    /// MIL-F-8785C fig. 7: probability of exceeding the intensity, the curve used above 2000 ft.
    pub fn exceedance_probability(self) -> f64 {
        match self {
            Self::Light => 1e-2,
            Self::Moderate => 1e-3,
            Self::Severe => 1e-5,
        }
    }

    /// The fig. 7 curve of this intensity, `sigma` [ft/s] at [`TABLE_ALTITUDE_FT`].
    fn table_sigma_ftps(self) -> &'static [f64; 12] {
        match self {
            Self::Light => &SIGMA_LIGHT_FTPS,
            Self::Moderate => &SIGMA_MODERATE_FTPS,
            Self::Severe => &SIGMA_SEVERE_FTPS,
        }
    }
}

/// Altitudes [ft] of the MIL-F-8785C fig. 7 curves, as digitised in Yeager, NASA CR-1998-206937
/// (the table JSBSim and MATLAB's Dryden block use).
const TABLE_ALTITUDE_FT: [f64; 12] =
    [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0];
/// Fig. 7, probability of exceedance 10^-2 (light): `sigma` [ft/s].
const SIGMA_LIGHT_FTPS: [f64; 12] = [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0];
/// Fig. 7, probability of exceedance 10^-3 (moderate): `sigma` [ft/s].
const SIGMA_MODERATE_FTPS: [f64; 12] = [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0];
/// Fig. 7, probability of exceedance 10^-5 (severe): `sigma` [ft/s].
const SIGMA_SEVERE_FTPS: [f64; 12] = [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1];

/// Upper end of the low-altitude model [ft].
const LOW_ALTITUDE_TOP_FT: f64 = 1000.0;
/// Lower end of the medium/high-altitude model [ft].
const HIGH_ALTITUDE_BOTTOM_FT: f64 = 2000.0;
/// Scale length of all components above 2000 ft [ft].
const HIGH_ALTITUDE_SCALE_FT: f64 = 1750.0;
/// Floor on the altitude in the low-altitude formulas [ft] (they degenerate at `h = 0`).
const LOW_ALTITUDE_FLOOR_FT: f64 = 10.0;

/// Standard deviations and scale lengths of the three turbulence components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenParameters {
    /// `[sigma_u, sigma_v, sigma_w]` [m/s]
    pub sigma: [f64; 3],
    /// `[L_u, L_v, L_w]` [m]
    pub scale_length: [f64; 3],
}

impl DrydenParameters {
    /// MIL-F-8785C intensities and scale lengths at height `altitude` [m] above ground:
    /// - `h < 1000 ft`: `L_w = h`, `L_u = L_v = h / (0.177 + 0.000823 h)^1.2` (h in ft, floored
    ///   at 10 ft); `sigma_w = 0.1 W20`, `sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4`;
    /// - `h > 2000 ft`: `L_u = L_v = L_w = 1750 ft`, `sigma_u = sigma_v = sigma_w` from the
    ///   fig. 7 exceedance curve, interpolated linearly in altitude (held beyond 500 / 80000 ft);
    /// - in between: each `sigma` and `L` linear in `h` from its 1000 ft to its 2000 ft value.
    pub fn mil_f_8785c(intensity: TurbulenceIntensity, altitude: f64) -> Self {
        let h = altitude / FOOT;
        let (sigma_ftps, scale_ft) = if h <= LOW_ALTITUDE_TOP_FT {
            low_altitude_ft(intensity, h)
        } else if h >= HIGH_ALTITUDE_BOTTOM_FT {
            high_altitude_ft(intensity, h)
        } else {
            let (s0, l0) = low_altitude_ft(intensity, LOW_ALTITUDE_TOP_FT);
            let (s1, l1) = high_altitude_ft(intensity, HIGH_ALTITUDE_BOTTOM_FT);
            let f = (h - LOW_ALTITUDE_TOP_FT) / (HIGH_ALTITUDE_BOTTOM_FT - LOW_ALTITUDE_TOP_FT);
            let lerp = |a: [f64; 3], b: [f64; 3]| [0, 1, 2].map(|k| a[k] + f * (b[k] - a[k]));
            (lerp(s0, s1), lerp(l0, l1))
        };
        Self { sigma: sigma_ftps.map(|s| s * FOOT), scale_length: scale_ft.map(|l| l * FOOT) }
    }

    /// The parameters a (validated) config asks for: its `sigma`, or those of its `intensity`.
    pub fn from_config(config: &DrydenConfig) -> Self {
        // the scale lengths do not depend on the intensity
        let standard = Self::mil_f_8785c(config.intensity.unwrap_or(TurbulenceIntensity::Light), config.altitude);
        match config.sigma {
            Some(sigma) => Self { sigma, ..standard },
            None => standard,
        }
    }
}

/// Low-altitude `([sigma_u, sigma_v, sigma_w]` [ft/s], `[L_u, L_v, L_w]` [ft]) at `h` [ft].
fn low_altitude_ft(intensity: TurbulenceIntensity, h: f64) -> ([f64; 3], [f64; 3]) {
    let h = h.max(LOW_ALTITUDE_FLOOR_FT);
    let d = 0.177 + 0.000823 * h;
    let l_uv = h / d.powf(1.2);
    let sigma_w = 0.1 * intensity.wind_speed_at_20ft() / FOOT;
    let sigma_uv = sigma_w / d.powf(0.4);
    ([sigma_uv, sigma_uv, sigma_w], [l_uv, l_uv, h])
}

/// Medium/high-altitude `(sigma` [ft/s], `L` [ft]) at `h` [ft]: isotropic.
fn high_altitude_ft(intensity: TurbulenceIntensity, h: f64) -> ([f64; 3], [f64; 3]) {
    let sigma = interpolate(&TABLE_ALTITUDE_FT, intensity.table_sigma_ftps(), h);
    ([sigma; 3], [HIGH_ALTITUDE_SCALE_FT; 3])
}

/// Piecewise-linear interpolation in a table, held constant beyond its ends.
fn interpolate(xs: &[f64; 12], ys: &[f64; 12], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    for i in 1..xs.len() {
        if x <= xs[i] {
            let f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            return ys[i - 1] + f * (ys[i] - ys[i - 1]);
        }
    }
    ys[ys.len() - 1]
}

/// Past this `p T` a filter forgets its state within one sample (`e^-1000` is 0 in f64).
const FULL_DECORRELATION: f64 = 1000.0;

/// The `u` filter, `z' = a z + b n`, output `sigma_u z` (`z` has unit variance).
#[derive(Debug, Clone, Copy, PartialEq)]
struct FirstOrder {
    /// `a = exp(-p T)`, `p = V / L`
    decay: f64,
    /// `b = sqrt(1 - a^2)`
    noise: f64,
}

impl FirstOrder {
    /// Exact sampling at `y = p T` of `dz = -p z dt + sqrt(2p) dW`.
    fn new(y: f64) -> Self {
        let y = y.min(FULL_DECORRELATION);
        Self { decay: (-y).exp(), noise: (-(-2.0 * y).exp_m1()).sqrt() }
    }
}

/// The `v` (or `w`) filter in scaled Jordan form: `z1 = sqrt(p) x1`, `z2 = p^1.5 x2` with
/// `dx1 = -p x1 dt + dW`, `dx2 = (x1 - p x2) dt`; output `sigma (sqrt(3) z1 + (1 - sqrt(3)) z2)`,
/// which is `H_v` (stationary covariance of `z`: `[[1/2, 1/4], [1/4, 1/4]]`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct SecondOrder {
    /// `exp(-p T)`: diagonal of the transition matrix
    decay: f64,
    /// `p T exp(-p T)`: its `z1 -> z2` entry
    coupling: f64,
    /// Cholesky factor `[l11, l21, l22]` of the noise covariance accumulated over one period
    noise: [f64; 3],
}

impl SecondOrder {
    /// Exact sampling at `y = p T`; the noise covariance is `integral_0^y r^k e^(-2r) dr`
    /// for `k = 0, 1, 2` (entries 11, 12, 22).
    fn new(y: f64) -> Self {
        let y = y.min(FULL_DECORRELATION);
        let decay = (-y).exp();
        let [q11, q12, q22] = [0, 1, 2].map(|k| moment_of_decay(k, y));
        let noise = cholesky2(q11, q12, q22);
        Self { decay, coupling: y * decay, noise }
    }
}

/// `integral_0^y r^k e^(-2r) dr` for `k` in 0..=2, accurate for every `y >= 0`.
fn moment_of_decay(k: u32, y: f64) -> f64 {
    if y < 0.5 {
        // series of e^(-2r): sum_n (-2)^n y^(n+k+1) / (n! (n+k+1)); 25 terms reach 1e-20
        let mut term = y.powi(k as i32 + 1); // (-2y)^n y^(k+1) / n!
        let mut sum = 0.0;
        for n in 0..25 {
            sum += term / f64::from(n + k + 1);
            term *= -2.0 * y / f64::from(n + 1);
        }
        sum
    } else {
        let e = (-2.0 * y).exp();
        match k {
            0 => -(-2.0 * y).exp_m1() / 2.0,
            1 => (1.0 - e * (1.0 + 2.0 * y)) / 4.0,
            _ => (1.0 - e * (1.0 + 2.0 * y + 2.0 * y * y)) / 4.0,
        }
    }
}

/// Lower Cholesky factor `[l11, l21, l22]` of `[[a, b], [b, c]]` (zero where degenerate).
fn cholesky2(a: f64, b: f64, c: f64) -> [f64; 3] {
    if a.is_nan() || a <= 0.0 {
        return [0.0; 3];
    }
    let l11 = a.sqrt();
    let l21 = b / l11;
    [l11, l21, (c - l21 * l21).max(0.0).sqrt()]
}

/// The three shaping filters, sampled exactly at one period (shared by every agent).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenFilter {
    /// `[sigma_u, sigma_v, sigma_w]` [m/s]
    sigma: [f64; 3],
    /// the `u` filter
    u: FirstOrder,
    /// the `v` and `w` filters
    vw: [SecondOrder; 2],
}

impl DrydenFilter {
    /// The filters for `parameters` at `airspeed` [m/s], sampled every `sample_period` [s]
    /// (both positive: see [`DrydenConfig::validate`]).
    pub fn new(parameters: &DrydenParameters, airspeed: f64, sample_period: f64) -> Self {
        let y = |k: usize| airspeed * sample_period / parameters.scale_length[k];
        Self { sigma: parameters.sigma, u: FirstOrder::new(y(0)), vw: [SecondOrder::new(y(1)), SecondOrder::new(y(2))] }
    }
}

/// Stationary-covariance Cholesky factor of the scaled second-order state:
/// `[[1/2, 1/4], [1/4, 1/4]] = L L^T`.
const STATIONARY_SECOND_ORDER: [f64; 3] = [1.0 / SQRT_2, SQRT_2 / 4.0, 1.0 / (2.0 * SQRT_2)];

/// One agent's turbulence: its random stream, filter state and current (held) velocity.
#[derive(Debug, Clone)]
pub struct DrydenStream {
    /// the stream's own generator
    rng: Rng,
    /// scaled filter states `[u, v1, v2, w1, w2]` (dimensionless)
    z: [f64; 5],
    /// turbulence velocity `[u, v, w]` -> `[x, y, z]` [m/s] of the current sample
    velocity: [f64; 3],
}

impl DrydenStream {
    /// A stream started from the filters' stationary distribution, so there is no transient.
    pub fn new(filter: &DrydenFilter, mut rng: Rng) -> Self {
        let [l11, l21, l22] = STATIONARY_SECOND_ORDER;
        let mut z = [0.0; 5];
        z[0] = rng.normal();
        for c in [1, 3] {
            let (n1, n2) = (rng.normal(), rng.normal());
            z[c] = l11 * n1;
            z[c + 1] = l21 * n1 + l22 * n2;
        }
        let mut stream = Self { rng, z, velocity: [0.0; 3] };
        stream.update_velocity(filter);
        stream
    }

    /// Advances by one sample period (5 normal draws).
    pub fn step(&mut self, filter: &DrydenFilter) {
        let u = &filter.u;
        self.z[0] = u.decay * self.z[0] + u.noise * self.rng.normal();
        for (c, f) in [(1, &filter.vw[0]), (3, &filter.vw[1])] {
            let (n1, n2) = (self.rng.normal(), self.rng.normal());
            let [l11, l21, l22] = f.noise;
            let z1 = self.z[c];
            self.z[c] = f.decay * z1 + l11 * n1;
            self.z[c + 1] = f.coupling * z1 + f.decay * self.z[c + 1] + l21 * n1 + l22 * n2;
        }
        self.update_velocity(filter);
    }

    /// The current turbulence velocity [m/s] in the inertial frame (`u -> x, v -> y, w -> z`).
    pub fn velocity(&self) -> Vector3<f64> {
        Vector3::from(self.velocity)
    }

    /// Recomputes the held velocity from the filter states.
    fn update_velocity(&mut self, filter: &DrydenFilter) {
        const SQRT_3: f64 = 1.732_050_807_568_877_2;
        let s = filter.sigma;
        self.velocity = [
            s[0] * self.z[0],
            s[1] * (SQRT_3 * self.z[1] + (1.0 - SQRT_3) * self.z[2]),
            s[2] * (SQRT_3 * self.z[3] + (1.0 - SQRT_3) * self.z[4]),
        ];
    }
}

/// Per-agent independent Dryden turbulence: one [`DrydenStream`] per agent, stream
/// `TURBULENCE_STREAM_BASE + agent` of the seed, sampled every `sample_period` and held.
#[derive(Debug, Clone)]
pub struct DrydenTurbulence {
    /// intensities and scale lengths in use
    parameters: DrydenParameters,
    /// the discretised filters
    filter: DrydenFilter,
    /// sample period [s]
    sample_period: f64,
    /// index `k` of the current sample, held on `[k T, (k + 1) T)`
    sample: u64,
    /// one stream per agent, contiguous
    streams: Vec<DrydenStream>,
}

impl DrydenTurbulence {
    /// Validates `config` and starts one stationary stream per agent.
    pub fn new(config: &DrydenConfig, n_agents: usize, seed: u64) -> Result<Self, ConfigError> {
        config.validate()?;
        let parameters = DrydenParameters::from_config(config);
        let filter = DrydenFilter::new(&parameters, config.airspeed, config.sample_period);
        let streams = (0..n_agents)
            .map(|a| DrydenStream::new(&filter, Rng::new(seed, TURBULENCE_STREAM_BASE + a as u64)))
            .collect();
        Ok(Self { parameters, filter, sample_period: config.sample_period, sample: 0, streams })
    }

    /// Steps every stream to sample `floor(t / T)` (to within a relative 1e-9, so `t = k T`
    /// computed by accumulation lands on `k`); earlier or NaN `t` is a no-op. The work is
    /// `n_agents` times the number of periods crossed, whatever the calls' spacing.
    pub fn advance_to(&mut self, t: f64) {
        let target = (t / self.sample_period * (1.0 + 1e-9)).floor();
        if target.is_nan() || target <= self.sample as f64 {
            return;
        }
        let target = target as u64; // saturating
        let steps = target - self.sample;
        for stream in &mut self.streams {
            for _ in 0..steps {
                stream.step(&self.filter);
            }
        }
        self.sample = target;
    }

    /// The held turbulence velocity of `agent` [m/s] (zero for an index out of range).
    pub fn velocity(&self, agent: usize) -> Vector3<f64> {
        self.streams.get(agent).map_or_else(Vector3::zeros, DrydenStream::velocity)
    }

    /// The intensities and scale lengths in use.
    pub fn parameters(&self) -> &DrydenParameters {
        &self.parameters
    }

    /// The sample period [s].
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }

    /// True when every `sigma` is zero (e.g. light turbulence above 45000 ft).
    pub fn is_zero(&self) -> bool {
        self.parameters.sigma.iter().all(|&s| s == 0.0)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn config(intensity: TurbulenceIntensity, altitude: f64) -> DrydenConfig {
        DrydenConfig { intensity: Some(intensity), sigma: None, altitude, airspeed: 20.0, sample_period: 0.01 }
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    /// Runs one stream `n` samples and returns its velocity samples.
    fn run(parameters: &DrydenParameters, airspeed: f64, period: f64, seed: u64, n: usize) -> Vec<[f64; 3]> {
        let filter = DrydenFilter::new(parameters, airspeed, period);
        let mut s = DrydenStream::new(&filter, Rng::new(seed, 0));
        (0..n)
            .map(|_| {
                let v = s.velocity;
                s.step(&filter);
                v
            })
            .collect()
    }

    fn std_dev(x: &[[f64; 3]], k: usize) -> f64 {
        (x.iter().map(|v| v[k] * v[k]).sum::<f64>() / x.len() as f64).sqrt()
    }

    fn correlation_at_lag(x: &[[f64; 3]], k: usize, lag: usize) -> f64 {
        let num: f64 = x.windows(lag + 1).map(|w| w[0][k] * w[lag][k]).sum::<f64>() / (x.len() - lag) as f64;
        num / std_dev(x, k).powi(2)
    }

    #[test]
    fn low_altitude_scale_lengths_follow_the_formulas() {
        // h = 100 m = 328.084 ft: 0.177 + 0.000823 h = 0.447013, ^1.2 = 0.380533,
        // L_u = 328.084 / 0.380533 = 862.17 ft = 262.794 m; L_w = h.
        let p = DrydenParameters::mil_f_8785c(TurbulenceIntensity::Light, 100.0);
        assert!(close(p.scale_length[0], 262.794, 1e-5), "{:?}", p);
        assert!(close(p.scale_length[1], 262.794, 1e-5));
        assert!(close(p.scale_length[2], 100.0, 1e-12));
        // h = 300 m = 984.252 ft: 0.987039^1.2 = 0.984472, L_u = 999.77 ft = 304.733 m.
        let p = DrydenParameters::mil_f_8785c(TurbulenceIntensity::Light, 300.0);
        assert!(close(p.scale_length[0], 304.733, 1e-5), "{:?}", p);
        assert!(close(p.scale_length[2], 300.0, 1e-12));
    }

    #[test]
    fn low_altitude_intensities_follow_the_formulas() {
        // light: sigma_w = 0.1 * 15 kt = 0.771667 m/s; sigma_u = sigma_w / 0.447013^0.4 at 100 m
        let p = DrydenParameters::mil_f_8785c(TurbulenceIntensity::Light, 100.0);
        assert!(close(p.sigma[2], 0.771_667, 1e-6));
        assert!(close(p.sigma[0], 1.064_882, 1e-6), "{:?}", p);
        assert_eq!(p.sigma[0], p.sigma[1]);
        let p = DrydenParameters::mil_f_8785c(TurbulenceIntensity::Severe, 300.0);
        assert!(close(p.sigma[0], 2.327_112, 1e-6), "{:?}", p);
    }

    #[test]
    fn high_altitude_uses_the_exceedance_table() {
        // 3000 m = 9842.52 ft: light between 6.7 ft/s (7500 ft) and 4.6 ft/s (15000 ft)
        let p = DrydenParameters::mil_f_8785c(TurbulenceIntensity::Light, 3000.0);
        let expected = (6.7 + (9842.52 - 7500.0) / 7500.0 * (4.6 - 6.7)) * FOOT;
        assert!(close(p.sigma[0], expected, 1e-5), "{:?}", p);
        assert_eq!(p.sigma, [p.sigma[0]; 3]);
        assert_eq!(p.scale_length, [1750.0 * FOOT; 3]);
        // above the table: held at its last column
        let p = DrydenParameters::mil_f_8785c(TurbulenceIntensity::Severe, 30_000.0);
        assert!(close(p.sigma[0], 5.1 * FOOT, 1e-12));
    }

    #[test]
    fn transition_altitudes_interpolate_and_are_continuous() {
        let at_ft = |h: f64| DrydenParameters::mil_f_8785c(TurbulenceIntensity::Moderate, h * FOOT);
        // 1500 ft: halfway between 1000 ft (L = 1000 ft, sigma = 0.1 W20) and 2000 ft (1750 ft, table)
        let p = at_ft(1500.0);
        assert!(close(p.scale_length[2], 1375.0 * FOOT, 1e-9));
        let low = 0.1 * TurbulenceIntensity::Moderate.wind_speed_at_20ft();
        let high = (9.6 + 250.0 / 2000.0 * (10.6 - 9.6)) * FOOT;
        assert!(close(p.sigma[1], 0.5 * (low + high), 1e-9));
        for edge in [1000.0, 2000.0] {
            let (a, b) = (at_ft(edge - 1e-6), at_ft(edge + 1e-6));
            for k in 0..3 {
                assert!(close(a.sigma[k], b.sigma[k], 1e-6) && close(a.scale_length[k], b.scale_length[k], 1e-6));
            }
        }
    }

    #[test]
    fn intensities_are_ordered_light_moderate_severe() {
        use TurbulenceIntensity::*;
        for altitude in [5.0, 100.0, 300.0, 450.0, 1000.0, 5000.0, 10_000.0] {
            let s = |i| DrydenParameters::mil_f_8785c(i, altitude).sigma;
            let (l, m, v) = (s(Light), s(Moderate), s(Severe));
            for k in 0..3 {
                assert!(l[k] < m[k] && m[k] < v[k], "altitude {altitude}: {l:?} {m:?} {v:?}");
            }
        }
    }

    #[test]
    fn exact_discretisation_keeps_the_stationary_covariance() {
        // Phi P Phi^T + Q = P for P = [[1/2, 1/4], [1/4, 1/4]], at any p T
        for y in [1e-6, 1e-3, 0.2, 0.49, 0.5, 1.0, 3.0, 50.0, 1e5] {
            let f = SecondOrder::new(y);
            let [l11, l21, l22] = f.noise;
            let (q11, q12, q22) = (l11 * l11, l11 * l21, l21 * l21 + l22 * l22);
            let (a, c) = (f.decay, f.coupling);
            // Phi = [[a, 0], [c, a]]
            let p11 = a * a * 0.5 + q11;
            let p12 = a * (c * 0.5 + a * 0.25) + q12;
            let p22 = c * c * 0.5 + 2.0 * c * a * 0.25 + a * a * 0.25 + q22;
            assert!((p11 - 0.5).abs() < 1e-14 && (p12 - 0.25).abs() < 1e-14 && (p22 - 0.25).abs() < 1e-14, "y = {y}");
            let u = FirstOrder::new(y);
            assert!((u.decay * u.decay + u.noise * u.noise - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn output_standard_deviation_matches_sigma_at_fine_and_coarse_periods() {
        // L/V = 1.5 s (u, v) and 0.5 s (w); 20000 s of turbulence per run
        let parameters = DrydenParameters { sigma: [1.0, 2.0, 0.5], scale_length: [30.0, 30.0, 10.0] };
        for (period, n) in [(0.05, 400_000), (1.0, 20_000)] {
            let x = run(&parameters, 20.0, period, 11, n);
            for k in 0..3 {
                let s = std_dev(&x, k);
                assert!(close(s, parameters.sigma[k], 0.03), "T = {period}, component {k}: {s}");
            }
        }
    }

    #[test]
    fn correlation_at_lag_l_over_v_is_the_dryden_one() {
        // T = 0.05 s, L/V = 1.5 s = 30 samples: u -> e^-1, v -> e^-1 / 2 (R_v(L) = sigma^2 e^-1 / 2)
        let parameters = DrydenParameters { sigma: [1.0, 1.0, 1.0], scale_length: [30.0, 30.0, 30.0] };
        let x = run(&parameters, 20.0, 0.05, 5, 400_000);
        let e = (-1.0f64).exp();
        let ru = correlation_at_lag(&x, 0, 30);
        assert!((ru - e).abs() < 0.03, "u: {ru}");
        let rv = correlation_at_lag(&x, 1, 30);
        assert!((rv - e / 2.0).abs() < 0.03, "v: {rv}");
        // and much shorter than that is still strongly correlated, much longer is not
        assert!(correlation_at_lag(&x, 0, 3) > 0.85 && correlation_at_lag(&x, 0, 300).abs() < 0.05);
    }

    #[test]
    fn same_seed_same_turbulence_and_different_seeds_differ() {
        let c = config(TurbulenceIntensity::Moderate, 100.0);
        let mut a = DrydenTurbulence::new(&c, 3, 42).unwrap();
        let mut b = DrydenTurbulence::new(&c, 3, 42).unwrap();
        let mut other = DrydenTurbulence::new(&c, 3, 43).unwrap();
        let mut differ = false;
        for i in 0..1000 {
            let t = i as f64 * 0.01;
            for d in [&mut a, &mut b, &mut other] {
                d.advance_to(t);
            }
            for agent in 0..3 {
                assert_eq!(a.velocity(agent), b.velocity(agent));
                differ |= a.velocity(agent) != other.velocity(agent);
            }
        }
        assert!(differ);
    }

    #[test]
    fn one_long_advance_equals_many_short_ones() {
        let c = config(TurbulenceIntensity::Light, 50.0);
        let mut a = DrydenTurbulence::new(&c, 2, 1).unwrap();
        let mut b = a.clone();
        a.advance_to(7.0);
        for i in 0..=700 {
            b.advance_to(i as f64 * 0.01);
        }
        assert_eq!(a.velocity(1), b.velocity(1));
        // going back in time, or a NaN, changes nothing
        a.advance_to(3.0);
        a.advance_to(f64::NAN);
        assert_eq!(a.velocity(1), b.velocity(1));
    }

    #[test]
    fn agents_streams_are_independent() {
        // 30 m at 60 m/s: L_u/V = 2.5 s, L_w/V = 0.5 s; 10000 s of turbulence
        let c = DrydenConfig { airspeed: 60.0, ..config(TurbulenceIntensity::Light, 30.0) };
        let mut d = DrydenTurbulence::new(&c, 2, 9).unwrap();
        let (mut s01, mut s00, mut s11) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for i in 0..200_000 {
            d.advance_to(i as f64 * 0.05);
            let (a, b) = (d.velocity(0), d.velocity(1));
            for k in 0..3 {
                s01[k] += a[k] * b[k];
                s00[k] += a[k] * a[k];
                s11[k] += b[k] * b[k];
            }
        }
        for k in 0..3 {
            let rho = s01[k] / (s00[k] * s11[k]).sqrt();
            assert!(rho.abs() < 0.06, "component {k}: rho = {rho}");
        }
    }

    #[test]
    fn turbulence_is_held_between_samples() {
        let mut d = DrydenTurbulence::new(&config(TurbulenceIntensity::Severe, 100.0), 1, 3).unwrap();
        d.advance_to(0.1);
        let v = d.velocity(0);
        d.advance_to(0.1099);
        assert_eq!(d.velocity(0), v);
        d.advance_to(0.11);
        assert_ne!(d.velocity(0), v);
        assert_eq!(d.velocity(1), Vector3::zeros());
    }

    #[test]
    fn validation_names_the_offending_key() {
        let ok = config(TurbulenceIntensity::Light, 300.0);
        assert!(ok.validate().is_ok());
        let err = |c: DrydenConfig| c.validate().unwrap_err().path;
        assert_eq!(err(DrydenConfig { altitude: 0.0, ..ok.clone() }), "altitude");
        assert_eq!(err(DrydenConfig { altitude: f64::NAN, ..ok.clone() }), "altitude");
        assert_eq!(err(DrydenConfig { airspeed: -3.0, ..ok.clone() }), "airspeed");
        assert_eq!(err(DrydenConfig { sample_period: 0.0, ..ok.clone() }), "sample_period");
        assert_eq!(err(DrydenConfig { sample_period: f64::INFINITY, ..ok.clone() }), "sample_period");
        assert_eq!(err(DrydenConfig { sigma: Some([1.0; 3]), ..ok.clone() }), "sigma");
        assert_eq!(err(DrydenConfig { intensity: None, ..ok.clone() }), "intensity");
        let explicit = DrydenConfig { intensity: None, sigma: Some([1.0, -1.0, 1.0]), ..ok.clone() };
        assert_eq!(err(explicit), "sigma[1]");
        let explicit = DrydenConfig { intensity: None, sigma: Some([1.0, 0.0, 2.0]), ..ok };
        assert!(explicit.validate().is_ok());
        assert_eq!(DrydenParameters::from_config(&explicit).sigma, [1.0, 0.0, 2.0]);
    }
}
