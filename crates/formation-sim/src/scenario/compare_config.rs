//! The `[compare]` section: the label of the scenario's own `[controller]`, the band that
//! defines convergence, the start of the window of the error bound, and one
//! `[[compare.variants]]` table per alternative controller (`formation compare` runs them).

use serde::{Deserialize, Serialize};

use super::safety_config::SafetyConfig;
use super::{ControllerConfig, Scenario};
use crate::ConfigError;

/// The `[compare]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareConfig {
    /// label of the scenario's own `[controller]` in the comparison (`pbsmc`)
    pub label: String,
    /// convergence band: the convergence time is the time after which
    /// `max_i |p_i - p_L - delta_i|` stays below it [m]
    pub band: f64,
    /// the error bound is `max_{t >= bound_after} max_i |p_i - p_L - delta_i|` [s]
    pub bound_after: f64,
    /// the alternative controllers
    #[serde(default)]
    pub variants: Vec<ControllerVariant>,
}

/// One alternative controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerVariant {
    /// label (`cc`, `ismc`, `dmpc`)
    pub name: String,
    /// one-line description for the table
    #[serde(default)]
    pub description: String,
    /// the controller, as under `[controller]`
    pub controller: ControllerConfig,
    /// the safety filter of this variant (absent: the scenario's own `[safety]`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety: Option<SafetyConfig>,
}

impl CompareConfig {
    /// Every label, the scenario's own first.
    pub fn labels(&self) -> Vec<&str> {
        std::iter::once(self.label.as_str()).chain(self.variants.iter().map(|v| v.name.as_str())).collect()
    }

    /// Checks labels, band and window, and each variant of this scenario with `check_variant`
    /// (the checks across sections); paths relative to `[compare]`.
    pub fn validate(
        &self,
        s: &Scenario,
        check_variant: impl Fn(&Scenario) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        if self.label.trim().is_empty() {
            return Err(ConfigError::new("label", "must not be empty"));
        }
        if !(self.band.is_finite() && self.band > 0.0) {
            return Err(ConfigError::new("band", format!("must be finite and positive, got {}", self.band)));
        }
        // a window past a shorter run is refused by `compare` itself, so `run --duration`
        // of a shipped scenario stays possible
        if !(self.bound_after.is_finite() && self.bound_after >= 0.0) {
            return Err(ConfigError::new("bound_after", "must be finite and non-negative"));
        }
        for (k, v) in self.variants.iter().enumerate() {
            if v.name.trim().is_empty() || v.name.contains(',') {
                return Err(ConfigError::new(format!("variants[{k}].name"), "must be non-empty, without commas"));
            }
            if self.labels().iter().filter(|l| **l == v.name).count() > 1 {
                return Err(ConfigError::new(
                    format!("variants[{k}].name"),
                    format!("label `{}` is used twice", v.name),
                ));
            }
            let variant = v.apply_safety(s.with_controller(v.controller.clone()));
            check_variant(&variant)
                .map_err(|e| if e.path.starts_with("controller") { e.within(&format!("variants[{k}]")) } else { e })?;
        }
        Ok(())
    }
}

impl Scenario {
    /// This scenario with another controller, without claims or comparison.
    pub fn with_controller(&self, controller: ControllerConfig) -> Scenario {
        let mut s = self.clone();
        s.controller = controller;
        s.compare = None;
        s.claims.clear();
        s
    }

    /// The scenario of comparison label `label` (the own controller or a variant).
    pub fn variant(&self, label: &str) -> Option<Scenario> {
        let c = self.compare.as_ref()?;
        if c.label == label {
            return Some(self.with_controller(self.controller.clone()));
        }
        c.variants.iter().find(|v| v.name == label).map(|v| v.apply_safety(self.with_controller(v.controller.clone())))
    }
}

impl ControllerVariant {
    /// `s` with this variant's `[safety]`, where it gives one.
    fn apply_safety(&self, mut s: Scenario) -> Scenario {
        if let Some(safety) = &self.safety {
            s.safety = Some(safety.clone());
        }
        s
    }
}
