//! The `[[claims]]` entries of a scenario: a paper's claims, each a metric and a bound.

use serde::{Deserialize, Serialize};

use super::{PlantConfig, Scenario};
use crate::ConfigError;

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
    /// Whether the metric compares drones with each other (pairs, synchronisation), so that
    /// a one-drone team would meet it for want of a pair.
    pub fn needs_two_drones(self) -> bool {
        matches!(
            self,
            ClaimMetric::MinPairwiseDistance
                | ClaimMetric::MaxPairwiseDistance
                | ClaimMetric::SyncErrorFinal
                | ClaimMetric::SyncErrorRatio
                | ClaimMetric::SyncErrorMaxAfter
                | ClaimMetric::MaxVelocityErrorFinal
        )
    }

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

    /// Settling times: NaN means the value never stayed inside its band, a failure rather
    /// than a missing measurement.
    pub fn nan_means_never(self) -> bool {
        matches!(
            self,
            ClaimMetric::FormationErrorConvergenceTime
                | ClaimMetric::SlidingBandTime
                | ClaimMetric::ObserverSettlingTime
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

/// What a claim is expected to do on its scenario: the docs say which claims of a paper do
/// not reproduce, and the scenario marks them so that a change of verdict stands out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expected {
    /// the claim holds on this scenario (the default)
    #[default]
    Holds,
    /// the claim is known not to hold on this scenario; `expected_reason` says why
    Fails,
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
    /// whether the claim is expected to hold here (default) or to fail
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expected: Option<Expected>,
    /// why the claim is expected to fail (required with `expected = "fails"`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expected_reason: Option<String>,
}

impl ClaimConfig {
    /// Checks the claim's shape; paths are relative to this claim.
    pub fn validate(&self, s: &Scenario) -> Result<(), ConfigError> {
        if self.metric.needs_load() && !matches!(s.plant, PlantConfig::QuadrotorSlungLoad(_)) {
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
        self.validate_expected()?;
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

    /// `expected = "fails"` needs its reason, and a reason needs `expected = "fails"`.
    fn validate_expected(&self) -> Result<(), ConfigError> {
        let reason = self.expected_reason.as_deref().map(str::trim);
        match (self.expected.unwrap_or_default(), reason) {
            (Expected::Fails, None) => Err(ConfigError::new(
                "expected",
                "`expected = \"fails\"` needs `expected_reason`, the reason the claim does not hold here",
            )),
            (_, Some("")) => Err(ConfigError::new("expected_reason", "must not be empty")),
            (Expected::Holds, Some(_)) => {
                Err(ConfigError::new("expected_reason", "only a claim with `expected = \"fails\"` takes a reason"))
            }
            _ => Ok(()),
        }
    }
}
