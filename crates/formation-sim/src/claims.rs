//! A paper's claims, declared in the scenario (`[[claims]]`) and checked against the run.

use serde::Serialize;

use crate::metrics::{RunMetrics, SeriesPoint};
use crate::run_status::{RunState, RunStatus};
pub use crate::scenario::claim_config::{ClaimConfig, ClaimMetric, Expected};

/// What a claim's check says about the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// the measured value lies on the claimed side of the bound
    Holds,
    /// it does not
    Fails,
    /// the run cannot tell: it did not complete, the window is empty or nothing was measured
    NotEvaluated,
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
    /// whether the claim holds on this run (`verdict` is `holds`)
    pub pass: bool,
    /// holds, fails or not evaluated
    pub verdict: Verdict,
    /// why the verdict is `not_evaluated` (or a failure without a value), else null
    pub reason: Option<String>,
    /// what the scenario expects of the claim
    pub expected: Expected,
    /// why the claim is expected to fail (null when it is expected to hold)
    pub expected_reason: Option<String>,
    /// the verdict differs from `expected`: a claim expected to hold that does not, or a
    /// claim expected to fail that holds
    pub regression: bool,
    /// what the run adds to the measured value (P3's obstacle claim: the drones that
    /// entered an obstacle); left out when nothing
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// start of the claim's window [s], to tell an empty window
    #[serde(skip)]
    pub after: Option<f64>,
}

impl ClaimResult {
    /// Sets the verdict, its reason and `regression` for a run that stopped with `status`
    /// (from the measured value alone, so judging again gives the same result).
    pub fn judge(&mut self, status: &RunStatus) {
        let (verdict, reason) = self.verdict_on(status);
        self.verdict = verdict;
        self.reason = reason;
        self.pass = verdict == Verdict::Holds;
        self.regression = match self.expected {
            Expected::Holds => verdict != Verdict::Holds,
            Expected::Fails => verdict == Verdict::Holds,
        };
    }

    fn verdict_on(&self, status: &RunStatus) -> (Verdict, Option<String>) {
        let not_evaluated = |why: String| (Verdict::NotEvaluated, Some(why));
        if status.state != RunState::Completed {
            return not_evaluated(format!("run {} at t = {:.3} s", status.state.name(), status.time));
        }
        if let Some(a) = self.after.filter(|a| *a >= status.time) {
            return not_evaluated(format!("window after t = {a} s is empty"));
        }
        if !self.measured.is_finite() {
            if self.metric.nan_means_never() {
                return (Verdict::Fails, Some("never settled inside its band".to_string()));
            }
            return not_evaluated("the run gives no finite value for this metric".to_string());
        }
        let holds = match self.comparison {
            "above" => self.measured > self.bound,
            _ => self.measured < self.bound,
        };
        if holds { (Verdict::Holds, None) } else { (Verdict::Fails, None) }
    }
}

impl ClaimConfig {
    /// The claim checked against a finished run (a window that starts after the run's end
    /// measures nothing: `ClaimResult::judge` reports it as not evaluated).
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

    /// The claim against a measured value, judged as on a completed run that reached the
    /// end of its window (the summary judges it again with the run's status).
    pub fn check_measured(&self, measured: f64) -> ClaimResult {
        let (comparison, bound) = match (self.above, self.below) {
            (Some(b), _) => ("above", b),
            (None, Some(b)) => ("below", b),
            (None, None) => ("below", f64::NAN),
        };
        let mut result = ClaimResult {
            id: self.id.clone(),
            statement: self.statement.clone(),
            metric: self.metric,
            measured,
            comparison,
            bound,
            pass: false,
            verdict: Verdict::NotEvaluated,
            reason: None,
            expected: self.expected.unwrap_or_default(),
            expected_reason: self.expected_reason.clone(),
            regression: false,
            note: None,
            after: self.after,
        };
        result.judge(&RunStatus::completed(f64::INFINITY));
        result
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

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(metric: ClaimMetric, below: f64) -> ClaimConfig {
        ClaimConfig {
            id: "C".into(),
            statement: "s".into(),
            metric,
            after: None,
            band: None,
            above: None,
            below: Some(below),
            expected: None,
            expected_reason: None,
        }
    }

    #[test]
    fn a_value_on_the_claimed_side_holds_and_one_beyond_fails() {
        let c = claim(ClaimMetric::SyncErrorFinal, 1.0);
        let r = c.check_measured(0.5);
        assert_eq!((r.verdict, r.pass, r.regression), (Verdict::Holds, true, false));
        let r = c.check_measured(2.0);
        assert_eq!((r.verdict, r.pass, r.regression), (Verdict::Fails, false, true));
    }

    #[test]
    fn a_missing_value_is_not_evaluated_but_a_band_never_entered_fails() {
        let r = claim(ClaimMetric::SyncErrorFinal, 1.0).check_measured(f64::NAN);
        assert_eq!((r.verdict, r.pass), (Verdict::NotEvaluated, false));
        assert!(r.reason.is_some());
        let r = claim(ClaimMetric::SlidingBandTime, 10.0).check_measured(f64::NAN);
        assert_eq!((r.verdict, r.pass), (Verdict::Fails, false));
        assert_eq!(r.reason.as_deref(), Some("never settled inside its band"));
    }

    #[test]
    fn an_empty_window_or_an_incomplete_run_is_not_evaluated() {
        let mut c = claim(ClaimMetric::SyncErrorMaxAfter, 1.0);
        c.after = Some(100.0);
        let mut r = c.check_measured(0.5);
        r.judge(&RunStatus::completed(60.0));
        assert_eq!(r.verdict, Verdict::NotEvaluated);
        assert_eq!(r.reason.as_deref(), Some("window after t = 100 s is empty"));
        r.judge(&RunStatus::completed(200.0));
        assert_eq!(r.verdict, Verdict::Holds);
        r.judge(&RunStatus::diverged(107.49, "agent 8: stall"));
        assert_eq!((r.verdict, r.pass), (Verdict::NotEvaluated, false));
        assert_eq!(r.reason.as_deref(), Some("run diverged at t = 107.490 s"));
        r.judge(&RunStatus::interrupted(5.0, "stopped"));
        assert_eq!(r.reason.as_deref(), Some("run interrupted at t = 5.000 s"));
    }

    #[test]
    fn an_expected_failure_is_a_regression_only_when_it_holds() {
        let mut c = claim(ClaimMetric::SyncErrorFinal, 1.0);
        c.expected = Some(Expected::Fails);
        c.expected_reason = Some("the docs say so".into());
        let r = c.check_measured(2.0);
        assert_eq!((r.verdict, r.regression), (Verdict::Fails, false));
        assert!(!c.check_measured(f64::NAN).regression, "not evaluated is no regression of an expected failure");
        let r = c.check_measured(0.5);
        assert_eq!((r.verdict, r.regression), (Verdict::Holds, true));
    }
}
