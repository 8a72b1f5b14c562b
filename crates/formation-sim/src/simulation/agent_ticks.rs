//! The control step of a large swarm across all cores: every drone's receive, sensing and
//! tick depend only on the state broadcast at the start of the step and on its own
//! controller, so they run in parallel (rayon) with the results of the sequential loop,
//! whatever the number of threads.

use std::cell::RefCell;
use std::time::{Duration, Instant};

use formation_core::{Observation, Received, SensedNeighbour, Vec3};
use rayon::prelude::*;

use super::Simulation;
use super::swarm_phases::NO_NEAREST;
use crate::metrics::run_metrics::AgentSample;
use crate::plant::Plant;
use crate::plant::swarm::AtInstant;
use crate::spatial::sense_within;

/// From this many drones sensing goes through the cell grid (the pair table of the
/// metrics stops at 64 drones too).
pub(super) const SPATIAL_INDEX_MIN_AGENTS: usize = 65;

/// From this many drones the controllers tick in parallel.
pub(super) const PARALLEL_MIN_AGENTS: usize = 256;

/// Drones per rayon task: large enough that scheduling costs little against the ticks.
const AGENTS_PER_TASK: usize = 64;

/// The parallel step times one tick in this many (drone `i` at step `k` when
/// `(i + k) % TIMED_ONE_IN == 0`, so every drone is timed in turn): the two clock reads of a
/// timed tick were 3.4 % of a 10,000-drone step's wall time (`perf record`, docs/scale.md),
/// and the mean tick time only needs a sample.
const TIMED_ONE_IN: usize = 16;

/// One thread's reusable buffers.
#[derive(Default)]
struct Scratch {
    received: Vec<Received<f64>>,
    sensed: Vec<SensedNeighbour<f64>>,
    near: Vec<u32>,
}

thread_local! {
    /// Each pool thread keeps its buffers from step to step (their contents never carry
    /// over: every drone clears them first), so the step does not allocate.
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

impl Simulation {
    /// The body of the sequential loop of `step_with` (no outside commands) for every drone,
    /// in parallel: disturbance estimate, receive, sense, tick, input; then the drone's true
    /// unknown force and metrics sample (what `sample_agents_parallel` computes, from the
    /// same values: the state at the start of the step and this tick's record and input), so
    /// the step needs no pass of its own for them.
    pub(super) fn tick_all_parallel(&mut self, t: f64) {
        let grid = (self.use_index && self.sensing_range.is_finite()).then_some(&self.grid);
        let (network, positions, velocities) = (&self.network, &self.positions, &self.velocities);
        let (own, range, dt, leader) = (&self.own, self.sensing_range, self.dt, self.scenario.leader.as_ref());
        let (plant, x) = (&self.plant, &self.x);
        let world = &AtInstant::new(&self.world, t);
        let n = self.controllers.len();
        let phase = (self.step % TIMED_ONE_IN as u64) as usize;
        // sized once (every slot is overwritten below)
        self.samples.resize(n, AgentSample::of(Vec3::zeros(), Vec3::zeros(), &self.ticks[0], None, Vec3::zeros()));
        let (elapsed, timed): (Duration, u64) = self
            .controllers
            .par_iter_mut()
            .zip(self.ticks.par_iter_mut())
            .zip(self.inputs.par_iter_mut())
            .zip(self.estimates.par_iter_mut())
            .zip(self.nearest.par_iter_mut())
            .zip(self.truths.par_iter_mut())
            .zip(self.samples.par_iter_mut())
            .enumerate()
            .with_min_len(AGENTS_PER_TASK)
            .map(|(i, ((((((controller, tick), input), estimate), nearest), truth), sample))| {
                with_scratch(|s| {
                    *estimate = controller.disturbance_estimate();
                    network.receive(t, i, &mut s.received);
                    sense_within(grid, positions, velocities, i, range, &mut s.sensed, &mut s.near);
                    *nearest = nearest_above(i, &s.sensed);
                    let observation = Observation {
                        time: t,
                        own: own[i],
                        received: &s.received,
                        sensed: &s.sensed,
                        obstacles: &[],
                        target: None,
                        leader: leader.filter(|l| l.is_pinned(i)).map(|l| l.at(t)),
                    };
                    let spent = if (i + phase).is_multiple_of(TIMED_ONE_IN) {
                        let started = Instant::now();
                        controller.tick(&observation, dt, tick);
                        (started.elapsed(), 1)
                    } else {
                        controller.tick(&observation, dt, tick);
                        (Duration::ZERO, 0)
                    };
                    if let Some(a) = tick.actuation {
                        *input = a;
                    }
                    *truth = plant.unknown_force(t, x, i, input, world);
                    *sample = AgentSample::of(positions[i], velocities[i], tick, *estimate, *truth);
                    spent
                })
            })
            .reduce(|| (Duration::ZERO, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        self.controller_time += elapsed;
        self.controller_ticks += timed;
        self.nearest_step = Some(self.step);
        self.sampled_step = Some(self.step);
    }
}

/// Runs `f` with this thread's buffers, or with fresh ones should they be in use already
/// (a tick that waited on the pool and ran another drone's task on this thread).
fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut s) => f(&mut s),
        Err(_) => f(&mut Scratch::default()),
    })
}

/// The nearest of the sensed drones `j > i` as `(|p_i - p_j|^2, j)`, the first in `j` on
/// ties (`sensed` is in increasing `j`); [`NO_NEAREST`] when there is none.
fn nearest_above(i: usize, sensed: &[SensedNeighbour<f64>]) -> (f64, u32) {
    let mut best = NO_NEAREST;
    for s in sensed.iter().filter(|s| usize::from(s.id) > i) {
        let d2 = s.relative_position.norm_squared();
        if d2 < best.0 {
            best = (d2, u32::from(s.id));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use crate::RunOptions;
    use crate::scenario::grid_swarm::GridSwarm;
    use crate::simulation::Simulation;

    #[test]
    fn the_tick_pass_samples_what_the_separate_sample_pass_samples() {
        let scenario = GridSwarm::of(300).scenario().expect("valid grid swarm");
        let mut sim = Simulation::new(scenario, "grid swarm", RunOptions::default()).expect("builds");
        for step in 0..5 {
            let t = sim.time();
            sim.broadcast(t);
            sim.tick_all_parallel(t);
            let (truths, samples) = (sim.truths.clone(), sim.samples.clone());
            assert_eq!(samples.len(), 300);
            sim.sample_agents_parallel(t);
            assert_eq!(truths, sim.truths, "step {step}");
            for (a, b) in samples.iter().zip(&sim.samples) {
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "step {step}");
            }
            assert!(truths.iter().any(|d| d.norm() > 0.0), "the swarm feels a disturbance");
            sim.finish_step(t).expect("steps");
        }
    }

    #[test]
    fn the_parallel_step_times_every_drone_in_turn_one_tick_in_sixteen() {
        let scenario = GridSwarm::of(300).scenario().expect("valid grid swarm");
        let mut sim = Simulation::new(scenario, "grid swarm", RunOptions::default()).expect("builds");
        let steps = 2 * super::TIMED_ONE_IN;
        for _ in 0..steps {
            sim.step().expect("steps");
        }
        let (wall, timed) = sim.controller_wall_time();
        // 300 drones x 32 steps / 16: a phase that did not turn with the step would time
        // drones 0, 16, .., 288 every step (19 x 32 = 608)
        assert_eq!(timed, (300 * steps / super::TIMED_ONE_IN) as u64);
        assert!(wall > std::time::Duration::ZERO);
    }
}
