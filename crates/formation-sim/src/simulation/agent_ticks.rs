//! The control step of every drone, one loop body for the sequential and the parallel
//! step: each drone's receive, sensing, tick and metrics sample depend only on the state
//! broadcast at the start of the step, on the world readings sensed before the ticks and
//! on its own controller, so large swarms run them across all cores (rayon) with the
//! results of the sequential loop, whatever the number of threads.

use std::cell::RefCell;
use std::time::{Duration, Instant};

use formation_core::{Actuation, Observation, OwnState, Received, SensedNeighbour, Vec3};
use rayon::prelude::*;

use super::Simulation;
use super::swarm_phases::NO_NEAREST;
use crate::agent::{AgentController, TickRecord};
use crate::faults::FaultRun;
use crate::metrics::run_metrics::AgentSample;
use crate::network::Network;
use crate::plant::swarm::AtInstant;
use crate::plant::{AnyPlant, Plant};
use crate::scenario::LeaderConfig;
use crate::spatial::{CellGrid, sense_within};
use crate::world::{AgentReadings, Disturbances};

/// From this many drones sensing goes through the cell grid (the pair table of the
/// metrics stops at 64 drones too).
pub(super) const SPATIAL_INDEX_MIN_AGENTS: usize = 65;

/// From this many drones the per-drone phases of a step run in parallel, and the metrics
/// take the closest pair from what the drones sensed (see `closest_sensed_pair`).
pub(super) const PARALLEL_MIN_AGENTS: usize = 256;

/// Drones per rayon task: large enough that scheduling costs little against the ticks.
const AGENTS_PER_TASK: usize = 64;

/// The parallel step times one tick in this many (drone `i` at step `k` when
/// `(i + k) % TIMED_ONE_IN == 0`, so every drone is timed in turn): the two clock reads of a
/// timed tick were 3.4 % of a 10,000-drone step's wall time (`perf record`, docs/scale.md),
/// and the mean tick time only needs a sample. The sequential step times every tick.
const TIMED_ONE_IN: usize = 16;

/// One thread's reusable buffers.
#[derive(Default)]
pub(super) struct Scratch {
    received: Vec<Received<f64>>,
    sensed: Vec<SensedNeighbour<f64>>,
    near: Vec<u32>,
}

thread_local! {
    /// Each thread keeps its buffers from step to step (their contents never carry over:
    /// every drone clears them first), so the step does not allocate.
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// What the plant and the world give the metrics of drone `i` at `t`: its true unknown force
/// and its sample (the one body of every path that samples the drones).
pub(super) struct AgentView<'a> {
    pub(super) t: f64,
    pub(super) plant: &'a AnyPlant,
    pub(super) x: &'a [f64],
    pub(super) world: AtInstant<'a, Disturbances>,
    pub(super) positions: &'a [Vec3<f64>],
    pub(super) velocities: &'a [Vec3<f64>],
}

impl AgentView<'_> {
    /// Drone `i`'s true unknown force under `input` (into `truth`) and its metrics sample
    /// from its tick record and disturbance estimate.
    pub(super) fn sample(
        &self,
        i: usize,
        input: &Actuation<f64>,
        tick: &TickRecord,
        estimate: Option<Vec3<f64>>,
        truth: &mut Vec3<f64>,
    ) -> AgentSample {
        *truth = self.plant.unknown_force(self.t, self.x, i, input, &self.world);
        AgentSample::of(self.positions[i], self.velocities[i], tick, estimate, *truth)
    }
}

/// What every drone's tick at one step reads: the state broadcast at its start.
struct StepInputs<'a> {
    dt: f64,
    network: &'a Network,
    grid: Option<&'a CellGrid>,
    own: &'a [OwnState<f64>],
    range: f64,
    leader: Option<&'a LeaderConfig>,
    /// per drone, what it senses of the world extensions (empty: nothing)
    readings: &'a [AgentReadings],
    /// the scenario's faults, when it has any
    faults: Option<&'a FaultRun>,
    /// the control step
    step: u64,
    view: AgentView<'a>,
}

/// The slots of one drone that its tick writes.
struct AgentSlots<'a> {
    controller: &'a mut Box<dyn AgentController>,
    tick: &'a mut TickRecord,
    input: &'a mut Actuation<f64>,
    estimate: &'a mut Option<Vec3<f64>>,
    nearest: &'a mut (f64, u32),
    truth: &'a mut Vec3<f64>,
    sample: &'a mut AgentSample,
}

/// The per-drone columns of the simulation that the ticks write, handed out drone by drone.
struct AgentColumns<'a> {
    controllers: &'a mut [Box<dyn AgentController>],
    ticks: &'a mut [TickRecord],
    inputs: &'a mut [Actuation<f64>],
    estimates: &'a mut [Option<Vec3<f64>>],
    nearest: &'a mut [(f64, u32)],
    truths: &'a mut [Vec3<f64>],
    samples: &'a mut [AgentSample],
}

/// One drone's slots as the zipped columns hand them out.
type Zipped<'a> = (
    (
        (
            (
                ((&'a mut Box<dyn AgentController>, &'a mut TickRecord), &'a mut Actuation<f64>),
                &'a mut Option<Vec3<f64>>,
            ),
            &'a mut (f64, u32),
        ),
        &'a mut Vec3<f64>,
    ),
    &'a mut AgentSample,
);

/// The zipped slots of one drone, named.
fn slots_of(((((((controller, tick), input), estimate), nearest), truth), sample): Zipped<'_>) -> AgentSlots<'_> {
    AgentSlots { controller, tick, input, estimate, nearest, truth, sample }
}

impl<'a> AgentColumns<'a> {
    /// Drone by drone, in order.
    fn slots(self) -> impl Iterator<Item = AgentSlots<'a>> {
        let c = self.controllers.iter_mut().zip(self.ticks.iter_mut()).zip(self.inputs.iter_mut());
        let c = c.zip(self.estimates.iter_mut()).zip(self.nearest.iter_mut());
        c.zip(self.truths.iter_mut()).zip(self.samples.iter_mut()).map(slots_of)
    }

    /// Drone by drone, across the rayon pool.
    fn par_slots(self) -> impl IndexedParallelIterator<Item = AgentSlots<'a>> {
        let c = self.controllers.par_iter_mut().zip(self.ticks.par_iter_mut()).zip(self.inputs.par_iter_mut());
        let c = c.zip(self.estimates.par_iter_mut()).zip(self.nearest.par_iter_mut());
        c.zip(self.truths.par_iter_mut()).zip(self.samples.par_iter_mut()).map(slots_of)
    }
}

impl StepInputs<'_> {
    /// The loop body of the control step for drone `i`: disturbance estimate, receive,
    /// sense, tick (timed when `timed`), input; then its nearest sensed drone of larger
    /// index, its true unknown force and its metrics sample (from the same values the
    /// metrics pass would take: the state at the start of the step and this tick's record
    /// and input), so the step needs no pass of its own for them. Returns the time spent
    /// in the tick (zero when not timed).
    fn tick_agent(&self, i: usize, a: AgentSlots<'_>, s: &mut Scratch, timed: bool) -> Duration {
        let (t, view) = (self.view.t, &self.view);
        *a.estimate = a.controller.disturbance_estimate();
        self.network.receive(t, i, &mut s.received);
        sense_within(self.grid, view.positions, view.velocities, i, self.range, &mut s.sensed, &mut s.near);
        *a.nearest = nearest_above(i, &s.sensed);
        let readings = self.readings.get(i);
        let mut own = self.own[i];
        if let Some(f) = self.faults {
            f.readings().corrupt(i, t, self.step, &mut own, &mut s.received);
        }
        let observation = Observation {
            time: t,
            own,
            received: &s.received,
            sensed: &s.sensed,
            obstacles: readings.map_or(&[][..], |r| &r.obstacles),
            target: readings.and_then(|r| r.target),
            leader: self.leader.filter(|l| l.is_pinned(i)).map(|l| l.at(t)),
        };
        let spent = if timed {
            let started = Instant::now();
            a.controller.tick(&observation, self.dt, a.tick);
            started.elapsed()
        } else {
            a.controller.tick(&observation, self.dt, a.tick);
            Duration::ZERO
        };
        match (a.tick.actuation, self.faults) {
            (Some(u), Some(f)) => f.dropouts().apply(i, t, u, a.input),
            (Some(u), None) => *a.input = u,
            (None, _) => {}
        }
        *a.sample = view.sample(i, a.input, a.tick, *a.estimate, a.truth);
        spent
    }
}

impl Simulation {
    /// Every drone's control step at `t` (no outside commands), [`StepInputs::tick_agent`]
    /// for each: in order, or across all cores on the parallel path (which times one tick
    /// in [`TIMED_ONE_IN`]).
    pub(super) fn tick_all(&mut self, t: f64) {
        let parallel = self.parallel;
        let phase = (self.step % TIMED_ONE_IN as u64) as usize;
        let one_in = if parallel { TIMED_ONE_IN } else { 1 };
        // sized once (every slot is overwritten below)
        let blank = AgentSample::of(Vec3::zeros(), Vec3::zeros(), &TickRecord::default(), None, Vec3::zeros());
        self.samples.resize(self.controllers.len(), blank);
        let (step, columns) = self.tick_parts(t);
        let body = |(i, slots): (usize, AgentSlots<'_>)| {
            let timed = (i + phase).is_multiple_of(one_in);
            let spent = with_scratch(|s| step.tick_agent(i, slots, s, timed));
            (spent, u64::from(timed))
        };
        let (elapsed, timed) = if parallel {
            columns.par_slots().enumerate().with_min_len(AGENTS_PER_TASK).map(body).reduce(no_time, add_time)
        } else {
            columns.slots().enumerate().map(body).fold(no_time(), add_time)
        };
        self.controller_time += elapsed;
        self.controller_ticks += timed;
        self.nearest_step = Some(self.step);
        self.sampled_step = Some(self.step);
    }

    /// The shared inputs of the step's ticks at `t` and the columns they write.
    fn tick_parts(&mut self, t: f64) -> (StepInputs<'_>, AgentColumns<'_>) {
        let Self { controllers, ticks, inputs, estimates, nearest, truths, samples, .. } = self;
        let columns = AgentColumns { controllers, ticks, inputs, estimates, nearest, truths, samples };
        let Self { network, grid, use_index, own, sensing_range, dt, scenario, readings, faults, step, .. } = self;
        let Self { plant, x, world, positions, velocities, .. } = self;
        let step = StepInputs {
            dt: *dt,
            network,
            grid: (*use_index && sensing_range.is_finite()).then_some(&*grid),
            own,
            range: *sensing_range,
            leader: scenario.leader.as_ref(),
            readings,
            faults: faults.as_ref(),
            step: *step,
            view: AgentView { t, plant, x, world: AtInstant::new(world, t), positions, velocities },
        };
        (step, columns)
    }
}

/// No tick timed.
fn no_time() -> (Duration, u64) {
    (Duration::ZERO, 0)
}

/// The time and count of the timed ticks of two sets of drones together.
fn add_time(a: (Duration, u64), b: (Duration, u64)) -> (Duration, u64) {
    (a.0 + b.0, a.1 + b.1)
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
            sim.tick_all(t);
            let (truths, samples) = (sim.truths.clone(), sim.samples.clone());
            assert_eq!(samples.len(), 300);
            sim.sample_agents(t);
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
