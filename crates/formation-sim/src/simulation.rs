//! One run: every control period each drone observes, ticks its own controller, the
//! network carries the broadcasts, and the plant is integrated with the inputs held.

use std::path::PathBuf;
use std::time::Duration;

use formation_core::{Actuation, Message, OwnState, Received, SensedNeighbour, Vec3};

use crate::SimError;
use crate::agent::{AgentController, TickRecord};
use crate::faults::FaultRun;
use crate::integrate::{DormandPrince, Integrator, IntegratorKind, Rk4};
use crate::metrics::run_metrics::AgentSample;
use crate::metrics::{ClosestPair, FormationSample, RunMetrics};
use crate::network::{LinkFaults, Network};
use crate::plant::{AnyPlant, Plant};
use crate::record::{AgentFrame, Frame, LogEncoding, MetricsFrame, RecordMeta, Recorder};
use crate::run_event::RunEvent;
use crate::run_status::RunStatus;
use crate::scenario::Scenario;
use crate::spatial::{CellGrid, sense_within};
use crate::summary::Summary;
use crate::world::payload_watch::PayloadWatch;
use crate::world::{AgentReadings, Disturbances, FencingScene, StepState, WorldExtension};

mod agent_ticks;
mod swarm_phases;

/// Where and how to run, beyond the scenario itself.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// write the MCAP log here
    pub log: Option<PathBuf>,
}

/// A simulation in progress.
pub struct Simulation {
    scenario: Scenario,
    source: String,
    plant: AnyPlant,
    controllers: Vec<Box<dyn AgentController>>,
    network: Network,
    world: Disturbances,
    integrator: Integrator,
    x: Vec<f64>,
    step: u64,
    steps: u64,
    dt: f64,
    record_every: u64,
    inputs: Vec<Actuation<f64>>,
    ticks: Vec<TickRecord>,
    metrics: RunMetrics,
    own: Vec<OwnState<f64>>,
    positions: Vec<Vec3<f64>>,
    velocities: Vec<Vec3<f64>>,
    messages: Vec<Message<f64>>,
    received: Vec<Received<f64>>,
    sensed: Vec<SensedNeighbour<f64>>,
    samples: Vec<AgentSample>,
    estimates: Vec<Option<Vec3<f64>>>,
    truths: Vec<Vec3<f64>>,
    sensing_range: f64,
    log: Option<PathBuf>,
    log_encoding: LogEncoding,
    recorder: Option<Recorder>,
    last_closest: Option<ClosestPair>,
    formation_samples: Vec<FormationSample>,
    controller_time: Duration,
    controller_ticks: u64,
    /// the step whose broadcast is done (an observation taken before `step` sends it early)
    broadcast_step: Option<u64>,
    /// what the scenario adds to the world (target and obstacles, a load), in call order
    extensions: Vec<Box<dyn WorldExtension>>,
    /// per drone, what it senses of the extensions at this step (empty when none senses)
    readings: Vec<AgentReadings>,
    /// the per-drone phases of a step run across all cores; see [`Simulation::use_parallel_step`]
    parallel: bool,
    /// cell grid over the positions for range-limited sensing (large swarms, finite range)
    grid: CellGrid,
    /// sense through `grid` (same neighbours as all pairs); see [`Simulation::use_spatial_index`]
    use_index: bool,
    /// scratch of the grid queries
    near: Vec<u32>,
    /// per drone, its nearest sensed drone of larger index (parallel step)
    nearest: Vec<(f64, u32)>,
    /// the step whose ticks filled `nearest`
    nearest_step: Option<u64>,
    /// the step whose `truths` and `samples` the parallel control step made (after each tick)
    sampled_step: Option<u64>,
    /// why the run stopped before its end (divergence, a failed log, the caller)
    stopped: Option<RunStatus>,
    /// the scenario's `[[faults]]` (none: `None`)
    faults: Option<FaultRun>,
    /// what happened during the run, for the summary's `events`
    events: Vec<RunEvent>,
}

/// The status of a run that stopped at `time` on `error`: a divergence (the plant's envelope
/// or the integrator), else interrupted by the failure.
fn status_of_error(error: &SimError, time: f64) -> RunStatus {
    match error {
        SimError::Diverged { time, agent, reason } => RunStatus::diverged(*time, format!("agent {agent}: {reason}")),
        SimError::Integration { time, reason } => RunStatus::diverged(*time, format!("integration failed: {reason}")),
        other => RunStatus::interrupted(time, other.to_string()),
    }
}

/// The metrics of a run of `scenario`, folding the windows its claims measure.
fn run_metrics(scenario: &Scenario, n: usize, dt: f64) -> RunMetrics {
    let mut m =
        if scenario.leader.is_some() { RunMetrics::new(n, dt).with_formation() } else { RunMetrics::new(n, dt) };
    for c in &scenario.claims {
        m.watch_after(c.after.unwrap_or(0.0));
    }
    m
}

/// What drone `i` observes at the current time, owned (see [`Simulation::observation`]).
#[derive(Clone, Debug, PartialEq)]
pub struct AgentObservation {
    /// time [s]
    pub time: f64,
    /// own navigation state
    pub own: OwnState<f64>,
    /// the messages that reached it, delayed, with the link weights
    pub received: Vec<Received<f64>>,
    /// the neighbours its own sensors see
    pub sensed: Vec<SensedNeighbour<f64>>,
}

/// The integrator `settings` ask for, over a state of `len` components.
fn integrator_of(settings: &crate::scenario::SimulationSettings, len: usize) -> Integrator {
    match settings.integrator {
        IntegratorKind::Rk4 => Integrator::Rk4(Rk4::new(len, settings.physics_substeps)),
        IntegratorKind::Dopri5 => Integrator::Dopri5(DormandPrince::new(len, settings.rtol, settings.atol)),
    }
}

impl Simulation {
    /// Builds the run of a validated scenario. `source` names the scenario file in logs.
    pub fn new(scenario: Scenario, source: &str, options: RunOptions) -> Result<Self, SimError> {
        let controllers = crate::kinds::build_agent_controllers(&scenario)?;
        Self::with_controllers(scenario, source, options, controllers)
    }

    /// Builds the run with the given controllers, one per drone, in place of the ones the
    /// scenario's kind builds (the firmware in the loop: `firmware_link`).
    pub fn with_controllers(
        scenario: Scenario,
        source: &str,
        options: RunOptions,
        controllers: Vec<Box<dyn AgentController>>,
    ) -> Result<Self, SimError> {
        let n = scenario.agents.len();
        if controllers.len() != n {
            return Err(SimError::Commands(format!("{} controllers given for {n} agents", controllers.len())));
        }
        let seed = scenario.simulation.seed;
        let plant = crate::kinds::build_plant(&scenario);
        let x = plant.initial_state();
        let own: Vec<OwnState<f64>> = (0..n).map(|i| plant.own_state(&x, i)).collect();
        let initial: Vec<Message<f64>> = own
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let mut m = Message::new(i as u16, 0.0, s.position, s.velocity);
                m.shared = controllers[i].shared(s);
                m
            })
            .collect();
        let mut network = Network::new(&scenario.network, n, seed, &initial).map_err(|e| e.within("network"))?;
        let faults = FaultRun::new(&scenario);
        if faults.is_some() {
            network.set_faults(LinkFaults::new(&scenario.faults, &network.link_pairs(), seed));
        }
        let world = Disturbances::new(&scenario.disturbance, n, seed).map_err(|e| e.within("disturbance"))?;
        let settings = &scenario.simulation;
        let integrator = integrator_of(settings, x.len());
        let dt = settings.control_period;
        let extensions =
            crate::kinds::extensions_of(&scenario, &*crate::kinds::controller_kind(&scenario.controller)?)?;
        let senses = extensions.iter().any(|e| e.senses());
        Ok(Self {
            steps: settings.steps(),
            record_every: settings.record_every(),
            dt,
            metrics: run_metrics(&scenario, n, dt),
            sensing_range: scenario.sensing.range(),
            scenario,
            source: source.to_string(),
            plant,
            controllers,
            network,
            world,
            integrator,
            x,
            step: 0,
            inputs: vec![Actuation::Force(Vec3::zeros()); n],
            ticks: vec![TickRecord::default(); n],
            own,
            positions: vec![Vec3::zeros(); n],
            velocities: vec![Vec3::zeros(); n],
            messages: initial,
            received: Vec::with_capacity(n),
            sensed: Vec::with_capacity(n),
            samples: Vec::with_capacity(n),
            estimates: vec![None; n],
            truths: vec![Vec3::zeros(); n],
            log: options.log,
            log_encoding: LogEncoding::default(),
            recorder: None,
            last_closest: None,
            formation_samples: Vec::with_capacity(n),
            controller_time: Duration::ZERO,
            controller_ticks: 0,
            broadcast_step: None,
            extensions,
            readings: if senses { vec![AgentReadings::default(); n] } else { Vec::new() },
            parallel: n >= agent_ticks::PARALLEL_MIN_AGENTS,
            grid: CellGrid::new(),
            use_index: n >= agent_ticks::SPATIAL_INDEX_MIN_AGENTS,
            near: Vec::new(),
            nearest: vec![swarm_phases::NO_NEAREST; n],
            nearest_step: None,
            sampled_step: None,
            stopped: None,
            faults,
            events: Vec::new(),
        })
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// Control periods done and in all.
    pub fn progress(&self) -> (u64, u64) {
        (self.step, self.steps)
    }

    /// True once the scenario's duration is reached.
    pub fn is_finished(&self) -> bool {
        self.step >= self.steps
    }

    /// The scenario being run.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The plant's state vector.
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// Drone `i`'s true navigation state.
    pub fn own_state(&self, i: usize) -> OwnState<f64> {
        self.plant.own_state(&self.x, i)
    }

    /// What drone `i`'s controller produced at the last step (actuation, flags, breakdown terms).
    pub fn tick_record(&self, i: usize) -> &TickRecord {
        &self.ticks[i]
    }

    /// The metrics accumulated so far.
    pub fn metrics(&self) -> &RunMetrics {
        &self.metrics
    }

    /// The world extension of type `T` (e.g. [`FencingScene`], [`PayloadWatch`]), when the
    /// scenario has one.
    pub fn extension<T: WorldExtension + 'static>(&self) -> Option<&T> {
        self.extensions.iter().find_map(|e| e.as_any().downcast_ref::<T>())
    }

    /// P2: the load and its cables watched so far, when the plant carries a load.
    pub fn payload(&self) -> Option<&PayloadWatch> {
        self.extension()
    }

    /// P3: the target, obstacles and fencing metrics, when the scenario has a `[target]`.
    pub fn fencing(&self) -> Option<&FencingScene> {
        self.extension()
    }

    /// Wall-clock time spent inside the timed controller ticks, and the number of ticks
    /// timed (not in the summary, which stays deterministic): every tick in the sequential
    /// step, one in 16 in the parallel step of a large swarm (`agent_ticks`), so the mean is
    /// the time over the count either way.
    pub fn controller_wall_time(&self) -> (Duration, u64) {
        (self.controller_time, self.controller_ticks)
    }

    /// The inputs applied over the last control period, one per drone.
    pub fn commands(&self) -> &[Actuation<f64>] {
        &self.inputs
    }

    /// The observers' disturbance estimates [N] at the start of the last control period.
    pub fn disturbance_estimates(&self) -> &[Option<Vec3<f64>>] {
        &self.estimates
    }

    /// What drone `i`'s controller would observe at the current time: the same messages and
    /// readings `step` hands it next. `None` when there is no drone `i`.
    pub fn observation(&mut self, i: usize) -> Option<AgentObservation> {
        if i >= self.controllers.len() {
            return None;
        }
        let t = self.time();
        self.broadcast(t);
        self.network.receive(t, i, &mut self.received);
        self.sense_neighbours(i);
        let mut own = self.own[i];
        if let Some(f) = &self.faults {
            f.readings().corrupt(i, t, self.step, &mut own, &mut self.received);
        }
        Some(AgentObservation { time: t, own, received: self.received.clone(), sensed: self.sensed.clone() })
    }

    /// Whether sensing goes through the cell grid (on by default from
    /// 64 drones with a finite sensing range) or visits every drone; both give the same
    /// neighbours in the same order, so the run does not change. For checks and benchmarks.
    pub fn use_spatial_index(&mut self, on: bool) {
        self.use_index = on;
        self.broadcast_step = None;
    }

    /// Whether the per-drone phases of a step (reading the states, the ticks, the metrics
    /// samples) run across all cores (on by default from 256 drones) or in order; both give
    /// the same results. For checks and benchmarks.
    pub fn use_parallel_step(&mut self, on: bool) {
        self.parallel = on;
    }

    /// Whether to keep the metrics' whole time series ([`RunMetrics::series`]; the default).
    /// Off, a run's memory stays flat however long it runs; the claims are measured the same.
    pub fn keep_series(&mut self, on: bool) {
        self.metrics.keep_series(on);
    }

    /// How the MCAP log encodes its messages (protobuf unless set); set it before the first step.
    pub fn set_log_encoding(&mut self, encoding: LogEncoding) {
        self.log_encoding = encoding;
    }

    /// Advances one control period.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.step_with(None)
    }

    /// Advances one control period; with `commands` (one per drone, finite) they replace the on-board controllers' outputs,
    /// pass through the same input limits as the controllers' own (`Controller::bound_external`: P0's `F_max`) and go to the same plant.
    /// The controllers are then not ticked: their observers and states stay as they were.
    pub fn step_with(&mut self, commands: Option<&[Actuation<f64>]>) -> Result<(), SimError> {
        let t = self.time();
        let n = self.controllers.len();
        if let Some(c) = commands {
            if c.len() != n {
                return Err(SimError::Commands(format!("{} commands given for {n} agents", c.len())));
            }
            if let Some(i) = c.iter().position(|a| !a.as_vec3().iter().all(|x| x.is_finite())) {
                return Err(SimError::Commands(format!("the command of agent {i} is not finite")));
            }
        }
        if let Some(f) = &mut self.faults {
            f.advance(t, self.step, &self.network, &mut self.events);
        }
        self.broadcast(t);
        match commands {
            Some(c) => self.apply_commands(c),
            None => {
                self.sense_world(t);
                self.tick_all(t);
            }
        }
        let result = self.finish_step(t);
        if let Err(e) = &result {
            self.stopped = Some(status_of_error(e, self.time()));
        }
        result
    }

    /// Marks the run as stopped by its caller for `reason`: its summary has status
    /// `interrupted` and passes no claim. A run that already diverged keeps that status.
    pub fn interrupt(&mut self, reason: impl Into<String>) {
        if self.stopped.is_none() {
            self.stopped = Some(RunStatus::interrupted(self.time(), reason));
        }
    }

    /// How the run stands: completed at its end, diverged, or interrupted (also when it is
    /// summarised before its end without a reason given).
    pub fn status(&self) -> RunStatus {
        match &self.stopped {
            Some(s) => s.clone(),
            None if self.is_finished() => RunStatus::completed(self.time()),
            None => RunStatus::interrupted(
                self.time(),
                format!("stopped before the end, t = {:.3} s", self.steps as f64 * self.dt),
            ),
        }
    }

    /// Advances one control period with every on-board controller ticked as in [`Simulation::step`],
    /// then `residuals` (one per drone, finite, of the plant's input kind) added to their commands;
    /// each sum passes the controller's input limits (`Controller::bound_external`) and goes to the
    /// same plant: a residual policy on top of the scenario's own controllers. Zero residuals give
    /// the native step exactly.
    pub fn step_with_residuals(&mut self, residuals: &[Actuation<f64>]) -> Result<(), SimError> {
        let t = self.time();
        let n = self.controllers.len();
        if residuals.len() != n {
            return Err(SimError::Commands(format!("{} residuals given for {n} agents", residuals.len())));
        }
        if let Some(i) = residuals.iter().position(|a| !all_finite(a)) {
            return Err(SimError::Commands(format!("the residual of agent {i} is not finite")));
        }
        if let Some(f) = &mut self.faults {
            f.advance(t, self.step, &self.network, &mut self.events);
        }
        self.broadcast(t);
        self.sense_world(t);
        self.tick_all(t);
        // a zero residual leaves the controller's command, within its limits by construction,
        // as it is: bounding it again could move a saturated one by rounding
        for (i, r) in residuals.iter().enumerate().filter(|(_, r)| !is_zero(r)) {
            let sum = plus(self.inputs[i], *r)
                .ok_or_else(|| SimError::Commands(format!("the residual of agent {i} is not of its command's kind")))?;
            let (bounded, saturated) = self.controllers[i].bound_external(&self.own[i], sum);
            let tick = &mut self.ticks[i];
            tick.actuation = Some(bounded);
            tick.flags.saturated |= saturated;
            tick.effort = bounded.as_vec3().norm();
            self.inputs[i] = bounded;
        }
        // the ticks sampled the drones under the controllers' own inputs: sample again
        self.sampled_step = None;
        self.finish_step(t)
    }

    /// Outside `commands` in place of the controllers' outputs, through their input limits.
    fn apply_commands(&mut self, commands: &[Actuation<f64>]) {
        for (i, c) in commands.iter().enumerate() {
            self.estimates[i] = self.controllers[i].disturbance_estimate();
            // the controller's own input limits (P0: F_max), then the same plant
            let (bounded, saturated) = self.controllers[i].bound_external(&self.own[i], *c);
            let tick = &mut self.ticks[i];
            tick.actuation = Some(bounded);
            tick.flags = Default::default();
            tick.flags.saturated = saturated;
            tick.effort = bounded.as_vec3().norm();
            tick.terms.iter_mut().for_each(|v| *v = [0.0; 3]);
            self.inputs[i] = bounded;
        }
    }

    /// What every drone senses of the world extensions at `t`, before any tick.
    fn sense_world(&mut self, t: f64) {
        if self.readings.is_empty() {
            return;
        }
        for r in &mut self.readings {
            r.target = None;
            r.obstacles.clear();
        }
        for e in &mut self.extensions {
            e.sense(t, &self.positions, &mut self.readings);
        }
    }

    /// Reads every drone's state and broadcasts its message at `t`, once per step.
    fn broadcast(&mut self, t: f64) {
        if self.broadcast_step == Some(self.step) {
            return;
        }
        self.broadcast_step = Some(self.step);
        self.read_states(t);
        self.network.broadcast(t, &self.messages);
        self.world.advance_to(t);
        if self.sensing_index().is_some() {
            self.grid.rebuild(&self.positions, self.sensing_range);
        }
    }

    /// The grid to sense through, when it is in use.
    fn sensing_index(&self) -> Option<&CellGrid> {
        (self.use_index && self.sensing_range.is_finite()).then_some(&self.grid)
    }

    /// Metrics, log and integration of the step that started at `t`.
    fn finish_step(&mut self, t: f64) -> Result<(), SimError> {
        self.sample_metrics(t);
        if self.log.is_some() && self.step.is_multiple_of(self.record_every) {
            self.record_frame(t)?;
        }
        self.integrator
            .advance(&self.plant, t, &mut self.x, &self.inputs, &self.world, self.dt)
            .map_err(|e| SimError::Integration { time: e.time, reason: e.reason })?;
        self.step += 1;
        self.plant.check(&self.x).map_err(|f| SimError::Diverged {
            time: self.time(),
            agent: f.agent,
            reason: f.reason,
        })?;
        Ok(())
    }

    /// Runs to the end, calling `progress(done, total)` every control period.
    pub fn run(&mut self, progress: &mut dyn FnMut(u64, u64)) -> Result<(), SimError> {
        while !self.is_finished() {
            self.step()?;
            progress(self.step, self.steps);
        }
        Ok(())
    }

    /// Closes the log and builds the summary of the run so far.
    pub fn finish(mut self) -> Result<Summary, SimError> {
        if let Some(r) = self.recorder.take() {
            r.finish()?;
        }
        let mut summary = Summary::new(
            &self.scenario,
            &self.source,
            &self.metrics,
            self.network.stats(),
            self.integrator.stats(),
            self.time(),
        );
        summary.run_id = crate::run_id::run_id(&self.scenario, &self.source);
        summary.safety = crate::safety::SafetySummary::of(self.controllers.iter().filter_map(|c| c.safety()));
        if let Some(f) = &mut self.faults {
            f.close(self.step as f64 * self.dt, &self.network, &mut self.events);
        }
        summary.events = std::mem::take(&mut self.events);
        let status = self.status();
        let summary = self.extensions.iter().fold(summary, |s, e| e.summarise(&self.scenario, s));
        Ok(summary.with_events_in_order().with_status(status))
    }

    /// What each drone's safety filter did so far (empty without `[safety]`).
    pub fn safety_stats(&self) -> Vec<&crate::safety::SafetyStats> {
        self.controllers.iter().filter_map(|c| c.safety()).collect()
    }

    /// The neighbours drone `i`'s own sensors see (current relative states within range).
    fn sense_neighbours(&mut self, i: usize) {
        let grid = (self.use_index && self.sensing_range.is_finite()).then_some(&self.grid);
        sense_within(grid, &self.positions, &self.velocities, i, self.sensing_range, &mut self.sensed, &mut self.near);
    }

    /// The metrics of the step that started at `t`, after every drone's tick.
    fn sample_metrics(&mut self, t: f64) {
        // the ticks sample every drone after its tick; outside commands leave it to here
        if self.sampled_step != Some(self.step) {
            self.sample_agents(t);
        }
        // large swarms (no per-pair table in the metrics) take the closest pair from sensing
        let large = self.controllers.len() >= agent_ticks::PARALLEL_MIN_AGENTS;
        let sensed = if large && self.nearest_step == Some(self.step) { self.closest_sensed_pair() } else { None };
        self.last_closest = match sensed {
            Some(c) => self.metrics.sample_with_closest(t, &self.samples, &self.velocities, Some(c)),
            None => self.metrics.sample(t, &self.samples, &self.positions, &self.velocities),
        };
        self.sample_formation(t);
        let step = StepState {
            time: t,
            plant: &self.plant,
            x: &self.x,
            inputs: &self.inputs,
            world: &self.world,
            positions: &self.positions,
            velocities: &self.velocities,
            ticks: &self.ticks,
        };
        for e in &mut self.extensions {
            e.sample(&step);
        }
    }

    /// The formation errors against the leader at `t`, when the scenario has one.
    fn sample_formation(&mut self, t: f64) {
        let Some(leader) = self.scenario.leader.as_ref() else { return };
        let l = leader.at(t);
        let v_l = formation_core::model::velocity_of(l.speed, l.heading, l.path_angle);
        self.formation_samples.clear();
        for i in 0..self.controllers.len() {
            let tick = &self.ticks[i];
            let term = |name: &str| tick.names.iter().position(|n| *n == name).map(|k| tick.terms[k]);
            let offset = self.scenario.agents[i].offset();
            self.formation_samples.push(FormationSample {
                position_error: (self.positions[i] - l.position - offset).norm(),
                velocity_error: (self.velocities[i] - v_l).norm(),
                sliding: term("sliding_variable").map(|s| Vec3::from(s).norm()),
                hamiltonian: term("hamiltonian").map(|h| h[0]),
                command: match self.inputs[i] {
                    Actuation::SpeedHeadingPath(u) => Some(u),
                    _ => None,
                },
                limits: self.plant.limit_activity(t, &self.x, i, &self.inputs[i], &self.world),
            });
        }
        self.metrics.sample_formation(t, &self.formation_samples);
    }

    fn record_frame(&mut self, t: f64) -> Result<(), SimError> {
        if self.recorder.is_none() {
            let Some(path) = self.log.as_ref() else { return Ok(()) };
            let kind = crate::kinds::controller_kind(&self.scenario.controller).ok();
            let meta = RecordMeta {
                scenario: self.scenario.name.clone(),
                source: self.source.clone(),
                seed: self.scenario.simulation.seed,
                run_id: crate::run_id::run_id(&self.scenario, &self.source),
                agent_count: self.controllers.len(),
                safety_distance: kind.as_ref().and_then(|k| k.safety_distance()).unwrap_or(0.0),
                controller: self.scenario.controller.name().to_string(),
                command_limit: kind.as_ref().and_then(|k| k.command_limit()).unwrap_or(0.0),
                plant: self.plant.name().to_string(),
                term_names: self
                    .ticks
                    .first()
                    .map(|t| t.names.iter().map(|s| s.to_string()).collect())
                    .unwrap_or_default(),
            };
            let scenario = self.scenario.to_toml();
            self.recorder = Some(Recorder::create_with_scenario(path, &meta, self.log_encoding, Some(&scenario))?);
        }
        let angles = self.plant.attitude_angles();
        let agents = (0..self.controllers.len())
            .map(|i| {
                let tick = &self.ticks[i];
                AgentFrame {
                    position: self.own[i].position.into(),
                    velocity: self.own[i].velocity.into(),
                    attitude: self.own[i].attitude.into(),
                    orientation: angles.orientation(self.own[i].attitude.into()),
                    command: self.inputs[i].as_vec3().into(),
                    effort: tick.effort,
                    terms: tick.terms.clone(),
                    disturbance: self.truths[i].into(),
                    disturbance_estimate: self.estimates[i].map(Into::into),
                    saturated: tick.flags.saturated,
                    non_finite_input: tick.flags.non_finite_input,
                    barrier_breached: tick.flags.barrier_breached,
                }
            })
            .collect();
        let point = self.metrics.folds().last();
        let metrics = MetricsFrame {
            min_distance: self.last_closest.map_or(f64::INFINITY, |c| c.distance),
            min_pair: self.last_closest.map_or([0, 0], |c| c.pair),
            sync_error: point.map_or(0.0, |p| p.sync_error),
            formation_error: self.metrics.formation().and_then(|f| f.series().last()).map(|p| p.max_position_error),
            disturbance_error: self.samples.iter().filter_map(|s| s.disturbance_error).collect(),
            link_count: self.network.link_count(),
        };
        if let Some(r) = self.recorder.as_mut() {
            let (mut objects, mut fixed) = (Vec::new(), Vec::new());
            for e in &self.extensions {
                e.scene_objects(t, &mut objects);
                if r.frames_written() == 0 {
                    e.static_objects(&mut fixed);
                }
            }
            r.write_with_objects(&Frame { time: t, agents, metrics }, &objects)?;
            if !fixed.is_empty() {
                r.write_static_objects(&fixed)?;
            }
            for e in &self.extensions {
                e.record(t, r)?;
            }
        }
        Ok(())
    }
}

/// Whether every number of `a` is finite.
fn all_finite(a: &Actuation<f64>) -> bool {
    let thrust = match a {
        Actuation::ThrustTorque { thrust, .. } => *thrust,
        _ => 0.0,
    };
    thrust.is_finite() && a.as_vec3().iter().all(|x| x.is_finite())
}

/// Whether every number of `a` is zero.
fn is_zero(a: &Actuation<f64>) -> bool {
    let thrust = match a {
        Actuation::ThrustTorque { thrust, .. } => *thrust,
        _ => 0.0,
    };
    thrust == 0.0 && a.as_vec3().iter().all(|x| *x == 0.0)
}

/// `a + b` number by number, when both are of one kind.
fn plus(a: Actuation<f64>, b: Actuation<f64>) -> Option<Actuation<f64>> {
    use Actuation as A;
    Some(match (a, b) {
        (A::Force(x), A::Force(y)) => A::Force(x + y),
        (A::WindAxisForce(x), A::WindAxisForce(y)) => A::WindAxisForce(x + y),
        (A::SpeedHeadingPath(x), A::SpeedHeadingPath(y)) => A::SpeedHeadingPath(x + y),
        (A::ThrustLoadBank(x), A::ThrustLoadBank(y)) => A::ThrustLoadBank(x + y),
        (A::ThrustTorque { thrust: t, torque: q }, A::ThrustTorque { thrust: u, torque: r }) => {
            A::ThrustTorque { thrust: t + u, torque: q + r }
        }
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p0() -> Scenario {
        shipped("p0_collision_free_formation")
    }

    fn shipped(name: &str) -> Scenario {
        let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        Scenario::from_file(&path).unwrap_or_else(|e| panic!("the shipped {name} loads: {e}"))
    }

    /// Runs `scenario` cut to `duration` [s] on the parallel or the sequential path: the
    /// state after every step, bit for bit, whether any drone sensed an obstacle, and the
    /// summary.
    fn run_on_path(mut scenario: Scenario, duration: f64, parallel: bool) -> (Vec<Vec<u64>>, bool, String) {
        scenario.simulation.duration = duration;
        let mut sim = Simulation::new(scenario, "test", RunOptions::default()).expect("builds");
        sim.use_parallel_step(parallel);
        let (mut states, mut sensed_obstacle) = (Vec::new(), false);
        while !sim.is_finished() {
            sim.step().expect("steps");
            states.push(sim.state().iter().map(|x| x.to_bits()).collect());
            sensed_obstacle |= sim.readings.iter().any(|r| !r.obstacles.is_empty());
        }
        (states, sensed_obstacle, sim.finish().expect("finishes").to_json())
    }

    #[test]
    fn world_extensions_step_the_same_on_the_parallel_path() {
        // P3 (target and obstacles sensed before the ticks), with and without the safety
        // filter (whose scenario has no obstacles), and P2 (the load watched after the ticks)
        for (name, duration, obstacles, key) in [
            ("p3_fencing_manoeuvring_target", 20.0, true, "\"fencing\""),
            ("safety_p3_manoeuvring_target", 10.0, false, "\"fencing\""),
            ("p2_slung_load_transport", 2.0, false, "\"payload\""),
        ] {
            let (states, sensed, summary) = run_on_path(shipped(name), duration, false);
            let (par_states, par_sensed, par_summary) = run_on_path(shipped(name), duration, true);
            assert_eq!(sensed, obstacles, "{name}: obstacles sensed");
            assert_eq!(par_sensed, sensed, "{name}");
            for (k, (a, b)) in states.iter().zip(&par_states).enumerate() {
                assert_eq!(a, b, "{name}: state after step {k}");
            }
            assert_eq!(states.len(), par_states.len(), "{name}");
            assert_eq!(summary, par_summary, "{name}: summary");
            assert!(summary.contains(key), "{name}: the summary has the extension's part");
        }
    }

    #[test]
    fn commands_from_outside_drive_the_same_plant() {
        let mut native = Simulation::new(p0(), "p0", RunOptions::default()).expect("builds");
        let mut driven = Simulation::new(p0(), "p0", RunOptions::default()).expect("builds");
        for _ in 0..50 {
            native.step().expect("steps");
            let commands = native.commands().to_vec();
            driven.step_with(Some(&commands)).expect("steps");
            assert_eq!(native.state(), driven.state());
        }
        assert!(driven.step_with(Some(&native.commands()[1..])).is_err());
        let mut bad = native.commands().to_vec();
        bad[3] = Actuation::WindAxisForce(Vec3::new(f64::NAN, 0.0, 0.0));
        assert!(matches!(driven.step_with(Some(&bad)), Err(SimError::Commands(_))));
    }

    #[test]
    fn zero_residuals_leave_the_run_as_it_is() {
        let mut native = Simulation::new(p0(), "p0", RunOptions::default()).expect("builds");
        let mut residual = Simulation::new(p0(), "p0", RunOptions::default()).expect("builds");
        let zero = vec![Actuation::WindAxisForce(Vec3::zeros()); 10];
        for _ in 0..50 {
            native.step().expect("steps");
            residual.step_with_residuals(&zero).expect("steps");
            assert_eq!(native.state(), residual.state());
            assert_eq!(native.commands(), residual.commands());
        }
        let push = vec![Actuation::WindAxisForce(Vec3::new(20.0, 0.0, 0.0)); 10];
        residual.step_with_residuals(&push).expect("steps");
        native.step().expect("steps");
        let (a, b) = (native.commands()[0].as_vec3(), residual.commands()[0].as_vec3());
        assert!(b.x > a.x, "the residual thrust adds to the controller's: {} vs {}", b.x, a.x);
        assert!(residual.step_with_residuals(&zero[1..]).is_err());
        let force = vec![Actuation::Force(Vec3::new(1.0, 0.0, 0.0)); 10];
        assert!(matches!(residual.step_with_residuals(&force), Err(SimError::Commands(_))));
    }

    #[test]
    fn an_observation_is_what_the_controller_then_sees() {
        let mut a = Simulation::new(p0(), "p0", RunOptions::default()).expect("builds");
        let mut b = Simulation::new(p0(), "p0", RunOptions::default()).expect("builds");
        for _ in 0..30 {
            let seen = a.observation(5).expect("agent 5 exists");
            assert_eq!(seen.time, a.time());
            assert_eq!(seen.own.position, a.own_state(5).position);
            a.step().expect("steps");
            b.step().expect("steps");
            assert_eq!(a.state(), b.state(), "observing must not change the run");
        }
        assert!(!a.observation(5).expect("exists").received.is_empty());
        assert!(a.observation(10).is_none());
    }
}
