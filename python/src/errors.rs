//! The exceptions: one per kind of failure, all `FormationError`s; messages are the CLI's.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(_formation, FormationError, PyException, "Base class of every error of `formation`.");
create_exception!(
    _formation,
    ScenarioError,
    FormationError,
    "A scenario that cannot be used; `key`, `line`, `column` and `file` say where (as the CLI does)."
);
create_exception!(
    _formation,
    SimulationError,
    FormationError,
    "A run that cannot be built or went wrong (diverged, integration failed, log not written)."
);
create_exception!(
    _formation,
    CommandError,
    FormationError,
    "Commands given to `Simulation.step` that cannot be applied."
);
create_exception!(
    _formation,
    ParameterError,
    FormationError,
    "Parameters refused by a controller block's constructor."
);
create_exception!(_formation, LogError, FormationError, "An MCAP log that cannot be read.");

/// A scenario error as `ScenarioError`, with its location as attributes.
pub fn scenario_error(py: Python<'_>, e: &formation_sim::ScenarioError) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    let value = err.value(py);
    let (file, key, line, column) = match e {
        formation_sim::ScenarioError::Invalid { file, key, line, column, .. } => {
            (file.clone(), Some(key.clone()), Some(*line), Some(*column))
        }
        formation_sim::ScenarioError::Io { path, .. } => (path.display().to_string(), None, None, None),
    };
    let _ = value.setattr("file", file);
    let _ = value.setattr("key", key);
    let _ = value.setattr("line", line);
    let _ = value.setattr("column", column);
    err
}

/// A simulator error as the matching exception.
pub fn sim_error(py: Python<'_>, e: &formation_sim::SimError) -> PyErr {
    use formation_sim::SimError;
    match e {
        SimError::Scenario(s) => scenario_error(py, s),
        SimError::Config(c) => {
            let err = ScenarioError::new_err(e.to_string());
            let value = err.value(py);
            let _ = value.setattr("key", c.path.clone());
            let _ = value.setattr("file", py.None());
            let _ = value.setattr("line", py.None());
            let _ = value.setattr("column", py.None());
            err
        }
        SimError::Commands(_) => CommandError::new_err(e.to_string()),
        _ => SimulationError::new_err(e.to_string()),
    }
}

/// A block's refused parameter as `ParameterError`.
pub fn param_error(e: formation_core::ParamError) -> PyErr {
    ParameterError::new_err(e.to_string())
}
