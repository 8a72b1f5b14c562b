//! The `[disturbance.wind.turbulence]` section: Dryden turbulence (MIL-F-8785C) as a
//! scenario gives it, and its checks.

use serde::{Deserialize, Serialize};

use super::vector_profile::finite;
use crate::ConfigError;

/// MIL-F-8785C turbulence intensity: the wind at 20 ft `W20` below 1000 ft and the
/// probability-of-exceedance curve of fig. 7 above 2000 ft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceIntensity {
    /// `W20` = 15 kt; exceedance probability 10^-2
    Light,
    /// `W20` = 30 kt; exceedance probability 10^-3
    Moderate,
    /// `W20` = 45 kt; exceedance probability 10^-5
    Severe,
}

/// Dryden turbulence of the scenario (`[disturbance.wind.turbulence]`). Give exactly one
/// of `intensity` and `sigma`; the scale lengths always follow MIL-F-8785C from `altitude`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrydenConfig {
    /// MIL-F-8785C intensity, `"light"`, `"moderate"` or `"severe"` (sets `sigma_u, sigma_v, sigma_w`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intensity: Option<TurbulenceIntensity>,
    /// explicit standard deviations `[sigma_u, sigma_v, sigma_w]` [m/s], instead of `intensity`
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<[f64; 3]>,
    /// height above ground [m] giving scale lengths (and intensities from `intensity`)
    pub altitude: f64,
    /// nominal airspeed `V` [m/s] of the shaping filters (frozen-field hypothesis)
    pub airspeed: f64,
    /// period [s] the filters are sampled at; the turbulence is held in between (default 0.01)
    #[serde(default = "default_sample_period")]
    pub sample_period: f64,
}

/// The default filter sample period [s].
fn default_sample_period() -> f64 {
    0.01
}

impl DrydenConfig {
    /// Checks the section; error paths are relative to it (`altitude`, `sigma[2]`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match (self.intensity, self.sigma) {
            (Some(_), Some(_)) => {
                return Err(ConfigError::new("sigma", "give either `intensity` or `sigma`, not both"));
            }
            (None, None) => {
                return Err(ConfigError::new(
                    "intensity",
                    "missing: give `intensity` (\"light\", \"moderate\" or \"severe\") or `sigma` [m/s]",
                ));
            }
            (None, Some(sigma)) => {
                for (k, &s) in sigma.iter().enumerate() {
                    if !(s.is_finite() && s >= 0.0) {
                        return Err(ConfigError::new(
                            format!("sigma[{k}]"),
                            format!("must be finite and non-negative, got {s}"),
                        ));
                    }
                }
            }
            (Some(_), None) => {}
        }
        for (key, value) in
            [("altitude", self.altitude), ("airspeed", self.airspeed), ("sample_period", self.sample_period)]
        {
            finite(key, value)?;
            if value <= 0.0 {
                return Err(ConfigError::new(key, format!("must be positive, got {value}")));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn parses_from_toml_with_the_default_period() {
        let c: DrydenConfig = toml::from_str("intensity = \"light\"\naltitude = 300.0\nairspeed = 25.0").unwrap();
        assert_eq!(c.intensity, Some(TurbulenceIntensity::Light));
        assert_eq!(c.sample_period, 0.01);
        assert!(toml::from_str::<DrydenConfig>("intensity = \"gentle\"\naltitude = 1.0\nairspeed = 1.0").is_err());
        assert!(toml::from_str::<DrydenConfig>("altitude = 1.0\nairspeed = 1.0\nextra = 2").is_err());
    }
}
