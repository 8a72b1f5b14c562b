//! Foxglove's common message types (`foxglove.Vector3`, `Quaternion`, `Pose`, `Color`), their
//! protobuf encoding by Foxglove's field numbers, and the JSON Schema pieces every Foxglove
//! schema of the log is built from.

use serde::Serialize;
use serde_json::{Value, json};

use super::protobuf::{ProtoMessage, ProtoWriter};
use super::schema::{integer, number};

#[derive(Serialize, Clone, Copy)]
pub(super) struct Vector3 {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
}

#[derive(Serialize, Clone, Copy)]
pub(super) struct Quaternion {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
    pub(super) w: f64,
}

#[derive(Serialize, Clone, Copy)]
pub(super) struct Pose {
    pub(super) position: Vector3,
    pub(super) orientation: Quaternion,
}

#[derive(Serialize, Clone, Copy)]
pub(super) struct Color {
    pub(super) r: f64,
    pub(super) g: f64,
    pub(super) b: f64,
    pub(super) a: f64,
}

pub(super) const IDENTITY: Quaternion = Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 };

pub(super) fn vector(v: [f64; 3]) -> Vector3 {
    Vector3 { x: v[0], y: v[1], z: v[2] }
}

impl ProtoMessage for Vector3 {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.double(1, self.x);
        w.double(2, self.y);
        w.double(3, self.z);
    }
}

impl ProtoMessage for Quaternion {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.double(1, self.x);
        w.double(2, self.y);
        w.double(3, self.z);
        w.double(4, self.w);
    }
}

impl ProtoMessage for Pose {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.position);
        w.message(2, &self.orientation);
    }
}

impl ProtoMessage for Color {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.double(1, self.r);
        w.double(2, self.g);
        w.double(3, self.b);
        w.double(4, self.a);
    }
}

/// A Foxglove object schema: all `properties` required, other keys allowed (as Foxglove's).
pub(super) fn object(title: &str, description: &str, properties: Vec<(&str, Value)>) -> Value {
    let required: Vec<&str> = properties.iter().map(|(name, _)| *name).collect();
    let properties: serde_json::Map<String, Value> =
        properties.into_iter().map(|(name, s)| (name.to_string(), s)).collect();
    json!({
        "title": title,
        "description": description,
        "type": "object",
        "properties": properties,
        "required": required,
    })
}

pub(super) fn time(description: &str) -> Value {
    let mut t = object("time", description, vec![("sec", integer("seconds")), ("nsec", nanoseconds())]);
    t["required"] = json!([]);
    t
}

pub(super) fn duration(description: &str) -> Value {
    let mut d = object(
        "duration",
        description,
        vec![("sec", json!({ "type": "integer", "description": "seconds" })), ("nsec", nanoseconds())],
    );
    d["required"] = json!([]);
    d
}

pub(super) fn nanoseconds() -> Value {
    json!({ "type": "integer", "minimum": 0, "maximum": 999_999_999, "description": "nanoseconds" })
}

pub(super) fn vector3(title: &str, description: &str) -> Value {
    object(
        title,
        description,
        vec![("x", number("x coordinate")), ("y", number("y coordinate")), ("z", number("z coordinate"))],
    )
}

pub(super) fn quaternion(description: &str) -> Value {
    object(
        "foxglove.Quaternion",
        description,
        vec![("x", number("x value")), ("y", number("y value")), ("z", number("z value")), ("w", number("w value"))],
    )
}

pub(super) fn pose(description: &str) -> Value {
    let orientation = quaternion("Quaternion denoting orientation in 3D space");
    object(
        "foxglove.Pose",
        description,
        vec![
            ("position", vector3("foxglove.Vector3", "Point denoting position in 3D space")),
            ("orientation", orientation),
        ],
    )
}

pub(super) fn color(description: &str) -> Value {
    object(
        "foxglove.Color",
        description,
        vec![
            ("r", number("Red value between 0 and 1")),
            ("g", number("Green value between 0 and 1")),
            ("b", number("Blue value between 0 and 1")),
            ("a", number("Alpha value between 0 and 1")),
        ],
    )
}
