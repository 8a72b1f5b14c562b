//! The exceptions: one per kind of failure, all `FormationError`s; messages are the CLI's.
//!
//! Each class also derives from the builtin exception that fits (`ValueError` for refused
//! input, `IndexError` for an index out of range, `KeyError` for an unknown name,
//! `RuntimeError` for a run that went wrong), so `except ValueError` keeps catching a bad
//! argument. Python's `type()` builds them at import: a class with two bases cannot be
//! declared through pyo3's `create_exception!`.

use pyo3::exceptions::{PyBaseException, PyException, PyIndexError, PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// A base of one of the classes: a builtin exception or a class declared before it.
#[derive(Clone, Copy)]
enum Base {
    Exception,
    Value,
    Index,
    Key,
    Runtime,
    Own(usize),
}

/// One class: its name, docstring and bases, and whether `str()` is the plain message
/// (`KeyError` would quote it).
struct Class {
    name: &'static str,
    doc: &'static str,
    bases: &'static [Base],
    plain_str: bool,
}

/// Builds the unit type `$name` whose `new_err(message)` raises the class at `$index` of [`CLASSES`].
macro_rules! error_kinds {
    ($($index:literal $name:ident;)*) => {$(
        #[doc = concat!("`formation.", stringify!($name), "`: see [`CLASSES`].")]
        pub struct $name;

        impl $name {
            /// The exception with `message` (`str(e)`).
            pub fn new_err(message: impl Into<String>) -> PyErr {
                raise($index, message.into())
            }
        }
    )*};
}

error_kinds! {
    0 FormationError;
    1 ScenarioError;
    2 SimulationError;
    3 CommandError;
    4 ParameterError;
    5 LogError;
    6 ArgumentError;
    7 ArgumentIndexError;
    8 UnknownScenarioError;
}

/// Every class, bases first.
const CLASSES: [Class; 9] = [
    Class {
        name: "FormationError",
        doc: "Base class of every error of `formation`.",
        bases: &[Base::Exception],
        plain_str: false,
    },
    Class {
        name: "ScenarioError",
        doc: "A scenario that cannot be used (also a `ValueError`); `key`, `line`, `column` and `file` say where (as the CLI does).",
        bases: &[Base::Own(0), Base::Value],
        plain_str: false,
    },
    Class {
        name: "SimulationError",
        doc: "A run that cannot be built, went wrong (diverged, integration failed, log not written) or is over (also a `RuntimeError`).",
        bases: &[Base::Own(0), Base::Runtime],
        plain_str: false,
    },
    Class {
        name: "CommandError",
        doc: "Commands given to `Simulation.step` that cannot be applied (also a `ValueError`).",
        bases: &[Base::Own(0), Base::Value],
        plain_str: false,
    },
    Class {
        name: "ParameterError",
        doc: "Parameters refused by a controller block's constructor (also a `ValueError`).",
        bases: &[Base::Own(0), Base::Value],
        plain_str: false,
    },
    Class { name: "LogError", doc: "An MCAP log that cannot be read.", bases: &[Base::Own(0)], plain_str: false },
    Class {
        name: "ArgumentError",
        doc: "An argument of a `formation` call that cannot be used (also a `ValueError`); `argument` names it.",
        bases: &[Base::Own(0), Base::Value],
        plain_str: false,
    },
    Class {
        name: "ArgumentIndexError",
        doc: "An index argument out of range (also an `IndexError`); `argument` names it.",
        bases: &[Base::Own(6), Base::Index],
        plain_str: false,
    },
    Class {
        name: "UnknownScenarioError",
        doc: "No shipped scenario of that name (also a `KeyError`); the message lists the shipped names.",
        bases: &[Base::Own(1), Base::Key],
        plain_str: true,
    },
];

/// The classes, built once per interpreter.
static TYPES: PyOnceLock<Vec<Py<PyType>>> = PyOnceLock::new();

fn build(py: Python<'_>) -> PyResult<Vec<Py<PyType>>> {
    let mut built: Vec<Py<PyType>> = Vec::with_capacity(CLASSES.len());
    for class in &CLASSES {
        let bases = class
            .bases
            .iter()
            .map(|b| match *b {
                Base::Exception => py.get_type::<PyException>(),
                Base::Value => py.get_type::<PyValueError>(),
                Base::Index => py.get_type::<PyIndexError>(),
                Base::Key => py.get_type::<PyKeyError>(),
                Base::Runtime => py.get_type::<PyRuntimeError>(),
                Base::Own(k) => built[k].bind(py).clone(),
            })
            .collect::<Vec<_>>();
        let dict = PyDict::new(py);
        dict.set_item("__doc__", class.doc)?;
        dict.set_item("__module__", "formation")?;
        if class.plain_str {
            dict.set_item("__str__", py.get_type::<PyBaseException>().getattr("__str__")?)?;
        }
        let ty = py.get_type::<PyType>().call1((class.name, PyTuple::new(py, bases)?, dict))?;
        built.push(ty.cast_into::<PyType>()?.unbind());
    }
    Ok(built)
}

/// Every class with its name, for the module to export.
pub fn classes(py: Python<'_>) -> PyResult<Vec<(&'static str, Bound<'_, PyType>)>> {
    let types = TYPES.get_or_try_init(py, || build(py))?;
    Ok(CLASSES.iter().zip(types).map(|(c, t)| (c.name, t.bind(py).clone())).collect())
}

fn raise(index: usize, message: String) -> PyErr {
    Python::attach(|py| match TYPES.get_or_try_init(py, || build(py)) {
        Ok(types) => PyErr::from_type(types[index].bind(py).clone(), message),
        Err(e) => e,
    })
}

/// An argument refused: `ArgumentError` (or `ArgumentIndexError` when `index`) with `argument` set.
pub fn argument_error(argument: &str, message: impl Into<String>, index: bool) -> PyErr {
    let err = if index { ArgumentIndexError::new_err(message) } else { ArgumentError::new_err(message) };
    Python::attach(|py| {
        let _ = err.value(py).setattr("argument", argument);
    });
    err
}

/// Sets `file`, `key`, `line` and `column` on a `ScenarioError`, and `argument` to None
/// (an override's error sets it afterwards).
fn locate(err: &PyErr, file: Option<String>, key: Option<String>, line: Option<usize>, column: Option<usize>) {
    Python::attach(|py| {
        let value = err.value(py);
        let _ = value.setattr("file", file);
        let _ = value.setattr("key", key);
        let _ = value.setattr("line", line);
        let _ = value.setattr("column", column);
        let _ = value.setattr("argument", None::<&str>);
    });
}

/// `UnknownScenarioError` for the shipped scenario `name`, with `argument` = `"name"`.
pub fn unknown_scenario(message: String) -> PyErr {
    let err = UnknownScenarioError::new_err(message);
    locate(&err, None, None, None, None);
    Python::attach(|py| {
        let _ = err.value(py).setattr("argument", "name");
    });
    err
}

/// A scenario error as `ScenarioError`, with its location as attributes.
pub fn scenario_error(e: &formation_sim::ScenarioError) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    match e {
        formation_sim::ScenarioError::Invalid { file, key, line, column, .. } => {
            locate(&err, Some(file.clone()), Some(key.clone()), Some(*line), Some(*column));
        }
        formation_sim::ScenarioError::Io { path, .. } => {
            locate(&err, Some(path.display().to_string()), None, None, None)
        }
    }
    err
}

/// A scenario refused at `key` where no text locates it (a dict, an override): the message
/// names the key path and `source`, and `line` and `column` are None.
pub fn keyed_scenario_error(source: &str, key: &str, reason: &str) -> PyErr {
    let err = if key.is_empty() {
        ScenarioError::new_err(format!("{source}: {reason}"))
    } else {
        ScenarioError::new_err(format!("{source}: `{key}`: {reason}"))
    };
    locate(&err, Some(source.to_string()), (!key.is_empty()).then(|| key.to_string()), None, None);
    err
}

/// A simulator error as the matching exception.
pub fn sim_error(e: &formation_sim::SimError) -> PyErr {
    use formation_sim::SimError;
    match e {
        SimError::Scenario(s) => scenario_error(s),
        SimError::Config(c) => {
            let err = ScenarioError::new_err(e.to_string());
            locate(&err, None, Some(c.path.clone()), None, None);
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
