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
    /// P1: time after which `max_i |p_i - p_L - delta_i|` stays below `band` [s] (NaN: never)
    FormationErrorConvergenceTime,
    /// P1: time after which `max_i |sigma_i|` stays below `band` [s] (NaN: never)
    SlidingBandTime,
    /// P1: `max_{t >= after} max_i |p_i - p_L - delta_i|` [m]
    FormationErrorMaxAfter,
    /// P1: `max_i |p_i - p_L - delta_i|` at the end [m]
    FormationErrorFinal,
    /// P1: `sum_i H_smc,i(T) / sum_i H_smc,i(0)` [-]
    HamiltonianRatio,
    /// P1: largest fraction of agent-ticks spent at any one Table 1 limit [-]
    LimitTimeFractionMax,
    /// P3: fencing error `H(p)` at the end [m]
    FencingErrorFinal,
    /// P3: `max H(p)` over the last 10 % of the run [m]
    FencingErrorLateMax,
    /// P3: `max_t max_{i<j} |p_ij|` [m]
    MaxPairwiseDistance,
    /// P3: smallest centre-to-surface distance to any obstacle [m]
    MinObstacleClearance,
    /// P3: `max_i |q_i - V_T|` at the end [m/s]
    SpeedErrorFinal,
    /// P3: time after which every observer's velocity error stays below 0.1 m/s [s]
    ObserverSettlingTime,
    /// P2: drone-steps with a position or attitude error on or outside its envelope [-]
    EnvelopeViolations,
    /// P2: closest any drone came to the load [m]
    MinLoadDistance,
    /// P2: smallest tension of any cable over the run [N] (below 0: a cable went slack)
    MinCableTension,
    /// P2: largest `|zeta_l - zeta_l^d|`, the load against its reference [m]
    LoadErrorMax,
    /// P2 Table 4: mean over drones and steps of `|zeta_l^d + delta_i - zeta_i|^2` [m^2]
    PositionMse,
    /// P2 Table 4: mean over drones and steps of the squared attitude error [rad^2]
    AttitudeMse,
}

impl ClaimMetric {
    fn needs_after(self) -> bool {
        matches!(
            self,
            ClaimMetric::SyncErrorMaxAfter
                | ClaimMetric::DisturbanceErrorMaxAfter
                | ClaimMetric::FormationErrorMaxAfter
        )
    }

    fn needs_load(self) -> bool {
        matches!(
            self,
            ClaimMetric::EnvelopeViolations
                | ClaimMetric::MinLoadDistance
                | ClaimMetric::MinCableTension
                | ClaimMetric::LoadErrorMax
                | ClaimMetric::PositionMse
                | ClaimMetric::AttitudeMse
        )
    }

    fn needs_band(self) -> bool {
        matches!(self, ClaimMetric::FormationErrorConvergenceTime | ClaimMetric::SlidingBandTime)
    }

    fn needs_leader(self) -> bool {
        matches!(
            self,
            ClaimMetric::FormationErrorConvergenceTime
                | ClaimMetric::SlidingBandTime
                | ClaimMetric::FormationErrorMaxAfter
                | ClaimMetric::FormationErrorFinal
                | ClaimMetric::HamiltonianRatio
                | ClaimMetric::LimitTimeFractionMax
        )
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
    /// the band of `*_convergence_time` / `sliding_band_time` metrics [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band: Option<f64>,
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
    pub fn validate(&self, s: &Scenario) -> Result<(), ConfigError> {
        if self.metric.needs_load() && !matches!(s.plant, crate::scenario::PlantConfig::QuadrotorSlungLoad(_)) {
            return Err(ConfigError::new(
                "metric",
                "this metric measures a slung load: it needs `[plant.quadrotor_slung_load]`",
            ));
        }
        if self.metric.needs_leader() && s.leader.is_none() {
            return Err(ConfigError::new("metric", "this metric measures against the virtual leader: add `[leader]`"));
        }
        match (self.metric.needs_band(), self.band) {
            (true, None) => return Err(ConfigError::new("band", "this metric needs `band` [m]")),
            (true, Some(b)) if !(b.is_finite() && b > 0.0) => {
                return Err(ConfigError::new("band", "must be finite and positive"));
            }
            (false, Some(_)) => return Err(ConfigError::new("band", "this metric takes no band")),
            _ => {}
        }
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
    pub fn check_payload(&self, p: &crate::payload_watch::PayloadSummary) -> Option<ClaimResult> {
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
    let series = m.series();
    let window = || series.iter().filter(move |p| p.time >= after);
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
