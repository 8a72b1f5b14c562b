//! What drones tell each other.

use crate::math::Vec3;
use crate::real::Real;

/// Number of controller-specific scalars a message carries beside position and velocity
/// (P1's 6-state leader estimate, P4's synchronisation error, P2's desired trajectory).
pub const SHARED_LEN: usize = 9;

/// One broadcast of drone `sender`, stamped with the time it describes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Message<T: Real> {
    /// index of the sending drone
    pub sender: u16,
    /// time the message describes (its send time) [s]
    pub stamp: T,
    /// sender's position [m]
    pub position: Vec3<T>,
    /// sender's velocity [m/s]
    pub velocity: Vec3<T>,
    /// controller-specific broadcast state; meaning fixed by the controller that fills it
    pub shared: [T; SHARED_LEN],
}

impl<T: Real> Message<T> {
    /// A message of `sender` at `stamp` with no controller-specific content.
    pub fn new(sender: u16, stamp: T, position: Vec3<T>, velocity: Vec3<T>) -> Self {
        Self { sender, stamp, position, velocity, shared: [T::zero(); SHARED_LEN] }
    }
}

/// A message as it reached the receiver through the link `sender -> receiver`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Received<T: Real> {
    /// weight `c_ij` of the link, from the receiver's own configuration [N s/m or -]
    pub weight: T,
    /// the content, as the sender broadcast it at `message.stamp`
    pub message: Message<T>,
}
