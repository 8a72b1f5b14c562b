//! The whole scenario file.

use serde::{Deserialize, Serialize};

use super::claim_config::ClaimConfig;
use super::compare_config::CompareConfig;
use super::disturbance_config::DisturbanceConfig;
use super::fault_config::FaultConfig;
use super::network_config::NetworkConfig;
use super::obstacle_config::ObstacleConfig;
use super::safety_config::SafetyConfig;
use super::target_config::TargetConfig;
use super::{AgentConfig, ControllerConfig, LeaderConfig, PlantConfig, SensingConfig, SimulationSettings};

/// A scenario: what to simulate, with what, and which claims to check.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// short name, used for output folders
    pub name: String,
    /// one-line description shown by `formation list`
    #[serde(default)]
    pub description: String,
    /// the paper it reproduces (`P0` ... `P4`), if any
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paper: Option<String>,
    /// time, integration, seed, recording
    pub simulation: SimulationSettings,
    /// the vehicle model
    pub plant: PlantConfig,
    /// the drones
    pub agents: Vec<AgentConfig>,
    /// the on-board controller
    pub controller: ControllerConfig,
    /// the virtual leader and the drones pinned to it (P1)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leader: Option<LeaderConfig>,
    /// on-board neighbour sensing
    #[serde(default)]
    pub sensing: SensingConfig,
    /// the communication network
    pub network: NetworkConfig,
    /// forces and wind
    #[serde(default)]
    pub disturbance: DisturbanceConfig,
    /// the paper's claims, checked at the end of the run
    #[serde(default)]
    pub claims: Vec<ClaimConfig>,
    /// alternative controllers for `formation compare` (P1 Table 3 and later papers' baselines)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<CompareConfig>,
    /// P3: the uncooperative target the swarm fences
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<TargetConfig>,
    /// P3: convex obstacles (`[[obstacles]]`)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleConfig>,
    /// the CBF safety filter around every drone's controller (docs/safety.md)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety: Option<SafetyConfig>,
    /// drone dropouts, link cuts, loss bursts, noisy or broken readings (`[[faults]]`, docs/faults.md)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultConfig>,
}
