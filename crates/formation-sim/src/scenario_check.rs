//! Checks across sections: what makes a run meaningless is refused before it starts. The
//! checks need the kinds (building every controller, resolving `[safety]`), the world and
//! the network, so they sit above them; `Scenario::from_toml` and `validated` run them.

use std::path::Path;

use formation_core::Vec3;

use crate::ConfigError;
use crate::kinds::{ControllerKind, agent_context, controller_kind, plant_kind, safety_settings};
use crate::scenario::locate::{location_of, span_of_path};
use crate::scenario::{Scenario, ScenarioError};

/// Every check of the scenario, each error with its key path from the document root.
pub fn validate(s: &Scenario) -> Result<(), ConfigError> {
    if s.name.trim().is_empty() {
        return Err(ConfigError::new("name", "must not be empty"));
    }
    s.simulation.validate().map_err(|e| e.within("simulation"))?;
    s.plant.validate().map_err(|e| e.within("plant"))?;
    s.sensing.validate().map_err(|e| e.within("sensing"))?;
    if s.agents.is_empty() {
        return Err(ConfigError::new("agents", "the scenario has no agents"));
    }
    if s.agents.len() > u16::MAX as usize {
        return Err(ConfigError::new("agents", format!("at most {} agents", u16::MAX)));
    }
    for (i, a) in s.agents.iter().enumerate() {
        a.validate().map_err(|e| e.within(&format!("agents[{i}]")))?;
    }
    // before anything that builds the links or the histories
    crate::memory_estimate::check_memory(s)?;
    let kind = controller_kind(&s.controller)?;
    check_initial_separation(s, &*kind)?;
    s.network.validate(s.agents.len(), s.simulation.duration).map_err(|e| e.within("network"))?;
    s.disturbance.validate(s.agents.len()).map_err(|e| e.within("disturbance"))?;
    plant_kind(&s.plant).check(s)?;
    kind.check(s)?;
    check_claims_have_pairs(s)?;
    check_leader(s, &*kind)?;
    check_world_extensions(s, &*kind)?;
    check_faults(s)?;
    let key = s.controller.key();
    for i in 0..s.agents.len() {
        kind.build(&agent_context(s, &key, i))?;
    }
    safety_settings(s, &*kind)?;
    if let Some(c) = &s.compare {
        c.validate(s, validate).map_err(|e| e.within("compare"))?;
    }
    if kind.needs_strong_connectivity() {
        check_strong_connectivity(s)?;
    }
    for (i, c) in s.claims.iter().enumerate() {
        c.validate(s).map_err(|e| e.within(&format!("claims[{i}]")))?;
    }
    Ok(())
}

/// P1: a leader section for leader-following controllers, every drone hearing a pinned one.
fn check_leader(s: &Scenario, kind: &dyn ControllerKind) -> Result<(), ConfigError> {
    let n = s.agents.len();
    if let Some(l) = &s.leader {
        l.validate(n).map_err(|e| e.within("leader"))?;
    }
    if !kind.follows_leader() {
        return Ok(());
    }
    let Some(leader) = &s.leader else {
        return Err(ConfigError::new(
            "leader",
            format!(
                "`{}` follows a virtual leader: add a `[leader]` section (position, speed, heading_deg, pinned)",
                s.controller.name()
            ),
        ));
    };
    let links = s.network.topology.links(n).map_err(|e| e.within("network.topology"))?;
    let hears = crate::network::reaches(n, &links, &leader.pinned);
    if let Some(i) = hears.iter().position(|h| !h) {
        return Err(ConfigError::new(
            "network.topology",
            format!(
                "drone {i} cannot reach a pinned drone ({:?}) through the communication graph: its leader estimate would never converge (P1 section 2.2 needs every drone connected to L)",
                leader.pinned
            ),
        ));
    }
    Ok(())
}

/// No two drones start within the kind's start separation (its safety distance, P3's `2 r_in`).
fn check_initial_separation(s: &Scenario, kind: &dyn ControllerKind) -> Result<(), ConfigError> {
    let Some(d) = kind.start_separation() else { return Ok(()) };
    let positions: Vec<Vec3<f64>> = s.agents.iter().map(|a| a.initial_position()).collect();
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            let r = (positions[i] - positions[j]).norm();
            if r <= d {
                return Err(ConfigError::new(
                    format!("agents[{j}].position"),
                    format!("agents {i} and {j} start {r:.2} m apart, inside the safety distance {d} m"),
                ));
            }
        }
    }
    Ok(())
}

fn check_strong_connectivity(s: &Scenario) -> Result<(), ConfigError> {
    let n = s.agents.len();
    if n < 2 {
        return Ok(());
    }
    let links = s.network.topology.links(n).map_err(|e| e.within("network.topology"))?;
    if !crate::network::is_strongly_connected(n, &links) {
        return Err(ConfigError::new(
            "network.topology",
            format!(
                "the communication graph is not strongly connected, which `{}` needs (P0 Theorem 2): every drone must reach every other through directed links",
                s.controller.name()
            ),
        ));
    }
    Ok(())
}

/// The target and obstacles well formed, every drone's body clear of every obstacle at the start.
fn check_world_extensions(s: &Scenario, kind: &dyn ControllerKind) -> Result<(), ConfigError> {
    if let Some(t) = &s.target {
        t.validate().map_err(|e| e.within("target"))?;
    }
    let obstacles = crate::world::Obstacles::new(&s.obstacles).map_err(|e| e.within("obstacles"))?;
    let body = kind.body_radius();
    for (i, a) in s.agents.iter().enumerate() {
        let p: Vec3<f64> = a.initial_position();
        for k in 0..obstacles.len() {
            let d = obstacles.signed_distance(k, &p);
            if d <= body {
                return Err(ConfigError::new(
                    format!("obstacles[{k}]"),
                    format!(
                        "obstacle {k} contains the start of agent {i} (its body of radius {body} m reaches {:.2} m into it)",
                        body - d
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Every `[[faults]]` entry against the agents and the links of the topology.
fn check_faults(s: &Scenario) -> Result<(), ConfigError> {
    if s.faults.is_empty() {
        return Ok(());
    }
    let n = s.agents.len();
    let links = s.network.topology.links(n).map_err(|e| e.within("network.topology"))?;
    let has_link = |from: usize, to: usize| links.iter().any(|e| e.from == from && e.to == to);
    for (k, f) in s.faults.iter().enumerate() {
        f.validate(n, &has_link).map_err(|e| e.within(&format!("faults[{k}]")))?;
    }
    Ok(())
}

/// A claim on pairs of drones (separation, synchronisation) refused on a one-drone team:
/// it would hold for want of a pair.
fn check_claims_have_pairs(s: &Scenario) -> Result<(), ConfigError> {
    if s.agents.len() >= 2 {
        return Ok(());
    }
    match s.claims.iter().position(|c| c.metric.needs_two_drones()) {
        Some(k) => Err(ConfigError::new(
            format!("claims[{k}].metric"),
            "this metric compares drones with each other: the scenario needs at least two `[[agents]]`",
        )),
        None => Ok(()),
    }
}

impl Scenario {
    /// Reads and validates the scenario at `path`.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|source| ScenarioError::Io { path: path.to_path_buf(), source })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Parses and validates scenario `text`; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Self::parse(text, file)?.validated(text, file)
    }

    /// Validates a scenario built in code (`text` locates errors when given).
    pub fn validated(self, text: &str, file: &str) -> Result<Self, ScenarioError> {
        match validate(&self) {
            Ok(()) => Ok(self),
            Err(e) => {
                let offset = span_of_path(text, &e.path).map_or(0, |s| s.start);
                let at = location_of(text, offset);
                Err(ScenarioError::Invalid {
                    file: file.to_string(),
                    key: e.path,
                    line: at.line,
                    column: at.column,
                    message: e.message,
                })
            }
        }
    }
}
