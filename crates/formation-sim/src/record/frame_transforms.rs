//! `/tf`: Foxglove's `foxglove.FrameTransforms`, one transform `world` -> `agent/<i>` per
//! agent and frame: the body's position and orientation (the plant's attitude, see
//! [`AgentFrame::orientation`](super::AgentFrame::orientation)). Foxglove's 3D panel draws
//! the frames as axes and can follow one drone. An agent whose position or orientation is
//! not finite has no transform in that frame (Foxglove keeps its last one).

use serde::Serialize;
use serde_json::Value;

use super::foxglove_types::{Quaternion, Vector3, object, quaternion, time, vector, vector3};
use super::protobuf::{ProtoMessage, ProtoWriter};
use super::schema::{array, string};
use super::{Frame, time::Stamp};

/// Schema name of the `/tf` channel.
pub const FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";

/// The frame every transform starts from, and that `/scene` entities are drawn in.
pub const WORLD_FRAME: &str = "world";

/// `foxglove.FrameTransforms`.
#[derive(Serialize)]
pub(crate) struct FrameTransforms {
    transforms: Vec<FrameTransform>,
}

/// `foxglove.FrameTransform`.
#[derive(Serialize)]
struct FrameTransform {
    timestamp: Stamp,
    parent_frame_id: &'static str,
    child_frame_id: String,
    translation: Vector3,
    rotation: Quaternion,
}

/// The name of agent `i`'s body frame.
pub fn agent_frame_id(i: usize) -> String {
    format!("agent/{i}")
}

/// The transforms of `frame` (see the module docs).
pub(crate) fn frame_transforms(frame: &Frame, stamp: Stamp) -> FrameTransforms {
    let transforms = frame
        .agents
        .iter()
        .enumerate()
        .filter(|(_, a)| a.position.iter().chain(&a.orientation).all(|x| x.is_finite()))
        .map(|(i, a)| {
            let [x, y, z, w] = a.orientation;
            FrameTransform {
                timestamp: stamp,
                parent_frame_id: WORLD_FRAME,
                child_frame_id: agent_frame_id(i),
                translation: vector(a.position),
                rotation: Quaternion { x, y, z, w },
            }
        })
        .collect();
    FrameTransforms { transforms }
}

impl ProtoMessage for FrameTransforms {
    /// `foxglove.FrameTransforms`: `transforms` = 1.
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        for t in &self.transforms {
            w.message(1, t);
        }
    }
}

impl ProtoMessage for FrameTransform {
    /// `foxglove.FrameTransform`, by Foxglove's field numbers.
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.message(1, &self.timestamp);
        w.string(2, self.parent_frame_id);
        w.string(3, &self.child_frame_id);
        w.message(4, &self.translation);
        w.message(5, &self.rotation);
    }
}

/// The JSON Schema of `foxglove.FrameTransforms`, field for field as Foxglove defines it.
pub(crate) fn frame_transforms_schema() -> Value {
    let transform = object(
        "foxglove.FrameTransform",
        "A transform between two reference frames in 3D space",
        vec![
            ("timestamp", time("Timestamp of transform")),
            ("parent_frame_id", string("Name of the parent frame")),
            ("child_frame_id", string("Name of the child frame")),
            ("translation", vector3("foxglove.Vector3", "Translation component of the transform")),
            ("rotation", quaternion("Rotation component of the transform")),
        ],
    );
    object(
        FRAME_TRANSFORMS,
        "An array of FrameTransform messages",
        vec![("transforms", array(transform, "Array of transforms"))],
    )
}

#[cfg(test)]
mod tests {
    use super::super::schema::check::{foxglove_parsable, validate};
    use super::super::{AgentFrame, MetricsFrame};
    use super::*;

    fn agent(position: [f64; 3], orientation: [f64; 4]) -> AgentFrame {
        AgentFrame {
            position,
            velocity: [0.0; 3],
            attitude: [0.0; 3],
            orientation,
            command: [0.0; 3],
            effort: 0.0,
            terms: vec![],
            disturbance: [0.0; 3],
            disturbance_estimate: None,
            saturated: false,
            non_finite_input: false,
            barrier_breached: false,
        }
    }

    #[test]
    fn one_transform_per_finite_agent_matching_the_schema() {
        let metrics = MetricsFrame {
            min_distance: 1.0,
            min_pair: [0, 1],
            sync_error: 0.0,
            formation_error: None,
            disturbance_error: vec![],
            link_count: 0,
        };
        let half = core::f64::consts::FRAC_1_SQRT_2;
        let agents = vec![
            agent([1.0, 2.0, 3.0], [0.0, 0.0, half, half]),
            agent([f64::NAN, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]),
            agent([4.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]),
        ];
        let frame = Frame { time: 2.0, agents, metrics };
        let message = serde_json::to_value(frame_transforms(&frame, Stamp::from_nanos(2_000_000_000))).expect("json");
        let schema = frame_transforms_schema();
        assert_eq!(foxglove_parsable(&schema), Ok(()));
        assert_eq!(validate(&message, &schema, ""), Ok(()));
        let transforms = message["transforms"].as_array().expect("an array");
        let children: Vec<&str> = transforms.iter().map(|t| t["child_frame_id"].as_str().unwrap_or("")).collect();
        assert_eq!(children, ["agent/0", "agent/2"]);
        assert_eq!(transforms[0]["parent_frame_id"], WORLD_FRAME);
        assert_eq!(transforms[0]["translation"]["y"], 2.0);
        assert_eq!(transforms[0]["rotation"]["z"], half);
    }
}
