//! The recorder: a simulation run, frame by frame, into one MCAP file.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Metadata};
use mcap::{WriteOptions, Writer};
use serde::Serialize;

use super::foxglove::{SCENE_UPDATE, scene_update, scene_update_schema};
use super::frame_transforms::{FRAME_TRANSFORMS, frame_transforms, frame_transforms_schema};
use super::meta::{META, METADATA_NAME, meta_schema};
use super::metrics::{METRICS, Metrics, metrics_schema};
use super::payload::{PAYLOAD, PayloadFrame, payload_schema};
use super::protobuf::{ProtoMessage, ProtoWriter};
use super::scenario_attachment::{SCENARIO_ATTACHMENT, SCENARIO_MEDIA_TYPE};
use super::scene_objects::{SceneObject, objects_update};
use super::schema::to_text;
use super::swarm_state::{SWARM_STATE, SwarmState, swarm_state_schema};
use super::time::{Stamp, nanos};
use super::{Frame, RecordError, RecordMeta};

/// Topic of the Foxglove 3D scene (`foxglove.SceneUpdate`).
pub const SCENE_TOPIC: &str = "/scene";
/// Topic of the per-agent state (`formation.SwarmState`).
pub const SWARM_STATE_TOPIC: &str = "/swarm/state";
/// Topic of the swarm-wide metrics (`formation.Metrics`).
pub const METRICS_TOPIC: &str = "/metrics";
/// Topic of the run's description (`formation.Meta`), one message at t = 0.
pub const META_TOPIC: &str = "/meta";
/// Topic of P2's load and cables (`formation.Payload`), only in runs that carry a load.
pub const PAYLOAD_TOPIC: &str = "/payload";
/// Topic of every agent's body frame (`foxglove.FrameTransforms`).
pub const TF_TOPIC: &str = "/tf";
/// Topic of the objects that never move (`foxglove.SceneUpdate`), one message at the first
/// frame, so Foxglove still has them after a seek (it shows a topic's latest message).
pub const STATIC_SCENE_TOPIC: &str = "/scene/static";

/// The FileDescriptorSet of `foxglove.SceneUpdate` (`proto/foxglove/SceneUpdate.proto`,
/// made by `scripts/proto-descriptors`).
const SCENE_DESCRIPTORS: &[u8] = include_bytes!("proto/foxglove_scene_update.desc");
/// The FileDescriptorSet of `foxglove.FrameTransforms` (`proto/foxglove/FrameTransforms.proto`).
const TF_DESCRIPTORS: &[u8] = include_bytes!("proto/foxglove_frame_transforms.desc");
/// The FileDescriptorSet of the `formation.*` messages (`proto/formation.proto`).
const FORMATION_DESCRIPTORS: &[u8] = include_bytes!("proto/formation.desc");

/// Compression of the chunks: lz4 costs a run less than zstd at any level and still
/// shrinks the chunks by half or more (the measurement is in docs/performance.md).
const CHUNK_COMPRESSION: mcap::Compression = mcap::Compression::Lz4;

/// How the messages of a log are encoded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LogEncoding {
    /// protobuf with FileDescriptorSet schemas (Foxglove's `foxglove.SceneUpdate` and
    /// `proto/formation.proto`): small and fast to write
    #[default]
    Protobuf,
    /// JSON with JSON Schemas: readable as text, larger and slower to write
    Json,
}

impl LogEncoding {
    /// The MCAP `message_encoding` of every channel.
    fn message_encoding(self) -> &'static str {
        match self {
            Self::Protobuf => "protobuf",
            Self::Json => "json",
        }
    }

    /// The MCAP `encoding` of every schema.
    fn schema_encoding(self) -> &'static str {
        match self {
            Self::Protobuf => "protobuf",
            Self::Json => "jsonschema",
        }
    }
}

/// A message the recorder writes, in either encoding.
trait Message: Serialize + ProtoMessage {}
impl<T: Serialize + ProtoMessage> Message for T {}

/// Writes a run to an MCAP file: [`create`](Self::create), [`write`](Self::write) every
/// frame, then [`finish`](Self::finish). Identical inputs give byte-identical files.
///
/// Dropping a recorder without `finish` still tries to complete the file, ignoring errors.
pub struct Recorder {
    sink: Sink,
    meta: RecordMeta,
    channels: Channels,
    /// log time of the last frame written [ns]
    last_nanos: Option<u64>,
    /// frames written so far (wrapping), the sequence number of the next
    frames: u32,
}

/// The MCAP writer with the file's path (for errors) and a reused encoding buffer.
struct Sink {
    path: PathBuf,
    writer: Writer<BufWriter<File>>,
    buffer: Vec<u8>,
    encoding: LogEncoding,
}

impl core::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Recorder").field("path", &self.sink.path).field("frames", &self.frames).finish_non_exhaustive()
    }
}

/// Channel ids of the four topics (and of `/payload`, once it has a message).
struct Channels {
    meta: u16,
    scene: u16,
    state: u16,
    metrics: u16,
    tf: u16,
    payload: Option<u16>,
    fixed: Option<u16>,
}

/// What [`Recorder::finish`] wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RecordStats {
    /// messages on all channels
    pub messages: u64,
    /// size of the file [bytes]
    pub bytes: u64,
}

impl Recorder {
    /// Creates (or truncates) the file at `path` and writes the header, the metadata record
    /// `formation`, the schemas and the channels; messages in protobuf.
    pub fn create(path: &Path, meta: &RecordMeta) -> Result<Self, RecordError> {
        Self::create_with(path, meta, LogEncoding::default())
    }

    /// Like [`create`](Self::create), with the messages in `encoding`.
    pub fn create_with(path: &Path, meta: &RecordMeta, encoding: LogEncoding) -> Result<Self, RecordError> {
        Self::create_with_scenario(path, meta, encoding, None)
    }

    /// Like [`create_with`](Self::create_with), with the run's scenario text attached as
    /// [`SCENARIO_ATTACHMENT`] before the first chunk.
    pub fn create_with_scenario(
        path: &Path,
        meta: &RecordMeta,
        encoding: LogEncoding,
        scenario: Option<&str>,
    ) -> Result<Self, RecordError> {
        if let Some(reason) = meta.problem() {
            return Err(RecordError::InvalidMeta { path: path.to_path_buf(), reason });
        }
        let file = File::create(path).map_err(|source| RecordError::Io { path: path.to_path_buf(), source })?;
        let options = WriteOptions::new()
            // fixed: no host name, no date; changes only with these crates' versions
            .library(format!("formation-sim/{} {}", env!("CARGO_PKG_VERSION"), mcap::LIBRARY_IDENTIFIER))
            // zstd's multi-threaded output differs from its single-threaded one, and the
            // default thread count is the machine's: fix it so every machine writes the same
            // bytes, should the chunks go back to zstd
            .compression_threads(0)
            .compression(Some(CHUNK_COMPRESSION));
        let mcap_error = |e| RecordError::mcap(path, e);
        let mut writer = options.create(BufWriter::new(file)).map_err(mcap_error)?;
        // before the schemas and channels, which open the first chunk: writing metadata
        // closes the open chunk, and would leave one holding no message
        writer
            .write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata: meta.metadata() })
            .map_err(mcap_error)?;
        if let Some(text) = scenario {
            let attachment = mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: SCENARIO_ATTACHMENT.to_string(),
                media_type: SCENARIO_MEDIA_TYPE.to_string(),
                data: std::borrow::Cow::Borrowed(text.as_bytes()),
            };
            writer.attach(&attachment).map_err(mcap_error)?;
        }
        let mut sink = Sink { path: path.to_path_buf(), writer, buffer: Vec::new(), encoding };
        let channels = Channels {
            meta: sink.channel(META_TOPIC, META, meta_schema)?,
            scene: sink.channel(SCENE_TOPIC, SCENE_UPDATE, scene_update_schema)?,
            state: sink
                .channel(SWARM_STATE_TOPIC, SWARM_STATE, || swarm_state_schema(meta.agent_count, &meta.term_names))?,
            metrics: sink.channel(METRICS_TOPIC, METRICS, metrics_schema)?,
            tf: sink.channel(TF_TOPIC, FRAME_TRANSFORMS, frame_transforms_schema)?,
            payload: None,
            fixed: None,
        };
        Ok(Self { sink, meta: meta.clone(), channels, last_nanos: None, frames: 0 })
    }

    /// Writes one frame: its `/scene`, `/swarm/state` and `/metrics` messages, logged at the
    /// frame's time, preceded on the first call by the `/meta` message at t = 0.
    ///
    /// The frame must have `agent_count` agents, each with one term per term name, one or no
    /// `disturbance_error` per agent, a `min_pair` of agent indices, and a time later than
    /// the previous frame's (after rounding to nanoseconds).
    pub fn write(&mut self, frame: &Frame) -> Result<(), RecordError> {
        self.write_with_objects(frame, &[])
    }

    /// [`Recorder::write`], with the world's `objects` (obstacles, a target, a load) drawn in
    /// the frame's `/scene` after the agents.
    pub fn write_with_objects(&mut self, frame: &Frame, objects: &[SceneObject]) -> Result<(), RecordError> {
        let log_time = self.check(frame).map_err(|reason| RecordError::InvalidFrame {
            path: self.sink.path.clone(),
            time: frame.time,
            reason,
        })?;
        let (sink, channels, meta) = (&mut self.sink, &self.channels, &self.meta);
        if self.last_nanos.is_none() {
            sink.message(channels.meta, META_TOPIC, 0, 0, meta)?;
        }
        let sequence = self.frames;
        let stamp = Stamp::from_nanos(log_time);
        let mut scene = scene_update(frame, meta.safety_distance, stamp);
        scene.entities.extend(objects_update(objects, stamp).entities);
        sink.message(channels.scene, SCENE_TOPIC, sequence, log_time, &scene)?;
        let transforms = frame_transforms(frame, stamp);
        sink.message(channels.tf, TF_TOPIC, sequence, log_time, &transforms)?;
        let state = SwarmState::new(frame, &meta.term_names);
        sink.message(channels.state, SWARM_STATE_TOPIC, sequence, log_time, &state)?;
        let metrics = Metrics::new(frame.time, &frame.metrics);
        sink.message(channels.metrics, METRICS_TOPIC, sequence, log_time, &metrics)?;
        self.last_nanos = Some(log_time);
        self.frames = self.frames.wrapping_add(1);
        Ok(())
    }

    /// Writes P2's `/payload` message for the frame just written (same time); the channel and
    /// its schema are added on the first call, so a run without a load has no such channel.
    pub fn write_payload(&mut self, payload: &PayloadFrame) -> Result<(), RecordError> {
        let path = self.sink.path.clone();
        let invalid = |reason: String| RecordError::InvalidFrame { path: path.clone(), time: payload.time, reason };
        let log_time = nanos(payload.time).filter(|t| Some(*t) == self.last_nanos);
        let Some(log_time) = log_time else {
            return Err(invalid("a payload message goes with the frame just written, at its time".into()));
        };
        let cables = payload.tensions.len();
        let per_cable = [payload.slack.len(), payload.cable_lengths.len(), payload.cable_forces.len()];
        if cables != self.meta.agent_count
            || per_cable.iter().chain([&payload.fault_forces.len()]).any(|l| *l != cables)
        {
            return Err(invalid(format!("one cable per drone expected ({} drones)", self.meta.agent_count)));
        }
        let channel = match self.channels.payload {
            Some(c) => c,
            None => {
                *self.channels.payload.insert(self.sink.channel(PAYLOAD_TOPIC, PAYLOAD, || payload_schema(cables))?)
            }
        };
        self.sink.message(channel, PAYLOAD_TOPIC, self.frames.wrapping_sub(1), log_time, payload)
    }

    /// Writes the objects that never move on `/scene/static`, at the time of the frame just
    /// written; the channel is added on the first call, so a run without such objects has none.
    pub fn write_static_objects(&mut self, objects: &[SceneObject]) -> Result<(), RecordError> {
        let Some(log_time) = self.last_nanos else {
            let reason = "static objects go with the first frame, after it is written".to_string();
            return Err(RecordError::InvalidFrame { path: self.sink.path.clone(), time: 0.0, reason });
        };
        let channel = match self.channels.fixed {
            Some(c) => c,
            None => {
                *self.channels.fixed.insert(self.sink.channel(STATIC_SCENE_TOPIC, SCENE_UPDATE, scene_update_schema)?)
            }
        };
        let update = objects_update(objects, Stamp::from_nanos(log_time));
        self.sink.message(channel, STATIC_SCENE_TOPIC, 0, log_time, &update)
    }

    /// Number of frames written so far.
    pub fn frames_written(&self) -> u32 {
        self.frames
    }

    /// Writes the summary section and the footer, and closes the file.
    pub fn finish(self) -> Result<RecordStats, RecordError> {
        let Sink { path, mut writer, .. } = self.sink;
        let summary = writer.finish().map_err(|e| RecordError::mcap(&path, e))?;
        let file = writer
            .into_inner()
            .into_inner()
            .map_err(|e| RecordError::Io { path: path.clone(), source: e.into_error() })?;
        let bytes = file.metadata().map_err(|source| RecordError::Io { path: path.clone(), source })?.len();
        let messages = summary.stats.map_or(0, |s| s.message_count);
        Ok(RecordStats { messages, bytes })
    }

    /// The log time of `frame` [ns], or why the frame cannot be recorded.
    fn check(&self, frame: &Frame) -> Result<u64, String> {
        let log_time = nanos(frame.time).ok_or("the time must be finite, non-negative and below 584 years")?;
        if let Some(last) = self.last_nanos
            && log_time <= last
        {
            return Err(format!("the time must be later than the previous frame's ({last} ns)"));
        }
        let (n, terms) = (self.meta.agent_count, self.meta.term_names.len());
        if frame.agents.len() != n {
            return Err(format!("{} agents, the recording has {n}", frame.agents.len()));
        }
        if let Some((i, agent)) = frame.agents.iter().enumerate().find(|(_, a)| a.terms.len() != terms) {
            return Err(format!("agent {i} has {} command terms, term_names has {terms}", agent.terms.len()));
        }
        let errors = frame.metrics.disturbance_error.len();
        if errors != 0 && errors != n {
            return Err(format!("{errors} disturbance errors for {n} agents"));
        }
        if frame.metrics.min_pair.iter().any(|&i| i >= n) {
            return Err(format!("min_pair {:?} is not a pair of agents", frame.metrics.min_pair));
        }
        Ok(log_time)
    }
}

impl Sink {
    /// Adds the schema `name` and the channel `topic`; `json_schema` makes the JSON Schema
    /// of a JSON log.
    fn channel(
        &mut self,
        topic: &str,
        name: &str,
        json_schema: impl FnOnce() -> serde_json::Value,
    ) -> Result<u16, RecordError> {
        let json_text;
        let data = match self.encoding {
            LogEncoding::Protobuf if name == SCENE_UPDATE => SCENE_DESCRIPTORS,
            LogEncoding::Protobuf if name == FRAME_TRANSFORMS => TF_DESCRIPTORS,
            LogEncoding::Protobuf => FORMATION_DESCRIPTORS,
            LogEncoding::Json => {
                json_text = to_text(&json_schema());
                &json_text
            }
        };
        let mcap_error = |e| RecordError::mcap(&self.path, e);
        let schema = self.writer.add_schema(name, self.encoding.schema_encoding(), data).map_err(mcap_error)?;
        let encoding = self.encoding.message_encoding();
        self.writer.add_channel(schema, topic, encoding, &BTreeMap::new()).map_err(mcap_error)
    }

    /// Encodes `message` and writes it on `channel`.
    fn message(
        &mut self,
        channel: u16,
        topic: &'static str,
        sequence: u32,
        log_time: u64,
        message: &impl Message,
    ) -> Result<(), RecordError> {
        self.buffer.clear();
        match self.encoding {
            LogEncoding::Protobuf => message.write_fields(&mut ProtoWriter::new(&mut self.buffer)),
            LogEncoding::Json => serde_json::to_writer(&mut self.buffer, message)
                .map_err(|source| RecordError::Json { path: self.path.clone(), topic, source })?,
        }
        let header = MessageHeader { channel_id: channel, sequence, log_time, publish_time: log_time };
        self.writer.write_to_known_channel(&header, &self.buffer).map_err(|e| RecordError::mcap(&self.path, e))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Deserialize;
    use serde_json::Value;

    use super::super::schema::check::validate;
    use super::super::{AgentFrame, MetricsFrame};
    use super::*;

    const TERMS: [&str; 3] = ["consensus", "repulsion", "anti_windup"];

    fn meta(agent_count: usize) -> RecordMeta {
        RecordMeta {
            scenario: "p0_three_agents".into(),
            source: "scenarios/p0.toml".into(),
            seed: 42,
            run_id: "0123456789abcdef".into(),
            agent_count,
            safety_distance: 8.0,
            controller: "collision_free_formation".into(),
            command_limit: 50.0,
            plant: "fixed_wing_point_mass".into(),
            term_names: TERMS.iter().map(|t| t.to_string()).collect(),
        }
    }

    /// `count` frames 0.1 s apart of `agents` agents on circles; agent 0 has no observer.
    fn frames(count: usize, agents: usize) -> Vec<Frame> {
        (0..count)
            .map(|k| {
                let t = 0.1 * k as f64;
                let agent_frames: Vec<AgentFrame> = (0..agents)
                    .map(|i| {
                        let phase = t + i as f64;
                        let wave = |a: f64| [a * phase.cos(), a * phase.sin(), 0.1 * a];
                        AgentFrame {
                            position: [30.0 * i as f64 + 5.0 * phase.cos(), 5.0 * phase.sin(), 100.0],
                            velocity: [-5.0 * phase.sin(), 5.0 * phase.cos(), 0.0],
                            attitude: [0.0, 0.01 * phase, phase % 6.0],
                            orientation: [0.0, 0.0, 0.0, 1.0],
                            command: wave(2.0),
                            effort: 1.5 + phase.sin(),
                            terms: vec![wave(1.0), wave(0.5), wave(0.25)],
                            disturbance: [0.3, -0.2, 0.0],
                            disturbance_estimate: (i > 0).then_some([0.29, -0.21, 0.01]),
                            saturated: k % 7 == i,
                            non_finite_input: false,
                            barrier_breached: k == 10 && i == 1,
                        }
                    })
                    .collect();
                let disturbance_error = (0..agents).map(|i| if i == 0 { 0.0 } else { 0.014 }).collect();
                Frame {
                    time: t,
                    agents: agent_frames,
                    metrics: MetricsFrame {
                        min_distance: 25.0 - 0.1 * k as f64,
                        min_pair: [0, 1],
                        sync_error: 1.0 / (1.0 + t),
                        formation_error: (k > 0).then_some(2.0 / (1.0 + t)),
                        disturbance_error,
                        link_count: 2 * agents,
                    },
                }
            })
            .collect()
    }

    fn temp_path(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("formation-record-{}-{name}.mcap", std::process::id()))
    }

    fn record(path: &Path, meta: &RecordMeta, frames: &[Frame]) -> RecordStats {
        record_with(path, meta, frames, LogEncoding::Protobuf)
    }

    fn record_with(path: &Path, meta: &RecordMeta, frames: &[Frame], encoding: LogEncoding) -> RecordStats {
        let mut recorder = Recorder::create_with(path, meta, encoding).expect("create");
        for frame in frames {
            recorder.write(frame).expect("write");
        }
        recorder.finish().expect("finish")
    }

    /// `/swarm/state` as a reader decodes it.
    #[derive(Debug, PartialEq, Deserialize, serde::Serialize)]
    #[serde(deny_unknown_fields)]
    struct StateBack {
        time: f64,
        positions: Vec<[f64; 3]>,
        velocities: Vec<[f64; 3]>,
        attitudes: Vec<[f64; 3]>,
        commands: Vec<[f64; 3]>,
        efforts: Vec<f64>,
        terms: BTreeMap<String, Vec<[f64; 3]>>,
        disturbances: Vec<[f64; 3]>,
        disturbance_estimates: Vec<Option<[f64; 3]>>,
        saturated: Vec<bool>,
        non_finite_input: Vec<bool>,
        barrier_breached: Vec<bool>,
    }

    impl StateBack {
        fn of(frame: &Frame) -> Self {
            let rows = |f: fn(&AgentFrame) -> [f64; 3]| frame.agents.iter().map(f).collect();
            let flags = |f: fn(&AgentFrame) -> bool| frame.agents.iter().map(f).collect();
            let terms = TERMS
                .iter()
                .enumerate()
                .map(|(k, name)| (name.to_string(), frame.agents.iter().map(|a| a.terms[k]).collect()))
                .collect();
            Self {
                time: frame.time,
                positions: rows(|a| a.position),
                velocities: rows(|a| a.velocity),
                attitudes: rows(|a| a.attitude),
                commands: rows(|a| a.command),
                efforts: frame.agents.iter().map(|a| a.effort).collect(),
                terms,
                disturbances: rows(|a| a.disturbance),
                disturbance_estimates: frame.agents.iter().map(|a| a.disturbance_estimate).collect(),
                saturated: flags(|a| a.saturated),
                non_finite_input: flags(|a| a.non_finite_input),
                barrier_breached: flags(|a| a.barrier_breached),
            }
        }
    }

    /// `a == b` up to one rounding of every number: serde_json (without its
    /// `float_roundtrip` feature) may parse the last bit off; the text itself is exact
    /// (compared byte for byte above) and Python's `json` reads it back exactly.
    fn assert_close(a: &StateBack, b: &StateBack) {
        fn close(a: &Value, b: &Value) -> bool {
            match (a, b) {
                (Value::Number(x), Value::Number(y)) => {
                    let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
                    (x - y).abs() <= 2.0 * f64::EPSILON * x.abs().max(y.abs())
                }
                (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| close(x, y)),
                (Value::Object(x), Value::Object(y)) => {
                    x.len() == y.len() && x.iter().zip(y).all(|((kx, x), (ky, y))| kx == ky && close(x, y))
                }
                _ => a == b,
            }
        }
        let value = |s: &StateBack| serde_json::to_value(s).expect("serialisable");
        assert!(close(&value(a), &value(b)), "{a:?}\n!=\n{b:?}");
    }

    #[test]
    fn json_record_reads_back_with_five_channels_and_the_written_state() {
        let path = temp_path("readback");
        let (meta, frames) = (meta(3), frames(50, 3));
        let stats = record_with(&path, &meta, &frames, LogEncoding::Json);
        let bytes = std::fs::read(&path).expect("read back");
        assert_eq!(stats, RecordStats { messages: 1 + 4 * 50, bytes: bytes.len() as u64 });

        let mut counts: BTreeMap<String, usize> = BTreeMap::new();
        let mut last_time: BTreeMap<String, u64> = BTreeMap::new();
        for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
            let message = message.expect("a valid message");
            let channel = &message.channel;
            let schema = channel.schema.as_ref().expect("every channel has a schema");
            let expected_schema = match channel.topic.as_str() {
                SCENE_TOPIC => SCENE_UPDATE,
                SWARM_STATE_TOPIC => SWARM_STATE,
                METRICS_TOPIC => METRICS,
                META_TOPIC => META,
                TF_TOPIC => FRAME_TRANSFORMS,
                other => panic!("unexpected topic {other}"),
            };
            assert_eq!(schema.name, expected_schema);
            assert_eq!(schema.encoding, "jsonschema");
            assert_eq!(channel.message_encoding, "json");
            assert_eq!(message.log_time, message.publish_time);
            if let Some(&last) = last_time.get(&channel.topic) {
                assert!(message.log_time > last, "log times increase on {}", channel.topic);
            }
            last_time.insert(channel.topic.clone(), message.log_time);
            let k = counts.entry(channel.topic.clone()).or_default();

            let value: Value = serde_json::from_slice(&message.data).expect("valid JSON");
            let schema: Value = serde_json::from_slice(&schema.data).expect("a JSON schema");
            assert_eq!(validate(&value, &schema, &channel.topic), Ok(()));
            match channel.topic.as_str() {
                SWARM_STATE_TOPIC => {
                    let written = serde_json::to_vec(&SwarmState::new(&frames[*k], &meta.term_names));
                    assert_eq!(message.data.as_ref(), written.expect("serialisable").as_slice());
                    let state: StateBack = serde_json::from_slice(&message.data).expect("a SwarmState");
                    assert_close(&state, &StateBack::of(&frames[*k]));
                    assert_eq!(message.log_time, nanos(frames[*k].time).expect("finite time"));
                }
                META_TOPIC => {
                    assert_eq!(message.log_time, 0);
                    assert_eq!(value, serde_json::to_value(&meta).expect("serialisable"));
                }
                SCENE_TOPIC => assert_eq!(value["entities"][2]["id"], "agent/2"),
                TF_TOPIC => {
                    let written =
                        serde_json::to_value(frame_transforms(&frames[*k], Stamp::from_nanos(message.log_time)));
                    assert_eq!(value, written.expect("serialisable"));
                    assert_eq!(value["transforms"][2]["child_frame_id"], "agent/2");
                }
                _ => {}
            }
            *k += 1;
        }
        let expected: BTreeMap<String, usize> =
            [(SCENE_TOPIC, 50), (SWARM_STATE_TOPIC, 50), (METRICS_TOPIC, 50), (TF_TOPIC, 50), (META_TOPIC, 1)]
                .into_iter()
                .map(|(topic, n)| (topic.to_string(), n))
                .collect();
        assert_eq!(counts, expected);

        let summary = mcap::Summary::read(&bytes).expect("readable").expect("a summary section");
        assert_eq!(summary.stats.as_ref().map(|s| s.message_count), Some(201));
        assert_eq!(summary.channels.len(), 5);
        assert!(!summary.chunk_indexes.is_empty());
        let mut indexed = 0;
        for chunk in &summary.chunk_indexes {
            assert_eq!(chunk.compression, "lz4");
            let indexes = summary.read_message_indexes(&bytes, chunk).expect("message indexes");
            indexed += indexes.values().map(Vec::len).sum::<usize>();
        }
        assert_eq!(indexed, 201);
        let index = summary.metadata_indexes.first().expect("a metadata index");
        let metadata = mcap::read::metadata(&bytes, index).expect("the metadata record");
        assert_eq!(metadata.name, METADATA_NAME);
        assert_eq!(metadata.metadata, meta.metadata());
        std::fs::remove_file(&path).expect("remove");
    }

    /// A frame with NaN and infinite numbers in every kind of field.
    fn non_finite_frame() -> Frame {
        let mut frame = frames(1, 3).remove(0);
        frame.agents[0].position[1] = f64::NAN;
        frame.agents[1].velocity = [f64::INFINITY; 3];
        frame.agents[2].disturbance_estimate = Some([f64::NAN, 0.0, 0.0]);
        frame.metrics.min_distance = f64::NAN;
        frame.metrics.disturbance_error[2] = f64::NAN;
        frame
    }

    /// `a == b` with NaN equal to NaN.
    fn same_rows(a: &[Vec<[f64; 3]>], b: &[Vec<[f64; 3]>]) -> bool {
        let bits = |r: &[Vec<[f64; 3]>]| -> Vec<u64> { r.iter().flatten().flatten().map(|x| x.to_bits()).collect() };
        bits(a) == bits(b)
    }

    #[test]
    fn protobuf_log_reads_back_to_the_written_values() {
        let path = temp_path("protobuf");
        let meta = meta(3);
        let mut frames = frames(20, 3);
        frames[0] = non_finite_frame();
        frames[3].metrics.formation_error = None;
        let stats = record(&path, &meta, &frames);
        assert_eq!(stats.messages, 1 + 4 * 20);
        let bytes = std::fs::read(&path).expect("read back");
        let mut k = BTreeMap::<String, usize>::new();
        for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
            let message = message.expect("a valid message");
            let (channel, schema) = (&message.channel, message.channel.schema.as_ref().expect("a schema"));
            assert_eq!((channel.message_encoding.as_str(), schema.encoding.as_str()), ("protobuf", "protobuf"));
            let expected_descriptors = match channel.topic.as_str() {
                SCENE_TOPIC => SCENE_DESCRIPTORS,
                TF_TOPIC => TF_DESCRIPTORS,
                _ => FORMATION_DESCRIPTORS,
            };
            assert_eq!(schema.data.as_ref(), expected_descriptors);
            let i = *k.entry(channel.topic.clone()).and_modify(|i| *i += 1).or_default();
            let frame = &frames[i];
            let expected = match channel.topic.as_str() {
                SWARM_STATE_TOPIC => serde_json::to_value(SwarmState::new(frame, &meta.term_names)),
                METRICS_TOPIC => serde_json::to_value(Metrics::new(frame.time, &frame.metrics)),
                META_TOPIC => serde_json::to_value(&meta),
                TF_TOPIC => {
                    // foxglove.FrameTransforms: one `transforms` (1) field per agent with a finite pose
                    let transforms = super::super::protobuf::fields(&message.data).count();
                    assert_eq!(
                        transforms,
                        frame.agents.iter().filter(|a| a.position.iter().all(|x| x.is_finite())).count()
                    );
                    continue;
                }
                _ => {
                    // foxglove.SceneUpdate: one `entities` (2) field per agent, `id` (3) `agent/<i>`
                    let entities: Vec<_> =
                        super::super::protobuf::fields(&message.data).map(|f| f.expect("a field")).collect();
                    assert_eq!(entities.len(), 3);
                    let id = super::super::protobuf::fields(entities[2].1.bytes())
                        .map(|f| f.expect("a field"))
                        .find(|f| f.0 == 3);
                    assert_eq!(id.map(|f| f.1.bytes()), Some(&b"agent/2"[..]));
                    continue;
                }
            };
            let value = super::super::message_json(&message).expect("decodable");
            assert_eq!(value, expected.expect("serialisable"), "{} #{i}", channel.topic);
        }
        let log = super::super::RunLog::read(&path).expect("readable");
        let written: Vec<Vec<[f64; 3]>> =
            frames.iter().map(|f| f.agents.iter().map(|a| a.position).collect()).collect();
        assert!(same_rows(&log.positions, &written));
        let estimates: Vec<Vec<[f64; 3]>> = frames
            .iter()
            .map(|f| f.agents.iter().map(|a| a.disturbance_estimate.unwrap_or([f64::NAN; 3])).collect())
            .collect();
        assert!(same_rows(&log.estimates, &estimates));
        assert_eq!(log.times, frames.iter().map(|f| f.time).collect::<Vec<_>>());
        assert!(log.metrics[0].min_distance.is_nan() && log.metrics[3].formation_error.is_nan());
        assert_eq!(log.metrics[1].formation_error, frames[1].metrics.formation_error.unwrap_or_default());
        assert_eq!(log.meta.as_ref().map(|m| m.term_names.clone()), Some(meta.term_names.clone()));
        std::fs::remove_file(&path).expect("remove");
    }

    #[test]
    fn same_frames_give_byte_identical_files() {
        let (a, b) = (temp_path("same-a"), temp_path("same-b"));
        let (meta, frames) = (meta(3), frames(50, 3));
        record(&a, &meta, &frames);
        record(&b, &meta, &frames);
        let (a_bytes, b_bytes) = (std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
        assert!(a_bytes == b_bytes, "two recordings of the same frames differ");
        std::fs::remove_file(&a).expect("remove a");
        std::fs::remove_file(&b).expect("remove b");
    }

    #[test]
    fn unwritable_path_gives_an_error_naming_it() {
        let path = std::env::temp_dir().join("formation-no-such-directory").join("run.mcap");
        let error = Recorder::create(&path, &meta(3)).expect_err("cannot create in a missing directory");
        assert!(matches!(error, RecordError::Io { .. }), "{error:?}");
        assert!(error.to_string().contains(&path.display().to_string()), "{error}");
    }

    #[test]
    fn frames_that_do_not_fit_are_refused_and_the_file_stays_valid() {
        let path = temp_path("refused");
        let mut recorder = Recorder::create(&path, &meta(3)).expect("create");
        let good = frames(2, 3);
        recorder.write(&good[1]).expect("write");
        let mut refused = vec![good[0].clone(), good[1].clone(), frames(3, 2)[2].clone()];
        let mut bad = frames(3, 3)[2].clone();
        bad.agents[1].terms.pop();
        refused.push(bad);
        let mut bad = frames(3, 3)[2].clone();
        bad.metrics.min_pair = [0, 3];
        refused.push(bad);
        let mut bad = frames(3, 3)[2].clone();
        bad.time = f64::NAN;
        refused.push(bad);
        for frame in &refused {
            let error = recorder.write(frame).expect_err("refused");
            assert!(matches!(error, RecordError::InvalidFrame { .. }), "{error:?}");
            assert!(error.to_string().contains(&path.display().to_string()), "{error}");
        }
        recorder.write(&frames(3, 3)[2]).expect("a fitting frame is still accepted");
        assert_eq!(recorder.finish().expect("finish").messages, 1 + 4 * 2);
        let bytes = std::fs::read(&path).expect("read back");
        assert_eq!(mcap::MessageStream::new(&bytes).expect("an MCAP file").count(), 9);
        std::fs::remove_file(&path).expect("remove");
    }

    #[test]
    fn static_objects_are_one_message_on_their_own_topic_after_the_first_frame() {
        use super::super::{SceneObject, SceneShape};
        let path = temp_path("static-objects");
        let mut recorder = Recorder::create(&path, &meta(3)).expect("create");
        let ball = SceneObject {
            id: "obstacle/0".into(),
            shape: SceneShape::Ball { radius: 5.0 },
            position: [0.0; 3],
            orientation: [0.0, 0.0, 0.0, 1.0],
            color: [0.5; 4],
        };
        assert!(recorder.write_static_objects(std::slice::from_ref(&ball)).is_err(), "no frame yet");
        let frames = frames(3, 3);
        recorder.write(&frames[0]).expect("frame");
        recorder.write_static_objects(&[ball]).expect("static objects");
        recorder.write(&frames[1]).expect("frame");
        recorder.finish().expect("finish");
        let bytes = std::fs::read(&path).expect("read back");
        let topics: Vec<String> = mcap::MessageStream::new(&bytes)
            .expect("an MCAP file")
            .map(|m| m.expect("a message").channel.topic.clone())
            .filter(|t| t.starts_with(SCENE_TOPIC))
            .collect();
        assert_eq!(topics, [SCENE_TOPIC, STATIC_SCENE_TOPIC, SCENE_TOPIC]);
        std::fs::remove_file(&path).expect("remove");
    }

    #[test]
    fn invalid_meta_is_refused_before_creating_the_file() {
        let path = temp_path("invalid-meta");
        let bad = RecordMeta { safety_distance: -1.0, ..meta(3) };
        let error = Recorder::create(&path, &bad).expect_err("refused");
        assert!(matches!(error, RecordError::InvalidMeta { .. }), "{error:?}");
        assert!(!path.exists());
    }

    #[test]
    fn non_finite_values_give_valid_json() {
        let path = temp_path("non-finite");
        record_with(&path, &meta(3), &[non_finite_frame()], LogEncoding::Json);
        let bytes = std::fs::read(&path).expect("read back");
        for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
            let message = message.expect("a valid message");
            let value: Value = serde_json::from_slice(&message.data).expect("valid JSON");
            let schema = message.channel.schema.as_ref().expect("a schema");
            let schema: Value = serde_json::from_slice(&schema.data).expect("a JSON schema");
            assert_eq!(validate(&value, &schema, &message.channel.topic), Ok(()));
            if message.channel.topic == SWARM_STATE_TOPIC {
                assert_eq!(value["positions"][0], serde_json::json!([5.0, null, 100.0]));
            }
        }
        std::fs::remove_file(&path).expect("remove");
    }

    /// Leaves `formation_record_test.mcap` in the temp directory for the Python reader test
    /// (`FORMATION_TEST_LOG`), and prints the size of a frame of 10 agents
    /// (`cargo test -p formation-sim fixture -- --nocapture`).
    #[test]
    fn writes_the_python_reader_fixture() {
        let path = std::env::temp_dir().join("formation_record_test.mcap");
        let stats = record(&path, &meta(3), &frames(50, 3));
        assert_eq!(stats.messages, 201);

        let ten = temp_path("ten-agents");
        let stats = record(&ten, &meta(10), &frames(1000, 10));
        let bytes = std::fs::read(&ten).expect("read back");
        let mut json: BTreeMap<String, usize> = BTreeMap::new();
        for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
            let message = message.expect("a valid message");
            *json.entry(message.channel.topic.clone()).or_default() += message.data.len();
        }
        println!("10 agents, 1000 frames: {} bytes in the file, {} a frame", stats.bytes, stats.bytes / 1000);
        for (topic, total) in &json {
            println!("  {topic}: {} bytes of JSON a message", total / if topic == META_TOPIC { 1 } else { 1000 });
        }
        assert!(stats.bytes / 1000 < 4096, "a 10-agent frame should stay a few kB in the file");
        std::fs::remove_file(&ten).expect("remove");
    }
}
