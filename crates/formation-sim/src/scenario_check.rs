//! Checks across sections: what makes a run meaningless is refused before it starts. The
//! checks need the kinds (building every controller, resolving `[safety]`), the world and
//! the network, so they sit above them; `Scenario::from_toml` and `validated` run them.

use std::path::Path;

use formation_core::Vec3;

use crate::ConfigError;
use crate::kinds::{ControllerKind, agent_context, controller_kind, safety_settings};
use crate::scenario::disturbance_config::WindConfig;
use crate::scenario::locate::{location_of, span_of_path};
use crate::scenario::{PlantConfig, Scenario, ScenarioError};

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
    let kind = controller_kind(&s.controller)?;
    check_plant_start(s)?;
    check_initial_separation(s, &*kind)?;
    s.network.validate(s.agents.len(), s.simulation.duration).map_err(|e| e.within("network"))?;
    s.disturbance.validate(s.agents.len()).map_err(|e| e.within("disturbance"))?;
    if matches!(
        s.plant,
        PlantConfig::DoubleIntegrator(_) | PlantConfig::Quadrotor(_) | PlantConfig::QuadrotorSlungLoad(_)
    ) && !is_calm(&s.disturbance.wind)
    {
        return Err(ConfigError::new(
            "disturbance.wind",
            format!(
                "the {} has no aerodynamics, so wind cannot act on it: give the disturbance as `forces`",
                s.plant.name().replace('_', " ")
            ),
        ));
    }
    if matches!(s.plant, PlantConfig::KinematicFixedWing(_)) && !is_calm(&s.disturbance.wind) {
        return Err(ConfigError::new(
            "disturbance.wind",
            "the kinematic fixed-wing has no aerodynamics, so wind cannot act on it: give input disturbances as `forces`",
        ));
    }
    check_leader(s, &*kind)?;
    check_slung_load(s)?;
    validate_target_fencing(s)?;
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

fn check_plant_start(s: &Scenario) -> Result<(), ConfigError> {
    if let PlantConfig::FixedWingPointMass(p) = &s.plant {
        for (i, a) in s.agents.iter().enumerate() {
            let speed = a.initial_velocity().norm();
            if speed < p.min_speed {
                return Err(ConfigError::new(
                    format!("agents[{i}].{}", if a.velocity.is_some() { "velocity" } else { "speed" }),
                    format!(
                        "initial speed {speed:.2} m/s is below the plant's `min_speed` {} m/s: the aircraft would stall",
                        p.min_speed
                    ),
                ));
            }
        }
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
    if let PlantConfig::KinematicFixedWing(lim) = &s.plant {
        for (i, a) in s.agents.iter().enumerate() {
            let k = a.initial_kinematics();
            if k.x < lim.min_speed || k.x > lim.max_speed {
                return Err(ConfigError::new(
                    format!("agents[{i}].{}", if a.velocity.is_some() { "velocity" } else { "speed" }),
                    format!(
                        "initial speed {} m/s is outside [V_min, V_max] = [{}, {}] m/s",
                        k.x, lim.min_speed, lim.max_speed
                    ),
                ));
            }
            if k.z < lim.min_path_angle || k.z > lim.max_path_angle {
                return Err(ConfigError::new(
                    format!("agents[{i}].path_angle_deg"),
                    "initial path angle is outside [gamma_min, gamma_max]",
                ));
            }
        }
    }
    Ok(())
}

fn check_initial_separation(s: &Scenario, kind: &dyn ControllerKind) -> Result<(), ConfigError> {
    let Some(d) = kind.safety_distance() else { return Ok(()) };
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

/// True when the wind section asks for no wind at all.
fn is_calm(wind: &WindConfig) -> bool {
    wind.mean == [0.0; 3] && wind.gusts.is_empty() && wind.turbulence.is_none()
}

/// P3's checks across sections: target present, obstacles well formed and clear of every start.
fn validate_target_fencing(s: &Scenario) -> Result<(), ConfigError> {
    if let Some(t) = &s.target {
        t.validate().map_err(|e| e.within("target"))?;
    }
    let obstacles = crate::world::Obstacles::new(&s.obstacles).map_err(|e| e.within("obstacles"))?;
    let body = match &s.controller {
        crate::scenario::ControllerConfig::TargetFencing(c) => {
            if s.target.is_none() {
                return Err(ConfigError::new("target", "`target_fencing` fences a target: add a `[target]` section"));
            }
            c.body_radius
        }
        _ => 0.0,
    };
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
    if let PlantConfig::FixedWingLoadFactor(p) = &s.plant {
        let w = &s.disturbance.wind;
        if w.mean != [0.0; 3] || !w.gusts.is_empty() || w.turbulence.is_some() {
            return Err(ConfigError::new(
                "disturbance.wind",
                "P3's fixed-wing takes drag along the inertial velocity (no wind model): give disturbances as `forces`",
            ));
        }
        for (i, a) in s.agents.iter().enumerate() {
            let v = a.initial_velocity().norm();
            if v <= p.stall_speed {
                return Err(ConfigError::new(
                    format!("agents[{i}].{}", if a.velocity.is_some() { "velocity" } else { "speed" }),
                    format!("initial speed {v:.2} m/s is at or below the plant's `stall_speed` {} m/s", p.stall_speed),
                ));
            }
        }
    }
    Ok(())
}

/// The checks across sections for the P2 plant: its controller, calm `[disturbance.wind]`, at most 16 drones.
fn check_slung_load(s: &Scenario) -> Result<(), ConfigError> {
    let PlantConfig::QuadrotorSlungLoad(_) = &s.plant else { return Ok(()) };
    if s.agents.len() > crate::plant::quadrotor_slung_load::MAX_SLUNG_DRONES {
        return Err(ConfigError::new(
            "agents",
            format!("at most {} drones carry one load", crate::plant::quadrotor_slung_load::MAX_SLUNG_DRONES),
        ));
    }
    if !matches!(s.controller, crate::scenario::ControllerConfig::SlungLoadTransport(_)) {
        return Err(ConfigError::new(
            "plant",
            format!("`[plant.quadrotor_slung_load]` is flown by `slung_load_transport`, not `{}`", s.controller.name()),
        ));
    }
    Ok(())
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
