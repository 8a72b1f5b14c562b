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

impl ShapeConfig {
    /// The shape enlarged by `factor` about its local origin.
    pub fn scaled(&self, factor: f64) -> Self {
        let f = factor;
        match self {
            Self::Ball { radius } => Self::Ball { radius: radius * f },
            Self::Cuboid { half_extents } => Self::Cuboid { half_extents: half_extents.map(|h| h * f) },
            Self::Cylinder { half_height, radius } => {
                Self::Cylinder { half_height: half_height * f, radius: radius * f }
            }
            Self::Capsule { half_height, radius } => Self::Capsule { half_height: half_height * f, radius: radius * f },
            Self::ConvexMesh { points } => {
                Self::ConvexMesh { points: points.iter().map(|p| p.map(|x| x * f)).collect() }
            }
        }
    }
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

impl ObstacleConfig {
    /// The obstacle enlarged by `factor` about its centre (same pose).
    pub fn scaled(&self, factor: f64) -> Self {
        Self { shape: self.shape.scaled(factor), ..self.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_enlarges_every_dimension_and_keeps_the_pose() {
        let o = ObstacleConfig {
            center: [1.0, 2.0, 3.0],
            rotation: [0.0, 0.0, 0.3],
            shape: ShapeConfig::Cylinder { half_height: 300.0, radius: 15.0 },
        };
        let s = o.scaled(2.0);
        assert_eq!(s.center, o.center);
        assert_eq!(s.rotation, o.rotation);
        assert_eq!(s.shape, ShapeConfig::Cylinder { half_height: 600.0, radius: 30.0 });
        assert_eq!(ShapeConfig::Ball { radius: 30.0 }.scaled(2.0), ShapeConfig::Ball { radius: 60.0 });
    }
}
