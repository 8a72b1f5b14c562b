//! Reading a recorded run back: the `/meta`, `/swarm/state`, `/metrics` (and P2's `/payload`) channels of an
//! MCAP file into arrays (time-major), for reports and for Python.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde::de::DeserializeOwned;

use super::PayloadFrame;
use super::proto_json::{protobuf_to_json, schema_name};
use super::recorder::{META_TOPIC, METRICS_TOPIC, PAYLOAD_TOPIC, SWARM_STATE_TOPIC};

/// A log that cannot be read back.
#[derive(Debug, thiserror::Error)]
#[error("cannot read the recording `{}`: {reason}", path.display())]
pub struct ReadError {
    /// the file
    pub path: PathBuf,
    /// why
    pub reason: String,
}

/// What a recording is of (the `/meta` message).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct LogMeta {
    /// scenario name
    pub scenario: String,
    /// scenario file
    pub source: String,
    /// seed
    pub seed: u64,
    /// the run's id (logs written before run ids have none)
    #[serde(default)]
    pub run_id: Option<String>,
    /// number of agents
    pub agent_count: usize,
    /// safety distance [m] (0 when none)
    pub safety_distance: f64,
    /// controller name
    pub controller: String,
    /// bound on the control effort (0 when none)
    #[serde(default)]
    pub command_limit: f64,
    /// plant name
    pub plant: String,
    /// names of the command terms
    pub term_names: Vec<String>,
}

/// One `/metrics` message.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct MetricsRow {
    /// time [s]
    pub time: f64,
    /// closest-pair distance [m] (NaN when not recorded)
    #[serde(default = "nan")]
    pub min_distance: f64,
    /// `mu(t)` [m^2/s^2]
    #[serde(default = "nan")]
    pub sync_error: f64,
    /// communication links
    #[serde(default)]
    pub link_count: usize,
    /// formation error [m] (NaN when the run has none)
    #[serde(default = "nan")]
    pub formation_error: f64,
}

fn nan() -> f64 {
    f64::NAN
}

#[derive(Deserialize)]
struct StateMessage {
    time: f64,
    positions: Vec<[Option<f64>; 3]>,
    velocities: Vec<[Option<f64>; 3]>,
    #[serde(default)]
    attitudes: Vec<[Option<f64>; 3]>,
    commands: Vec<[Option<f64>; 3]>,
    #[serde(default)]
    efforts: Vec<Option<f64>>,
    terms: BTreeMap<String, Vec<[Option<f64>; 3]>>,
    disturbances: Vec<[Option<f64>; 3]>,
    disturbance_estimates: Vec<Option<[Option<f64>; 3]>>,
    saturated: Vec<bool>,
}

#[derive(Deserialize)]
struct PayloadMessage {
    time: f64,
    slack: Vec<bool>,
    slack_count: usize,
    load_position: [Option<f64>; 3],
    load_velocity: [Option<f64>; 3],
    #[serde(default)]
    load_reference: Option<[Option<f64>; 3]>,
    tensions: Vec<Option<f64>>,
    cable_lengths: Vec<Option<f64>>,
    cable_forces: Vec<[Option<f64>; 3]>,
    wind: [Option<f64>; 3],
    fault_forces: Vec<[Option<f64>; 3]>,
    downwash: [Option<f64>; 3],
}

impl PayloadMessage {
    fn frame(self) -> PayloadFrame {
        let numbers = |v: Vec<Option<f64>>| v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect();
        PayloadFrame {
            time: self.time,
            slack: self.slack,
            slack_count: self.slack_count,
            load_position: row(&self.load_position),
            load_velocity: row(&self.load_velocity),
            load_reference: self.load_reference.as_ref().map(row),
            tensions: numbers(self.tensions),
            cable_lengths: numbers(self.cable_lengths),
            cable_forces: self.cable_forces.iter().map(row).collect(),
            wind: row(&self.wind),
            fault_forces: self.fault_forces.iter().map(row).collect(),
            downwash: row(&self.downwash),
        }
    }
}

/// Rows of `[x, y, z]`, one per agent, one row set per frame.
pub type Rows = Vec<Vec<[f64; 3]>>;

/// A recorded run, time-major: `positions[k][i]` is agent `i` at `times[k]`; `null`s read as NaN.
#[derive(Clone, Debug, Default)]
pub struct RunLog {
    /// what was recorded
    pub meta: Option<LogMeta>,
    /// frame times [s]
    pub times: Vec<f64>,
    /// positions [m]
    pub positions: Rows,
    /// velocities [m/s]
    pub velocities: Rows,
    /// attitude angles (roll/bank, pitch/flight-path, yaw/heading) [rad]; empty rows in old logs
    pub attitudes: Rows,
    /// applied commands (plant units)
    pub commands: Rows,
    /// control effort per agent (controller measure)
    pub efforts: Vec<Vec<f64>>,
    /// command breakdown, by term name
    pub terms: BTreeMap<String, Rows>,
    /// true disturbance forces [N]
    pub disturbances: Rows,
    /// observer estimates [N] (NaN without an observer)
    pub estimates: Rows,
    /// saturation flags
    pub saturated: Vec<Vec<bool>>,
    /// the `/metrics` messages
    pub metrics: Vec<MetricsRow>,
    /// P2: the `/payload` messages, `null`s as NaN (empty for a run without a load)
    pub payload: Vec<PayloadFrame>,
    /// the scenario the run was recorded from (its `scenario.toml` attachment), if the log has it
    pub scenario_toml: Option<String>,
    /// why the file ended before its end record (a run killed or crashed while writing),
    /// `None` for a complete log; the records before the cut are read
    pub ends_early: Option<String>,
}

/// A message of either encoding: JSON as written, protobuf through its JSON value.
fn parse<T: DeserializeOwned>(message: &mcap::Message<'_>) -> Result<T, String> {
    match message.channel.message_encoding.as_str() {
        "protobuf" => {
            let value = protobuf_to_json(schema_name(message), &message.data)?;
            serde_json::from_value(value).map_err(|e| e.to_string())
        }
        _ => serde_json::from_slice(&message.data).map_err(|e| e.to_string()),
    }
}

fn row(v: &[Option<f64>; 3]) -> [f64; 3] {
    v.map(|x| x.unwrap_or(f64::NAN))
}

impl RunLog {
    /// Number of agents (from the first frame, else the metadata).
    pub fn agent_count(&self) -> usize {
        self.positions.first().map_or_else(|| self.meta.as_ref().map_or(0, |m| m.agent_count), Vec::len)
    }

    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, ReadError> {
        let bytes = std::fs::read(path).map_err(|e| ReadError { path: path.to_path_buf(), reason: e.to_string() })?;
        Self::from_bytes(&bytes, path)
    }

    /// Reads the log held in `bytes`; `path` names it in errors. Any bytes give a log or an
    /// error, never a panic (the `mcap_reader` fuzz target, docs/fuzzing.md).
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, ReadError> {
        let fail = |reason: String| ReadError { path: path.to_path_buf(), reason };
        // a log cut short has no end magic: read it up to its last whole record
        let stream = mcap::MessageStream::new_with_options(bytes, mcap::read::Options::IgnoreEndMagic.into())
            .map_err(|e| fail(format!("not an MCAP file: {e}")))?;
        let mut log = RunLog { scenario_toml: super::scenario_attachment(bytes), ..RunLog::default() };
        for message in stream {
            let message = match message {
                Ok(m) => m,
                Err(e) if log.meta.is_some() => {
                    log.ends_early = Some(e.to_string());
                    break;
                }
                Err(e) => return Err(fail(format!("damaged MCAP file: {e}"))),
            };
            let topic = message.channel.topic.as_str();
            let parse_error = |e: String| fail(format!("a `{topic}` message is not what the recorder writes: {e}"));
            match topic {
                META_TOPIC => log.meta = Some(parse(&message).map_err(parse_error)?),
                METRICS_TOPIC => log.metrics.push(parse(&message).map_err(parse_error)?),
                PAYLOAD_TOPIC => log.payload.push(parse::<PayloadMessage>(&message).map_err(parse_error)?.frame()),
                SWARM_STATE_TOPIC => {
                    let s: StateMessage = parse(&message).map_err(parse_error)?;
                    log.times.push(s.time);
                    log.positions.push(s.positions.iter().map(row).collect());
                    log.velocities.push(s.velocities.iter().map(row).collect());
                    log.attitudes.push(s.attitudes.iter().map(row).collect());
                    log.commands.push(s.commands.iter().map(row).collect());
                    log.efforts.push(s.efforts.iter().map(|e| e.unwrap_or(f64::NAN)).collect());
                    for (name, rows) in &s.terms {
                        log.terms.entry(name.clone()).or_default().push(rows.iter().map(row).collect());
                    }
                    log.disturbances.push(s.disturbances.iter().map(row).collect());
                    log.estimates
                        .push(s.disturbance_estimates.iter().map(|e| e.as_ref().map_or([f64::NAN; 3], row)).collect());
                    log.saturated.push(s.saturated);
                }
                _ => {}
            }
        }
        if log.times.is_empty() {
            return Err(fail("no `/swarm/state` message: nothing was recorded".into()));
        }
        if log.ends_early.is_some() {
            log.trim_to_whole_frames();
        }
        Ok(log)
    }

    /// The time of the last frame, when the log ends early.
    pub fn ends_early_at(&self) -> Option<f64> {
        self.ends_early.as_ref().and(self.times.last().copied())
    }

    /// Drops what the cut left of the last frames: a frame's channels may lie in two chunks,
    /// so the log ends at the last time every recorded channel reached.
    fn trim_to_whole_frames(&mut self) {
        let last = |t: Option<f64>| t.unwrap_or(f64::INFINITY);
        let end = last(self.times.last().copied())
            .min(last(self.metrics.last().map(|m| m.time)))
            .min(last(self.payload.last().map(|p| p.time)));
        let keep = self.times.partition_point(|&t| t <= end);
        self.times.truncate(keep);
        for rows in [&mut self.positions, &mut self.velocities, &mut self.attitudes, &mut self.commands] {
            rows.truncate(keep);
        }
        for rows in self.terms.values_mut() {
            rows.truncate(keep);
        }
        self.disturbances.truncate(keep);
        self.estimates.truncate(keep);
        self.efforts.truncate(keep);
        self.saturated.truncate(keep);
        self.metrics.retain(|m| m.time <= end);
        self.payload.retain(|p| p.time <= end);
    }
}
