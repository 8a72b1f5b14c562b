//! A paper's claims, declared in the scenario (`[[claims]]`) and checked against the run.

use serde::{Deserialize, Serialize};

use crate::ConfigError;
use crate::metrics::RunMetrics;
use crate::scenario::Scenario;

/// What a claim measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimMetric {
    /// `min_t min_{i<j} E_ij(t)` [m]
    MinPairwiseDistance,
    /// `mu(T)` at the end of the run [m^2/s^2]
    SyncErrorFinal,
    /// `mu(T) / mu(0)` [-]
    SyncErrorRatio,
    /// `max_{t >= after} mu(t)` [m^2/s^2]
    SyncErrorMaxAfter,
    /// `max_{t >= after} max_i |d_i - d_hat_i|` [N]
    DisturbanceErrorMaxAfter,
    /// `max_{i<j} e_ij(T)` at the end [m/s]
    MaxVelocityErrorFinal,
    /// mean over agents of the fraction of ticks saturated [-]
    SaturatedFractionMean,
}

impl ClaimMetric {
    fn needs_after(self) -> bool {
        matches!(self, ClaimMetric::SyncErrorMaxAfter | ClaimMetric::DisturbanceErrorMaxAfter)
    }
}

/// One claim: `metric` must lie above or below a bound.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimConfig {
    /// short identifier (`P0-C1`)
    pub id: String,
    /// the claim in words, with its source in the paper
    pub statement: String,
    /// what is measured
    pub metric: ClaimMetric,
    /// start of the window for `*_after` metrics [s]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after: Option<f64>,
    /// the measured value must be strictly above this
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub above: Option<f64>,
    /// the measured value must be strictly below this
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub below: Option<f64>,
}

/// A checked claim, as the summary reports it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClaimResult {
    /// identifier
    pub id: String,
    /// the claim in words
    pub statement: String,
    /// what was measured
    pub metric: ClaimMetric,
    /// the measured value (null when the run cannot measure it)
    pub measured: f64,
    /// `above` or `below`
    pub comparison: &'static str,
    /// the bound
    pub bound: f64,
    /// whether the claim holds on this run
    pub pass: bool,
}

impl ClaimConfig {
    /// Checks the claim's shape; paths are relative to this claim.
    pub fn validate(&self, _s: &Scenario) -> Result<(), ConfigError> {
        if self.id.trim().is_empty() {
            return Err(ConfigError::new("id", "must not be empty"));
        }
        match (self.above, self.below) {
            (Some(_), Some(_)) | (None, None) => {
                return Err(ConfigError::new("metric", "give exactly one of `above` or `below`"));
            }
            (Some(b), None) | (None, Some(b)) if !b.is_finite() => {
                return Err(ConfigError::new(if self.above.is_some() { "above" } else { "below" }, "must be finite"));
            }
            _ => {}
        }
        match (self.metric.needs_after(), self.after) {
            (true, None) => Err(ConfigError::new("after", "this metric needs `after`, the start of its window [s]")),
            (true, Some(a)) if !(a.is_finite() && a >= 0.0) => {
                Err(ConfigError::new("after", "must be finite and not negative"))
            }
            (false, Some(_)) => Err(ConfigError::new("after", "this metric takes no window")),
            _ => Ok(()),
        }
    }

    /// The claim checked against a finished run (a window that starts after the run's end
    /// measures nothing: the claim is reported as not holding, with a null value).
    pub fn check(&self, metrics: &RunMetrics) -> ClaimResult {
        let measured = measure(self.metric, self.after.unwrap_or(0.0), metrics);
        let (comparison, bound, pass) = match (self.above, self.below) {
            (Some(b), _) => ("above", b, measured > b),
            (None, Some(b)) => ("below", b, measured < b),
            (None, None) => ("below", f64::NAN, false),
        };
        ClaimResult {
            id: self.id.clone(),
            statement: self.statement.clone(),
            metric: self.metric,
            measured,
            comparison,
            bound,
            pass,
        }
    }
}

/// The value of `metric` on a finished run (NaN when the run cannot measure it).
pub fn measure(metric: ClaimMetric, after: f64, m: &RunMetrics) -> f64 {
    let series = m.series();
    let window = || series.iter().filter(move |p| p.time >= after);
    let summary = || m.summary();
    match metric {
        ClaimMetric::MinPairwiseDistance => series.iter().map(|p| p.min_distance).fold(f64::INFINITY, f64::min),
        ClaimMetric::SyncErrorFinal => series.last().map_or(f64::NAN, |p| p.sync_error),
        ClaimMetric::SyncErrorRatio => match (series.first(), series.last()) {
            (Some(a), Some(b)) if a.sync_error > 0.0 => b.sync_error / a.sync_error,
            _ => f64::NAN,
        },
        ClaimMetric::SyncErrorMaxAfter => window().map(|p| p.sync_error).fold(f64::NAN, f64::max),
        ClaimMetric::DisturbanceErrorMaxAfter => window().map(|p| p.disturbance_error).fold(f64::NAN, f64::max),
        ClaimMetric::MaxVelocityErrorFinal => summary().max_velocity_error_final,
        ClaimMetric::SaturatedFractionMean => {
            let f = summary().saturated_fraction;
            if f.is_empty() { f64::NAN } else { f.iter().sum::<f64>() / f.len() as f64 }
        }
    }
}
