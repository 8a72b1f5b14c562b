//! Per-link delay profiles `T_ij(t)` (P0 section 3.3) and their bounds.

use crate::rng::Rng;
pub use crate::scenario::delay_profile::DelayProfile;

impl DelayProfile {
    /// `T(t)` [s]; a `Random` profile gives its realisation of key 0 (each link of a
    /// [`Network`](super::Network) draws its own realisation).
    pub fn at(&self, t: f64) -> f64 {
        self.value(t, 0)
    }

    /// `T(t)` for the realisation `key` (only `Random` depends on it).
    fn value(&self, t: f64, key: u64) -> f64 {
        match *self {
            Self::None => 0.0,
            Self::Constant { value } => value,
            Self::Decaying { a, b } => a * (-b * t).exp(),
            Self::Growing { a, b, cap } => (a * (b * t).exp()).min(cap),
            Self::Piecewise { ref points } => piecewise_at(points, t),
            Self::Random { min, max, hold } => random_at(min, max, hold, key, t),
        }
    }

    /// An upper bound of `T(t)` over `t` in `[0, duration]` [s] (exact but for `Random`,
    /// where it is `max`).
    pub fn max_over(&self, duration: f64) -> f64 {
        let d = duration.max(0.0);
        match *self {
            Self::None => 0.0,
            Self::Constant { value } => value,
            Self::Decaying { a, .. } => a,
            Self::Growing { .. } => self.at(d),
            Self::Piecewise { ref points } => {
                let inside = points.iter().filter(|p| p[0] >= 0.0 && p[0] <= d).map(|p| p[1]);
                inside.fold(self.at(0.0).max(self.at(d)), f64::max)
            }
            Self::Random { max, .. } => max,
        }
    }

    /// The supremum of `dT/dt` over `[0, duration]` (signed: a decaying delay gives a
    /// negative value); for `Random` the bound `(max - min) / hold`.
    /// P0 Theorem 2 needs it below 1 (`dT_ij/dt <= h_ij < 1`).
    pub fn max_rate(&self, duration: f64) -> f64 {
        let d = duration.max(0.0);
        match *self {
            Self::None | Self::Constant { .. } => 0.0,
            Self::Decaying { a, b } => {
                if a == 0.0 {
                    0.0
                } else {
                    -a * b * (-b * d).exp()
                }
            }
            Self::Growing { a, b, cap } => {
                if a == 0.0 || a >= cap {
                    0.0
                } else {
                    b * (a * (b * d).exp()).min(cap)
                }
            }
            Self::Piecewise { ref points } => piecewise_max_rate(points, d),
            Self::Random { min, max, hold } => {
                if max > min {
                    (max - min) / hold
                } else {
                    0.0
                }
            }
        }
    }

    /// Whether `T(t) -> 0` as `t -> infinity` (P0 Theorem 2 assumes it).
    pub fn vanishes(&self) -> bool {
        match *self {
            Self::None | Self::Decaying { .. } => true,
            Self::Constant { value } => value == 0.0,
            Self::Growing { a, .. } => a == 0.0,
            Self::Piecewise { ref points } => points.last().is_none_or(|p| p[1] == 0.0),
            Self::Random { max, .. } => max == 0.0,
        }
    }
}

fn piecewise_at(points: &[[f64; 2]], t: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return 0.0;
    };
    if t <= first[0] {
        return first[1];
    }
    if t >= last[0] {
        return last[1];
    }
    // first point with time > t; 1 <= k < len here
    let k = points.partition_point(|p| p[0] <= t);
    let (p0, p1) = (points[k - 1], points[k]);
    let s = (t - p0[0]) / (p1[0] - p0[0]);
    p0[1] + (p1[1] - p0[1]) * s
}

fn piecewise_max_rate(points: &[[f64; 2]], d: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return 0.0;
    };
    // the profile is held constant (rate 0) where [0, d] leaves the points' span
    let mut rate: f64 = if first[0] > 0.0 || last[0] < d || points.len() == 1 { 0.0 } else { f64::NEG_INFINITY };
    for w in points.windows(2) {
        if w[0][0] <= d && w[1][0] >= 0.0 {
            rate = rate.max((w[1][1] - w[0][1]) / (w[1][0] - w[0][0]));
        }
    }
    rate
}

/// Sample `k` of the random realisation `key`: a pure function of `(key, k)`, so the same
/// seed and link give the same delays whatever the order of the queries.
fn random_sample(min: f64, max: f64, key: u64, k: u64) -> f64 {
    Rng::new(key, k).uniform_in(min, max)
}

fn random_at(min: f64, max: f64, hold: f64, key: u64, t: f64) -> f64 {
    if max <= min || hold.is_nan() || hold <= 0.0 {
        return min;
    }
    let x = (t / hold).max(0.0);
    if !x.is_finite() {
        return min;
    }
    let k = x.floor();
    let s = x - k;
    let k = k as u64; // saturating cast, x is finite and >= 0
    let t0 = random_sample(min, max, key, k);
    let t1 = random_sample(min, max, key, k.saturating_add(1));
    t0 + (t1 - t0) * s
}

/// A profile as one link realises it: the `Random` profile's samples depend on the link's key.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RealisedDelay {
    profile: DelayProfile,
    key: u64,
}

/// Top bits tagging the delay streams of the run's [`Rng`], apart from other subsystems.
const DELAY_STREAM_TAG: u64 = 0xDE1A << 48;

impl RealisedDelay {
    /// The realisation of `profile` on link `from -> to` in the run seeded by `seed`.
    pub(crate) fn new(profile: DelayProfile, seed: u64, from: usize, to: usize) -> Self {
        let key = Rng::new(seed, DELAY_STREAM_TAG ^ link_id(from, to)).next_u64();
        Self { profile, key }
    }

    /// `T_ij(t)` [s] of this link.
    pub(crate) fn at(&self, t: f64) -> f64 {
        self.profile.value(t, self.key)
    }

    /// The profile realised.
    pub(crate) fn profile(&self) -> &DelayProfile {
        &self.profile
    }

    /// Whether the realisation depends on the link (a `Random` profile).
    pub(crate) fn is_random(&self) -> bool {
        matches!(self.profile, DelayProfile::Random { .. })
    }
}

/// A number naming the link `from -> to` (agent indices fit in 16 bits, see `Message::sender`).
pub(crate) fn link_id(from: usize, to: usize) -> u64 {
    ((from as u64 & 0xFFFF_FFFF) << 32) | (to as u64 & 0xFFFF_FFFF)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + b.abs())
    }

    #[test]
    fn none_is_zero_and_vanishes() {
        let p = DelayProfile::default();
        assert_eq!(p, DelayProfile::None);
        assert_eq!(p.at(3.0), 0.0);
        assert_eq!(p.max_over(100.0), 0.0);
        assert_eq!(p.max_rate(100.0), 0.0);
        assert!(p.vanishes());
    }

    #[test]
    fn constant_is_constant_and_vanishes_only_at_zero() {
        let p = DelayProfile::Constant { value: 2.0 };
        assert_eq!(p.at(0.0), 2.0);
        assert_eq!(p.at(50.0), 2.0);
        assert_eq!(p.max_over(10.0), 2.0);
        assert_eq!(p.max_rate(10.0), 0.0);
        assert!(!p.vanishes());
        assert!(DelayProfile::Constant { value: 0.0 }.vanishes());
    }

    #[test]
    fn decaying_follows_p0_profile() {
        let p = DelayProfile::Decaying { a: 0.2, b: 0.4 };
        assert!(close(p.at(0.0), 0.2));
        assert!(close(p.at(5.0), 0.2 * (-2.0f64).exp()));
        assert!(close(p.max_over(30.0), 0.2));
        // dT/dt = -0.08 e^{-0.4 t} < 0: its supremum over [0, 10] is at t = 10
        assert!(close(p.max_rate(10.0), -0.08 * (-4.0f64).exp()));
        assert!(p.max_rate(10.0) < 0.0);
        assert!(p.vanishes());
    }

    #[test]
    fn growing_is_capped() {
        let p = DelayProfile::Growing { a: 2.0, b: 0.01, cap: 4.0 };
        assert!(close(p.at(0.0), 2.0));
        assert!(close(p.at(50.0), 2.0 * 0.5f64.exp()));
        assert_eq!(p.at(100.0), 4.0); // 2 e^1 = 5.44 > cap
        assert!(close(p.max_over(10.0), 2.0 * 0.1f64.exp()));
        assert_eq!(p.max_over(1000.0), 4.0);
        assert!(close(p.max_rate(10.0), 0.01 * 2.0 * 0.1f64.exp()));
        assert!(close(p.max_rate(1000.0), 0.04));
        assert_eq!(DelayProfile::Growing { a: 2.0, b: 0.01, cap: 2.0 }.max_rate(10.0), 0.0);
        assert!(!p.vanishes());
    }

    #[test]
    fn piecewise_interpolates_and_holds_outside() {
        let p = DelayProfile::Piecewise { points: vec![[1.0, 2.0], [3.0, 0.0]] };
        assert_eq!(p.at(0.0), 2.0);
        assert!(close(p.at(2.0), 1.0));
        assert_eq!(p.at(5.0), 0.0);
        assert_eq!(p.max_over(10.0), 2.0);
        assert_eq!(p.max_rate(10.0), 0.0); // slope -1, held (0) outside
        assert!(p.vanishes());
        let up = DelayProfile::Piecewise { points: vec![[0.0, 0.0], [2.0, 1.0], [4.0, 1.5]] };
        assert!(close(up.max_rate(10.0), 0.5));
        assert!(close(up.max_over(3.0), 1.25));
        assert!(!up.vanishes());
    }

    #[test]
    fn random_stays_in_bounds_and_is_continuous() {
        let p = DelayProfile::Random { min: 0.1, max: 0.5, hold: 0.5 };
        let d = RealisedDelay::new(p.clone(), 42, 1, 2);
        let rate = p.max_rate(100.0);
        assert!(close(rate, 0.8));
        let dt = 1e-3;
        let mut prev = d.at(0.0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 1..100_000 {
            let t = k as f64 * dt;
            let v = d.at(t);
            assert!((0.1..=0.5).contains(&v), "T({t}) = {v}");
            assert!((v - prev).abs() <= rate * dt + 1e-12, "jump at t = {t}");
            lo = lo.min(v);
            hi = hi.max(v);
            prev = v;
        }
        assert!(lo < 0.15 && hi > 0.45, "samples should cover [min, max]: {lo}..{hi}");
        assert_eq!(p.max_over(100.0), 0.5);
        assert!(!p.vanishes());
    }

    #[test]
    fn random_is_deterministic_per_seed_and_link() {
        let p = DelayProfile::Random { min: 0.0, max: 1.0, hold: 0.2 };
        let a = RealisedDelay::new(p.clone(), 7, 0, 1);
        let same = RealisedDelay::new(p.clone(), 7, 0, 1);
        let other_seed = RealisedDelay::new(p.clone(), 8, 0, 1);
        let other_link = RealisedDelay::new(p, 7, 1, 0);
        let ts: Vec<f64> = (0..50).map(|k| k as f64 * 0.37).collect();
        // same values whatever the query order
        let forward: Vec<f64> = ts.iter().map(|&t| a.at(t)).collect();
        let backward: Vec<f64> = ts.iter().rev().map(|&t| same.at(t)).collect();
        assert!(forward.iter().eq(backward.iter().rev()));
        assert!(ts.iter().any(|&t| a.at(t) != other_seed.at(t)));
        assert!(ts.iter().any(|&t| a.at(t) != other_link.at(t)));
    }
}
