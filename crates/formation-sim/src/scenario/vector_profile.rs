//! Time profiles of a 3-vector as a scenario writes them: the shapes of force disturbances
//! and wind gusts, and their checks.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// A 3-vector function of time, per component (x east, y north, z up); its unit is that
/// of the quantity it shapes (N for a force, m/s for a wind gust).
///
/// TOML: an inline table tagged by `kind`, e.g.
/// `{ kind = "one_minus_cosine", start = 5.0, duration = 2.0, amplitude = [0.0, 20.0, 0.0] }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum VectorProfile {
    /// `value` at all times.
    Constant {
        /// the constant value
        value: [f64; 3],
    },
    /// `amplitude_k sin(frequency_k t + phase_k) + offset_k` per component `k`; a cosine
    /// is the phase `pi/2` (P1's `d_i = [0.3 sin t, 0.03 cos 2t, 0.01 cos t]`).
    Sinusoid {
        /// amplitude per component
        amplitude: [f64; 3],
        /// angular frequency per component [rad/s]
        frequency: [f64; 3],
        /// phase per component [rad] (default 0)
        #[serde(default)]
        phase: [f64; 3],
        /// constant offset per component (default 0)
        #[serde(default)]
        offset: [f64; 3],
    },
    /// Discrete gust `A/2 (1 - cos(2 pi (t - start)/duration))` on `[start, start + duration]`,
    /// zero elsewhere (MIL-F-8785C discrete gust shape, full rise and fall).
    OneMinusCosine {
        /// time the gust begins [s]
        start: f64,
        /// length of the whole gust, rise and fall [s], positive
        duration: f64,
        /// peak value per component, reached at `start + duration/2`
        amplitude: [f64; 3],
    },
    /// `before` for `t < time`, `after` from `time` on.
    Step {
        /// switching time [s]
        time: f64,
        /// value before `time`
        before: [f64; 3],
        /// value from `time` on
        after: [f64; 3],
    },
}

impl VectorProfile {
    /// Checks every number is finite and a gust `duration` is positive; error paths are
    /// relative to the profile (`duration`, `amplitude[1]`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Self::Constant { value } => finite3("value", value),
            Self::Sinusoid { amplitude, frequency, phase, offset } => {
                finite3("amplitude", amplitude)?;
                finite3("frequency", frequency)?;
                finite3("phase", phase)?;
                finite3("offset", offset)
            }
            Self::OneMinusCosine { start, duration, amplitude } => {
                finite("start", *start)?;
                finite("duration", *duration)?;
                if *duration <= 0.0 {
                    return Err(ConfigError::new("duration", "must be positive"));
                }
                finite3("amplitude", amplitude)
            }
            Self::Step { time, before, after } => {
                finite("time", *time)?;
                finite3("before", before)?;
                finite3("after", after)
            }
        }
    }
}

/// `Err` at `key` unless `x` is finite.
pub(crate) fn finite(key: &str, x: f64) -> Result<(), ConfigError> {
    if x.is_finite() { Ok(()) } else { Err(ConfigError::new(key, format!("must be finite, got {x}"))) }
}

/// `Err` at `key[k]` for the first non-finite component.
pub(crate) fn finite3(key: &str, v: &[f64; 3]) -> Result<(), ConfigError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(k) => finite(&format!("{key}[{k}]"), v[k]),
        None => Ok(()),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_offending_key() {
        let gust = VectorProfile::OneMinusCosine { start: 0.0, duration: 0.0, amplitude: [1.0; 3] };
        assert_eq!(gust.validate().unwrap_err().path, "duration");
        let gust = VectorProfile::OneMinusCosine { start: 0.0, duration: -1.0, amplitude: [1.0; 3] };
        assert_eq!(gust.validate().unwrap_err().message, "must be positive");
        let sin = VectorProfile::Sinusoid {
            amplitude: [1.0; 3],
            frequency: [1.0, f64::NAN, 1.0],
            phase: [0.0; 3],
            offset: [0.0; 3],
        };
        assert_eq!(sin.validate().unwrap_err().path, "frequency[1]");
        let step = VectorProfile::Step { time: f64::INFINITY, before: [0.0; 3], after: [0.0; 3] };
        assert_eq!(step.validate().unwrap_err().path, "time");
        assert!(VectorProfile::Constant { value: [1.0, 2.0, 3.0] }.validate().is_ok());
    }

    #[test]
    fn parses_from_toml_with_defaults() {
        #[derive(Deserialize)]
        struct Holder {
            p: VectorProfile,
        }
        let h: Holder =
            toml::from_str("p = { kind = \"sinusoid\", amplitude = [1.0, 0.0, 0.0], frequency = [2.0, 0.0, 0.0] }")
                .unwrap();
        assert_eq!(
            h.p,
            VectorProfile::Sinusoid {
                amplitude: [1.0, 0.0, 0.0],
                frequency: [2.0, 0.0, 0.0],
                phase: [0.0; 3],
                offset: [0.0; 3]
            }
        );
        let bad = toml::from_str::<Holder>("p = { kind = \"constant\", value = [1.0, 0.0, 0.0], typo = 1 }");
        assert!(bad.is_err());
    }
}
