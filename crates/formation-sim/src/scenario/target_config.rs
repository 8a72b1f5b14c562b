//! The `[target]` section (P3 section 4): the uncooperative target's initial state and the
//! per-axis sinusoid of its acceleration, and its checks.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// The `[target]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetConfig {
    /// initial position [m]
    pub position: [f64; 3],
    /// initial velocity [m/s]
    pub velocity: [f64; 3],
    /// amplitude of each axis's acceleration `A` [m/s^2] (zero: constant velocity)
    #[serde(default)]
    pub amplitude: [f64; 3],
    /// angular frequency of each axis `w` [rad/s] (zero: constant acceleration `A sin(phase)`)
    #[serde(default)]
    pub angular_frequency: [f64; 3],
    /// phase of each axis [rad]
    #[serde(default)]
    pub phase: [f64; 3],
}

impl TargetConfig {
    /// Checks that every number is finite; paths relative to `[target]`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (key, v) in [
            ("position", self.position),
            ("velocity", self.velocity),
            ("amplitude", self.amplitude),
            ("angular_frequency", self.angular_frequency),
            ("phase", self.phase),
        ] {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(ConfigError::new(key, "must be finite"));
            }
        }
        if self.angular_frequency.iter().any(|w| *w < 0.0) {
            return Err(ConfigError::new("angular_frequency", "must not be negative"));
        }
        Ok(())
    }
}
