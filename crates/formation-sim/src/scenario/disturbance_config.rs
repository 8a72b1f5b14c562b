//! The scenario's `[disturbance]` section: explicit force disturbances `d_i` (P0, P1) and
//! the wind at each drone (mean + gusts + Dryden turbulence), and its checks.

use serde::{Deserialize, Serialize};

use super::agent_selector::AgentSelector;
use super::dryden_config::DrydenConfig;
use super::vector_profile::{VectorProfile, finite3};
use crate::ConfigError;

/// The scenario's `[disturbance]` section; the default is no disturbance at all.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceConfig {
    /// explicit force disturbances `d_i` [N], summed (`[[disturbance.forces]]`)
    #[serde(default)]
    pub forces: Vec<ForceDisturbance>,
    /// the wind at the drones [m/s] (`[disturbance.wind]`)
    #[serde(default)]
    pub wind: WindConfig,
}

/// The axes a force disturbance's profile is given in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceFrame {
    /// inertial `[x east, y north, z up]`
    #[default]
    Inertial,
    /// the drone's wind axes `[along the velocity, heading normal, path-angle normal]`: P0's
    /// `d_i = R_i d_i0` with `d_i0 = [d_V, d_chi, d_gamma]`, turning with the drone
    WindAxes,
}

impl ForceFrame {
    /// True for the default (not written out).
    pub fn is_inertial(&self) -> bool {
        *self == Self::Inertial
    }
}

/// One explicit force disturbance [N] (P0's `d_i`, P1's `d_i`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceDisturbance {
    /// the agents it acts on: `"all"` (default) or a list of indices, `[0, 3]`
    #[serde(default)]
    pub agents: AgentSelector,
    /// the force [N] as a function of time
    pub profile: VectorProfile,
    /// the axes of `profile`: `"inertial"` (default) or `"wind_axes"` (P0's `R_i d_i0`)
    #[serde(default, skip_serializing_if = "ForceFrame::is_inertial")]
    pub frame: ForceFrame,
}

/// The wind [m/s] in the inertial frame: `mean + sum(gusts(t)) + turbulence`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// constant wind [m/s] (x east, y north, z up), the same for every agent
    #[serde(default)]
    pub mean: [f64; 3],
    /// gusts [m/s], summed, the same for every agent: any [`VectorProfile`]
    #[serde(default)]
    pub gusts: Vec<VectorProfile>,
    /// Dryden turbulence, independent per agent (`[disturbance.wind.turbulence]`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turbulence: Option<DrydenConfig>,
}

impl DisturbanceConfig {
    /// Checks the section for `n_agents` agents; error paths are relative to it
    /// (`forces[1].agents[0]`, `forces[0].profile.duration`, `wind.turbulence.altitude`).
    pub fn validate(&self, n_agents: usize) -> Result<(), ConfigError> {
        for (i, force) in self.forces.iter().enumerate() {
            let at = format!("forces[{i}]");
            force.agents.validate(n_agents).map_err(|e| e.within("agents").within(&at))?;
            force.profile.validate().map_err(|e| e.within("profile").within(&at))?;
        }
        self.wind.validate().map_err(|e| e.within("wind"))
    }
}

impl WindConfig {
    /// Checks the wind; error paths are relative to it (`mean[2]`, `gusts[0].duration`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        finite3("mean", &self.mean)?;
        for (j, gust) in self.gusts.iter().enumerate() {
            gust.validate().map_err(|e| e.within(&format!("gusts[{j}]")))?;
        }
        match &self.turbulence {
            Some(turbulence) => turbulence.validate().map_err(|e| e.within("turbulence")),
            None => Ok(()),
        }
    }
}
