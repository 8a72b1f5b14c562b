//! P3 section 3.2.3: obstacles of any convex shape (ball, cuboid, cylinder, capsule, convex
//! mesh) through parry3d. Parry's types are glam's: they are converted here, at this boundary,
//! and the rest of the simulator and the core only see `ObstacleReading`s (distance from the
//! drone's centre to the surface, unit normal from the obstacle towards the drone).

use crate::ConfigError;
use crate::record::{SceneObject, SceneShape};
pub use crate::scenario::obstacle_config::{ObstacleConfig, ShapeConfig};
use formation_core::{ObstacleReading, Vec3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder};

/// Subdivisions of a capsule's drawn mesh around and along it.
const MESH_SUBDIVISIONS: u32 = 16;
const OBSTACLE_COLOR: [f64; 4] = [0.55, 0.55, 0.6, 0.8];

/// The triangles of `mesh` (vertices and index triples, local coordinates) in world coordinates.
fn triangles((vertices, faces): (Vec<Vector>, Vec<[u32; 3]>), pose: &Pose) -> SceneShape {
    let world = |i: u32| -> [f64; 3] { (*pose * vertices[i as usize]).into() };
    SceneShape::Triangles(faces.iter().flat_map(|f| f.map(world)).collect())
}

#[derive(Clone, Debug)]
enum Shape {
    Ball(Ball),
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    Capsule(Capsule),
    Convex(Box<ConvexPolyhedron>),
}

/// The obstacles of a run, ready for queries.
#[derive(Clone, Debug, Default)]
pub struct Obstacles {
    items: Vec<(Shape, Pose)>,
}

fn glam(v: &Vec3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn nalg(v: Vector) -> Vec3<f64> {
    Vec3::new(v.x, v.y, v.z)
}

fn positive(key: &str, x: f64) -> Result<(), ConfigError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(key, format!("must be finite and positive, got {x}")))
    }
}

impl ShapeConfig {
    fn build(&self) -> Result<Shape, ConfigError> {
        Ok(match self {
            ShapeConfig::Ball { radius } => {
                positive("radius", *radius)?;
                Shape::Ball(Ball::new(*radius))
            }
            ShapeConfig::Cuboid { half_extents } => {
                for (k, h) in half_extents.iter().enumerate() {
                    positive(&format!("half_extents[{k}]"), *h)?;
                }
                Shape::Cuboid(Cuboid::new(Vector::new(half_extents[0], half_extents[1], half_extents[2])))
            }
            ShapeConfig::Cylinder { half_height, radius } => {
                positive("half_height", *half_height)?;
                positive("radius", *radius)?;
                Shape::Cylinder(Cylinder::new(*half_height, *radius))
            }
            ShapeConfig::Capsule { half_height, radius } => {
                positive("half_height", *half_height)?;
                positive("radius", *radius)?;
                Shape::Capsule(Capsule::new_z(*half_height, *radius))
            }
            ShapeConfig::ConvexMesh { points } => {
                if points.len() < 4 || points.iter().flatten().any(|x| !x.is_finite()) {
                    return Err(ConfigError::new("points", "a convex mesh needs at least 4 finite points"));
                }
                let pts: Vec<Vector> = points.iter().map(|p| Vector::new(p[0], p[1], p[2])).collect();
                let volume = hull_volume(&pts);
                let scale = pts.iter().map(|p| (*p - pts[0]).length()).fold(0.0, f64::max);
                if volume.is_nan() || volume <= 1e-9 * scale.powi(3) {
                    return Err(ConfigError::new(
                        "points",
                        "degenerate convex mesh: the points are coplanar (no volume)",
                    ));
                }
                let hull = ConvexPolyhedron::from_convex_hull(&pts).ok_or_else(|| {
                    ConfigError::new("points", "degenerate convex mesh: parry builds no hull from these points")
                })?;
                Shape::Convex(Box::new(hull))
            }
        })
    }
}

/// Six times the largest tetrahedron volume spanned by the points (zero when coplanar).
fn hull_volume(p: &[Vector]) -> f64 {
    let a = p[0];
    let Some(b) = p.iter().copied().max_by(|x, y| (*x - a).length().total_cmp(&(*y - a).length())) else { return 0.0 };
    let ab = b - a;
    let Some(c) = p.iter().copied().max_by(|x, y| ab.cross(*x - a).length().total_cmp(&ab.cross(*y - a).length()))
    else {
        return 0.0;
    };
    let n = ab.cross(c - a);
    p.iter().map(|x| n.dot(*x - a).abs()).fold(0.0, f64::max)
}

impl Obstacles {
    /// Builds and checks the shapes; errors name `[k].shape.<key>`.
    pub fn new(configs: &[ObstacleConfig]) -> Result<Self, ConfigError> {
        let mut items = Vec::with_capacity(configs.len());
        for (k, c) in configs.iter().enumerate() {
            if c.center.iter().chain(&c.rotation).any(|x| !x.is_finite()) {
                return Err(ConfigError::new(format!("[{k}].center"), "centre and rotation must be finite"));
            }
            let shape = c.shape.build().map_err(|e| e.within(&format!("[{k}].shape")))?;
            let mut pose = Pose::new(
                Vector::new(c.center[0], c.center[1], c.center[2]),
                Vector::new(c.rotation[0], c.rotation[1], c.rotation[2]),
            );
            if matches!(shape, Shape::Cylinder(_)) {
                // parry's cylinder axis is local y: turn it onto local z
                pose *= Pose::new(Vector::ZERO, Vector::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0));
            }
            items.push((shape, pose));
        }
        Ok(Self { items })
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True when there is none.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The reading of obstacle `k` from a drone centre at `p`: distance to the surface (zero
    /// inside) and the unit normal from the obstacle towards the drone (outwards when inside).
    pub fn reading(&self, k: usize, p: &Vec3<f64>) -> ObstacleReading<f64> {
        let (shape, pose) = &self.items[k];
        let pt = glam(p);
        let proj = match shape {
            Shape::Ball(s) => s.project_point(pose, pt, false),
            Shape::Cuboid(s) => s.project_point(pose, pt, false),
            Shape::Cylinder(s) => s.project_point(pose, pt, false),
            Shape::Capsule(s) => s.project_point(pose, pt, false),
            Shape::Convex(s) => s.project_point(pose, pt, false),
        };
        let offset = nalg(pt - proj.point);
        let d = offset.norm();
        let normal = if d > 0.0 {
            if proj.is_inside { -offset / d } else { offset / d }
        } else {
            // on the surface: point away from the pose's origin
            let out = p - nalg(pose.translation);
            if out.norm() > 0.0 { out.normalize() } else { Vec3::z() }
        };
        ObstacleReading { distance: if proj.is_inside { 0.0 } else { d }, normal }
    }

    /// Signed clearance of `p` to obstacle `k`: surface distance outside, minus the depth inside [m].
    pub fn signed_distance(&self, k: usize, p: &Vec3<f64>) -> f64 {
        let (shape, pose) = &self.items[k];
        let pt = glam(p);
        match shape {
            Shape::Ball(s) => s.distance_to_point(pose, pt, false),
            Shape::Cuboid(s) => s.distance_to_point(pose, pt, false),
            Shape::Cylinder(s) => s.distance_to_point(pose, pt, false),
            Shape::Capsule(s) => s.distance_to_point(pose, pt, false),
            Shape::Convex(s) => s.distance_to_point(pose, pt, false),
        }
    }

    /// The obstacles as the log draws them: `obstacle/<k>` in its own shape and pose (a
    /// capsule or a convex mesh as its triangles).
    pub fn scene_objects(&self) -> Vec<SceneObject> {
        self.items
            .iter()
            .enumerate()
            .map(|(k, (shape, pose))| {
                let mut pose = *pose;
                let drawn = match shape {
                    Shape::Ball(b) => SceneShape::Ball { radius: b.radius },
                    Shape::Cuboid(c) => SceneShape::Cuboid { half_extents: c.half_extents.into() },
                    Shape::Cylinder(c) => {
                        // back from parry's local y axis to the scenario's (and Foxglove's) z
                        pose *= Pose::new(Vector::ZERO, Vector::new(-std::f64::consts::FRAC_PI_2, 0.0, 0.0));
                        SceneShape::Cylinder { radius: c.radius, half_height: c.half_height }
                    }
                    Shape::Capsule(c) => triangles(c.to_trimesh(MESH_SUBDIVISIONS, MESH_SUBDIVISIONS), &pose),
                    Shape::Convex(c) => triangles(c.to_trimesh(), &pose),
                };
                let q = pose.rotation;
                SceneObject {
                    id: format!("obstacle/{k}"),
                    shape: drawn,
                    position: pose.translation.into(),
                    orientation: [q.x, q.y, q.z, q.w],
                    color: OBSTACLE_COLOR,
                }
            })
            .collect()
    }

    /// The readings a drone at `p` gets: obstacles whose surface is within `range` [m].
    pub fn sense(&self, p: &Vec3<f64>, range: f64, out: &mut Vec<ObstacleReading<f64>>) {
        out.clear();
        for k in 0..self.items.len() {
            let r = self.reading(k, p);
            if r.distance <= range {
                out.push(r);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(shape: ShapeConfig) -> Obstacles {
        Obstacles::new(&[ObstacleConfig { center: [100.0, 0.0, 0.0], rotation: [0.0; 3], shape }]).unwrap()
    }

    #[test]
    fn every_shape_gives_distance_and_outward_normal() {
        let p = Vec3::new(100.0, 0.0, 80.0);
        let shapes = [
            (ShapeConfig::Ball { radius: 30.0 }, 50.0),
            (ShapeConfig::Cuboid { half_extents: [30.0, 30.0, 30.0] }, 50.0),
            (ShapeConfig::Cylinder { half_height: 30.0, radius: 10.0 }, 50.0),
            (ShapeConfig::Capsule { half_height: 20.0, radius: 10.0 }, 50.0),
            (
                ShapeConfig::ConvexMesh {
                    points: vec![[-30.0, -30.0, -30.0], [30.0, -30.0, -30.0], [0.0, 30.0, -30.0], [0.0, 0.0, 30.0]],
                },
                50.0,
            ),
        ];
        for (shape, expected) in shapes {
            let o = one(shape.clone());
            let r = o.reading(0, &p);
            assert!((r.distance - expected).abs() < 1e-9, "{shape:?}: {}", r.distance);
            assert!((r.normal - Vec3::z()).norm() < 1e-9, "{shape:?}: {:?}", r.normal);
            assert!((o.signed_distance(0, &p) - expected).abs() < 1e-9);
        }
    }

    #[test]
    fn inside_reads_zero_distance_and_points_out() {
        let o = one(ShapeConfig::Ball { radius: 30.0 });
        let r = o.reading(0, &Vec3::new(110.0, 0.0, 0.0));
        assert_eq!(r.distance, 0.0);
        assert!((r.normal - Vec3::x()).norm() < 1e-9);
        assert!((o.signed_distance(0, &Vec3::new(110.0, 0.0, 0.0)) + 20.0).abs() < 1e-9);
        let mut out = Vec::new();
        o.sense(&Vec3::new(300.0, 0.0, 0.0), 100.0, &mut out);
        assert!(out.is_empty(), "170 m away is beyond a 100 m range");
        o.sense(&Vec3::new(200.0, 0.0, 0.0), 100.0, &mut out);
        assert_eq!(out.len(), 1);
    }

    #[test]
    fn rotation_turns_the_cylinder_axis() {
        let rotated = Obstacles::new(&[ObstacleConfig {
            center: [0.0; 3],
            rotation: [std::f64::consts::FRAC_PI_2, 0.0, 0.0],
            shape: ShapeConfig::Cylinder { half_height: 50.0, radius: 5.0 },
        }])
        .unwrap();
        // local z (the axis) becomes world -y: a point on world y at 40 m is inside the axis span
        assert!((rotated.reading(0, &Vec3::new(0.0, 40.0, 20.0)).distance - 15.0).abs() < 1e-9);
    }

    #[test]
    fn degenerate_meshes_are_refused_by_key() {
        let flat =
            ShapeConfig::ConvexMesh { points: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]] };
        let e = Obstacles::new(&[ObstacleConfig { center: [0.0; 3], rotation: [0.0; 3], shape: flat }]).unwrap_err();
        assert_eq!(e.path, "[0].shape.points");
        let e = Obstacles::new(&[ObstacleConfig {
            center: [0.0; 3],
            rotation: [0.0; 3],
            shape: ShapeConfig::Ball { radius: -1.0 },
        }])
        .unwrap_err();
        assert_eq!(e.path, "[0].shape.radius");
    }
}
