//! A paper's claims, declared in the scenario (`[[claims]]`) and checked against the run.

use serde::Serialize;

use crate::metrics::{RunMetrics, SeriesPoint};
pub use crate::scenario::claim_config::{ClaimConfig, ClaimMetric};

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
    /// The claim checked against a finished run (a window that starts after the run's end
    /// measures nothing: the claim is reported as not holding, with a null value).
    pub fn check(&self, metrics: &RunMetrics) -> ClaimResult {
        self.check_measured(measure(self.metric, self.after.unwrap_or(0.0), self.band.unwrap_or(0.0), metrics))
    }

    /// P3: the claim checked against a run's fencing figures, if its metric is one of them.
    pub fn check_fencing(&self, f: &crate::metrics::FencingSummary) -> Option<ClaimResult> {
        let measured = match self.metric {
            ClaimMetric::FencingErrorFinal => f.final_fencing_error,
            ClaimMetric::FencingErrorLateMax => f.late_max_fencing_error,
            ClaimMetric::MaxPairwiseDistance => f.max_pair_distance,
            ClaimMetric::MinObstacleClearance => f.min_obstacle_clearance,
            ClaimMetric::SpeedErrorFinal => f.final_speed_error,
            ClaimMetric::ObserverSettlingTime => f.observer_settling_time,
            _ => return None,
        };
        Some(self.check_measured(measured))
    }

    /// P2: the claim checked against a run's load figures, if its metric is one of them.
    pub fn check_payload(&self, p: &crate::metrics::PayloadSummary) -> Option<ClaimResult> {
        let measured = match self.metric {
            ClaimMetric::EnvelopeViolations => p.position_envelope_violations + p.attitude_envelope_violations,
            ClaimMetric::MinLoadDistance => p.min_load_distance,
            ClaimMetric::MinCableTension => p.min_cable_tension,
            ClaimMetric::LoadErrorMax => p.max_load_error,
            ClaimMetric::PositionMse => p.position_mse,
            ClaimMetric::AttitudeMse => p.attitude_mse,
            _ => return None,
        };
        Some(self.check_measured(measured))
    }

    /// The claim against a measured value.
    pub fn check_measured(&self, measured: f64) -> ClaimResult {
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
pub fn measure(metric: ClaimMetric, after: f64, band: f64, m: &RunMetrics) -> f64 {
    let f = m.formation();
    let on_formation = |g: &dyn Fn(&crate::metrics::FormationMetrics) -> f64| f.map_or(f64::NAN, g);
    let folds = m.folds();
    let window = || m.series().iter().filter(move |p| p.time >= after);
    let after_max = |pick: fn(&SeriesPoint) -> f64, watched: fn((f64, f64)) -> f64| {
        folds.maxima_after(after).map_or_else(|| window().map(pick).fold(f64::NAN, f64::max), watched)
    };
    let summary = || m.summary();
    match metric {
        // P3's metrics come from the fencing figures (`ClaimConfig::check_fencing`)
        ClaimMetric::FencingErrorFinal
        | ClaimMetric::FencingErrorLateMax
        | ClaimMetric::MaxPairwiseDistance
        | ClaimMetric::MinObstacleClearance
        | ClaimMetric::SpeedErrorFinal
        | ClaimMetric::ObserverSettlingTime => f64::NAN,
        // P2's from the load figures (`ClaimConfig::check_payload`)
        ClaimMetric::EnvelopeViolations
        | ClaimMetric::MinLoadDistance
        | ClaimMetric::MinCableTension
        | ClaimMetric::LoadErrorMax
        | ClaimMetric::PositionMse
        | ClaimMetric::AttitudeMse => f64::NAN,
        ClaimMetric::MinPairwiseDistance => folds.min_distance(),
        ClaimMetric::SyncErrorFinal => folds.last().map_or(f64::NAN, |p| p.sync_error),
        ClaimMetric::SyncErrorRatio => match (folds.first(), folds.last()) {
            (Some(a), Some(b)) if a.sync_error > 0.0 => b.sync_error / a.sync_error,
            _ => f64::NAN,
        },
        ClaimMetric::SyncErrorMaxAfter => after_max(|p| p.sync_error, |(sync, _)| sync),
        ClaimMetric::DisturbanceErrorMaxAfter => after_max(|p| p.disturbance_error, |(_, d)| d),
        ClaimMetric::MaxVelocityErrorFinal => summary().max_velocity_error_final,
        ClaimMetric::SaturatedFractionMean => {
            let f = summary().saturated_fraction;
            if f.is_empty() { f64::NAN } else { f.iter().sum::<f64>() / f.len() as f64 }
        }
        ClaimMetric::FormationErrorConvergenceTime => {
            on_formation(&|f| f.settling_time(band, |p| p.max_position_error))
        }
        ClaimMetric::SlidingBandTime => on_formation(&|f| f.settling_time(band, |p| p.max_sliding)),
        ClaimMetric::FormationErrorMaxAfter => on_formation(&|f| f.max_after(after, |p| p.max_position_error)),
        ClaimMetric::FormationErrorFinal => on_formation(&|f| f.summary().position_error_final),
        ClaimMetric::HamiltonianRatio => on_formation(&|f| {
            let s = f.summary();
            s.hamiltonian_final / s.hamiltonian_initial
        }),
        ClaimMetric::LimitTimeFractionMax => {
            on_formation(&|f| f.limit_time_fraction().iter().map(|(_, x)| *x).fold(0.0, f64::max))
        }
    }
}
