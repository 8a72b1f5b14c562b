//! A campaign's plan: the scenario, its varied keys and its seeds, from the command line
//! (`--vary KEY=VALUES --seeds K`) or from a campaign file that can be committed and rerun:
//!
//! ```toml
//! [campaign]
//! scenario = "../scenarios/p0_collision_free_formation.toml"  # relative to this file
//! seeds = 20                                                   # runs per grid point
//! duration = 60.0                                              # optional override [s]
//! vary = [
//!   { key = "network.loss_probability", values = "0:0.5:6" },
//!   { key = "agents[*].mass", values = [200.0, 215.0] },
//! ]
//! perturb = { position = 20.0, heading_deg = 10.0, speed = 2.0 }  # optional neighbourhood
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Value;

use super::axis::{Axis, show};
use super::perturbation::Perturbation;
use crate::scenario::Scenario;
use crate::scenario::key_path;

/// The most runs one campaign may hold.
pub const MAX_RUNS: usize = 1_000_000;

/// One run of the grid: the values of every axis (in axis order) and the seed.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPoint {
    /// position in the grid (rows are keyed by it)
    pub index: usize,
    /// index of the grid point (the values without the seed)
    pub point: usize,
    /// one value per axis
    pub values: Vec<Value>,
    /// `simulation.seed` of the run
    pub seed: u64,
}

/// A campaign: every combination of the axes' values, each run with every seed.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// the scenario file, as errors name it
    pub file: String,
    /// its text
    pub text: String,
    /// the varied keys
    pub axes: Vec<Axis>,
    /// the seeds of each grid point
    pub seeds: Vec<u64>,
    /// `simulation.duration` override [s]
    pub duration: Option<f64>,
    /// how far each run moves the drones' starts (by draws from its seed)
    pub perturb: Perturbation,
}

/// The `[campaign]` table of a campaign file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignFile {
    campaign: CampaignSection,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignSection {
    scenario: PathBuf,
    #[serde(default)]
    seeds: Option<u64>,
    #[serde(default)]
    duration: Option<f64>,
    #[serde(default)]
    vary: Vec<VarySection>,
    #[serde(default)]
    perturb: Perturbation,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VarySection {
    key: String,
    values: Value,
}

impl VarySection {
    fn axis(&self) -> Result<Axis, String> {
        match &self.values {
            Value::String(s) => Axis::of(&self.key, s),
            Value::Array(items) if !items.is_empty() => Ok(Axis { key: self.key.clone(), values: items.clone() }),
            _ => Err(format!("`{}`: `values` must be \"START:STOP:COUNT\", \"a,b,c\" or a non-empty array", self.key)),
        }
    }
}

/// True when `text` is a campaign file rather than a scenario.
pub fn is_campaign_file(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("campaign"))
}

impl Campaign {
    /// The campaign of scenario `file` (text `text`) over `axes`, `seeds` seeds from the
    /// scenario's own seed on.
    pub fn new(file: &str, text: String, axes: Vec<Axis>, seeds: u64, duration: Option<f64>) -> Result<Self, String> {
        let base: Scenario = Scenario::from_toml(&text, file).map_err(|e| e.to_string())?;
        let first = base.simulation.seed;
        if seeds == 0 {
            return Err("--seeds: at least one seed per grid point".into());
        }
        let seeds: Vec<u64> = (0..seeds).map(|k| first.wrapping_add(k)).collect();
        let campaign = Self { file: file.to_string(), text, axes, seeds, duration, perturb: Perturbation::default() };
        let runs = campaign.axes.iter().try_fold(campaign.seeds.len(), |n, a| n.checked_mul(a.values.len()));
        match runs {
            Some(n) if n <= MAX_RUNS => Ok(campaign),
            _ => Err(format!("the grid holds more than {MAX_RUNS} runs")),
        }
    }

    /// Reads a campaign file (its scenario path relative to the file).
    pub fn from_file(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let c: CampaignFile = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let c = c.campaign;
        let scenario = path.parent().unwrap_or(Path::new(".")).join(&c.scenario);
        let scenario_text = std::fs::read_to_string(&scenario)
            .map_err(|e| format!("{}: campaign.scenario: {e}", scenario.display()))?;
        let axes = c.vary.iter().map(VarySection::axis).collect::<Result<Vec<_>, _>>()?;
        c.perturb.check()?;
        let campaign =
            Self::new(&scenario.display().to_string(), scenario_text, axes, c.seeds.unwrap_or(1), c.duration)?;
        Ok(campaign.with_perturbation(c.perturb))
    }

    /// The campaign with each run's drone starts moved by `p`.
    pub fn with_perturbation(mut self, p: Perturbation) -> Self {
        self.perturb = p;
        self
    }

    /// Every run, the first axis varying slowest and the seed fastest.
    pub fn runs(&self) -> Vec<RunPoint> {
        let mut out = Vec::new();
        let points: usize = self.axes.iter().map(|a| a.values.len()).product();
        for point in 0..points {
            let mut rest = point;
            let mut values = vec![Value::Boolean(false); self.axes.len()];
            for (k, axis) in self.axes.iter().enumerate().rev() {
                values[k] = axis.values[rest % axis.values.len()].clone();
                rest /= axis.values.len();
            }
            for &seed in &self.seeds {
                out.push(RunPoint { index: out.len(), point, values: values.clone(), seed });
            }
        }
        out
    }

    /// The label of run `r` in errors and logs: `file [key=value, ..., seed=s]`.
    pub fn label(&self, r: &RunPoint) -> String {
        let mut parts: Vec<String> =
            self.axes.iter().zip(&r.values).map(|(a, v)| format!("{}={}", a.key, show(v))).collect();
        parts.push(format!("seed={}", r.seed));
        format!("{} [{}]", self.file, parts.join(", "))
    }

    /// The validated scenario of run `r`; errors name the varied key they come from.
    pub fn scenario(&self, r: &RunPoint) -> Result<Scenario, String> {
        let mut doc: Value = toml::from_str(&self.text).map_err(|e| format!("{}: {e}", self.file))?;
        for (axis, value) in self.axes.iter().zip(&r.values) {
            key_path::set(&mut doc, &axis.key, value).map_err(|e| format!("--vary {e}"))?;
        }
        self.perturb.apply(&mut doc, r.seed)?;
        key_path::set(&mut doc, "simulation.seed", &Value::Integer(r.seed as i64)).map_err(|e| format!("seed: {e}"))?;
        if let Some(d) = self.duration {
            key_path::set(&mut doc, "simulation.duration", &Value::Float(d)).map_err(|e| format!("duration: {e}"))?;
        }
        let text = toml::to_string(&doc).map_err(|e| format!("{}: {e}", self.label(r)))?;
        Scenario::from_toml(&text, &self.label(r)).map_err(|e| match e {
            crate::scenario::ScenarioError::Invalid { key, message, .. } => {
                let varied = self.axes.iter().find(|a| key == a.key || a.key.starts_with(&format!("{key}.")));
                match varied {
                    Some(a) => format!("{}: --vary {}: `{key}`: {message}", self.label(r), a.key),
                    None => match crate::scenario::locate::span_of_path(&self.text, &key) {
                        Some(span) => {
                            let at = crate::scenario::locate::location_of(&self.text, span.start);
                            format!(
                                "{}:{}:{}: `{key}`: {message} (in {})",
                                self.file,
                                at.line,
                                at.column,
                                self.label(r)
                            )
                        }
                        None => format!("{}: `{key}`: {message}", self.label(r)),
                    },
                }
            }
            other => other.to_string(),
        })
    }
}
