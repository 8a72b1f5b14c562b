//! One run of a campaign and its row: the varied values, the seed, how the run ended, each
//! claim's measured value and verdict, the summary metrics and the wall time.

use std::path::Path;
use std::time::Instant;

use super::axis::show;
use super::plan::{Campaign, RunPoint};
use crate::{RunOptions, SimError, Simulation, Summary};

/// The summary metrics a row carries: column name and JSON pointer into `summary.json`.
pub const METRICS: [(&str, &str); 9] = [
    ("min_distance", "/metrics/min_pairwise_distance/distance"),
    ("sync_error_final", "/metrics/sync_error_final"),
    ("max_velocity_error_final", "/metrics/max_velocity_error_final"),
    ("formation_error_final", "/metrics/formation/position_error_final"),
    ("fencing_error_final", "/fencing/final_fencing_error"),
    ("min_obstacle_clearance", "/fencing/min_obstacle_clearance"),
    ("load_error_max", "/payload/max_load_error"),
    ("min_cable_tension", "/payload/min_cable_tension"),
    ("simulated_time", "/simulated_time"),
];

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunEnd {
    /// it reached its duration
    Completed,
    /// the plant left its envelope at `time`
    Diverged {
        /// simulated time [s]
        time: f64,
        /// why
        reason: String,
    },
    /// it could not be built or stepped
    Failed(String),
}

/// One finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// position in the grid
    pub index: usize,
    /// grid point (values without the seed)
    pub point: usize,
    /// the varied values, as written
    pub values: Vec<String>,
    /// the seed
    pub seed: u64,
    /// how it ended
    pub end: RunEnd,
    /// each claim: id, measured value, whether it holds (never on a run that did not complete)
    pub claims: Vec<(String, f64, bool)>,
    /// the [`METRICS`], NaN where the run has none
    pub metrics: Vec<f64>,
    /// wall time of the run [s] (machine-dependent)
    pub wall_time: f64,
}

impl RunEnd {
    /// `completed`, `diverged` or `failed`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Completed => "completed",
            Self::Diverged { .. } => "diverged",
            Self::Failed(_) => "failed",
        }
    }
}

/// The metric at `pointer` of a summary's JSON, NaN where absent or null.
fn metric(summary: &serde_json::Value, pointer: &str) -> f64 {
    summary.pointer(pointer).and_then(serde_json::Value::as_f64).unwrap_or(f64::NAN)
}

/// Runs point `r` of `c` (recorded to `log_dir/run-<index>.mcap` when given).
pub fn run_point(c: &Campaign, r: &RunPoint, log_dir: Option<&Path>) -> RunRow {
    run_point_until(c, r, log_dir, &|| false)
}

/// [`run_point`] that gives up between two steps once `stop()` is true: the row then says
/// `failed` with [`STOPPED`] (a caller that stops discards its rows).
pub fn run_point_until(c: &Campaign, r: &RunPoint, log_dir: Option<&Path>, stop: &(dyn Fn() -> bool + Sync)) -> RunRow {
    let started = Instant::now();
    let (end, summary) = match simulate(c, r, log_dir, stop) {
        Ok(done) => done,
        Err(e) => (RunEnd::Failed(e), None),
    };
    let json = summary.as_ref().and_then(|s| serde_json::to_value(s).ok()).unwrap_or_default();
    let completed = end == RunEnd::Completed;
    let claims = summary
        .as_ref()
        .map(|s| {
            s.claims.iter().map(|k| (k.id.clone(), k.measured, completed && k.pass && k.measured.is_finite())).collect()
        })
        .unwrap_or_default();
    RunRow {
        index: r.index,
        point: r.point,
        values: r.values.iter().map(show).collect(),
        seed: r.seed,
        end,
        claims,
        metrics: METRICS.iter().map(|(_, p)| metric(&json, p)).collect(),
        wall_time: started.elapsed().as_secs_f64(),
    }
}

/// Why a run stopped by its caller failed.
pub const STOPPED: &str = "stopped before its end";

/// Steps `sim` to its end (true), or until `stop()` says to give up (false).
fn run_to_end(sim: &mut Simulation, stop: &(dyn Fn() -> bool + Sync)) -> Result<bool, SimError> {
    while !sim.is_finished() {
        if stop() {
            return Ok(false);
        }
        sim.step()?;
    }
    Ok(true)
}

/// Builds and runs the simulation of `r`: how it ended and its summary.
fn simulate(
    c: &Campaign,
    r: &RunPoint,
    log_dir: Option<&Path>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<(RunEnd, Option<Summary>), String> {
    let scenario = c.scenario(r)?;
    let log = log_dir.map(|d| d.join(format!("run-{}.mcap", r.index)));
    let mut sim = Simulation::new(scenario, &c.label(r), RunOptions { log }).map_err(|e| e.to_string())?;
    let end = match run_to_end(&mut sim, stop) {
        Ok(true) => RunEnd::Completed,
        Ok(false) => RunEnd::Failed(STOPPED.into()),
        Err(SimError::Diverged { time, agent, reason }) => {
            RunEnd::Diverged { time, reason: format!("agent {agent}: {reason}") }
        }
        Err(e) => RunEnd::Failed(e.to_string()),
    };
    let summary = sim.finish().map_err(|e| e.to_string())?;
    Ok((end, Some(summary)))
}
