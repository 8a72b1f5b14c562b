//! `formation.read_log`: a recorded MCAP back into numpy arrays, read by the Rust `mcap`
//! crate (no Python dependency); protobuf and JSON logs alike, through the JSON value of each
//! message.

use std::path::PathBuf;

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;

use crate::errors::LogError;

/// Per-agent row fields of `/swarm/state`.
const ROWS: [&str; 5] = ["positions", "velocities", "attitudes", "commands", "disturbances"];
/// Per-agent flag fields of `/swarm/state`.
const FLAGS: [&str; 3] = ["saturated", "non_finite_input", "barrier_breached"];
/// Scalar fields of `/metrics`.
const METRICS: [&str; 3] = ["min_distance", "sync_error", "formation_error"];

/// Everything read, in plain vectors, before the GIL is taken back.
#[derive(Default)]
struct Log {
    agents: usize,
    times: Vec<f64>,
    rows: [Vec<f64>; 5],
    estimates: Vec<f64>,
    flags: [Vec<bool>; 3],
    term_names: Vec<String>,
    terms: Vec<Vec<f64>>,
    metric_times: Vec<f64>,
    metrics: [Vec<f64>; 3],
    meta: Option<String>,
    /// P2's `/payload`: times, then per message the load (3), its reference (3), tensions and slack flags (cables)
    payload_times: Vec<f64>,
    cables: usize,
    load: [Vec<f64>; 2],
    tensions: Vec<f64>,
    slack: Vec<bool>,
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// Appends the (N, 3) rows of `v` (nulls as NaN); false when the shape is wrong.
fn push_rows(out: &mut Vec<f64>, v: Option<&Value>, n: usize) -> bool {
    let Some(rows) = v.and_then(Value::as_array) else { return false };
    if rows.len() != n {
        return false;
    }
    for row in rows {
        match row.as_array() {
            Some(xyz) if xyz.len() == 3 => out.extend(xyz.iter().map(number)),
            _ if row.is_null() => out.extend([f64::NAN; 3]),
            _ => return false,
        }
    }
    true
}

fn read(path: &PathBuf) -> Result<Log, String> {
    let where_ = path.display();
    let bytes = std::fs::read(path).map_err(|e| format!("{where_}: cannot read the log: {e}"))?;
    let stream = mcap::MessageStream::new(&bytes).map_err(|e| format!("{where_}: not an MCAP file: {e}"))?;
    let mut log = Log::default();
    let mut first = true;
    for message in stream {
        let message = message.map_err(|e| format!("{where_}: corrupt MCAP: {e}"))?;
        let topic = message.channel.topic.as_str();
        if !matches!(topic, "/swarm/state" | "/metrics" | "/meta" | "/payload") {
            continue;
        }
        let value: Value = formation_sim::record::message_json(&message)
            .map_err(|e| format!("{where_}: {topic} at {} ns: {e}", message.log_time))?;
        let bad = |what: &str| format!("{where_}: {topic} at {} ns: {what}", message.log_time);
        match topic {
            "/meta" => log.meta = Some(value.to_string()),
            "/payload" => log.push_payload(&value).map_err(|what| bad(&what))?,
            "/metrics" => {
                log.metric_times.push(value.get("time").map_or(f64::NAN, number));
                for (k, name) in METRICS.iter().enumerate() {
                    log.metrics[k].push(value.get(*name).map_or(f64::NAN, number));
                }
            }
            _ => {
                log.push_state(&value, first).map_err(|what| bad(&what))?;
                first = false;
            }
        }
    }
    if first {
        return Err(format!("{where_}: no /swarm/state message: not a formation recording"));
    }
    Ok(log)
}

impl Log {
    /// Appends one `/payload` message; `Err` says what is wrong with it.
    fn push_payload(&mut self, value: &Value) -> Result<(), String> {
        let tensions = value.get("tensions").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
        let slack = value.get("slack").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
        if self.payload_times.is_empty() {
            self.cables = tensions.len();
        }
        if tensions.len() != self.cables || slack.len() != self.cables {
            return Err(format!("`tensions` and `slack` are not {} cables", self.cables));
        }
        self.payload_times.push(value.get("time").map_or(f64::NAN, number));
        for (k, name) in ["load_position", "load_reference"].iter().enumerate() {
            match value.get(*name) {
                // a controller without a load reference: NaN rows
                None if k == 1 => self.load[k].extend([f64::NAN; 3]),
                v => {
                    let row = v.map(|r| Value::Array(vec![r.clone()]));
                    if !push_rows(&mut self.load[k], row.as_ref(), 1) {
                        return Err(format!("`{name}` is not [x, y, z]"));
                    }
                }
            }
        }
        self.tensions.extend(tensions.iter().map(number));
        self.slack.extend(slack.iter().map(|s| s.as_bool().unwrap_or(false)));
        Ok(())
    }

    /// Appends one `/swarm/state` frame (`first`: it sets the agent count and the term names);
    /// `Err` says what is wrong with it.
    fn push_state(&mut self, value: &Value, first: bool) -> Result<(), String> {
        let n = value.get("positions").and_then(Value::as_array).map_or(0, Vec::len);
        let terms = value.get("terms").and_then(Value::as_object);
        if first {
            self.agents = n;
            self.term_names = terms.map(|t| t.keys().cloned().collect()).unwrap_or_default();
            self.terms = vec![Vec::new(); self.term_names.len()];
        } else if n != self.agents {
            return Err(format!("{n} agents, the first frame had {}", self.agents));
        }
        self.times.push(value.get("time").map_or(f64::NAN, number));
        for (k, name) in ROWS.iter().enumerate() {
            if !push_rows(&mut self.rows[k], value.get(*name), n) {
                return Err(format!("`{name}` is not {n} rows of 3 numbers"));
            }
        }
        if !push_rows(&mut self.estimates, value.get("disturbance_estimates"), n) {
            return Err(format!("`disturbance_estimates` is not {n} rows"));
        }
        for (k, name) in FLAGS.iter().enumerate() {
            let flags = value.get(*name).and_then(Value::as_array).filter(|f| f.len() == n);
            let Some(flags) = flags else { return Err(format!("`{name}` is not {n} booleans")) };
            self.flags[k].extend(flags.iter().map(|f| f.as_bool().unwrap_or(false)));
        }
        for (k, name) in self.term_names.iter().enumerate() {
            if !push_rows(&mut self.terms[k], terms.and_then(|t| t.get(name)), n) {
                return Err(format!("term `{name}` is not {n} rows"));
            }
        }
        Ok(())
    }
}

/// Reads a recording of `formation run` (MCAP) into a dict of numpy arrays: `times` (T,),
/// `positions`, `velocities`, `attitudes`, `commands`, `disturbances`,
/// `disturbance_estimates` (T, N, 3), the flags (T, N), `terms` {name: (T, N, 3)},
/// `metrics` {`time`, `min_distance`, `sync_error`, `formation_error`: (M,)} and `meta`.
#[pyfunction]
pub fn read_log<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    crate::open_logs::refuse_open(&path)?;
    let log = py.detach(|| read(&path)).map_err(LogError::new_err)?;
    let (t, n) = (log.times.len(), log.agents);
    let d = PyDict::new(py);
    let cube = |v: Vec<f64>| PyArray1::from_vec(py, v).reshape([t, n, 3]);
    d.set_item("times", PyArray1::from_vec(py, log.times))?;
    for (name, v) in ROWS.iter().zip(log.rows) {
        d.set_item(*name, cube(v)?)?;
    }
    d.set_item("disturbance_estimates", cube(log.estimates)?)?;
    for (name, v) in FLAGS.iter().zip(log.flags) {
        d.set_item(*name, PyArray1::from_vec(py, v).reshape([t, n])?)?;
    }
    let terms = PyDict::new(py);
    for (name, v) in log.term_names.iter().zip(log.terms) {
        terms.set_item(name, cube(v)?)?;
    }
    d.set_item("terms", terms)?;
    let metrics = PyDict::new(py);
    metrics.set_item("time", PyArray1::from_vec(py, log.metric_times))?;
    for (name, v) in METRICS.iter().zip(log.metrics) {
        metrics.set_item(*name, PyArray1::from_vec(py, v))?;
    }
    d.set_item("metrics", metrics)?;
    let meta = match log.meta {
        Some(text) => py.import("json")?.call_method1("loads", (text,))?,
        None => py.None().into_bound(py),
    };
    d.set_item("meta", meta)?;
    if log.payload_times.is_empty() {
        d.set_item("payload", py.None())?;
    } else {
        let (p, c) = (log.payload_times.len(), log.cables);
        let payload = PyDict::new(py);
        payload.set_item("time", PyArray1::from_vec(py, log.payload_times))?;
        for (name, v) in ["load_position", "load_reference"].iter().zip(log.load) {
            payload.set_item(*name, PyArray1::from_vec(py, v).reshape([p, 3])?)?;
        }
        payload.set_item("tensions", PyArray1::from_vec(py, log.tensions).reshape([p, c])?)?;
        payload.set_item("slack", PyArray1::from_vec(py, log.slack).reshape([p, c])?)?;
        d.set_item("payload", payload)?;
    }
    Ok(d)
}
