//! Everything one drone knows at one control instant, and nothing more.

use crate::math::Vec3;
use crate::message::Received;
use crate::real::Real;
use crate::state::OwnState;

/// A neighbour seen by the drone's own sensors (current, not delayed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensedNeighbour<T: Real> {
    /// index of the neighbour
    pub id: u16,
    /// `p_i - p_j` [m]
    pub relative_position: Vec3<T>,
    /// `v_i - v_j` [m/s]
    pub relative_velocity: Vec3<T>,
}

/// One obstacle within sensing range, as a range sensor reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleReading<T: Real> {
    /// distance from the drone's centre to the obstacle's surface [m]
    pub distance: T,
    /// unit vector from the closest obstacle point towards the drone [-]
    pub normal: Vec3<T>,
}

/// The tracked target's position as measured on board (P3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetReading<T: Real> {
    /// target position [m]
    pub position: Vec3<T>,
}

/// The virtual leader's state as a drone with a direct link to it receives it (P1's pinned
/// drones, `i in L`); the others get `None` and must estimate it from their neighbours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeaderReading<T: Real> {
    /// leader position [m]
    pub position: Vec3<T>,
    /// leader speed `V_L` [m/s]
    pub speed: T,
    /// leader heading `chi_L` [rad]
    pub heading: T,
    /// leader flight-path angle `gamma_L` [rad]
    pub path_angle: T,
}

/// The inputs of one `tick`: the drone's state, the messages that reached it,
/// its own sensor readings.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a, T: Real> {
    /// time of the observation [s]
    pub time: T,
    /// own navigation state
    pub own: OwnState<T>,
    /// messages received from in-neighbours, each the latest value available for its link
    pub received: &'a [Received<T>],
    /// neighbours within sensing range
    pub sensed: &'a [SensedNeighbour<T>],
    /// obstacles within sensing range
    pub obstacles: &'a [ObstacleReading<T>],
    /// target measurement, where the mission has one
    pub target: Option<TargetReading<T>>,
    /// the virtual leader's state, for the drones pinned to it (P1)
    pub leader: Option<LeaderReading<T>>,
}

impl<'a, T: Real> Observation<'a, T> {
    /// An observation of `own` at `time` with nothing received or sensed.
    pub fn alone(time: T, own: OwnState<T>) -> Self {
        Self { time, own, received: &[], sensed: &[], obstacles: &[], target: None, leader: None }
    }
}
