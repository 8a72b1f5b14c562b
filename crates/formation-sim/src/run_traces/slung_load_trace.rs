//! P2: one slung-load run recorded step by step: each drone's errors and envelopes (as its
//! controller reports them), errors to the formation slot `zeta_l^d + delta_i`, inputs,
//! disturbance estimates against the plant's truth, cable tensions and lengths, the load
//! against its reference, the closest drone-drone and drone-load distances.

use formation_core::{Actuation, Vec3};

use crate::agent::TickRecord;
use crate::metrics::tracking_indices::{TrackingIndices, tracking_indices};
use crate::plant::QuadrotorSlungLoad;
use crate::plant::quadrotor_slung_load::SlungDrone;
use crate::scenario::{ControllerConfig, PlantConfig, Scenario};
use crate::world::Disturbances;
use crate::{ConfigError, RunOptions, SimError, Simulation};

/// Everything a P2 test or figure needs of one run.
#[derive(Clone, Debug, Default)]
pub struct SlungLoadTrace {
    /// sample times [s]
    pub time: Vec<f64>,
    /// control period [s]
    pub dt: f64,
    /// per drone: the controller's position error `zeta_i^d - zeta_i` [m]
    pub position_error: Vec<Vec<Vec3<f64>>>,
    /// per drone: error to the formation slot `zeta_l^d + delta_i - zeta_i` [m]
    pub slot_error: Vec<Vec<Vec3<f64>>>,
    /// per drone: upper and lower edges of the position envelopes [m]
    pub position_envelope: Vec<Vec<(Vec3<f64>, Vec3<f64>)>>,
    /// per drone: attitude error [rad]
    pub attitude_error: Vec<Vec<Vec3<f64>>>,
    /// per drone: upper and lower edges of the attitude envelopes [rad]
    pub attitude_envelope: Vec<Vec<(Vec3<f64>, Vec3<f64>)>>,
    /// per drone: `[U1, U2, U3, U4]` commanded [N, N, N, N m]
    pub inputs: Vec<Vec<[f64; 4]>>,
    /// per drone: translational disturbance estimate [N]
    pub estimate: Vec<Vec<Vec3<f64>>>,
    /// per drone: the plant's true unmodelled force [N]
    pub truth: Vec<Vec<Vec3<f64>>>,
    /// per drone: position [m]
    pub position: Vec<Vec<Vec3<f64>>>,
    /// per sample: cable tensions [N]
    pub tension: Vec<Vec<f64>>,
    /// per sample: cable lengths [m]
    pub cable_length: Vec<Vec<f64>>,
    /// load position [m]
    pub load: Vec<Vec3<f64>>,
    /// load reference `zeta_l^d` [m]
    pub load_reference: Vec<Vec3<f64>>,
    /// per sample: closest drone-drone distance [m]
    pub min_drone_distance: Vec<f64>,
    /// per sample: closest drone-load distance [m]
    pub min_load_distance: Vec<f64>,
    /// the run stopped early: why
    pub diverged: Option<String>,
    /// separation and safety-filter figures (scenarios with a `[safety]` section)
    pub safety: Option<crate::compare::safety_rows::SafetyRow>,
}

fn term(tick: &TickRecord, name: &str) -> Vec3<f64> {
    tick.names.iter().position(|n| *n == name).map_or(Vec3::zeros(), |k| Vec3::from(tick.terms[k]))
}

fn inputs_of(a: &Actuation<f64>, arm: f64) -> [f64; 4] {
    match a {
        Actuation::ThrustTorque { thrust, torque } => [*thrust, torque.x / arm, torque.y / arm, torque.z],
        _ => [0.0; 4],
    }
}

impl SlungLoadTrace {
    /// Table 4's indices on the slot errors and commanded inputs, from `after` seconds on.
    pub fn indices(&self, after: f64) -> TrackingIndices {
        let from = self.time.iter().position(|t| *t >= after).unwrap_or(self.time.len());
        tracking_indices(&self.slot_error, &self.attitude_error, &self.inputs, self.dt, from)
    }

    /// Table 4's indices over the samples with `from <= t < to` only.
    pub fn indices_between(&self, from: f64, to: f64) -> TrackingIndices {
        let end = self.time.iter().position(|t| *t >= to).unwrap_or(self.time.len());
        let cut = |v: &[Vec<Vec3<f64>>]| v.iter().map(|s| s[..end.min(s.len())].to_vec()).collect::<Vec<_>>();
        let inputs: Vec<Vec<[f64; 4]>> = self.inputs.iter().map(|s| s[..end.min(s.len())].to_vec()).collect();
        let start = self.time.iter().position(|t| *t >= from).unwrap_or(end);
        tracking_indices(&cut(&self.slot_error), &cut(&self.attitude_error), &inputs, self.dt, start)
    }

    /// Time of the last sample [s].
    pub fn end_time(&self) -> f64 {
        self.time.last().copied().unwrap_or(0.0)
    }

    /// Samples where some controller error lay outside its envelope (position, attitude).
    pub fn envelope_violations(&self) -> (usize, usize) {
        let outside = |e: &[Vec<Vec3<f64>>], env: &[Vec<(Vec3<f64>, Vec3<f64>)>]| {
            e.iter()
                .zip(env)
                .map(|(e, env)| {
                    e.iter().zip(env).filter(|(e, (u, l))| (0..3).any(|k| e[k] >= u[k] || e[k] <= l[k])).count()
                })
                .sum()
        };
        (outside(&self.position_error, &self.position_envelope), outside(&self.attitude_error, &self.attitude_envelope))
    }

    /// The smallest cable tension of the run [N] and the number of samples with a negative one.
    pub fn slack(&self) -> (f64, usize) {
        let min = self.tension.iter().flatten().copied().fold(f64::INFINITY, f64::min);
        (min, self.tension.iter().filter(|t| t.iter().any(|v| *v < 0.0)).count())
    }

    /// Largest `| |zeta_i - zeta_l| - L |` of the run [m].
    pub fn cable_drift(&self, length: f64) -> f64 {
        self.cable_length.iter().flatten().map(|l| (l - length).abs()).fold(0.0, f64::max)
    }
}

/// Runs a P2 scenario (plant `quadrotor_slung_load`, controller `slung_load_transport`) and records it.
pub fn record_slung_load(scenario: Scenario) -> Result<SlungLoadTrace, SimError> {
    record_slung_load_with(scenario, RunOptions::default())
}

/// [`record_slung_load`], with the run's `options` (an MCAP log, for the compare page).
pub fn record_slung_load_with(scenario: Scenario, options: RunOptions) -> Result<SlungLoadTrace, SimError> {
    let PlantConfig::QuadrotorSlungLoad(plant_cfg) = scenario.plant.clone() else {
        return Err(ConfigError::new("plant", "a slung-load trace needs `[plant.quadrotor_slung_load]`").into());
    };
    let ControllerConfig::SlungLoadTransport(ctrl) = scenario.controller.clone() else {
        return Err(
            ConfigError::new("controller", "a slung-load trace needs `[controller.slung_load_transport]`").into()
        );
    };
    let n = scenario.agents.len();
    let drones: Vec<SlungDrone> = scenario
        .agents
        .iter()
        .map(|a| SlungDrone { mass: a.mass, position: a.initial_position(), velocity: a.initial_velocity() })
        .collect();
    let offsets: Vec<Vec3<f64>> = scenario.agents.iter().map(|a| a.offset()).collect();
    let plant = QuadrotorSlungLoad::new((*plant_cfg).clone(), drones);
    let mut world =
        Disturbances::new(&scenario.disturbance, n, scenario.simulation.seed).map_err(|e| e.within("disturbance"))?;
    let mut sim = Simulation::new(scenario, "<p2>", options)?;
    let mut tr = SlungLoadTrace { dt: sim.scenario().simulation.control_period, ..Default::default() };
    for v in [
        &mut tr.position_error,
        &mut tr.slot_error,
        &mut tr.attitude_error,
        &mut tr.estimate,
        &mut tr.truth,
        &mut tr.position,
    ] {
        *v = vec![Vec::new(); n];
    }
    tr.position_envelope = vec![Vec::new(); n];
    tr.attitude_envelope = vec![Vec::new(); n];
    tr.inputs = vec![Vec::new(); n];
    while !sim.is_finished() {
        let t = sim.time();
        let x = sim.state().to_vec();
        if let Err(e) = sim.step() {
            tr.diverged = Some(e.to_string());
            break;
        }
        world.advance_to(t);
        let commands = sim.commands().to_vec();
        let (p_l, _) = plant.load_state(&x);
        let r_l = ctrl.load_trajectory.at(t).position;
        tr.time.push(t);
        tr.load.push(p_l);
        tr.load_reference.push(r_l);
        let cables = plant.cables(t, &x, &commands, &world);
        tr.tension.push(cables.iter().map(|c| c.tension).collect());
        tr.cable_length.push(cables.iter().map(|c| c.length).collect());
        let pos: Vec<Vec3<f64>> = (0..n).map(|i| Vec3::new(x[i * 12], x[i * 12 + 1], x[i * 12 + 2])).collect();
        let mut dd = f64::INFINITY;
        for i in 0..n {
            for j in i + 1..n {
                dd = dd.min((pos[i] - pos[j]).norm());
            }
        }
        tr.min_drone_distance.push(dd);
        tr.min_load_distance.push(pos.iter().map(|p| (p - p_l).norm()).fold(f64::INFINITY, f64::min));
        for i in 0..n {
            let tick = sim.tick_record(i);
            tr.position_error[i].push(term(tick, "position_error"));
            tr.slot_error[i].push(r_l + offsets[i] - pos[i]);
            tr.position_envelope[i].push((term(tick, "position_upper"), term(tick, "position_lower")));
            tr.attitude_error[i].push(term(tick, "attitude_error"));
            tr.attitude_envelope[i].push((term(tick, "attitude_upper"), term(tick, "attitude_lower")));
            tr.inputs[i].push(inputs_of(&commands[i], plant_cfg.arm_length));
            tr.estimate[i].push(term(tick, "disturbance_estimate"));
            tr.truth[i].push(plant.true_disturbance(t, &x, &commands, &world, i));
            tr.position[i].push(pos[i]);
        }
    }
    tr.safety = crate::compare::safety_rows::SafetyRow::of(&sim);
    // closes the log, if there is one
    sim.finish()?;
    Ok(tr)
}
