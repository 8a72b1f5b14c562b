//! The scenario's `[[faults]]` list: drone dropouts, link cuts, bursty or per-link loss,
//! sensor noise, outliers and non-finite readings (docs/faults.md), and the checks that look
//! only at the list, the agent count and the links.

use serde::{Deserialize, Serialize};

use super::agent_selector::AgentSelector;
use crate::ConfigError;

/// One fault of the run, active over its window `[from, until)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultConfig {
    /// a drone stops broadcasting (`silent`) or loses its controller (`controller`)
    Dropout {
        /// the drone (zero-based index)
        agent: usize,
        /// what it loses
        mode: DropoutMode,
        /// with `mode = "controller"`: the command applied in the window (default `zero`)
        #[serde(default)]
        command: HeldCommand,
        /// start of the window [s] (default 0)
        #[serde(default)]
        from: f64,
        /// end of the window [s] (default: the end of the run)
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until: Option<f64>,
    },
    /// the link `link[0] -> link[1]` (and back, with `both_directions`) carries nothing
    LinkCut {
        /// `[sender, receiver]`
        link: [usize; 2],
        /// also cut `link[1] -> link[0]`
        #[serde(default)]
        both_directions: bool,
        /// start of the window [s] (default 0)
        #[serde(default)]
        from: f64,
        /// end of the window [s] (default: the end of the run)
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until: Option<f64>,
    },
    /// Gilbert-Elliott bursts on every link (or the listed ones), drawn per message
    BurstLoss {
        /// `[sender, receiver]` pairs; left out, every link of the topology
        #[serde(default, skip_serializing_if = "Option::is_none")]
        links: Option<Vec<[usize; 2]>>,
        /// probability per message of going from the good to the bad state
        enter_bad: f64,
        /// probability per message of going from the bad back to the good state
        leave_bad: f64,
        /// loss probability of a message in the bad state (default 1)
        #[serde(default = "one")]
        loss_bad: f64,
        /// loss probability of a message in the good state (default 0)
        #[serde(default)]
        loss_good: f64,
        /// start of the window [s] (default 0)
        #[serde(default)]
        from: f64,
        /// end of the window [s] (default: the end of the run)
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until: Option<f64>,
    },
    /// independent loss on the listed links (every link when left out), on top of `[network]`
    LinkLoss {
        /// `[sender, receiver]` pairs; left out, every link of the topology
        #[serde(default, skip_serializing_if = "Option::is_none")]
        links: Option<Vec<[usize; 2]>>,
        /// loss probability per message
        probability: f64,
        /// start of the window [s] (default 0)
        #[serde(default)]
        from: f64,
        /// end of the window [s] (default: the end of the run)
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until: Option<f64>,
    },
    /// zero-mean Gaussian noise on every component of the readings
    SensorNoise {
        /// the drones whose readings are noisy (default all)
        #[serde(default)]
        agents: AgentSelector,
        /// which readings: `own` state, `received` messages, or `both` (default `own`)
        #[serde(default)]
        on: Reading,
        /// standard deviation on every position component [m]
        #[serde(default)]
        position_sigma: f64,
        /// standard deviation on every velocity component [m/s]
        #[serde(default)]
        velocity_sigma: f64,
        /// start of the window [s] (default 0)
        #[serde(default)]
        from: f64,
        /// end of the window [s] (default: the end of the run)
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until: Option<f64>,
    },
    /// with `probability` per reading, a jump of fixed size in a uniformly random direction
    Outliers {
        /// the drones whose readings jump (default all)
        #[serde(default)]
        agents: AgentSelector,
        /// which readings: `own`, `received` or `both` (default `own`)
        #[serde(default)]
        on: Reading,
        /// probability per reading (one own state, or one received message)
        probability: f64,
        /// size of the position jump [m]
        #[serde(default)]
        position_magnitude: f64,
        /// size of the velocity jump [m/s]
        #[serde(default)]
        velocity_magnitude: f64,
        /// start of the window [s] (default 0)
        #[serde(default)]
        from: f64,
        /// end of the window [s] (default: the end of the run)
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until: Option<f64>,
    },
    /// the position and velocity of a reading replaced by NaN or infinity at given times
    NonFinite {
        /// the drones whose readings break (default all)
        #[serde(default)]
        agents: AgentSelector,
        /// which readings: `own`, `received` or `both` (default `own`)
        #[serde(default)]
        on: Reading,
        /// the times [s]: the first control step at or after each
        times: Vec<f64>,
        /// `nan` (default) or `inf`
        #[serde(default)]
        value: NonFiniteValue,
    },
}

/// What a dropped-out drone loses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DropoutMode {
    /// its broadcasts reach nobody (receivers hold its last delivered message)
    Silent,
    /// its controller's output is not applied (see [`HeldCommand`])
    Controller,
}

/// The command of a drone whose controller dropped out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeldCommand {
    /// every number of the command zero, in the plant's own input variables (P0's wind-axis
    /// force: no thrust, lift or side force)
    #[default]
    Zero,
    /// the last command applied before the window, held
    Hold,
}

/// Which readings a reading fault corrupts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reading {
    /// the drone's own navigation state
    #[default]
    Own,
    /// every message it receives
    Received,
    /// both
    Both,
}

impl Reading {
    /// Whether the own state is corrupted.
    pub fn own(self) -> bool {
        matches!(self, Self::Own | Self::Both)
    }

    /// Whether received messages are corrupted.
    pub fn received(self) -> bool {
        matches!(self, Self::Received | Self::Both)
    }
}

/// The number a non-finite reading holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NonFiniteValue {
    /// NaN
    #[default]
    Nan,
    /// positive infinity
    Inf,
}

impl NonFiniteValue {
    /// The number.
    pub fn value(self) -> f64 {
        match self {
            Self::Nan => f64::NAN,
            Self::Inf => f64::INFINITY,
        }
    }
}

fn one() -> f64 {
    1.0
}

impl FaultConfig {
    /// The name of the kind, as the TOML spells it.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Dropout { .. } => "dropout",
            Self::LinkCut { .. } => "link_cut",
            Self::BurstLoss { .. } => "burst_loss",
            Self::LinkLoss { .. } => "link_loss",
            Self::SensorNoise { .. } => "sensor_noise",
            Self::Outliers { .. } => "outliers",
            Self::NonFinite { .. } => "non_finite",
        }
    }

    /// The window `[from, until)` [s] (`until` infinite: to the end of the run); `None` for
    /// `non_finite`, which acts at instants.
    pub fn window(&self) -> Option<(f64, f64)> {
        let (from, until) = match self {
            Self::Dropout { from, until, .. }
            | Self::LinkCut { from, until, .. }
            | Self::BurstLoss { from, until, .. }
            | Self::LinkLoss { from, until, .. }
            | Self::SensorNoise { from, until, .. }
            | Self::Outliers { from, until, .. } => (*from, *until),
            Self::NonFinite { .. } => return None,
        };
        Some((from, until.unwrap_or(f64::INFINITY)))
    }

    /// Checks the fault for `n_agents` drones whose directed links are `has_link(from, to)`;
    /// error paths are relative to the fault (`until`, `agents[1]`, `links[0]`).
    pub fn validate(&self, n_agents: usize, has_link: &dyn Fn(usize, usize) -> bool) -> Result<(), ConfigError> {
        if let Some((from, until)) = self.window() {
            check_window(from, until)?;
        }
        match self {
            Self::Dropout { agent, .. } => check_agent("agent", *agent, n_agents),
            Self::LinkCut { link, both_directions, .. } => {
                check_link("link", *link, n_agents, has_link)?;
                if *both_directions {
                    check_link("link", [link[1], link[0]], n_agents, has_link).map_err(|e| {
                        ConfigError::new(e.path, format!("{} (or set both_directions = false)", e.message))
                    })?;
                }
                Ok(())
            }
            Self::BurstLoss { links, enter_bad, leave_bad, loss_bad, loss_good, .. } => {
                check_links(links.as_deref(), n_agents, has_link)?;
                probability("enter_bad", *enter_bad)?;
                probability("leave_bad", *leave_bad)?;
                probability("loss_bad", *loss_bad)?;
                probability("loss_good", *loss_good)
            }
            Self::LinkLoss { links, probability: p, .. } => {
                check_links(links.as_deref(), n_agents, has_link)?;
                probability("probability", *p)
            }
            Self::SensorNoise { agents, position_sigma, velocity_sigma, .. } => {
                agents.validate(n_agents).map_err(|e| e.within("agents"))?;
                sizes(("position_sigma", *position_sigma), ("velocity_sigma", *velocity_sigma))
            }
            Self::Outliers { agents, probability: p, position_magnitude, velocity_magnitude, .. } => {
                agents.validate(n_agents).map_err(|e| e.within("agents"))?;
                probability("probability", *p)?;
                sizes(("position_magnitude", *position_magnitude), ("velocity_magnitude", *velocity_magnitude))
            }
            Self::NonFinite { agents, times, .. } => {
                agents.validate(n_agents).map_err(|e| e.within("agents"))?;
                check_times(times)
            }
        }
    }
}

/// `from` finite and `>= 0`, `until > from`.
fn check_window(from: f64, until: f64) -> Result<(), ConfigError> {
    if !(from.is_finite() && from >= 0.0) {
        return Err(ConfigError::new("from", format!("must be a finite time >= 0 s, got {from}")));
    }
    if until.is_nan() || until <= from {
        return Err(ConfigError::new(
            "until",
            format!("must be after `from` = {from} s, got {until}: the window would be empty"),
        ));
    }
    Ok(())
}

fn check_agent(key: &str, agent: usize, n_agents: usize) -> Result<(), ConfigError> {
    if agent >= n_agents {
        return Err(ConfigError::new(
            key,
            format!("agent index {agent} out of range: the scenario has {n_agents} agents"),
        ));
    }
    Ok(())
}

fn check_link(
    key: &str,
    [from, to]: [usize; 2],
    n_agents: usize,
    has_link: &dyn Fn(usize, usize) -> bool,
) -> Result<(), ConfigError> {
    for (k, agent) in [from, to].into_iter().enumerate() {
        check_agent(&format!("{key}[{k}]"), agent, n_agents)?;
    }
    if !has_link(from, to) {
        return Err(ConfigError::new(key, format!("the topology has no link {from} -> {to}")));
    }
    Ok(())
}

fn check_links(
    links: Option<&[[usize; 2]]>,
    n_agents: usize,
    has_link: &dyn Fn(usize, usize) -> bool,
) -> Result<(), ConfigError> {
    let Some(links) = links else { return Ok(()) };
    if links.is_empty() {
        return Err(ConfigError::new(
            "links",
            "the empty list selects no link: list [sender, receiver] pairs or leave `links` out for every link",
        ));
    }
    for (k, link) in links.iter().enumerate() {
        check_link(&format!("links[{k}]"), *link, n_agents, has_link)?;
        if links[..k].contains(link) {
            return Err(ConfigError::new(
                format!("links[{k}]"),
                format!("link {} -> {} is listed twice", link[0], link[1]),
            ));
        }
    }
    Ok(())
}

fn probability(key: &str, p: f64) -> Result<(), ConfigError> {
    if !(0.0..=1.0).contains(&p) {
        return Err(ConfigError::new(key, format!("is a probability: must lie in [0, 1], got {p}")));
    }
    Ok(())
}

/// Two finite sizes `>= 0`, not both zero (the fault would do nothing).
fn sizes(a: (&str, f64), b: (&str, f64)) -> Result<(), ConfigError> {
    for (key, v) in [a, b] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(ConfigError::new(key, format!("must be finite and >= 0, got {v}")));
        }
    }
    if a.1 == 0.0 && b.1 == 0.0 {
        return Err(ConfigError::new(a.0, format!("`{}` and `{}` are both 0: the fault would do nothing", a.0, b.0)));
    }
    Ok(())
}

fn check_times(times: &[f64]) -> Result<(), ConfigError> {
    if times.is_empty() {
        return Err(ConfigError::new("times", "no time given: list the times [s] of the non-finite readings"));
    }
    for (k, t) in times.iter().enumerate() {
        if !(t.is_finite() && *t >= 0.0) {
            return Err(ConfigError::new(format!("times[{k}]"), format!("must be a finite time >= 0 s, got {t}")));
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct Holder {
        faults: Vec<FaultConfig>,
    }

    fn parse(text: &str) -> Vec<FaultConfig> {
        toml::from_str::<Holder>(text).unwrap().faults
    }

    #[test]
    fn reads_every_kind_with_its_defaults() {
        let f = parse(
            "[[faults]]\nkind = \"dropout\"\nagent = 2\nmode = \"silent\"\nfrom = 5.0\nuntil = 9.0\n\
             [[faults]]\nkind = \"burst_loss\"\nenter_bad = 0.1\nleave_bad = 0.5\n\
             [[faults]]\nkind = \"non_finite\"\ntimes = [1.0]\n",
        );
        assert_eq!(f[0].window(), Some((5.0, 9.0)));
        assert!(
            matches!(f[1], FaultConfig::BurstLoss { loss_bad, loss_good, links: None, .. } if loss_bad == 1.0 && loss_good == 0.0)
        );
        assert_eq!(f[1].window(), Some((0.0, f64::INFINITY)));
        assert!(matches!(&f[2], FaultConfig::NonFinite { on: Reading::Own, value: NonFiniteValue::Nan, .. }));
        assert!(
            toml::from_str::<Holder>("[[faults]]\nkind = \"dropout\"\nagent = 1\nmode = \"silent\"\nspeed = 3\n")
                .is_err()
        );
    }

    #[test]
    fn validation_names_the_key() {
        let links = |a: usize, b: usize| a + 1 == b;
        let check = |text: &str| parse(text)[0].validate(4, &links).unwrap_err().path;
        assert_eq!(check("[[faults]]\nkind = \"dropout\"\nagent = 4\nmode = \"silent\"\n"), "agent");
        assert_eq!(
            check("[[faults]]\nkind = \"dropout\"\nagent = 1\nmode = \"silent\"\nfrom = 3.0\nuntil = 2.0\n"),
            "until"
        );
        assert_eq!(check("[[faults]]\nkind = \"link_cut\"\nlink = [1, 0]\n"), "link");
        assert_eq!(check("[[faults]]\nkind = \"link_cut\"\nlink = [0, 1]\nboth_directions = true\n"), "link");
        assert_eq!(check("[[faults]]\nkind = \"burst_loss\"\nenter_bad = 1.5\nleave_bad = 0.5\n"), "enter_bad");
        assert_eq!(
            check("[[faults]]\nkind = \"link_loss\"\nlinks = [[0, 1], [2, 7]]\nprobability = 0.1\n"),
            "links[1][1]"
        );
        assert_eq!(check("[[faults]]\nkind = \"sensor_noise\"\nagents = [0, 9]\nposition_sigma = 1.0\n"), "agents[1]");
        assert_eq!(check("[[faults]]\nkind = \"sensor_noise\"\n"), "position_sigma");
        assert_eq!(
            check("[[faults]]\nkind = \"outliers\"\nprobability = -0.1\nposition_magnitude = 1.0\n"),
            "probability"
        );
        assert_eq!(check("[[faults]]\nkind = \"non_finite\"\ntimes = [1.0, -2.0]\n"), "times[1]");
    }
}
