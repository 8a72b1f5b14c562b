//! P1, section 2.3: the distributed formation error
//! `eps_i = xi_id + sum_j a_ij xi_ij - xi_i` with the desired state taken from the drone's
//! own leader estimate: `xi_i^des = xi_i^L + xi_id`.
//!
//! Readings (docs/papers.md (P1), R1 and R2): P1's run has `xi_ij = 0`, so the neighbour sum
//! vanishes; the error is kept with the sign `e = xi_i - xi_i^des = -eps_i`, for which
//! `u = -K_p e - ...` is negative feedback; and the dynamic part is the inertial velocity
//! error `v_i - v_L` (a smooth one-to-one map of the `(V, chi, gamma)` errors), also given
//! as `(V, chi, gamma)` differences for logging.

use crate::math::Vec3;
use crate::model::wrap_angle;
use crate::observer::LeaderState;
use crate::real::Real;
use crate::state::OwnState;

/// `e_i = xi_i - (xi_i^L + xi_id)`, split as P1 partitions `xi = [q; p]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FormationError<T: Real> {
    /// `q`-part: `p_i - p_L - delta_i` [m]
    pub position: Vec3<T>,
    /// inertial velocity error `v_i - v_L` [m/s]
    pub velocity: Vec3<T>,
    /// `p`-part as printed: `[V - V_L, chi - chi_L, gamma - gamma_L]` [m/s, rad, rad]
    pub kinematic: Vec3<T>,
}

/// The formation error of a drone in state `own` with leader estimate `leader` and offset
/// `offset` (`xi_id`'s position part; its dynamic part is zero in P1).
pub fn formation_error<T: Real>(own: &OwnState<T>, leader: &LeaderState<T>, offset: &Vec3<T>) -> FormationError<T> {
    let speed = own.velocity.norm();
    FormationError {
        position: own.position - leader.position - offset,
        velocity: own.velocity - leader.velocity(),
        kinematic: Vec3::new(
            speed - leader.speed,
            wrap_angle(own.attitude.z - leader.heading),
            own.attitude.y - leader.path_angle,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drone_at_its_slot_with_the_leader_velocity_has_no_error() {
        let leader =
            LeaderState { position: Vec3::new(800.0, 800.0, 800.0), speed: 27.0, heading: 0.5, path_angle: 0.0 };
        let offset = Vec3::new(50.0, 50.0, 0.0);
        let mut own = OwnState::new(leader.position + offset, leader.velocity());
        own.attitude = Vec3::new(0.0, 0.0, 0.5);
        let e = formation_error(&own, &leader, &offset);
        assert!(e.position.norm() < 1e-12 && e.velocity.norm() < 1e-12 && e.kinematic.norm() < 1e-12);
        own.position.x += 3.0;
        assert_eq!(formation_error(&own, &leader, &offset).position, Vec3::new(3.0, 0.0, 0.0));
    }
}
