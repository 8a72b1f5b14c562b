//! The metrics of a whole run, accumulated every control period.

use formation_core::Vec3;
use rayon::prelude::*;
use serde::Serialize;

use super::formation_error::{FormationMetrics, FormationSample, FormationSummary};
use super::sync_error::{max_velocity_error, sync_error};
use crate::spatial::ClosestPairSearch;
use crate::spatial::pairwise::{ClosestPair, closest_pair};

/// Per-pair distance tables are kept up to this many agents.
pub const PAIR_TABLE_MAX_AGENTS: usize = 64;

/// From this many agents the per-agent sums are updated across all cores.
const PARALLEL_MIN_AGENTS: usize = 256;

/// Agents per rayon task of the per-agent sums.
const AGENTS_PER_TASK: usize = 512;

/// One sample of the scalar time series kept for the claims.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SeriesPoint {
    /// time [s]
    pub time: f64,
    /// closest-pair distance [m]
    pub min_distance: f64,
    /// `mu(t)` [m^2/s^2]
    pub sync_error: f64,
    /// `max_i |d_i - d_hat_i|` [N] (NaN without observer)
    pub disturbance_error: f64,
}

/// Streaming accumulator of a run's metrics.
#[derive(Clone, Debug)]
pub struct RunMetrics {
    n: usize,
    samples: u64,
    min: Option<(ClosestPair, f64)>,
    pair_min: Vec<(f64, f64)>,
    pair_buffer: Vec<f64>,
    series: Vec<SeriesPoint>,
    /// whether `series` keeps every point (else only `folds` see them)
    keep_series: bool,
    /// what the claims and the summary read of the series
    folds: super::series_folds::SeriesFolds,
    effort_sum: Vec<f64>,
    effort_sq_sum: Vec<f64>,
    saturated: Vec<u64>,
    non_finite: Vec<u64>,
    breached: Vec<u64>,
    disturbance_sq_sum: Vec<f64>,
    truth_sq_sum: Vec<f64>,
    disturbance_final: Vec<f64>,
    /// velocities of the last sample: `max_i,j |v_i - v_j|` is O(n^2), computed at summary time
    final_velocities: Vec<Vec3<f64>>,
    /// the closest pair through a cell grid when no per-pair table is kept
    closest_search: ClosestPairSearch,
    dt: f64,
    formation: Option<FormationMetrics>,
}

/// Per-agent inputs to one sample.
#[derive(Clone, Copy, Debug)]
pub struct AgentSample {
    /// true position [m]
    pub position: Vec3<f64>,
    /// true velocity [m/s]
    pub velocity: Vec3<f64>,
    /// control effort of the tick
    pub effort: f64,
    /// the tick saturated
    pub saturated: bool,
    /// the tick saw a non-finite input
    pub non_finite_input: bool,
    /// the tick saw a breached barrier
    pub barrier_breached: bool,
    /// `|d_i - d_hat_i|` [N] where the controller estimates `d_i`
    pub disturbance_error: Option<f64>,
    /// `|d_i|`, the true unknown force [N]
    pub disturbance: f64,
}

impl AgentSample {
    /// The sample of a drone at `position` with `velocity` whose tick wrote `tick`, under the
    /// true unknown force `truth` [N] and the controller's estimate of it (if any).
    pub fn of(
        position: Vec3<f64>,
        velocity: Vec3<f64>,
        tick: &crate::agent::TickRecord,
        estimate: Option<Vec3<f64>>,
        truth: Vec3<f64>,
    ) -> Self {
        Self {
            position,
            velocity,
            effort: tick.effort,
            saturated: tick.flags.saturated,
            non_finite_input: tick.flags.non_finite_input,
            barrier_breached: tick.flags.barrier_breached,
            disturbance_error: estimate.map(|d_hat| (truth - d_hat).norm()),
            disturbance: truth.norm(),
        }
    }
}

impl RunMetrics {
    /// An accumulator for `n` agents sampled every `dt` seconds.
    pub fn new(n: usize, dt: f64) -> Self {
        let pairs = if n <= PAIR_TABLE_MAX_AGENTS { n * n.saturating_sub(1) / 2 } else { 0 };
        Self {
            n,
            samples: 0,
            min: None,
            pair_min: vec![(f64::INFINITY, 0.0); pairs],
            pair_buffer: Vec::with_capacity(pairs),
            series: Vec::new(),
            keep_series: true,
            folds: Default::default(),
            effort_sum: vec![0.0; n],
            effort_sq_sum: vec![0.0; n],
            saturated: vec![0; n],
            non_finite: vec![0; n],
            breached: vec![0; n],
            disturbance_sq_sum: vec![0.0; n],
            truth_sq_sum: vec![0.0; n],
            disturbance_final: vec![f64::NAN; n],
            final_velocities: Vec::new(),
            closest_search: ClosestPairSearch::new(),
            dt,
            formation: None,
        }
    }

    /// Also accumulates P1's formation metrics (runs with a virtual leader).
    pub fn with_formation(mut self) -> Self {
        self.formation = Some(FormationMetrics::new(self.n, self.dt));
        self
    }

    /// Adds the formation samples at `time` (ignored without `with_formation`).
    pub fn sample_formation(&mut self, time: f64, agents: &[FormationSample]) {
        if let Some(f) = self.formation.as_mut() {
            f.sample(time, agents);
        }
    }

    /// P1's formation metrics, in runs with a virtual leader.
    pub fn formation(&self) -> Option<&FormationMetrics> {
        self.formation.as_ref()
    }

    /// Adds the sample at `time`; returns the closest pair then.
    pub fn sample(
        &mut self,
        time: f64,
        agents: &[AgentSample],
        positions: &[Vec3<f64>],
        velocities: &[Vec3<f64>],
    ) -> Option<ClosestPair> {
        let table = if self.pair_min.is_empty() { None } else { Some(&mut self.pair_buffer) };
        let closest = match table {
            Some(table) => closest_pair(positions, Some(table)),
            None => self.closest_search.find(positions),
        };
        if closest.is_some() {
            for (k, d) in self.pair_buffer.iter().enumerate() {
                if *d < self.pair_min[k].0 {
                    self.pair_min[k] = (*d, time);
                }
            }
        }
        self.record(time, agents, velocities, closest);
        closest
    }

    /// [`RunMetrics::sample`] when the closest pair at `time` is already known, e.g. from
    /// the neighbours the drones sensed: `closest` must be what [`closest_pair`] gives
    /// (the per-pair table, kept up to 64 agents, is then not updated).
    pub fn sample_with_closest(
        &mut self,
        time: f64,
        agents: &[AgentSample],
        velocities: &[Vec3<f64>],
        closest: Option<ClosestPair>,
    ) -> Option<ClosestPair> {
        self.closest_search.remember(closest);
        self.record(time, agents, velocities, closest);
        closest
    }

    /// Everything of a sample but the per-pair table.
    fn record(&mut self, time: f64, agents: &[AgentSample], velocities: &[Vec3<f64>], closest: Option<ClosestPair>) {
        self.samples += 1;
        if let Some(c) = closest
            && self.min.is_none_or(|(m, _)| c.distance < m.distance)
        {
            self.min = Some((c, time));
        }
        let worst_disturbance = if agents.len() >= PARALLEL_MIN_AGENTS {
            self.accumulate_parallel(agents)
        } else {
            let mut worst = f64::NAN;
            for (i, a) in agents.iter().enumerate() {
                self.effort_sum[i] += a.effort;
                self.effort_sq_sum[i] += a.effort * a.effort;
                self.saturated[i] += a.saturated as u64;
                self.non_finite[i] += a.non_finite_input as u64;
                self.breached[i] += a.barrier_breached as u64;
                self.truth_sq_sum[i] += a.disturbance * a.disturbance;
                if let Some(e) = a.disturbance_error {
                    self.disturbance_sq_sum[i] += e * e;
                    self.disturbance_final[i] = e;
                    worst = worst_of(worst, e);
                }
            }
            worst
        };
        let point = SeriesPoint {
            time,
            min_distance: closest.map_or(f64::INFINITY, |c| c.distance),
            sync_error: sync_error(velocities),
            disturbance_error: worst_disturbance,
        };
        self.folds.push(point);
        if self.keep_series {
            self.series.push(point);
        }
        self.final_velocities.clear();
        self.final_velocities.extend_from_slice(velocities);
    }

    /// The per-agent sums of the sequential loop across all cores (each agent's sums are
    /// its own); the worst disturbance error is a maximum, the same in any order.
    fn accumulate_parallel(&mut self, agents: &[AgentSample]) -> f64 {
        let effort = self.effort_sum.par_iter_mut().zip(self.effort_sq_sum.par_iter_mut());
        let flags = self.saturated.par_iter_mut().zip(self.non_finite.par_iter_mut()).zip(self.breached.par_iter_mut());
        let disturbance = self
            .truth_sq_sum
            .par_iter_mut()
            .zip(self.disturbance_sq_sum.par_iter_mut())
            .zip(self.disturbance_final.par_iter_mut());
        agents
            .par_iter()
            .zip(effort)
            .zip(flags)
            .zip(disturbance)
            .with_min_len(AGENTS_PER_TASK)
            .map(|(((a, (sum, sq)), ((saturated, non_finite), breached)), ((truth, error_sq), error_final))| {
                *sum += a.effort;
                *sq += a.effort * a.effort;
                *saturated += a.saturated as u64;
                *non_finite += a.non_finite_input as u64;
                *breached += a.barrier_breached as u64;
                *truth += a.disturbance * a.disturbance;
                match a.disturbance_error {
                    Some(e) => {
                        *error_sq += e * e;
                        *error_final = e;
                        e
                    }
                    None => f64::NAN,
                }
            })
            .reduce(|| f64::NAN, worst_of)
    }

    /// The time series, one point per sample (empty when not kept: [`RunMetrics::keep_series`]).
    pub fn series(&self) -> &[SeriesPoint] {
        &self.series
    }

    /// Whether to keep every point of the series (the default; the claims need only the
    /// folds, so a run that does not return the series holds constant memory).
    pub fn keep_series(&mut self, on: bool) {
        self.keep_series = on;
    }

    /// What the claims and the summary read of the series.
    pub fn folds(&self) -> &super::series_folds::SeriesFolds {
        &self.folds
    }

    /// Folds the maxima from `after` on too (a claim's window start) [s].
    pub fn watch_after(&mut self, after: f64) {
        self.folds.watch_after(after);
    }

    /// The summary of everything accumulated.
    pub fn summary(&self) -> RunMetricsSummary {
        let samples = self.samples.max(1) as f64;
        let first = self.folds.first();
        let last = self.folds.last();
        let pairs = if self.pair_min.is_empty() {
            Vec::new()
        } else {
            let mut out = Vec::with_capacity(self.pair_min.len());
            let mut k = 0;
            for i in 0..self.n {
                for j in i + 1..self.n {
                    out.push(PairMinimum { pair: [i, j], distance: self.pair_min[k].0, time: self.pair_min[k].1 });
                    k += 1;
                }
            }
            out
        };
        RunMetricsSummary {
            samples: self.samples,
            min_pairwise_distance: self.min.map(|(c, t)| MinDistance { distance: c.distance, pair: c.pair, time: t }),
            pair_min_distance: pairs,
            sync_error_initial: first.map_or(0.0, |p| p.sync_error),
            sync_error_final: last.map_or(0.0, |p| p.sync_error),
            sync_error_max: self.folds.sync_error_max(),
            max_velocity_error_final: if self.samples == 0 {
                0.0
            } else if self.n <= 2000 {
                max_velocity_error(&self.final_velocities)
            } else {
                f64::NAN
            },
            disturbance_rms: self.truth_sq_sum.iter().map(|s| (s / samples).sqrt()).collect(),
            disturbance_error_rms: self.disturbance_sq_sum.iter().map(|s| (s / samples).sqrt()).collect(),
            disturbance_error_final: self.disturbance_final.clone(),
            control_effort_mean: self.effort_sum.iter().map(|s| s / samples).collect(),
            control_effort_integral_squared: self.effort_sq_sum.iter().map(|s| s * self.dt).collect(),
            saturated_fraction: self.saturated.iter().map(|c| *c as f64 / samples).collect(),
            non_finite_input_ticks: self.non_finite.iter().sum(),
            barrier_breached_ticks: self.breached.iter().sum(),
            formation: self.formation.as_ref().map(|f| f.summary()),
        }
    }
}

/// The larger of two disturbance errors, NaN standing for "none" (associative and
/// commutative, so a parallel reduction gives the sequential loop's answer).
fn worst_of(a: f64, b: f64) -> f64 {
    if a.is_nan() {
        b
    } else if b.is_nan() {
        a
    } else {
        a.max(b)
    }
}

/// The closest approach of the run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MinDistance {
    /// `min_t min_{i<j} E_ij(t)` [m]
    pub distance: f64,
    /// the pair
    pub pair: [usize; 2],
    /// when [s]
    pub time: f64,
}

/// One pair's closest approach.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PairMinimum {
    /// the pair
    pub pair: [usize; 2],
    /// `min_t E_ij(t)` [m]
    pub distance: f64,
    /// when [s]
    pub time: f64,
}

/// The metrics section of the run summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunMetricsSummary {
    /// control periods sampled
    pub samples: u64,
    /// closest approach of any pair
    pub min_pairwise_distance: Option<MinDistance>,
    /// closest approach of every pair (up to 64 agents)
    pub pair_min_distance: Vec<PairMinimum>,
    /// `mu(0)` [m^2/s^2]
    pub sync_error_initial: f64,
    /// `mu(T)` at the end [m^2/s^2]
    pub sync_error_final: f64,
    /// `max_t mu(t)` [m^2/s^2]
    pub sync_error_max: f64,
    /// `max_{i<j} e_ij(T)` at the end [m/s]
    pub max_velocity_error_final: f64,
    /// RMS of the true unknown force `|d_i|` over the run, per agent [N]
    pub disturbance_rms: Vec<f64>,
    /// RMS of `|d_i - d_hat_i|` over the run, per agent [N]
    pub disturbance_error_rms: Vec<f64>,
    /// `|d_i - d_hat_i|` at the end, per agent [N]
    pub disturbance_error_final: Vec<f64>,
    /// mean control effort per agent (controller-defined units, P0: manoeuvring force [N])
    pub control_effort_mean: Vec<f64>,
    /// integral of the squared effort per agent
    pub control_effort_integral_squared: Vec<f64>,
    /// fraction of ticks saturated, per agent
    pub saturated_fraction: Vec<f64>,
    /// ticks (all agents) that saw a non-finite input
    pub non_finite_input_ticks: u64,
    /// ticks (all agents) that saw a breached barrier
    pub barrier_breached_ticks: u64,
    /// P1's formation metrics (runs with a virtual leader)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub formation: Option<FormationSummary>,
}
