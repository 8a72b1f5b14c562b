//! `[controller.dmpc]`: the horizon, weights and estimator of P1 Table 3's DMPC baseline.

use formation_core::observer::LeaderEstimatorParams;
use serde::{Deserialize, Serialize};

/// DMPC horizon, weights and estimator (P1 gives none of them: ours, docs/papers.md (P1)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DmpcConfig {
    /// leader consensus estimator
    pub estimator: LeaderEstimatorParams<f64>,
    /// prediction horizon `N` [steps], >= 1
    pub horizon: usize,
    /// prediction step `h` (inputs held over it) [s]
    pub step: f64,
    /// position-error weight `q_p` [1/m^2]
    pub position_weight: f64,
    /// velocity-error weight `q_v` [s^2/m^2]
    pub velocity_weight: f64,
    /// input weight `r` [s^4/m^2]
    pub input_weight: f64,
    /// multiplier of the last stage's error weights [-]
    #[serde(default = "ten")]
    pub terminal_weight: f64,
}

fn ten() -> f64 {
    10.0
}
