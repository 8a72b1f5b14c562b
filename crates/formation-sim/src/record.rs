//! Recording a run to MCAP, for Foxglove's 3D view and for the Python `mcap` reader.
//!
//! Every channel is protobuf (`message_encoding` `protobuf`, schemas of encoding `protobuf`
//! holding a FileDescriptorSet: Foxglove's `foxglove.SceneUpdate` from
//! `record/proto/foxglove/SceneUpdate.proto`, the others from `record/proto/formation.proto`),
//! or, with [`LogEncoding::Json`], JSON with JSON Schemas (`json`, `jsonschema`). Readers
//! take both: [`message_json`] turns a message of either encoding into the JSON value.
//!
//! | topic | schema | per frame |
//! | --- | --- | --- |
//! | `/scene` | `foxglove.SceneUpdate` | one entity `agent/<i>` per agent: safety sphere, body, velocity arrow, label; then the world's moving objects (P3's `target`, P2's `load` and `cables`) |
//! | `/scene/static` | `foxglove.SceneUpdate` | once, at the first frame, where the world has them: the objects that never move (`obstacle/<k>`) |
//! | `/swarm/state` | `formation.SwarmState` | every agent's state, command, command terms and flags, as `(N, 3)` rows |
//! | `/metrics` | `formation.Metrics` | minimum distance and pair, sync error, formation error, disturbance errors, links |
//! | `/meta` | `formation.Meta` | once, at t = 0: the [`RecordMeta`] (also the metadata record `formation`) |
//! | `/tf` | `foxglove.FrameTransforms` | one transform `world` -> `agent/<i>` per agent: position and body orientation |
//! | `/payload` | `formation.Payload` | P2 only (a slung load): load state and reference, cable tensions and slack flags, the parts of the true disturbance |
//!
//! Log and publish times are the simulation time in nanoseconds. The file has lz4 chunks
//! (docs/performance.md says why), message indexes and a summary section.
//!
//! **Determinism**: identical inputs give byte-identical files: no wall-clock time, a fixed
//! library string, messages from structs in declaration order, single-threaded compression.
//!
//! **Non-finite numbers** are written as they are in protobuf; never as invalid JSON: in `/swarm/state` rows and in
//! `/metrics` `disturbance_error` they are `null` (declared nullable in the schemas); the
//! `/metrics` scalars are left out instead; an agent with a non-finite position has an empty
//! `/scene` entity. The private `schema` module explains why nullable fields sit under `patternProperties`.

mod error;
mod foxglove;
mod foxglove_types;
mod frame;
mod frame_transforms;
mod meta;
mod metrics;
mod payload;
mod proto_json;
mod protobuf;
mod reader;
mod recorder;
mod scenario_attachment;
mod scene_entity;
mod scene_objects;
mod schema;
mod swarm_state;
mod time;

pub use error::RecordError;
pub use foxglove::{BODY_DIAMETER, SCENE_UPDATE};
pub use frame::{AgentFrame, Frame, MetricsFrame};
pub use frame_transforms::{FRAME_TRANSFORMS, WORLD_FRAME, agent_frame_id};
pub use meta::{META, METADATA_NAME, RecordMeta};
pub use metrics::METRICS;
pub use payload::{PAYLOAD, PayloadFrame};
pub use proto_json::{message_json, protobuf_to_json};
pub use reader::{LogMeta, MetricsRow, ReadError, Rows, RunLog};
pub use recorder::{
    LogEncoding, META_TOPIC, METRICS_TOPIC, PAYLOAD_TOPIC, RecordStats, Recorder, SCENE_TOPIC, STATIC_SCENE_TOPIC,
    SWARM_STATE_TOPIC, TF_TOPIC,
};
pub use scenario_attachment::{SCENARIO_ATTACHMENT, SCENARIO_MEDIA_TYPE, scenario_attachment};
pub use scene_objects::{SceneObject, SceneShape};
pub use swarm_state::SWARM_STATE;
