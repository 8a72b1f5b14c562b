//! P3's world as the simulation loop queries it: the target each drone measures, the obstacles
//! each drone senses within `mu`, and the P3 metrics sampled every control period.

use std::any::Any;

use formation_core::{Actuation, ObstacleReading, TargetReading, Vec3};

use super::extension::{AgentReadings, StepState, WorldExtension};
use super::{ObstacleConfig, Obstacles, TargetConfig};
use crate::ConfigError;
use crate::agent::TickRecord;
use crate::metrics::{FencingBounds, FencingMetrics, FencingStep};
use crate::scenario::Scenario;
use crate::summary::Summary;

/// Target, obstacles, readings and metrics of a P3 run.
#[derive(Clone, Debug)]
pub struct FencingScene {
    target: TargetConfig,
    obstacles: Obstacles,
    range: f64,
    readings: Vec<ObstacleReading<f64>>,
    clearances: Vec<f64>,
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
        Ok(Self {
            target,
            obstacles,
            range: bounds.sensing_range,
            readings: Vec::new(),
            clearances: vec![f64::INFINITY; n],
            estimates: vec![None; n],
            metrics: FencingMetrics::new(n, bounds),
        })
    }

    /// What a drone at `p` measures of the target and senses of the obstacles at `t`.
    pub fn observe(&mut self, t: f64, p: &Vec3<f64>) -> (Option<TargetReading<f64>>, &[ObstacleReading<f64>]) {
        self.obstacles.sense(p, self.range, &mut self.readings);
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
            self.clearances[i] =
                (0..self.obstacles.len()).map(|k| self.obstacles.signed_distance(k, p)).fold(f64::INFINITY, f64::min);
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

    fn summarise(&self, scenario: &Scenario, summary: Summary) -> Summary {
        summary.with_fencing(scenario, self.metrics())
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
