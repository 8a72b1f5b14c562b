//! The `[network]` section of a scenario: graph, delays, loss, broadcast rate, history.

use serde::{Deserialize, Serialize};

use super::delay_profile::DelayProfile;
use super::topology_config::TopologyConfig;

/// The communication network of a scenario: graph, delays, loss, broadcast rate, history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkConfig {
    /// the directed communication graph and its weights `c_ij`
    pub topology: TopologyConfig,
    /// delay `T_ij(t)` of every link without an entry in `link_delays` (default: none)
    #[serde(default)]
    pub delay: DelayProfile,
    /// per-link delay overrides
    #[serde(default)]
    pub link_delays: Vec<LinkDelay>,
    /// probability that one message on one link is lost (Bernoulli), in `[0, 1)` [-]
    #[serde(default)]
    pub loss_probability: f64,
    /// time between two broadcasts of an agent [s], > 0
    #[serde(default = "default_message_period")]
    pub message_period: f64,
    /// how far back each sender's broadcasts are kept [s]; must cover the longest delay
    #[serde(default = "default_history")]
    pub history: f64,
}

/// The delay of one link, overriding the network's default `delay`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkDelay {
    /// index of the sending agent `j`
    pub from: usize,
    /// index of the receiving agent `i`
    pub to: usize,
    /// the delay `T_ij(t)` of this link
    pub delay: DelayProfile,
}

fn default_message_period() -> f64 {
    0.01
}

fn default_history() -> f64 {
    30.0
}

impl NetworkConfig {
    /// The delay profile of link `from -> to` (its override, or the default `delay`).
    pub fn delay_of(&self, from: usize, to: usize) -> &DelayProfile {
        self.link_delays.iter().find(|d| d.from == from && d.to == to).map_or(&self.delay, |d| &d.delay)
    }
}
