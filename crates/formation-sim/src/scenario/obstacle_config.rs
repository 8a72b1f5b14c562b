//! The `[[obstacles]]` entries (P3 section 3.2.3): convex obstacles as a scenario gives them.

use serde::{Deserialize, Serialize};

/// The shape of one obstacle, in its own frame (cylinder and capsule axes along local z).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeConfig {
    /// a sphere (the paper's case)
    Ball {
        /// radius `r_o` [m]
        radius: f64,
    },
    /// a box
    Cuboid {
        /// half extents along the local axes [m]
        half_extents: [f64; 3],
    },
    /// a cylinder along local z
    Cylinder {
        /// half height [m]
        half_height: f64,
        /// radius [m]
        radius: f64,
    },
    /// a capsule along local z
    Capsule {
        /// half height of the segment [m]
        half_height: f64,
        /// radius [m]
        radius: f64,
    },
    /// the convex hull of points (at least 4, not coplanar)
    ConvexMesh {
        /// vertices in the local frame [m]
        points: Vec<[f64; 3]>,
    },
}

/// One `[[obstacles]]` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleConfig {
    /// centre of the local frame [m]
    pub center: [f64; 3],
    /// rotation of the local frame as an axis-angle vector [rad]
    #[serde(default)]
    pub rotation: [f64; 3],
    /// the shape
    pub shape: ShapeConfig,
}
