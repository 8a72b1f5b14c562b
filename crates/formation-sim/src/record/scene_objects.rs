//! What the world adds to `/scene` beyond the agents: obstacles in their real shapes, P3's
//! target, P2's load and its cables. The world extensions describe them as [`SceneObject`]s;
//! this module turns them into `foxglove.SceneEntity`s in the frame `world`.

use super::foxglove_types::{Color, IDENTITY, Pose, Quaternion, Vector3, vector};
use super::scene_entity::{
    CylinderPrimitive, LinePrimitive, SceneEntity, SceneUpdate, SizedPrimitive, TriangleListPrimitive,
};
use super::time::Stamp;

/// `foxglove.LinePrimitive` type: individual segments between pairs of points.
const LINE_LIST: u8 = 2;

/// Thickness of a drawn segment, in screen pixels.
const SEGMENT_PIXELS: f64 = 3.0;

/// The shape of a [`SceneObject`].
#[derive(Clone, Debug, PartialEq)]
pub enum SceneShape {
    /// a ball
    Ball {
        /// radius [m]
        radius: f64,
    },
    /// a box along the object's axes
    Cuboid {
        /// half the size along each axis [m]
        half_extents: [f64; 3],
    },
    /// a cylinder along the object's z axis
    Cylinder {
        /// radius [m]
        radius: f64,
        /// half the height [m]
        half_height: f64,
    },
    /// a triangle mesh: three points a triangle, in world coordinates (the pose is not applied)
    Triangles(Vec<[f64; 3]>),
    /// segments between pairs of points in world coordinates, each point with its colour `[r, g, b, a]`
    Segments {
        /// two points a segment
        points: Vec<[f64; 3]>,
        /// one colour a point
        colors: Vec<[f64; 4]>,
    },
}

/// One object the log draws: the entity `id` with one shape at a pose, in one colour.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneObject {
    /// the entity's id (`obstacle/<k>`, `target`, `load`, `cables`); a later object of the
    /// same id replaces it
    pub id: String,
    /// what is drawn
    pub shape: SceneShape,
    /// the centre [m]
    pub position: [f64; 3],
    /// unit quaternion `[x, y, z, w]` from the object's axes to the world's
    pub orientation: [f64; 4],
    /// `[r, g, b, a]` in [0, 1] (segments carry their own)
    pub color: [f64; 4],
}

fn color([r, g, b, a]: [f64; 4]) -> Color {
    Color { r, g, b, a }
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|x| x.is_finite())
}

/// The entity of one object; an object with a non-finite number has none of its primitives.
fn entity(object: &SceneObject, stamp: Stamp) -> SceneEntity {
    let mut e = SceneEntity::new(object.id.clone(), stamp);
    let [x, y, z, w] = object.orientation;
    let pose = Pose { position: vector(object.position), orientation: Quaternion { x, y, z, w } };
    if !finite(&object.position) || !finite(&object.orientation) {
        return e;
    }
    let c = color(object.color);
    let size = |v: [f64; 3]| Vector3 { x: v[0], y: v[1], z: v[2] };
    match &object.shape {
        SceneShape::Ball { radius } => {
            e.spheres.push(SizedPrimitive { pose, size: size([2.0 * radius; 3]), color: c });
        }
        SceneShape::Cuboid { half_extents: h } => {
            e.cubes.push(SizedPrimitive { pose, size: size([2.0 * h[0], 2.0 * h[1], 2.0 * h[2]]), color: c });
        }
        SceneShape::Cylinder { radius, half_height } => e.cylinders.push(CylinderPrimitive {
            pose,
            size: size([2.0 * radius, 2.0 * radius, 2.0 * half_height]),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: c,
        }),
        SceneShape::Triangles(points) if points.iter().all(|p| finite(p)) => {
            let world = Pose { position: vector([0.0; 3]), orientation: IDENTITY };
            let points = points.iter().map(|p| vector(*p)).collect();
            e.triangles.push(TriangleListPrimitive { pose: world, points, color: c, colors: [], indices: [] });
        }
        SceneShape::Segments { points, colors } if points.iter().all(|p| finite(p)) => {
            e.lines.push(LinePrimitive {
                kind: LINE_LIST,
                pose: Pose { position: vector([0.0; 3]), orientation: IDENTITY },
                thickness: SEGMENT_PIXELS,
                scale_invariant: true,
                points: points.iter().map(|p| vector(*p)).collect(),
                color: c,
                colors: colors.iter().map(|k| color(*k)).collect(),
                indices: [],
            });
        }
        SceneShape::Triangles(_) | SceneShape::Segments { .. } => {}
    }
    e
}

/// The `foxglove.SceneUpdate` that adds or replaces `objects`.
pub(crate) fn objects_update(objects: &[SceneObject], stamp: Stamp) -> SceneUpdate {
    SceneUpdate { deletions: [], entities: objects.iter().map(|o| entity(o, stamp)).collect() }
}

#[cfg(test)]
mod tests {
    use super::super::foxglove::scene_update_schema;
    use super::super::schema::check::validate;
    use super::*;

    fn object(id: &str, shape: SceneShape) -> SceneObject {
        SceneObject {
            id: id.into(),
            shape,
            position: [1.0, 2.0, 3.0],
            orientation: [0.0, 0.0, 0.0, 1.0],
            color: [0.5; 4],
        }
    }

    #[test]
    fn every_shape_is_one_primitive_of_its_kind_and_matches_the_schema() {
        let objects = [
            object("ball", SceneShape::Ball { radius: 2.0 }),
            object("box", SceneShape::Cuboid { half_extents: [1.0, 2.0, 3.0] }),
            object("cylinder", SceneShape::Cylinder { radius: 1.0, half_height: 4.0 }),
            object("mesh", SceneShape::Triangles(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])),
            object(
                "cables",
                SceneShape::Segments { points: vec![[0.0; 3], [0.0, 0.0, -1.0]], colors: vec![[1.0; 4], [0.0; 4]] },
            ),
        ];
        let message = serde_json::to_value(objects_update(&objects, Stamp::ZERO)).expect("json");
        assert_eq!(validate(&message, &scene_update_schema(), ""), Ok(()));
        let e = &message["entities"];
        assert_eq!(e[0]["spheres"][0]["size"]["x"], 4.0);
        assert_eq!(e[1]["cubes"][0]["size"]["z"], 6.0);
        assert_eq!(e[2]["cylinders"][0]["size"]["z"], 8.0);
        assert_eq!(e[3]["triangles"][0]["points"].as_array().map(Vec::len), Some(3));
        assert_eq!(e[4]["lines"][0]["type"], 2);
        assert_eq!(e[4]["lines"][0]["colors"].as_array().map(Vec::len), Some(2));
    }

    #[test]
    fn a_non_finite_object_is_an_empty_entity() {
        let mut o = object("target", SceneShape::Ball { radius: 1.0 });
        o.position[0] = f64::NAN;
        let message = serde_json::to_value(objects_update(&[o], Stamp::ZERO)).expect("json");
        assert_eq!(message["entities"][0]["id"], "target");
        assert_eq!(message["entities"][0]["spheres"], serde_json::json!([]));
        assert!(!message.to_string().contains("null"));
    }
}
