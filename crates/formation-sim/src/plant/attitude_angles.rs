//! What a plant's `OwnState::attitude` holds, and the orientation of the drone's body frame
//! in the world frame (z up) that the log's `/tf` transforms carry.

use nalgebra::{UnitQuaternion, Vector3};

/// The meaning of the three angles a plant reports as its attitude.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AttitudeAngles {
    /// roll, pitch, yaw of the body: `R = Rz(yaw) Ry(pitch) Rx(roll)` (the quadrotors, P2 and P4 eq. (1))
    #[default]
    Body,
    /// `(0, gamma, chi)`: the path angle (positive climbing) and heading of the velocity, a
    /// point mass's only attitude (P0, P1, P3): the body x axis along the velocity, no bank
    Path,
}

impl AttitudeAngles {
    /// The body frame's orientation in the world frame as a unit quaternion `[x, y, z, w]`;
    /// the identity when an angle is not finite.
    pub fn orientation(self, attitude: [f64; 3]) -> [f64; 4] {
        if !attitude.iter().all(|a| a.is_finite()) {
            return [0.0, 0.0, 0.0, 1.0];
        }
        let [roll, pitch, yaw] = attitude;
        let rotation = match self {
            Self::Body => UnitQuaternion::from_euler_angles(roll, pitch, yaw),
            // a climb turns the nose up: about the body y axis, that is a negative pitch
            Self::Path => UnitQuaternion::from_euler_angles(0.0, -pitch, yaw),
        };
        let q = rotation.quaternion();
        [q.i, q.j, q.k, q.w]
    }

    /// The body x axis in the world frame for `attitude`.
    pub fn nose(self, attitude: [f64; 3]) -> [f64; 3] {
        let [x, y, z, w] = self.orientation(attitude);
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        (q * Vector3::x()).into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn path_angles_point_the_nose_along_the_velocity() {
        for v in [[20.0f64, 0.0, 0.0], [0.0, -15.0, 3.0], [-3.0, 4.0, -2.0]] {
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let attitude = [0.0, (v[2] / speed).asin(), v[1].atan2(v[0])];
            let along = [v[0] / speed, v[1] / speed, v[2] / speed];
            assert!(close(AttitudeAngles::Path.nose(attitude), along), "{v:?}");
        }
    }

    #[test]
    fn body_angles_are_zyx_euler_angles() {
        // yaw a quarter turn: the nose points along +y
        assert!(close(AttitudeAngles::Body.nose([0.3, 0.0, core::f64::consts::FRAC_PI_2]), [0.0, 1.0, 0.0]));
        // a positive pitch (P4's theta) tips the nose down in a z-up world
        let nose = AttitudeAngles::Body.nose([0.0, 0.2, 0.0]);
        assert!(nose[2] < 0.0 && (nose[0] - 0.2f64.cos()).abs() < 1e-12);
        assert_eq!(AttitudeAngles::Body.orientation([f64::NAN, 0.0, 0.0]), [0.0, 0.0, 0.0, 1.0]);
    }
}
