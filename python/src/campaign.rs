//! The native half of `formation.campaign`: plan a campaign (validate every run, count the
//! runs, give the CSV header) and run the runs of a range of grid indices, with the GIL
//! released and Ctrl-C answered. The grid, the seeds and the rows are
//! `formation_sim::campaign`'s, so a campaign split into chunks (Ray tasks) gives the rows
//! of the whole, and the rows are those of `formation campaign`'s `campaign.csv`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use formation_sim::campaign::{self, Axis, Campaign, Perturbation, csv_rows};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

use crate::checkout::SignalCheck;
use crate::convert::to_toml;
use crate::errors::{ArgumentError, FormationError, ScenarioError, argument_error};
use crate::scenario::Scenario;

/// How long the waiting thread sleeps between two looks at the runs (and at signals).
const WAIT_SLICE: Duration = Duration::from_millis(10);

/// One varied key from Python: `(key, "START:STOP:COUNT" | "a,b,c" | [values])`.
fn axis(item: &Bound<'_, PyAny>) -> PyResult<Axis> {
    let pair =
        item.cast::<PyTuple>().map_err(|_| argument_error("vary", "`vary` items must be (key, values)", false))?;
    let key: String =
        pair.get_item(0)?.extract().map_err(|_| argument_error("vary", "`vary` keys must be str", false))?;
    let values = pair.get_item(1)?;
    if let Ok(text) = values.cast::<PyString>() {
        return Axis::of(&key, &text.to_cow()?).map_err(|e| vary_error(&key, e));
    }
    let list = match to_toml(&values, &key, 0)? {
        toml::Value::Array(list) if !list.is_empty() => list,
        toml::Value::Array(_) => return Err(vary_error(&key, format!("`{key}`: no values"))),
        one => vec![one],
    };
    Ok(Axis { key, values: list })
}

/// `ScenarioError` for varied key `key`, its `key` attribute set.
fn vary_error(key: &str, message: String) -> PyErr {
    let err = ScenarioError::new_err(message);
    Python::attach(|py| {
        let v = err.value(py);
        let _ = v.setattr("key", key);
        let _ = v.setattr("argument", "vary");
    });
    err
}

/// The campaign of the Python arguments (not yet validated run by run).
fn build(
    scenario: &Scenario,
    vary: &Bound<'_, PyList>,
    seeds: u64,
    duration: Option<f64>,
    perturb: Option<&str>,
) -> PyResult<Campaign> {
    let axes = vary.iter().map(|item| axis(&item)).collect::<PyResult<Vec<_>>>()?;
    let perturbation = perturb.map(Perturbation::parse).transpose().map_err(|e| argument_error("perturb", e, false))?;
    let c = Campaign::new(&scenario.source, scenario.inner.to_toml(), axes, seeds, duration)
        .map_err(ArgumentError::new_err)?;
    Ok(c.with_perturbation(perturbation.unwrap_or_default()))
}

/// A campaign's refusal: `ScenarioError` naming the varied key it comes from, when one.
fn refused(c: &Campaign, message: String) -> PyErr {
    match c.axes.iter().find(|a| message.contains(a.key.as_str())) {
        Some(a) => vary_error(&a.key, message),
        None => ScenarioError::new_err(message),
    }
}

/// Validates every run of the campaign (the first error, naming its run and key, raises
/// `ScenarioError`) and returns `(number of runs, campaign.csv header)`.
#[pyfunction]
#[pyo3(signature = (scenario, vary, *, seeds, duration = None, perturb = None))]
pub fn campaign_plan(
    py: Python<'_>,
    scenario: &Scenario,
    vary: &Bound<'_, PyList>,
    seeds: u64,
    duration: Option<f64>,
    perturb: Option<&str>,
) -> PyResult<(usize, String)> {
    let c = build(scenario, vary, seeds, duration, perturb)?;
    let ids = py.detach(|| campaign::validate(&c)).map_err(|e| refused(&c, e))?;
    Ok((c.runs().len(), csv_rows::header(&c, &ids)))
}

/// Runs the runs with grid indices `[start, stop)` on `jobs` threads (0: every core) and
/// returns their `campaign.csv` lines in grid order. The GIL is released; Ctrl-C stops the
/// runs between two steps and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (scenario, vary, *, seeds, start, stop, jobs = 0, duration = None, perturb = None))]
#[allow(clippy::too_many_arguments)]
pub fn campaign_rows(
    py: Python<'_>,
    scenario: &Scenario,
    vary: &Bound<'_, PyList>,
    seeds: u64,
    start: usize,
    stop: usize,
    jobs: usize,
    duration: Option<f64>,
    perturb: Option<&str>,
) -> PyResult<Vec<String>> {
    let c = build(scenario, vary, seeds, duration, perturb)?;
    let first = c.runs().into_iter().next();
    let claims = first.map(|r| py.detach(|| c.scenario(&r))).transpose().map_err(|e| refused(&c, e))?;
    let ids: Vec<String> = claims.map(|s| s.claims.iter().map(|k| k.id.clone()).collect()).unwrap_or_default();
    let rows = py.detach(|| run_answering_signals(&c, start..stop, jobs))?;
    Ok(rows.iter().map(|r| csv_rows::line(r, &ids)).collect())
}

/// [`campaign::run_rows`] on a thread of its own while this one checks for signals; an
/// interrupt stops the runs and is returned once they have stopped.
fn run_answering_signals(
    c: &Campaign,
    indices: std::ops::Range<usize>,
    jobs: usize,
) -> PyResult<Vec<campaign::RunRow>> {
    let cancel = AtomicBool::new(false);
    let stopped = || cancel.load(Ordering::Relaxed);
    std::thread::scope(|s| {
        let worker = s.spawn(|| campaign::run_rows(c, indices, jobs, &stopped));
        let mut signals = SignalCheck::default();
        while !worker.is_finished() {
            if let Err(e) = signals.poll() {
                cancel.store(true, Ordering::Relaxed);
                let _ = worker.join();
                return Err(e);
            }
            std::thread::sleep(WAIT_SLICE);
        }
        match worker.join() {
            Ok(rows) => rows.map_err(FormationError::new_err),
            Err(_) => Err(FormationError::new_err("a campaign run panicked")),
        }
    })
}
