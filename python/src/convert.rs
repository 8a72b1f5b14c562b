//! Python objects to and from TOML values, and 3-vectors from and to Python sequences.

use formation_core::Vec3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::{argument_error, keyed_scenario_error};

/// How a dict is named in scenario errors.
const DICT: &str = "<dict>";

/// Deepest nesting accepted from Python (a guard against self-referencing containers).
const MAX_DEPTH: usize = 64;

/// A Python dict/list/str/int/float/bool tree as a TOML value; `path` names it in errors.
pub fn to_toml(obj: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<toml::Value> {
    if depth > MAX_DEPTH {
        return Err(keyed_scenario_error(DICT, path, "nested too deeply"));
    }
    let key_of = |k: &str| if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj.extract().map_err(|_| keyed_scenario_error(DICT, path, "integer out of the 64-bit range"))?;
        return Ok(toml::Value::Integer(i));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let Ok(k) = k.extract::<String>() else {
                return Err(keyed_scenario_error(DICT, path, &format!("keys must be strings, not {}", k.get_type())));
            };
            if v.is_none() {
                continue; // an absent optional value
            }
            let value = to_toml(&v, &key_of(&k), depth + 1)?;
            table.insert(k, value);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() || obj.hasattr("tolist")? {
        let items = if obj.hasattr("tolist")? && !obj.is_instance_of::<PyList>() {
            obj.call_method0("tolist")?
        } else {
            obj.clone()
        };
        if !(items.is_instance_of::<PyList>() || items.is_instance_of::<PyTuple>()) {
            // a numpy scalar: its tolist() is a Python number
            return to_toml(&items, path, depth + 1);
        }
        let mut array = Vec::new();
        for (i, v) in items.try_iter()?.enumerate() {
            array.push(to_toml(&v?, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(toml::Value::Array(array));
    }
    Err(keyed_scenario_error(DICT, path, &format!("cannot use a {} in a scenario", obj.get_type())))
}

/// A TOML value as plain Python objects (dict, list, str, int, float, bool).
pub fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(from_toml(py, x)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let dict = PyDict::new(py);
            for (k, x) in t {
                dict.set_item(k, from_toml(py, x)?)?;
            }
            dict.into_any()
        }
    })
}

/// A 3-vector from any sequence of three numbers (list, tuple, numpy array).
pub fn vec3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec3<f64>> {
    let v: Vec<f64> = obj
        .extract()
        .or_else(|_| obj.call_method0("tolist").and_then(|l| l.extract()))
        .map_err(|_| argument_error(name, format!("`{name}` must be a sequence of 3 numbers"), false))?;
    match v.as_slice() {
        [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
        _ => Err(argument_error(name, format!("`{name}` must have 3 components, not {}", v.len()), false)),
    }
}

/// A 3-vector as a numpy array.
pub fn array<'py>(py: Python<'py>, v: &Vec3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// Three numbers from any sequence (list, tuple, numpy array), or `default` when absent.
pub fn triple(obj: Option<&Bound<'_, PyAny>>, name: &str, default: [f64; 3]) -> PyResult<[f64; 3]> {
    obj.map_or(Ok(default), |o| vec3(o, name).map(|v| [v.x, v.y, v.z]))
}

/// A non-negative integer argument (a Python int or anything with `__index__`).
pub fn count(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<u64> {
    obj.extract::<u64>().map_err(|_| {
        let why = match obj.call_method0("__index__") {
            Ok(i) => format!("must be a non-negative integer below 2**64, not {i}"),
            Err(_) => format!("must be an integer, not {}", obj.get_type()),
        };
        argument_error(name, format!("`{name}` {why}"), false)
    })
}

/// An index argument below `len` (negative ones refused, not counted from the end).
pub fn index(obj: &Bound<'_, PyAny>, name: &str, what: &str, len: usize) -> PyResult<usize> {
    let out_of_range = |shown: String| {
        argument_error(
            name,
            format!("`{name}` must be an index in 0..{len} (there are {len} {what}), not {shown}"),
            true,
        )
    };
    match count(obj, name) {
        Ok(i) => usize::try_from(i).ok().filter(|&i| i < len).ok_or_else(|| out_of_range(i.to_string())),
        Err(e) => match obj.call_method0("__index__") {
            Ok(i) => Err(out_of_range(i.to_string())),
            Err(_) => Err(e),
        },
    }
}

/// Rows of a `(K, 3)` sequence as 3-vectors, named `name[j]` in errors.
pub fn rows(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vec3<f64>>> {
    obj.try_iter()
        .map_err(|_| argument_error(name, format!("`{name}` must be a (K, 3) sequence"), false))?
        .enumerate()
        .map(|(j, row)| vec3(&row?, &format!("{name}[{j}]")))
        .collect()
}
