//! The `[simulation]` section: time, integration, seed, recording.

use serde::{Deserialize, Serialize};

use super::integrator_kind::IntegratorKind;
use crate::ConfigError;

/// How long and how finely to simulate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSettings {
    /// simulated time [s]
    pub duration: f64,
    /// controller period: every drone ticks once per period, inputs held in between [s]
    pub control_period: f64,
    /// plant integrator
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// RK4 steps per control period
    #[serde(default = "one")]
    pub physics_substeps: usize,
    /// relative tolerance of the adaptive integrator
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// absolute tolerance of the adaptive integrator
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// seed of every random stream (turbulence, loss, random delays); `--seed` overrides it
    #[serde(default)]
    pub seed: u64,
    /// period of the recorded frames (MCAP); a multiple of `control_period` is exact [s]
    #[serde(default = "default_record_period")]
    pub record_period: f64,
}

fn one() -> usize {
    1
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-6
}
fn default_record_period() -> f64 {
    0.1
}

impl SimulationSettings {
    /// Number of control periods in the run.
    pub fn steps(&self) -> u64 {
        (self.duration / self.control_period).round() as u64
    }

    /// Control periods between two recorded frames (at least 1).
    pub fn record_every(&self) -> u64 {
        ((self.record_period / self.control_period).round() as u64).max(1)
    }

    /// Checks ranges; paths are relative to `[simulation]`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("duration", self.duration)?;
        positive("control_period", self.control_period)?;
        if self.control_period > self.duration {
            return Err(ConfigError::new("control_period", "is longer than `duration`: nothing would run"));
        }
        if self.physics_substeps == 0 || self.physics_substeps > 10_000 {
            return Err(ConfigError::new("physics_substeps", "must lie in 1..=10000"));
        }
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        positive("record_period", self.record_period)?;
        if self.steps() > 100_000_000 {
            return Err(ConfigError::new(
                "duration",
                "more than 1e8 control periods: shorten the run or lengthen `control_period`",
            ));
        }
        Ok(())
    }
}

/// `Ok` when `x` is finite and positive, else an error at `key`.
pub(crate) fn positive(key: &str, x: f64) -> Result<(), ConfigError> {
    if !x.is_finite() {
        Err(ConfigError::new(key, format!("must be finite, got {x}")))
    } else if x <= 0.0 {
        Err(ConfigError::new(key, format!("must be positive, got {x}")))
    } else {
        Ok(())
    }
}

/// `Ok` when every component is finite, else an error at `key`.
pub(crate) fn finite3(key: &str, v: &[f64; 3]) -> Result<(), ConfigError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(ConfigError::new(format!("{key}[{i}]"), format!("must be finite, got {}", v[i]))),
        None => Ok(()),
    }
}
