//! The `[sensing]` section: what each drone's own sensors see of its neighbours.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// Range of the on-board relative-position sensing (radar, vision, ADS-B).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SensingConfig {
    /// neighbours farther than this are not sensed [m]; absent: every drone is sensed
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
}

impl SensingConfig {
    /// The range as a number (infinite when absent) [m].
    pub fn range(&self) -> f64 {
        self.range.unwrap_or(f64::INFINITY)
    }

    /// Checks values; paths are relative to `[sensing]`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self.range {
            Some(r) if r.is_nan() || r <= 0.0 => Err(ConfigError::new("range", format!("must be positive, got {r}"))),
            _ => Ok(()),
        }
    }
}
