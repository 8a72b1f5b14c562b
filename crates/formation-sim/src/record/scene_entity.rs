//! Foxglove's `foxglove.SceneUpdate`, `SceneEntity` and the primitives this recorder draws,
//! with their protobuf encoding by Foxglove's field numbers (`proto/foxglove/SceneUpdate.proto`).
//! A `Point3` has the fields of a `Vector3`, so one type serves both.

use serde::Serialize;

use super::foxglove_types::{Color, Pose, Vector3};
use super::frame_transforms::WORLD_FRAME;
use super::protobuf::{ProtoMessage, ProtoWriter};
use super::time::Stamp;

/// `foxglove.SceneUpdate`: entities to add or replace.
#[derive(Serialize)]
pub(crate) struct SceneUpdate {
    /// never used: every entity is replaced by id
    pub(super) deletions: [(); 0],
    pub(super) entities: Vec<SceneEntity>,
}

/// `foxglove.SceneEntity`, with the kinds this recorder never writes (metadata, models) left empty.
#[derive(Serialize)]
pub(super) struct SceneEntity {
    pub(super) timestamp: Stamp,
    pub(super) frame_id: &'static str,
    pub(super) id: String,
    pub(super) lifetime: Stamp,
    pub(super) frame_locked: bool,
    pub(super) metadata: [(); 0],
    pub(super) arrows: Vec<ArrowPrimitive>,
    pub(super) cubes: Vec<SizedPrimitive>,
    pub(super) spheres: Vec<SizedPrimitive>,
    pub(super) cylinders: Vec<CylinderPrimitive>,
    pub(super) lines: Vec<LinePrimitive>,
    pub(super) triangles: Vec<TriangleListPrimitive>,
    pub(super) texts: Vec<TextPrimitive>,
    pub(super) models: [(); 0],
}

impl SceneEntity {
    /// An entity `id` in the world frame with no primitive; `lifetime` zero keeps it until
    /// an entity of the same id replaces it.
    pub(super) fn new(id: String, stamp: Stamp) -> Self {
        Self {
            timestamp: stamp,
            frame_id: WORLD_FRAME,
            id,
            lifetime: Stamp::ZERO,
            frame_locked: false,
            metadata: [],
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: [],
        }
    }
}

/// `foxglove.SpherePrimitive` and `foxglove.CubePrimitive` (the same fields).
#[derive(Serialize)]
pub(super) struct SizedPrimitive {
    pub(super) pose: Pose,
    pub(super) size: Vector3,
    pub(super) color: Color,
}

/// `foxglove.CylinderPrimitive`: axis along the pose's z.
#[derive(Serialize)]
pub(super) struct CylinderPrimitive {
    pub(super) pose: Pose,
    pub(super) size: Vector3,
    pub(super) bottom_scale: f64,
    pub(super) top_scale: f64,
    pub(super) color: Color,
}

/// `foxglove.LinePrimitive`, in world coordinates (identity pose).
#[derive(Serialize)]
pub(super) struct LinePrimitive {
    /// 0 strip, 1 loop, 2 list (pairs of points)
    #[serde(rename = "type")]
    pub(super) kind: u8,
    pub(super) pose: Pose,
    pub(super) thickness: f64,
    pub(super) scale_invariant: bool,
    pub(super) points: Vec<Vector3>,
    pub(super) color: Color,
    /// per point, or empty for `color`
    pub(super) colors: Vec<Color>,
    pub(super) indices: [(); 0],
}

/// `foxglove.TriangleListPrimitive`: triangles as triples of points, in world coordinates.
#[derive(Serialize)]
pub(super) struct TriangleListPrimitive {
    pub(super) pose: Pose,
    pub(super) points: Vec<Vector3>,
    pub(super) color: Color,
    pub(super) colors: [(); 0],
    pub(super) indices: [(); 0],
}

#[derive(Serialize)]
pub(super) struct ArrowPrimitive {
    pub(super) pose: Pose,
    pub(super) shaft_length: f64,
    pub(super) shaft_diameter: f64,
    pub(super) head_length: f64,
    pub(super) head_diameter: f64,
    pub(super) color: Color,
}

#[derive(Serialize)]
pub(super) struct TextPrimitive {
    pub(super) pose: Pose,
    pub(super) billboard: bool,
    pub(super) font_size: f64,
    pub(super) scale_invariant: bool,
    pub(super) color: Color,
    pub(super) text: String,
}

impl ProtoMessage for SceneUpdate {
    /// `foxglove.SceneUpdate`: `entities` = 2 (no deletions).
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        for entity in &self.entities {
            w.message(2, entity);
        }
    }
}

impl ProtoMessage for SceneEntity {
    /// `foxglove.SceneEntity`: the fields this recorder fills, by Foxglove's numbers.
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.timestamp);
        w.string(2, self.frame_id);
        w.string(3, &self.id);
        w.message(4, &self.lifetime);
        w.boolean(5, self.frame_locked);
        for arrow in &self.arrows {
            w.message(7, arrow);
        }
        for cube in &self.cubes {
            w.message(8, cube);
        }
        for sphere in &self.spheres {
            w.message(9, sphere);
        }
        for cylinder in &self.cylinders {
            w.message(10, cylinder);
        }
        for line in &self.lines {
            w.message(11, line);
        }
        for triangles in &self.triangles {
            w.message(12, triangles);
        }
        for text in &self.texts {
            w.message(13, text);
        }
    }
}

impl ProtoMessage for SizedPrimitive {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.pose);
        w.message(2, &self.size);
        w.message(3, &self.color);
    }
}

impl ProtoMessage for ArrowPrimitive {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.pose);
        w.double(2, self.shaft_length);
        w.double(3, self.shaft_diameter);
        w.double(4, self.head_length);
        w.double(5, self.head_diameter);
        w.message(6, &self.color);
    }
}

impl ProtoMessage for TextPrimitive {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.pose);
        w.boolean(2, self.billboard);
        w.double(3, self.font_size);
        w.boolean(4, self.scale_invariant);
        w.message(5, &self.color);
        w.string(6, &self.text);
    }
}

impl ProtoMessage for CylinderPrimitive {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.pose);
        w.message(2, &self.size);
        w.double(3, self.bottom_scale);
        w.double(4, self.top_scale);
        w.message(5, &self.color);
    }
}

impl ProtoMessage for LinePrimitive {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.uint(1, u64::from(self.kind));
        w.message(2, &self.pose);
        w.double(3, self.thickness);
        w.boolean(4, self.scale_invariant);
        for point in &self.points {
            w.message(5, point);
        }
        w.message(6, &self.color);
        for color in &self.colors {
            w.message(7, color);
        }
    }
}

impl ProtoMessage for TriangleListPrimitive {
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.pose);
        for point in &self.points {
            w.message(2, point);
        }
        w.message(3, &self.color);
    }
}
