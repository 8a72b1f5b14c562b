//! What the Gymnasium and PettingZoo environments (`formation.gym`, `formation.pettingzoo`)
//! need of a run beyond stepping: the box of commands each plant accepts, the controller's
//! separation figures, and the target and obstacle readings a drone senses.

use formation_core::{ObstacleReading, Vec3};

/// Per drone, the lowest and highest command of each input variable, row by row
/// (`width` numbers a row), or why the plant takes no commands from outside.
pub struct CommandBox {
    /// numbers per row: 3, or 4 on the quadrotor
    pub width: usize,
    /// lower bounds, `agents * width`
    pub low: Vec<f64>,
    /// upper bounds, `agents * width`
    pub high: Vec<f64>,
}

impl CommandBox {
    /// The box of one scenario's plant, every drone's row as its plant kind gives it
    /// (`PlantKind::command_box`, given the controller's force bound).
    pub fn of(scenario: &formation_sim::Scenario) -> Result<Self, String> {
        let limit = formation_sim::kinds::controller_kind(&scenario.controller).ok().and_then(|k| k.command_limit());
        let plant = formation_sim::kinds::plant_kind(&scenario.plant);
        let mut b = Self { width: 3, low: Vec::new(), high: Vec::new() };
        for a in &scenario.agents {
            let Some((low, high)) = plant.command_box(a, limit) else {
                return Err(format!("Python commands are not supported on the `{}` plant yet", scenario.plant.name()));
            };
            b.width = low.len();
            b.low.extend(low);
            b.high.extend(high);
        }
        Ok(b)
    }
}

/// The controller's figures an environment's reward and termination read.
pub struct Separation {
    /// the separation the controller keeps, if any [m]
    pub safety_distance: Option<f64>,
    /// the closest two drones may start [m]
    pub start_separation: Option<f64>,
    /// the body radius of each drone [m]
    pub body_radius: f64,
    /// the bound on the controller's effort, if any
    pub command_limit: Option<f64>,
}

impl Separation {
    /// The figures of the scenario's controller kind (all empty for an unknown kind).
    pub fn of(scenario: &formation_sim::Scenario) -> Self {
        match formation_sim::kinds::controller_kind(&scenario.controller) {
            Ok(k) => Self {
                safety_distance: k.safety_distance(),
                start_separation: k.start_separation(),
                body_radius: k.body_radius(),
                command_limit: k.command_limit(),
            },
            Err(_) => Self { safety_distance: None, start_separation: None, body_radius: 0.0, command_limit: None },
        }
    }
}

/// Each drone's formation offset `o_i` [m] (zero without one), `agents * 3` numbers.
pub fn offsets(scenario: &formation_sim::Scenario) -> Vec<f64> {
    scenario.agents.iter().flat_map(|a| a.offset().iter().copied().collect::<Vec<_>>()).collect()
}

/// What a drone at `p` senses of P3's world at `t`, as its controller gets it: the target's
/// position, and the obstacles whose surface is within the controller's sensing range.
/// `None` without a target.
pub fn readings(sim: &formation_sim::Simulation, p: &Vec3<f64>) -> Option<(Vec3<f64>, Vec<ObstacleReading<f64>>)> {
    let scene = sim.fencing()?;
    let s = sim.scenario();
    let kind_range = formation_sim::kinds::controller_kind(&s.controller).ok().and_then(|k| k.sensing_range());
    let range = kind_range.unwrap_or(s.sensing.range());
    let mut obstacles = Vec::new();
    scene.obstacles().sense(p, range, &mut obstacles);
    Some((scene.target().at(sim.time()).position, obstacles))
}
