//! P2: what `summary.json` reports of the slung load (key `payload`): cable tensions and
//! slack stretches, the closest drone, the load error and the envelopes (P2 eqs. (16)-(18)),
//! and P2 Table 4's MSEs.

use serde::Serialize;

/// `summary.json` lists at most this many slack stretches (the first ones); it counts all.
pub const MAX_SLACK_EVENTS: usize = 100;

/// One stretch of time during which a cable's tension was negative.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SlackEvent {
    /// cable (= drone) index
    pub cable: usize,
    /// first step with a negative tension [s]
    pub start: f64,
    /// first step taut again, or the last step of the run if it never was [s]
    pub end: f64,
    /// the most negative tension of the stretch [N]
    pub min_tension: f64,
}

/// What `summary.json` reports of the load (key `payload`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PayloadSummary {
    /// control steps watched
    pub samples: usize,
    /// smallest tension of any cable [N] (negative: a cable went slack)
    pub min_cable_tension: f64,
    /// steps with at least one slack cable
    pub slack_samples: usize,
    /// slack stretches of any cable over the run
    pub slack_event_count: usize,
    /// the first [`MAX_SLACK_EVENTS`] slack stretches, in order of start
    pub slack_events: Vec<SlackEvent>,
    /// largest `| |zeta_i - zeta_l| - L |` [m]
    pub max_cable_drift: f64,
    /// closest drone to the load [m]
    pub min_load_distance: f64,
    /// largest `|zeta_l - zeta_l^d|` [m] (null without a load reference)
    pub max_load_error: f64,
    /// root mean square of `|zeta_l - zeta_l^d|` [m]
    pub rms_load_error: f64,
    /// drone-steps with a position error on or outside its envelope (null without envelopes)
    pub position_envelope_violations: f64,
    /// drone-steps with an attitude error on or outside its envelope (null without envelopes)
    pub attitude_envelope_violations: f64,
    /// mean over drones and steps of `|zeta_l^d + delta_i - zeta_i|^2` [m^2] (P2 Table 4)
    pub position_mse: f64,
    /// mean over drones and steps of `|e_Theta|^2` [rad^2] (P2 Table 4)
    pub attitude_mse: f64,
}
