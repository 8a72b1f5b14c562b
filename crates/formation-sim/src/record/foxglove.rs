//! `/scene`: Foxglove's `foxglove.SceneUpdate`, its JSON Schema and the scene of one frame.
//!
//! Each agent is the entity `agent/<i>` in the frame `world`, replaced every frame (same id,
//! lifetime zero): a translucent sphere of diameter `safety_distance` (two touch exactly at
//! the safety distance; red when the agent's barrier is breached or it is in the closest pair
//! below the safety distance, blue otherwise; none when the safety distance is 0), then an
//! opaque body sphere of [`BODY_DIAMETER`], a
//! velocity arrow as long as the distance flown in one second, and its index as a label.
//! An agent whose position is not finite keeps its entity but with no primitives, so it
//! disappears instead of carrying `null` coordinates.

use nalgebra::{UnitQuaternion, Vector3 as NVector3};
use serde_json::{Value, json};

use super::foxglove_types::{
    Color, IDENTITY, Pose, Quaternion, Vector3, color, duration, object, pose, time, vector, vector3,
};
use super::frame_transforms::agent_frame_id;
use super::scene_entity::{ArrowPrimitive, SceneEntity, SceneUpdate, SizedPrimitive, TextPrimitive};
use super::schema::{array, boolean, number, string};
use super::{Frame, time::Stamp};

/// Schema name of the `/scene` channel.
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";

/// Diameter of the opaque sphere drawn at each agent's position [m].
pub const BODY_DIAMETER: f64 = 2.0;

/// The arrow is as long as the distance the agent flies in this time [s].
const ARROW_TIME: f64 = 1.0;

const SAFE: Color = Color { r: 0.2, g: 0.5, b: 1.0, a: 0.25 };
const BREACHED: Color = Color { r: 1.0, g: 0.15, b: 0.1, a: 0.4 };
const BODY: Color = Color { r: 0.1, g: 0.2, b: 0.6, a: 1.0 };
const ARROW: Color = Color { r: 1.0, g: 0.8, b: 0.1, a: 1.0 };
const LABEL: Color = Color { r: 1.0, g: 1.0, b: 1.0, a: 1.0 };

fn ball(diameter: f64) -> Vector3 {
    Vector3 { x: diameter, y: diameter, z: diameter }
}

/// The scene of `frame`: one entity per agent (see the module docs).
pub(crate) fn scene_update(frame: &Frame, safety_distance: f64, stamp: Stamp) -> SceneUpdate {
    let metrics = &frame.metrics;
    let pair_too_close = metrics.min_distance < safety_distance;
    let entities = frame
        .agents
        .iter()
        .enumerate()
        .map(|(i, agent)| {
            let mut entity = SceneEntity::new(agent_frame_id(i), stamp);
            if !agent.position.iter().all(|x| x.is_finite()) {
                return entity;
            }
            let breached = agent.barrier_breached || (pair_too_close && metrics.min_pair.contains(&i));
            let position = vector(agent.position);
            let at = Pose { position, orientation: IDENTITY };
            if safety_distance > 0.0 {
                entity.spheres.push(SizedPrimitive {
                    pose: at,
                    size: ball(safety_distance),
                    color: if breached { BREACHED } else { SAFE },
                });
            }
            entity.spheres.push(SizedPrimitive { pose: at, size: ball(BODY_DIAMETER), color: BODY });
            if let Some(arrow) = velocity_arrow(position, agent.velocity) {
                entity.arrows.push(arrow);
            }
            let above = Vector3 { z: position.z + BODY_DIAMETER, ..position };
            entity.texts.push(TextPrimitive {
                pose: Pose { position: above, orientation: IDENTITY },
                billboard: true,
                font_size: 14.0,
                scale_invariant: true,
                color: LABEL,
                text: i.to_string(),
            });
            entity
        })
        .collect();
    SceneUpdate { deletions: [], entities }
}

/// An arrow from `tail` along `velocity`, or `None` when the velocity is zero or not finite.
fn velocity_arrow(tail: Vector3, velocity: [f64; 3]) -> Option<ArrowPrimitive> {
    let v = NVector3::from(velocity);
    let speed = v.norm();
    if !speed.is_finite() || speed <= f64::EPSILON {
        return None;
    }
    // Foxglove's arrow points along +x of its pose.
    let rotation = UnitQuaternion::rotation_between(&NVector3::x(), &v).unwrap_or_else(|| {
        // antiparallel to +x: half a turn about z
        UnitQuaternion::from_axis_angle(&NVector3::z_axis(), core::f64::consts::PI)
    });
    let q = rotation.quaternion();
    let length = speed * ARROW_TIME;
    Some(ArrowPrimitive {
        pose: Pose { position: tail, orientation: Quaternion { x: q.i, y: q.j, z: q.k, w: q.w } },
        shaft_length: 0.8 * length,
        shaft_diameter: 0.2 * BODY_DIAMETER,
        head_length: 0.2 * length,
        head_diameter: 0.5 * BODY_DIAMETER,
        color: ARROW,
    })
}

/// The JSON Schema of `foxglove.SceneUpdate`, field for field as Foxglove defines it.
pub(crate) fn scene_update_schema() -> Value {
    let entity = object(
        "foxglove.SceneEntity",
        "A visual element in a 3D scene",
        vec![
            ("timestamp", time("Timestamp of the entity")),
            ("frame_id", string("Frame of reference")),
            ("id", string("Identifier for the entity, replacing any prior entity with the same id")),
            ("lifetime", duration("Time after which the entity is removed; zero keeps it")),
            ("frame_locked", boolean("Whether the entity follows `frame_id` as it moves")),
            ("metadata", array(key_value(), "Additional user-provided metadata")),
            ("arrows", array(arrow_primitive(), "Arrow primitives")),
            ("cubes", array(sized_primitive("foxglove.CubePrimitive"), "Cube primitives")),
            ("spheres", array(sized_primitive("foxglove.SpherePrimitive"), "Sphere primitives")),
            ("cylinders", array(cylinder_primitive(), "Cylinder primitives")),
            ("lines", array(line_primitive(), "Line primitives")),
            ("triangles", array(triangle_list_primitive(), "Triangle list primitives")),
            ("texts", array(text_primitive(), "Text primitives")),
            ("models", array(model_primitive(), "Model primitives")),
        ],
    );
    let deletion = object(
        "foxglove.SceneEntityDeletion",
        "Command to remove previously published entities",
        vec![
            ("timestamp", time("Only matching entities earlier than this timestamp are deleted")),
            (
                "type",
                json!({
                    "title": "foxglove.SceneEntityDeletionType",
                    "description": "Type of deletion action to perform",
                    "oneOf": [
                        { "title": "MATCHING_ID", "const": 0, "description": "Delete the entity with `id`" },
                        { "title": "ALL", "const": 1, "description": "Delete all entities on the topic" },
                    ],
                }),
            ),
            ("id", string("Identifier which must match if `type` is `MATCHING_ID`")),
        ],
    );
    object(
        SCENE_UPDATE,
        "An update to the entities displayed in a 3D scene",
        vec![
            ("deletions", array(deletion, "Scene entities to delete")),
            ("entities", array(entity, "Scene entities to add or replace")),
        ],
    )
}

fn points(description: &str) -> Value {
    array(vector3("foxglove.Point3", "A point in 3D space"), description)
}

fn indices() -> Value {
    array(json!({ "type": "integer", "minimum": 0 }), "Indices into `points` and `colors`")
}

fn key_value() -> Value {
    object(
        "foxglove.KeyValuePair",
        "A key with its associated value",
        vec![("key", string("Key")), ("value", string("Value"))],
    )
}

fn sized_primitive(title: &str) -> Value {
    object(
        title,
        "A primitive with a pose, a size along each axis and a color",
        vec![
            ("pose", pose("Position of the center and orientation")),
            ("size", vector3("foxglove.Vector3", "Size along each axis")),
            ("color", color("Color")),
        ],
    )
}

fn arrow_primitive() -> Value {
    object(
        "foxglove.ArrowPrimitive",
        "A primitive representing an arrow",
        vec![
            ("pose", pose("Position of the tail; identity orientation points along +x")),
            ("shaft_length", number("Length of the arrow shaft")),
            ("shaft_diameter", number("Diameter of the arrow shaft")),
            ("head_length", number("Length of the arrow head")),
            ("head_diameter", number("Diameter of the arrow head")),
            ("color", color("Color of the arrow")),
        ],
    )
}

fn cylinder_primitive() -> Value {
    object(
        "foxglove.CylinderPrimitive",
        "A primitive representing a cylinder, elliptic cylinder, or truncated cone",
        vec![
            ("pose", pose("Position of the center and orientation")),
            ("size", vector3("foxglove.Vector3", "Size of the bounding box")),
            ("bottom_scale", number("0-1, ratio of the bottom face diameter to the bounding box")),
            ("top_scale", number("0-1, ratio of the top face diameter to the bounding box")),
            ("color", color("Color of the cylinder")),
        ],
    )
}

fn line_primitive() -> Value {
    let line_type = json!({
        "title": "foxglove.LineType",
        "description": "Drawing primitive to use for lines",
        "oneOf": [
            { "title": "LINE_STRIP", "const": 0, "description": "Connected line segments" },
            { "title": "LINE_LOOP", "const": 1, "description": "Closed polygon" },
            { "title": "LINE_LIST", "const": 2, "description": "Individual line segments" },
        ],
    });
    object(
        "foxglove.LinePrimitive",
        "A primitive representing a series of points connected by lines",
        vec![
            ("type", line_type),
            ("pose", pose("Origin of lines relative to reference frame")),
            ("thickness", number("Line thickness")),
            ("scale_invariant", boolean("Whether `thickness` is in screen pixels")),
            ("points", points("Points along the line")),
            ("color", color("Solid color, ignored if `colors` is non-empty")),
            ("colors", array(color("A color in RGBA format"), "Per-point colors")),
            ("indices", indices()),
        ],
    )
}

fn triangle_list_primitive() -> Value {
    object(
        "foxglove.TriangleListPrimitive",
        "A primitive representing a set of triangles",
        vec![
            ("pose", pose("Origin of triangles relative to reference frame")),
            ("points", points("Vertices, taken as triples")),
            ("color", color("Solid color, ignored if `colors` is non-empty")),
            ("colors", array(color("A color in RGBA format"), "Per-vertex colors")),
            ("indices", indices()),
        ],
    )
}

fn text_primitive() -> Value {
    object(
        "foxglove.TextPrimitive",
        "A primitive representing a text label",
        vec![
            ("pose", pose("Position of the center of the text box and orientation")),
            ("billboard", boolean("Whether the text always faces the camera")),
            ("font_size", number("Font size (height of one line of text)")),
            ("scale_invariant", boolean("Whether `font_size` is in screen pixels")),
            ("color", color("Color of the text")),
            ("text", string("Text")),
        ],
    )
}

fn model_primitive() -> Value {
    object(
        "foxglove.ModelPrimitive",
        "A primitive representing a 3D model file",
        vec![
            ("pose", pose("Origin of model relative to reference frame")),
            ("scale", vector3("foxglove.Vector3", "Scale factor along each axis")),
            ("color", color("Color used if `override_color` is true")),
            ("override_color", boolean("Whether to use `color` instead of the model's materials")),
            ("url", string("URL pointing to the model file")),
            ("media_type", string("Media type of the embedded model")),
            ("data", json!({ "type": "string", "contentEncoding": "base64", "description": "Embedded model" })),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::super::schema::check::{foxglove_parsable, validate};
    use super::super::{AgentFrame, MetricsFrame};
    use super::*;

    fn agent(position: [f64; 3], velocity: [f64; 3], breached: bool) -> AgentFrame {
        AgentFrame {
            position,
            velocity,
            attitude: [0.0; 3],
            orientation: [0.0, 0.0, 0.0, 1.0],
            command: [0.0; 3],
            effort: 0.0,
            terms: vec![],
            disturbance: [0.0; 3],
            disturbance_estimate: None,
            saturated: false,
            non_finite_input: false,
            barrier_breached: breached,
        }
    }

    fn frame(agents: Vec<AgentFrame>, min_distance: f64, min_pair: [usize; 2]) -> Frame {
        Frame {
            time: 1.5,
            agents,
            metrics: MetricsFrame {
                min_distance,
                min_pair,
                sync_error: 0.0,
                formation_error: None,
                disturbance_error: vec![],
                link_count: 0,
            },
        }
    }

    fn to_json(update: &SceneUpdate) -> Value {
        serde_json::to_value(update).expect("serialisable")
    }

    #[test]
    fn schema_is_parsable_by_foxglove_and_messages_match_it() {
        let schema = scene_update_schema();
        assert_eq!(foxglove_parsable(&schema), Ok(()));
        let f = frame(
            vec![agent([0.0, 0.0, 10.0], [3.0, 4.0, 0.0], false), agent([5.0, 0.0, 10.0], [0.0; 3], true)],
            5.0,
            [0, 1],
        );
        let message = to_json(&scene_update(&f, 8.0, Stamp::from_nanos(1_500_000_000)));
        assert_eq!(validate(&message, &schema, ""), Ok(()));
        let entity = &message["entities"][0];
        assert_eq!(entity["id"], "agent/0");
        assert_eq!(entity["frame_id"], "world");
        assert_eq!(entity["timestamp"], json!({"sec": 1, "nsec": 500_000_000}));
        assert_eq!(entity["spheres"][0]["size"], json!({"x": 8.0, "y": 8.0, "z": 8.0}));
        assert_eq!(entity["spheres"][1]["size"]["x"], BODY_DIAMETER);
    }

    #[test]
    fn close_pair_and_breached_barrier_turn_the_safety_sphere_red() {
        let safe = frame(vec![agent([0.0; 3], [0.0; 3], false), agent([9.0, 0.0, 0.0], [0.0; 3], false)], 9.0, [0, 1]);
        let red = |f: &Frame, i: usize| {
            to_json(&scene_update(f, 8.0, Stamp::ZERO))["entities"][i]["spheres"][0]["color"]["r"] == 1.0
        };
        assert!(!red(&safe, 0) && !red(&safe, 1));
        let close = frame(vec![agent([0.0; 3], [0.0; 3], false), agent([7.0, 0.0, 0.0], [0.0; 3], false)], 7.0, [0, 1]);
        assert!(red(&close, 0) && red(&close, 1));
        let breached =
            frame(vec![agent([0.0; 3], [0.0; 3], true), agent([9.0, 0.0, 0.0], [0.0; 3], false)], 9.0, [0, 1]);
        assert!(red(&breached, 0) && !red(&breached, 1));
    }

    #[test]
    fn zero_safety_distance_draws_only_the_body() {
        let f = frame(vec![agent([0.0; 3], [0.0; 3], false)], f64::INFINITY, [0, 0]);
        let message = to_json(&scene_update(&f, 0.0, Stamp::ZERO));
        let spheres = message["entities"][0]["spheres"].as_array().cloned().unwrap_or_default();
        assert_eq!(spheres.len(), 1);
        assert_eq!(spheres[0]["size"]["x"], BODY_DIAMETER);
    }

    #[test]
    fn velocity_arrow_points_along_the_velocity() {
        for v in [[3.0, 4.0, 0.0], [-2.0, 0.0, 0.0], [0.0, 0.0, -1.0]] {
            let arrow = velocity_arrow(vector([0.0; 3]), v).expect("a moving agent has an arrow");
            let o = arrow.pose.orientation;
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(o.w, o.x, o.y, o.z));
            let direction = q * NVector3::x();
            let v = NVector3::from(v);
            assert!((direction - v.normalize()).norm() < 1e-12, "{direction} vs {v}");
            assert!((arrow.shaft_length + arrow.head_length - v.norm() * ARROW_TIME).abs() < 1e-12);
        }
        assert!(velocity_arrow(vector([0.0; 3]), [0.0; 3]).is_none());
        assert!(velocity_arrow(vector([0.0; 3]), [f64::NAN, 0.0, 0.0]).is_none());
    }

    #[test]
    fn non_finite_position_hides_the_agent_instead_of_writing_null() {
        let f = frame(vec![agent([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], false)], f64::INFINITY, [0, 0]);
        let message = to_json(&scene_update(&f, 8.0, Stamp::ZERO));
        let entity = &message["entities"][0];
        assert_eq!(entity["id"], "agent/0");
        assert_eq!(entity["spheres"], json!([]));
        assert_eq!(entity["arrows"], json!([]));
        assert!(!message.to_string().contains("null"));
    }
}
