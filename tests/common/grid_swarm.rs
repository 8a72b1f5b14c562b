//! A P0-like swarm of any size on a square grid, for throughput measurements: P0's
//! fixed-wing plant and controller (Table 1 gains), each drone hearing its lattice
//! neighbours over delayed links and sensing the others within the barrier's cut-off.
//!
//! Test and bench support, not part of the library: included by `tests/common`, by
//! `benches/sim_throughput.rs`, by formation-sim's `grid_swarm_steps` example and by
//! formation-sim's own unit tests (each through `#[path]`).

use core::fmt::Write as _;

use formation_core::potential::{BarrierParams, BarrierPotential};

use formation_sim::rng::Rng;
use formation_sim::{Scenario, ScenarioError};

/// The grid swarm's size and layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridSwarm {
    /// number of drones (>= 2)
    pub agents: usize,
    /// distance between grid neighbours [m]
    pub spacing: f64,
    /// the barrier's gradient below which a pair is not sensed [N] (sets the sensing range)
    pub barrier_tolerance: f64,
    /// simulated time [s]
    pub duration: f64,
    /// seeds the initial speeds and headings and the random streams of the run
    pub seed: u64,
}

impl Default for GridSwarm {
    /// 100 drones 15 m apart, cut-off at 1e-6 N, 10 s.
    fn default() -> Self {
        Self { agents: 100, spacing: 15.0, barrier_tolerance: 1e-6, duration: 10.0, seed: 1 }
    }
}

/// P0 Table 1 barrier: `K_a = 1`, `d_ij = 10 m`.
const SAFETY_DISTANCE: f64 = 10.0;

/// The random stream of the drones' jitter ("grid").
const RNG_STREAM: u64 = 0x6772_6964;

/// The lightest drone's mass less one `MASS_STEP` [kg].
const BASE_MASS: f64 = 200.0;

/// Mass difference between successive drones (ten masses, repeating) [kg].
const MASS_STEP: f64 = 5.0;

/// Flight height [m].
const ALTITUDE: f64 = 1000.0;

/// Airspeed [m/s].
const SPEED: f64 = 60.0;

impl GridSwarm {
    /// `n` drones, the other settings at their defaults.
    pub fn of(agents: usize) -> Self {
        Self { agents, ..Self::default() }
    }

    /// The sensing range: the distance beyond which P0's barrier gradient
    /// `4 K_a r / (r^2 - d^2)^3` is below `barrier_tolerance` [m].
    pub fn sensing_range(&self) -> f64 {
        let params = BarrierParams { gain: 1.0, safety_distance: SAFETY_DISTANCE };
        BarrierPotential::new(params).map_or(f64::INFINITY, |b| b.cutoff_distance(self.barrier_tolerance))
    }

    /// Grid columns (rows fill up to `agents`).
    fn columns(&self) -> usize {
        (self.agents as f64).sqrt().ceil().max(1.0) as usize
    }

    /// The scenario as TOML.
    pub fn toml(&self) -> String {
        let mut t = String::with_capacity(200 * self.agents);
        self.write_run_and_control(&mut t);
        self.write_world_and_network(&mut t);
        self.write_edges(&mut t);
        self.write_agents(&mut t);
        t
    }

    /// The name, the run settings, P0's plant and its controller without the barrier.
    fn write_run_and_control(&self, t: &mut String) {
        let n = self.agents;
        let _ = write!(
            t,
            r#"name = "p0_grid_swarm_{n}"
description = "P0-like swarm of {n} fixed-wing drones on a {s} m grid, for throughput"
paper = "P0"

[simulation]
duration = {duration:?}
control_period = 0.01
integrator = "rk4"
physics_substeps = 1
seed = {seed}
record_period = 0.1

[plant.fixed_wing_point_mass]
wing_area = 1.37
cd0 = 0.02
kd = 0.1
air_density = 1.225
gravity = 9.81
min_speed = 20.0
max_speed = 300.0

[controller.collision_free_formation]
max_force = 50.0
saturation_scope = "manoeuvre"
formation_gain = 100.0
disturbance_sign = "oppose"
onboard_model = "plant"
warm_start_observer = true

[controller.collision_free_formation.eso]
delta = 0.2
l = [2.0, 0.1, 0.1]
gain_form = "high_gain"

[controller.collision_free_formation.anti_windup]
gain = 0.5
initial = [1.0, 1.0, 1.0]
floor = 1e-3

"#,
            s = self.spacing,
            duration = self.duration,
            seed = self.seed,
        );
    }

    /// The barrier, the sensing range, the disturbances and the network up to its edge list.
    fn write_world_and_network(&self, t: &mut String) {
        let _ = write!(
            t,
            r#"[controller.collision_free_formation.barrier]
gain = 1.0
safety_distance = {d:?}

[sensing]
range = {range:?}

[disturbance]
forces = [{{ agents = "all", profile = {{ kind = "sinusoid", amplitude = [15.0, 10.0, 5.0], frequency = [0.2, 0.15, 0.3] }} }}]

[disturbance.wind]
mean = [3.0, -2.0, 0.0]

[network]
message_period = 0.01
history = 0.3
loss_probability = 0.0
delay = {{ kind = "decaying", a = 0.2, b = 0.4 }}

[network.topology]
kind = "directed"
edges = [
"#,
            d = SAFETY_DISTANCE,
            range = self.sensing_range(),
        );
    }

    /// The edge list: each drone hears its lattice neighbours (up to 4), both ways.
    fn write_edges(&self, t: &mut String) {
        let (n, cols) = (self.agents, self.columns());
        for i in 0..n {
            let (r, c) = (i / cols, i % cols);
            let mut neighbours = [None; 4];
            neighbours[0] = (c > 0).then(|| i - 1);
            neighbours[1] = (c + 1 < cols && i + 1 < n).then_some(i + 1);
            neighbours[2] = (r > 0).then(|| i - cols);
            neighbours[3] = (i + cols < n).then_some(i + cols);
            for j in neighbours.into_iter().flatten() {
                let _ = writeln!(t, "  {{ from = {j}, to = {i}, weight = 10.0 }},");
            }
        }
        t.push_str("]\n");
    }

    /// The drones on the grid at `ALTITUDE`: masses cycling over ten values, speeds, heights
    /// and headings jittered from the seed.
    fn write_agents(&self, t: &mut String) {
        let cols = self.columns();
        let mut rng = Rng::new(self.seed, RNG_STREAM);
        for i in 0..self.agents {
            let (r, c) = (i / cols, i % cols);
            let _ = write!(
                t,
                "\n[[agents]]\nmass = {:?}\nposition = [{:?}, {:?}, {:?}]\nspeed = {:?}\nheading_deg = {:?}\npath_angle_deg = 0.0\n",
                BASE_MASS + MASS_STEP * (1 + i % 10) as f64,
                c as f64 * self.spacing,
                r as f64 * self.spacing,
                ALTITUDE + rng.uniform_in(-0.5, 0.5),
                SPEED + rng.uniform_in(-1.0, 1.0),
                rng.uniform_in(-2.0, 2.0),
            );
        }
    }

    /// The validated scenario.
    pub fn scenario(&self) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml(&self.toml(), &format!("<grid swarm of {}>", self.agents))
    }
}
