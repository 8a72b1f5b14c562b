//! Per-link delay profiles `T_ij(t)` of the `[network]` section (P0 section 3.3) and their checks.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// How the delay `T_ij(t)` [s] of a link evolves over the run.
/// P0 section 3.3: `T_ij(t) >= 0`, `dT_ij/dt <= h_ij < 1`, `T_ij(t) -> 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DelayProfile {
    /// no delay: `T = 0`
    #[default]
    None,
    /// `T = value`
    Constant {
        /// the delay [s], >= 0
        value: f64,
    },
    /// `T = a exp(-b t)`, P0's `0.2 e^{-0.4 t}`
    Decaying {
        /// initial delay [s], >= 0
        a: f64,
        /// decay rate [1/s], > 0
        b: f64,
    },
    /// `T = min(a exp(b t), cap)`, P0's `2 e^{0.01 t}` (capped so it stays bounded)
    Growing {
        /// initial delay [s], >= 0
        a: f64,
        /// growth rate [1/s], > 0
        b: f64,
        /// largest delay [s], >= a
        cap: f64,
    },
    /// `(t, T)` points linearly interpolated, held constant before the first and after the last
    Piecewise {
        /// `[t [s], T [s]]` pairs with strictly increasing `t` and `T >= 0`
        points: Vec<[f64; 2]>,
    },
    /// a uniform sample in `[min, max]` every `hold` seconds, linearly interpolated between
    /// samples, so `T` is continuous and `|dT/dt| <= (max - min) / hold`; deterministic per
    /// (seed, link)
    Random {
        /// smallest delay [s], >= 0
        min: f64,
        /// largest delay [s], >= min
        max: f64,
        /// time between two samples [s], > 0
        hold: f64,
    },
}

impl DelayProfile {
    /// Refuses a non-finite, negative or inconsistent parameter; the error path is relative
    /// to the profile (`b`, `cap`, `points[2]`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match *self {
            Self::None => Ok(()),
            Self::Constant { value } => non_negative("value", value),
            Self::Decaying { a, b } => {
                non_negative("a", a)?;
                positive("b", b, "the decay rate")
            }
            Self::Growing { a, b, cap } => {
                non_negative("a", a)?;
                positive("b", b, "the growth rate")?;
                if !cap.is_finite() || cap < a {
                    return Err(ConfigError::new(
                        "cap",
                        format!("the cap must be a finite delay >= a = {a} s, got {cap}"),
                    ));
                }
                Ok(())
            }
            Self::Piecewise { ref points } => {
                if points.is_empty() {
                    return Err(ConfigError::new("points", "give at least one [t, T] point"));
                }
                for (k, p) in points.iter().enumerate() {
                    let path = format!("points[{k}]");
                    if !p[0].is_finite() || !p[1].is_finite() || p[1] < 0.0 {
                        return Err(ConfigError::new(
                            path,
                            format!("a point is [t, T] with finite t and finite T >= 0, got [{}, {}]", p[0], p[1]),
                        ));
                    }
                    if k > 0 && p[0] <= points[k - 1][0] {
                        return Err(ConfigError::new(
                            path,
                            format!(
                                "times must be strictly increasing: t = {} s does not come after the previous point's {} s",
                                p[0],
                                points[k - 1][0]
                            ),
                        ));
                    }
                }
                Ok(())
            }
            Self::Random { min, max, hold } => {
                non_negative("min", min)?;
                if !max.is_finite() || max < min {
                    return Err(ConfigError::new(
                        "max",
                        format!("max must be a finite delay >= min = {min} s, got {max}"),
                    ));
                }
                positive("hold", hold, "the time between samples")
            }
        }
    }
}

fn non_negative(path: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(path, format!("a delay must be finite and >= 0 s, got {value}")))
    }
}

fn positive(path: &str, value: f64, what: &str) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(path, format!("{what} must be finite and > 0, got {value}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_refused_parameter() {
        let path = |p: DelayProfile| p.validate().err().map(|e| e.path);
        assert_eq!(path(DelayProfile::Constant { value: f64::NAN }), Some("value".into()));
        assert_eq!(path(DelayProfile::Constant { value: -1.0 }), Some("value".into()));
        assert_eq!(path(DelayProfile::Decaying { a: 0.2, b: 0.0 }), Some("b".into()));
        assert_eq!(path(DelayProfile::Decaying { a: -0.2, b: 1.0 }), Some("a".into()));
        assert_eq!(path(DelayProfile::Growing { a: 2.0, b: 0.01, cap: 1.0 }), Some("cap".into()));
        assert_eq!(path(DelayProfile::Growing { a: 2.0, b: f64::INFINITY, cap: 3.0 }), Some("b".into()));
        assert_eq!(path(DelayProfile::Piecewise { points: vec![] }), Some("points".into()));
        assert_eq!(path(DelayProfile::Piecewise { points: vec![[0.0, 1.0], [0.0, 2.0]] }), Some("points[1]".into()));
        assert_eq!(path(DelayProfile::Piecewise { points: vec![[0.0, 1.0], [1.0, -2.0]] }), Some("points[1]".into()));
        assert_eq!(path(DelayProfile::Random { min: 0.5, max: 0.1, hold: 1.0 }), Some("max".into()));
        assert_eq!(path(DelayProfile::Random { min: 0.0, max: 0.1, hold: 0.0 }), Some("hold".into()));
        assert_eq!(path(DelayProfile::Growing { a: 2.0, b: 0.01, cap: 4.0 }), None);
    }
}
