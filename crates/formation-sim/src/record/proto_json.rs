//! The recorder's own protobuf messages (`proto/formation.proto`) decoded into the JSON value
//! the JSON encoding writes for the same frame, so that every reader keeps one code path for
//! both encodings: non-finite numbers become `null`, a `/metrics` scalar that is not finite
//! and a missing `load_reference` are left out, `terms` becomes `{name: rows}`.

use serde_json::{Map, Value};

use super::meta::META;
use super::metrics::METRICS;
use super::payload::PAYLOAD;
use super::protobuf::{Wire, fields, read_vec3};
use super::swarm_state::SWARM_STATE;

/// How a field is decoded.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Double,
    /// a `double` left out of the value when it is not finite
    FiniteDouble,
    Uint,
    Text,
    /// a `Vec3` message, left out when absent
    Vec3,
    Doubles,
    Bools,
    Uints,
    Texts,
    Vec3s,
    /// `formation.CommandTerm` messages, gathered into `{name: rows}`
    Terms,
}

use Kind::*;

/// `formation.Meta`, field by field (number, name, kind).
const META_FIELDS: &[(u32, &str, Kind)] = &[
    (1, "scenario", Text),
    (2, "source", Text),
    (3, "seed", Uint),
    (4, "run_id", Text),
    (5, "agent_count", Uint),
    (6, "safety_distance", Double),
    (7, "controller", Text),
    (8, "command_limit", Double),
    (9, "plant", Text),
    (10, "term_names", Texts),
];

/// `formation.SwarmState`; `has_disturbance_estimate` (10) nulls the rows of `disturbance_estimates`.
const STATE_FIELDS: &[(u32, &str, Kind)] = &[
    (1, "time", Double),
    (2, "positions", Vec3s),
    (3, "velocities", Vec3s),
    (4, "attitudes", Vec3s),
    (5, "commands", Vec3s),
    (6, "efforts", Doubles),
    (7, "terms", Terms),
    (8, "disturbances", Vec3s),
    (9, "disturbance_estimates", Vec3s),
    (10, "has_disturbance_estimate", Bools),
    (11, "saturated", Bools),
    (12, "non_finite_input", Bools),
    (13, "barrier_breached", Bools),
];

/// `formation.Metrics`.
const METRICS_FIELDS: &[(u32, &str, Kind)] = &[
    (1, "time", Double),
    (2, "min_distance", FiniteDouble),
    (3, "min_pair", Uints),
    (4, "sync_error", FiniteDouble),
    (5, "formation_error", FiniteDouble),
    (6, "disturbance_error", Doubles),
    (7, "link_count", Uint),
];

/// `formation.Payload`.
const PAYLOAD_FIELDS: &[(u32, &str, Kind)] = &[
    (1, "time", Double),
    (2, "slack", Bools),
    (3, "slack_count", Uint),
    (4, "load_position", Vec3),
    (5, "load_velocity", Vec3),
    (6, "load_reference", Vec3),
    (7, "tensions", Doubles),
    (8, "cable_lengths", Doubles),
    (9, "cable_forces", Vec3s),
    (10, "wind", Vec3),
    (11, "fault_forces", Vec3s),
    (12, "downwash", Vec3),
];

/// The JSON value of a protobuf message of schema `schema` (`formation.Meta`, `.SwarmState`,
/// `.Metrics` or `.Payload`), or why it cannot be decoded.
pub fn protobuf_to_json(schema: &str, data: &[u8]) -> Result<Value, String> {
    let table = match schema {
        META => META_FIELDS,
        SWARM_STATE => STATE_FIELDS,
        METRICS => METRICS_FIELDS,
        PAYLOAD => PAYLOAD_FIELDS,
        other => return Err(format!("no protobuf decoder for the schema `{other}`")),
    };
    let mut value = decode(table, data)?;
    if schema == SWARM_STATE {
        null_missing_estimates(&mut value);
    }
    Ok(value)
}

/// The JSON value of a recorded message of either encoding (`json` or `protobuf`).
pub fn message_json(message: &mcap::Message<'_>) -> Result<Value, String> {
    match message.channel.message_encoding.as_str() {
        "protobuf" => protobuf_to_json(schema_name(message), &message.data),
        _ => serde_json::from_slice(&message.data).map_err(|e| format!("not JSON: {e}")),
    }
}

/// The name of the message's schema (empty without one).
pub(crate) fn schema_name<'a>(message: &'a mcap::Message<'_>) -> &'a str {
    message.channel.schema.as_ref().map_or("", |s| s.name.as_str())
}

/// Values gathered for one field while reading a message.
#[derive(Default)]
struct Slot {
    doubles: Vec<f64>,
    uints: Vec<u64>,
    texts: Vec<String>,
    rows: Vec<[f64; 3]>,
    terms: Vec<(String, Vec<[f64; 3]>)>,
    seen: bool,
}

fn decode(table: &[(u32, &str, Kind)], data: &[u8]) -> Result<Value, String> {
    let mut slots: Vec<Slot> = table.iter().map(|_| Slot::default()).collect();
    for field in fields(data) {
        let (number, wire) = field?;
        let Some(k) = table.iter().position(|(n, _, _)| *n == number) else { continue };
        let (_, name, kind) = table[k];
        gather(&mut slots[k], kind, wire).map_err(|e| format!("field `{name}`: {e}"))?;
    }
    let mut object = Map::new();
    for ((_, name, kind), slot) in table.iter().zip(slots) {
        if let Some(v) = finish(*kind, slot) {
            object.insert((*name).to_string(), v);
        }
    }
    Ok(Value::Object(object))
}

fn gather(slot: &mut Slot, kind: Kind, wire: Wire<'_>) -> Result<(), String> {
    slot.seen = true;
    match kind {
        Double | FiniteDouble => slot.doubles = vec![wire.double()],
        Uint => slot.uints = vec![wire.uint()],
        Text | Texts => slot.texts.push(text(wire.bytes())?),
        Vec3 | Vec3s => slot.rows.push(read_vec3(wire.bytes())?),
        Doubles => wire.push_doubles(&mut slot.doubles)?,
        Bools | Uints => wire.push_uints(&mut slot.uints)?,
        Terms => slot.terms.push(term(wire.bytes())?),
    }
    Ok(())
}

fn text(bytes: &[u8]) -> Result<String, String> {
    String::from_utf8(bytes.to_vec()).map_err(|e| format!("not UTF-8: {e}"))
}

/// One `formation.CommandTerm`: its name and rows.
fn term(data: &[u8]) -> Result<(String, Vec<[f64; 3]>), String> {
    let (mut name, mut rows) = (String::new(), Vec::new());
    for field in fields(data) {
        match field? {
            (1, wire) => name = text(wire.bytes())?,
            (2, wire) => rows.push(read_vec3(wire.bytes())?),
            _ => {}
        }
    }
    Ok((name, rows))
}

fn row(r: &[f64; 3]) -> Value {
    Value::Array(r.iter().map(|&x| Value::from(x)).collect())
}

fn rows(rows: &[[f64; 3]]) -> Value {
    Value::Array(rows.iter().map(row).collect())
}

/// The field's value; `None` leaves it out (an absent `Vec3`, a non-finite `FiniteDouble`).
fn finish(kind: Kind, slot: Slot) -> Option<Value> {
    let first_double = slot.doubles.first().copied().unwrap_or(0.0);
    Some(match kind {
        Double => Value::from(first_double),
        FiniteDouble => return first_double.is_finite().then(|| Value::from(first_double)),
        Uint => Value::from(slot.uints.first().copied().unwrap_or(0)),
        Text => Value::from(slot.texts.into_iter().next().unwrap_or_default()),
        Vec3 => return slot.seen.then(|| row(slot.rows.first().unwrap_or(&[0.0; 3]))),
        Doubles => Value::Array(slot.doubles.into_iter().map(Value::from).collect()),
        Bools => Value::Array(slot.uints.into_iter().map(|b| Value::Bool(b != 0)).collect()),
        Uints => Value::Array(slot.uints.into_iter().map(Value::from).collect()),
        Texts => Value::Array(slot.texts.into_iter().map(Value::from).collect()),
        Vec3s => rows(&slot.rows),
        Terms => Value::Object(slot.terms.iter().map(|(name, r)| (name.clone(), rows(r))).collect()),
    })
}

/// `disturbance_estimates[i]` becomes `null` where `has_disturbance_estimate[i]` is false, and
/// the flags go (the JSON encoding has no such field).
fn null_missing_estimates(value: &mut Value) {
    let Some(object) = value.as_object_mut() else { return };
    let flags = object.remove("has_disturbance_estimate");
    let flags = flags.as_ref().and_then(Value::as_array);
    if let (Some(flags), Some(Value::Array(estimates))) = (flags, object.get_mut("disturbance_estimates")) {
        for (estimate, has) in estimates.iter_mut().zip(flags) {
            if has == &Value::Bool(false) {
                *estimate = Value::Null;
            }
        }
    }
}
