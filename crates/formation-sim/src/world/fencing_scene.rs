//! P3's world as the simulation loop queries it: the target each drone measures, the obstacles
//! each drone senses within `mu`, and the P3 metrics sampled every control period.

use std::any::Any;

use formation_core::{Actuation, ObstacleReading, TargetReading, Vec3};

use super::extension::{AgentReadings, StepState, WorldExtension};
use super::{ObstacleConfig, Obstacles, TargetConfig};
use crate::ConfigError;
use crate::agent::TickRecord;
use crate::metrics::{FencingBounds, FencingMetrics, FencingStep};
use crate::record::{SceneObject, SceneShape};
use crate::run_event::RunEvent;
use crate::scenario::Scenario;
use crate::summary::Summary;

/// Drawn radius of the target in the log's scene [m].
const TARGET_RADIUS: f64 = 2.0;
const TARGET_COLOR: [f64; 4] = [1.0, 0.2, 0.2, 1.0];

/// Target, obstacles, readings and metrics of a P3 run.
#[derive(Clone, Debug)]
pub struct FencingScene {
    target: TargetConfig,
    obstacles: Obstacles,
    /// what the drones sense: `obstacles`, or each enlarged about its centre
    sensed: Obstacles,
    range: f64,
    readings: Vec<ObstacleReading<f64>>,
    clearances: Vec<f64>,
    /// per drone and obstacle (`i * obstacles + k`), the index in `entries` of the stay
    /// the drone's centre is in now
    inside: Vec<Option<usize>>,
    /// every entry of a drone's centre into an obstacle (`obstacle_entry` events)
    entries: Vec<RunEvent>,
    estimates: Vec<Option<(Vec3<f64>, Vec3<f64>)>>,
    metrics: FencingMetrics,
}

impl FencingScene {
    /// The scene of `n` drones fencing `target` among `obstacles`, judged against `bounds`
    /// (the drones sense obstacles within `bounds.sensing_range`).
    pub fn new(
        target: TargetConfig,
        obstacles: &[ObstacleConfig],
        n: usize,
        bounds: FencingBounds,
    ) -> Result<Self, ConfigError> {
        let obstacles = Obstacles::new(obstacles).map_err(|e| e.within("obstacles"))?;
        let count = obstacles.len();
        Ok(Self {
            target,
            sensed: obstacles.clone(),
            obstacles,
            range: bounds.sensing_range,
            readings: Vec::new(),
            clearances: vec![f64::INFINITY; n],
            inside: vec![None; n * count],
            entries: Vec::new(),
            estimates: vec![None; n],
            metrics: FencingMetrics::new(n, bounds),
        })
    }

    /// The drones sense every obstacle enlarged by `factor` about its centre (P3 eq. (20) read as
    /// `chi (r_in + r_o)`: with `factor = chi` a sphere's barrier moves to that distance); the
    /// true shapes still give the clearances and entries. `factor = 1` changes nothing.
    pub fn sensing_inflated(mut self, obstacles: &[ObstacleConfig], factor: f64) -> Result<Self, ConfigError> {
        if factor != 1.0 {
            let scaled: Vec<ObstacleConfig> = obstacles.iter().map(|o| o.scaled(factor)).collect();
            self.sensed = Obstacles::new(&scaled).map_err(|e| e.within("obstacles"))?;
        }
        Ok(self)
    }

    /// What a drone at `p` measures of the target and senses of the obstacles at `t`.
    pub fn observe(&mut self, t: f64, p: &Vec3<f64>) -> (Option<TargetReading<f64>>, &[ObstacleReading<f64>]) {
        self.sensed.sense(p, self.range, &mut self.readings);
        (Some(TargetReading { position: self.target.at(t).position }), &self.readings)
    }

    /// Samples the P3 metrics on the true states.
    pub fn sample(
        &mut self,
        t: f64,
        positions: &[Vec3<f64>],
        velocities: &[Vec3<f64>],
        ticks: &[TickRecord],
        inputs: &[Actuation<f64>],
    ) {
        for (i, p) in positions.iter().enumerate() {
            let mut clearance = f64::INFINITY;
            for k in 0..self.obstacles.len() {
                let d = self.obstacles.signed_distance(k, p);
                clearance = clearance.min(d);
                self.watch_entry(t, i, k, d);
            }
            self.clearances[i] = clearance;
            let term =
                |name: &str| ticks[i].names.iter().position(|n| *n == name).map(|k| Vec3::from(ticks[i].terms[k]));
            self.estimates[i] = term("target_velocity_estimate").zip(term("target_acceleration_estimate"));
        }
        let x = self.target.at(t);
        self.metrics.sample(&FencingStep {
            time: t,
            positions,
            velocities,
            target: (x.position, x.velocity, x.acceleration),
            estimates: &self.estimates,
            clearances: &self.clearances,
            inputs,
        });
    }

    /// Opens, deepens or closes drone `i`'s stay inside obstacle `k` at `t`, its centre at
    /// signed distance `d` [m] from the surface (negative: inside).
    fn watch_entry(&mut self, t: f64, i: usize, k: usize, d: f64) {
        let slot = &mut self.inside[i * self.obstacles.len() + k];
        match (*slot, d < 0.0) {
            (None, true) => {
                let mut e = RunEvent::at(t, "obstacle_entry");
                (e.agent, e.obstacle, e.depth) = (Some(i), Some(k), Some(-d));
                *slot = Some(self.entries.len());
                self.entries.push(e);
            }
            (Some(at), true) => {
                let depth = &mut self.entries[at].depth;
                *depth = depth.map(|x| x.max(-d));
            }
            (Some(_), false) => *slot = None,
            (None, false) => {}
        }
    }

    /// Every entry of a drone's centre into an obstacle so far.
    pub fn obstacle_entries(&self) -> &[RunEvent] {
        &self.entries
    }

    /// The metrics so far.
    pub fn metrics(&self) -> &FencingMetrics {
        &self.metrics
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }

    /// The target.
    pub fn target(&self) -> &TargetConfig {
        &self.target
    }
}

/// P3's scene in the simulation: every drone measures the target and senses the obstacles
/// within `mu` before the ticks; the P3 metrics are sampled after them and summarised.
impl WorldExtension for FencingScene {
    fn senses(&self) -> bool {
        true
    }

    fn sense(&mut self, t: f64, positions: &[Vec3<f64>], readings: &mut [AgentReadings]) {
        for (p, r) in positions.iter().zip(readings) {
            let (target, obstacles) = self.observe(t, p);
            r.target = target;
            r.obstacles.extend_from_slice(obstacles);
        }
    }

    fn sample(&mut self, step: &StepState<'_>) {
        FencingScene::sample(self, step.time, step.positions, step.velocities, step.ticks, step.inputs);
    }

    /// Draws the target at every frame.
    fn scene_objects(&self, t: f64, objects: &mut Vec<SceneObject>) {
        objects.push(SceneObject {
            id: "target".into(),
            shape: SceneShape::Ball { radius: TARGET_RADIUS },
            position: self.target.at(t).position.into(),
            orientation: [0.0, 0.0, 0.0, 1.0],
            color: TARGET_COLOR,
        });
    }

    /// Draws the obstacles, once.
    fn static_objects(&self, objects: &mut Vec<SceneObject>) {
        objects.extend(self.obstacles.scene_objects());
    }

    fn summarise(&self, scenario: &Scenario, summary: Summary) -> Summary {
        summary.with_fencing(scenario, self.metrics()).with_obstacle_entries(&self.entries)
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
