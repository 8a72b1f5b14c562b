//! What the Gymnasium and PettingZoo environments (`formation.gym`, `formation.pettingzoo`)
//! need of a run beyond stepping: the box of commands each plant accepts, the controller's
//! separation figures, and the target and obstacle readings a drone senses.

use formation_core::{ObstacleReading, Vec3};
use formation_sim::scenario::{ControllerConfig, PlantConfig};

/// Half-width of the force box per unit of weight where neither the controller nor the
/// plant bounds the force (P3's double integrator: "no input bound") [-]: 5 g.
const UNBOUNDED_FORCE_PER_WEIGHT: f64 = 5.0;

/// Standard gravity for that weight where the plant has no gravity of its own [m/s^2].
const STANDARD_GRAVITY: f64 = 9.81;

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
    /// The box of one scenario's plant: the quadrotor's rotor limits (`T in [0, T_max]`, roll
    /// and pitch torques within `arm T_max / 2`, yaw within its limit); P1's Table 1 speed and
    /// path-angle bounds with any heading in `[-pi, pi]`; on P0's fixed-wing the level-flight
    /// lift `m g` widened by the controller's `F_max` each way on every axis (the controller
    /// then clips to trim + `F_max`); on the double integrator `+-F_max`, or
    /// [`UNBOUNDED_FORCE_PER_WEIGHT`] weights when nothing bounds the force.
    pub fn of(scenario: &formation_sim::Scenario) -> Result<Self, String> {
        let limit = formation_sim::kinds::controller_kind(&scenario.controller).ok().and_then(|k| k.command_limit());
        let mut b = Self { width: 3, low: Vec::new(), high: Vec::new() };
        for a in &scenario.agents {
            let (low, high): (Vec<f64>, Vec<f64>) = match &scenario.plant {
                PlantConfig::Quadrotor(q) => {
                    b.width = 4;
                    let t = q.max_thrust(a.mass);
                    let rp = q.arm_length * t / 2.0;
                    (vec![0.0, -rp, -rp, -q.max_yaw_torque], vec![t, rp, rp, q.max_yaw_torque])
                }
                PlantConfig::KinematicFixedWing(k) => (
                    vec![k.min_speed, -std::f64::consts::PI, k.min_path_angle],
                    vec![k.max_speed, std::f64::consts::PI, k.max_path_angle],
                ),
                PlantConfig::FixedWingPointMass(p) => {
                    let weight = a.mass * p.gravity;
                    let half = weight + limit.unwrap_or(weight);
                    (vec![-half, -half, weight - half], vec![half, half, weight + half])
                }
                PlantConfig::DoubleIntegrator(_) => {
                    let half = limit.unwrap_or(UNBOUNDED_FORCE_PER_WEIGHT * a.mass * STANDARD_GRAVITY);
                    (vec![-half; 3], vec![half; 3])
                }
                other => return Err(format!("Python commands are not supported on the `{}` plant yet", other.name())),
            };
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
    let range = match &s.controller {
        ControllerConfig::TargetFencing(c) => c.sensing_range,
        _ => s.sensing.range(),
    };
    let mut obstacles = Vec::new();
    scene.obstacles().sense(p, range, &mut obstacles);
    Some((scene.target().at(sim.time()).position, obstacles))
}
