//! `formation.run`: a whole run in Rust with the GIL released, sampled into numpy arrays.

use std::path::PathBuf;

use formation_core::Vec3;
use formation_sim::Summary;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::checkout::SignalCheck;
use crate::convert::count;
use crate::errors::{FormationError, argument_error, sim_error};
use crate::native_run::NativeRun;
use crate::scenario::Scenario;

/// The per-period samples of a run, agent-major rows.
#[derive(Default)]
struct History {
    agents: usize,
    times: Vec<f64>,
    positions: Vec<f64>,
    velocities: Vec<f64>,
    commands: Vec<f64>,
    estimates: Vec<f64>,
}

impl History {
    fn new(agents: usize) -> Self {
        Self { agents, ..Self::default() }
    }

    /// Samples the control period that `sim` has just done.
    fn sample(&mut self, sim: &formation_sim::Simulation) {
        self.times.push(sim.time() - sim.scenario().simulation.control_period);
        for (c, d) in sim.commands().iter().zip(sim.disturbance_estimates()) {
            self.commands.extend(c.as_vec3().iter());
            self.estimates.extend(d.unwrap_or(Vec3::from_element(f64::NAN)).iter());
        }
    }

    fn into_dict<'py>(self, py: Python<'py>, d: &Bound<'py, PyDict>) -> PyResult<()> {
        let (t, n) = (self.times.len(), self.agents);
        d.set_item("times", PyArray1::from_vec(py, self.times))?;
        for (name, v) in [
            ("positions", self.positions),
            ("velocities", self.velocities),
            ("commands", self.commands),
            ("disturbance_estimates", self.estimates),
        ] {
            d.set_item(name, PyArray1::from_vec(py, v).reshape([t, n, 3])?)?;
        }
        Ok(())
    }
}

/// Steps `sim` to its end, sampling every `every` periods; Ctrl-C stops it within
/// [`crate::checkout::SIGNAL_PERIOD`] with `KeyboardInterrupt`.
fn run_to_end(sim: &mut formation_sim::Simulation, history: &mut History, every: u64) -> PyResult<()> {
    let mut signals = SignalCheck::default();
    while !sim.is_finished() {
        signals.poll()?;
        let (done, _) = sim.progress();
        let keep = done.is_multiple_of(every);
        if keep {
            for i in 0..history.agents {
                let s = sim.own_state(i);
                history.positions.extend(s.position.iter());
                history.velocities.extend(s.velocity.iter());
            }
        }
        sim.step().map_err(|e| sim_error(&e))?;
        if keep {
            history.sample(sim);
        }
    }
    Ok(())
}

/// What a whole run gives back before it becomes Python objects.
type Outcome = (History, Summary, Vec<[f64; 4]>);

/// Runs `scenario` to its end and returns the raw result dict (wrapped by `formation.run`).
/// An interrupted or failed run raises (`KeyboardInterrupt`, `SimulationError`) after
/// closing its log, which then reads back up to where the run stopped.
#[pyfunction]
#[pyo3(signature = (scenario, *, seed = None, duration = None, record_every = None, log = None))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    seed: Option<&Bound<'_, PyAny>>,
    duration: Option<f64>,
    record_every: Option<&Bound<'_, PyAny>>,
    log: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let every = record_every.map(|r| count(r, "record_every")).transpose()?.unwrap_or(1);
    if every == 0 {
        return Err(argument_error("record_every", "`record_every` must be at least 1, not 0", false));
    }
    let s = scenario.with_arguments(py, seed, duration)?;
    let n = s.inner.agents.len();
    let outcome = py.detach(move || -> PyResult<Outcome> {
        let mut run = NativeRun::new(s.inner, &s.source, log)?;
        let mut history = History::new(n);
        run_to_end(run.sim_mut(), &mut history, every)?;
        let series = run
            .sim()
            .metrics()
            .series()
            .iter()
            .map(|p| [p.time, p.min_distance, p.sync_error, p.disturbance_error])
            .collect();
        Ok((history, run.finish()?, series))
    });
    let (history, summary, series) = outcome?;
    let d = PyDict::new(py);
    history.into_dict(py, &d)?;
    d.set_item("summary", summary_dict(py, &summary)?)?;
    let columns = ["time", "min_distance", "sync_error", "disturbance_error"];
    let series_dict = PyDict::new(py);
    for (k, name) in columns.iter().enumerate() {
        series_dict.set_item(name, PyArray1::from_vec(py, series.iter().map(|p| p[k]).collect()))?;
    }
    d.set_item("series", series_dict)?;
    Ok(d)
}

/// The summary as a dict (via its JSON, so the keys are those of `summary.json`).
pub fn summary_dict<'py>(py: Python<'py>, summary: &Summary) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_string(summary).map_err(|e| FormationError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (json,))
}
