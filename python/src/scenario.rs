//! `formation.Scenario`: load, build from a dict, round-trip; the shipped scenarios.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use formation_sim::scenario::key_path;

use crate::convert::{count, from_toml, to_toml};
use crate::errors::{keyed_scenario_error, scenario_error, unknown_scenario};
use formation_sim::scenario::shipped;

/// How a scenario built from a dict is named in errors and logs.
const DICT: &str = "<dict>";

/// A validated scenario: what to simulate, with what, and which claims to check.
///
/// Build one with `Scenario.from_file(path)`, `Scenario.from_toml(text)`,
/// `Scenario.from_dict(d)` or `Scenario(d)`; `to_dict()` gives back a dict that
/// `from_dict` accepts. Invalid input raises `ScenarioError` naming the key, line and column.
#[pyclass(module = "formation", frozen, from_py_object)]
#[derive(Clone)]
pub struct Scenario {
    pub inner: formation_sim::Scenario,
    /// where it came from (a file, `<string>`, `<dict>`), as errors and logs name it
    pub source: String,
}

impl Scenario {
    /// Parses and validates `text` with the GIL released (a large swarm takes a while).
    fn parse(py: Python<'_>, text: &str, file: &str) -> PyResult<Self> {
        py.detach(|| formation_sim::Scenario::from_toml(text, file))
            .map(|inner| Self { inner, source: file.to_string() })
            .map_err(|e| scenario_error(&e))
    }

    /// The scenario with overrides applied, validated again; a refused value is named by
    /// its key path and the argument that set it (no line: the value is in no file).
    pub fn with_overrides(&self, py: Python<'_>, seed: Option<u64>, duration: Option<f64>) -> PyResult<Self> {
        let mut s = self.inner.clone();
        if let Some(seed) = seed {
            s.simulation.seed = seed;
        }
        if let Some(d) = duration {
            s.simulation.duration = d;
        }
        if seed.is_none() && duration.is_none() {
            return Ok(self.clone());
        }
        let source = &self.source;
        py.detach(|| {
            let text = s.to_toml();
            s.validated(&text, source)
        })
        .map(|inner| Self { inner, source: self.source.clone() })
        .map_err(|e| unlocated(&e, &self.source, &OVERRIDES))
    }

    /// `with_overrides` for Python arguments: `seed` must be a non-negative integer.
    pub fn with_arguments(
        &self,
        py: Python<'_>,
        seed: Option<&Bound<'_, PyAny>>,
        duration: Option<f64>,
    ) -> PyResult<Self> {
        let seed = seed.map(|s| count(s, "seed")).transpose()?;
        self.with_overrides(py, seed, duration)
    }
}

impl Scenario {
    /// The scenario with each `path: value` of `changes` set in its document, validated again.
    fn with_keys(&self, py: Python<'_>, changes: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut doc = toml::Value::try_from(&self.inner)
            .map_err(|e| crate::errors::FormationError::new_err(format!("cannot serialise the scenario: {e}")))?;
        let mut paths = Vec::new();
        for (key, value) in changes.iter() {
            let path: String = key.extract().map_err(|_| {
                crate::errors::argument_error(
                    "changes",
                    "keys must be key paths (str), such as `agents[*].mass`",
                    false,
                )
            })?;
            let value = to_toml(&value, &path, 0)?;
            key_path::set(&mut doc, &path, &value).map_err(|e| keyed_scenario_error(&self.source, &path, &e))?;
            paths.push(path);
        }
        let text = toml::to_string(&doc)
            .map_err(|e| keyed_scenario_error(&self.source, "", &format!("cannot express as TOML: {e}")))?;
        let arguments: Vec<(&str, &str)> = paths.iter().map(|p| (p.as_str(), "changes")).collect();
        py.detach(|| formation_sim::Scenario::from_toml(&text, &self.source))
            .map(|inner| Self { inner, source: self.source.clone() })
            .map_err(|e| unlocated(&e, &self.source, &arguments))
    }
}

/// The keys that `seed=` and `duration=` override, with the argument names.
const OVERRIDES: [(&str, &str); 2] = [("simulation.seed", "seed"), ("simulation.duration", "duration")];

/// A scenario error from a text the user never saw (a dict, overrides): named by the key
/// path and `source`, with the argument that set the key when it is one of `arguments`.
fn unlocated(e: &formation_sim::ScenarioError, source: &str, arguments: &[(&str, &str)]) -> PyErr {
    let formation_sim::ScenarioError::Invalid { key, message, .. } = e else {
        return scenario_error(e);
    };
    match arguments.iter().find(|(k, _)| k == key) {
        Some((_, argument)) => {
            let err = keyed_scenario_error(source, key, &format!("{message} (the `{argument}` argument)"));
            Python::attach(|py| {
                let _ = err.value(py).setattr("argument", *argument);
            });
            err
        }
        None => keyed_scenario_error(source, key, message),
    }
}

#[pymethods]
impl Scenario {
    /// `Scenario(d)`: the same as `Scenario.from_dict(d)`.
    #[new]
    fn new(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        Self::from_dict(py, d)
    }

    /// Reads and validates the scenario file at `path`.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let file = path.display().to_string();
        let text = py
            .detach(|| std::fs::read_to_string(&path))
            .map_err(|source| scenario_error(&formation_sim::ScenarioError::Io { path: path.clone(), source }))?;
        Self::parse(py, &text, &file)
    }

    /// Parses and validates scenario `text`; `name` stands for the file in errors.
    #[staticmethod]
    #[pyo3(signature = (text, *, name = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, name: &str) -> PyResult<Self> {
        Self::parse(py, text, name)
    }

    /// Builds and validates a scenario from a dict shaped like the TOML file
    /// (`None` values are left out, as absent keys). Errors name the key path
    /// (`simulation.duration`, `agents[2].mass`); `line` and `column` are None.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let value = to_toml(d.as_any(), "", 0)?;
        let text = toml::to_string_pretty(&value)
            .map_err(|e| keyed_scenario_error(DICT, "", &format!("cannot express as TOML: {e}")))?;
        py.detach(|| formation_sim::Scenario::from_toml(&text, DICT))
            .map(|inner| Self { inner, source: DICT.to_string() })
            .map_err(|e| unlocated(&e, DICT, &[]))
    }

    /// The scenario as a dict of plain Python values (round-trips through `from_dict`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value = toml::Value::try_from(&self.inner)
            .map_err(|e| crate::errors::FormationError::new_err(format!("cannot serialise the scenario: {e}")))?;
        from_toml(py, &value)
    }

    /// The scenario as TOML text (round-trips through `from_toml`).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Short name, used for output folders.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// One-line description.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// The paper reproduced (`"P0"` ...), if any.
    #[getter]
    fn paper(&self) -> Option<&str> {
        self.inner.paper.as_deref()
    }

    /// Where the scenario came from: a file path, `"<string>"` or `"<dict>"`.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// Number of drones.
    #[getter]
    fn agent_count(&self) -> usize {
        self.inner.agents.len()
    }

    /// Simulated time [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.simulation.duration
    }

    /// Control period [s].
    #[getter]
    fn control_period(&self) -> f64 {
        self.inner.simulation.control_period
    }

    /// Seed of every random stream.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.simulation.seed
    }

    /// The same scenario with the values of `changes` set at their key paths (the paths the
    /// errors print: `network.loss_probability`, `agents[2].mass`, `agents[*].mass` for every
    /// drone, `controller.collision_free_formation.max_force`) and another seed and/or
    /// duration, validated; a refused value raises `ScenarioError` naming its key and the
    /// argument.
    #[pyo3(signature = (changes = None, *, seed = None, duration = None))]
    fn replace(
        &self,
        py: Python<'_>,
        changes: Option<&Bound<'_, PyDict>>,
        seed: Option<&Bound<'_, PyAny>>,
        duration: Option<f64>,
    ) -> PyResult<Self> {
        let base = match changes {
            Some(c) if !c.is_empty() => self.with_keys(py, c)?,
            _ => self.clone(),
        };
        base.with_arguments(py, seed, duration)
    }

    /// Pickles through the TOML text (and the source it names in errors), so a scenario
    /// goes to `multiprocessing`, Ray or Dask workers.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let rebuild = py.import("formation")?.getattr("_scenario_from_toml")?;
        Ok((rebuild, (self.inner.to_toml(), self.source.clone())))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, agents={}, controller={:?}, plant={:?}, duration={})",
            self.inner.name,
            self.inner.agents.len(),
            self.inner.controller.name(),
            self.inner.plant.name(),
            self.inner.simulation.duration
        )
    }

    /// Loads a shipped scenario by name (with or without `.toml`); see `formation.scenarios()`.
    #[staticmethod]
    fn shipped(py: Python<'_>, name: &str) -> PyResult<Self> {
        let text = shipped_scenario_text(name)?;
        Self::parse(py, text, &format!("scenarios/{}", file_name(name)))
    }
}

fn file_name(name: &str) -> String {
    if name.ends_with(".toml") { name.to_string() } else { format!("{name}.toml") }
}

/// The names of the shipped scenarios (the repository's `scenarios/`, built into the package).
#[pyfunction]
pub fn scenarios() -> Vec<&'static str> {
    shipped::names()
}

/// The TOML text of the shipped scenario `name`, comments included.
#[pyfunction]
pub fn shipped_scenario_text(name: &str) -> PyResult<&'static str> {
    shipped::text(name)
        .ok_or_else(|| unknown_scenario(format!("no shipped scenario `{name}`; there are: {}", scenarios().join(", "))))
}
