//! What the image does with a frame: the P0 controllers of up to [`MAX_DRONES`] drones,
//! configured and ticked by the host, one reply per frame. The same code serves on the
//! board and, in-process, on the host (the host's `f32` reference).

use formation_core::control::CollisionFreeFormation;
use formation_core::{Controller, Message, Observation, Received, SensedNeighbour, Vec3};

use crate::messages::{Kind, MAX_DRONES, MAX_NEIGHBOURS, decode_configure, decode_tick, encode_command, frame};

/// Configured: accepted.
const ACCEPTED: u8 = 0;
/// Configured: a parameter was refused by the controller's constructor.
const PARAMETER_REFUSED: u8 = 1;

/// The drones' controllers and the buffers a tick's neighbours are decoded into.
pub struct Server {
    drones: [Option<CollisionFreeFormation<f32>>; MAX_DRONES],
    received: [Received<f32>; MAX_NEIGHBOURS],
    sensed: [SensedNeighbour<f32>; MAX_NEIGHBOURS],
}

impl Default for Server {
    fn default() -> Self {
        Self::new()
    }
}

impl Server {
    /// No drone configured.
    pub fn new() -> Self {
        let none = Received { weight: 0.0, message: Message::new(0, 0.0, Vec3::zeros(), Vec3::zeros()) };
        let unseen = SensedNeighbour { id: 0, relative_position: Vec3::zeros(), relative_velocity: Vec3::zeros() };
        Self { drones: [None; MAX_DRONES], received: [none; MAX_NEIGHBOURS], sensed: [unseen; MAX_NEIGHBOURS] }
    }

    /// The reply to one frame, written into `out`; its length (0 if `out` is too short).
    pub fn handle(&mut self, kind: u8, payload: &[u8], out: &mut [u8]) -> usize {
        let reply = match Kind::of(kind) {
            Some(Kind::Configure) => self.configure(payload, out),
            Some(Kind::Tick) => self.tick(payload, out),
            _ => None,
        };
        reply.or_else(|| short(Kind::Refused, &[kind], out)).unwrap_or(0)
    }

    fn configure(&mut self, payload: &[u8], out: &mut [u8]) -> Option<usize> {
        let c = decode_configure(payload)?;
        let slot = self.drones.get_mut(usize::from(c.drone))?;
        let status = match CollisionFreeFormation::new(c.params) {
            Ok(mut ctrl) => {
                if let Some(start) = &c.warm_start {
                    ctrl.warm_start(start);
                }
                *slot = Some(ctrl);
                ACCEPTED
            }
            Err(_) => PARAMETER_REFUSED,
        };
        short(Kind::Configured, &[c.drone, status], out)
    }

    /// P0 eq. (the law of section 3.3) on the decoded observation; the command frame.
    fn tick(&mut self, payload: &[u8], out: &mut [u8]) -> Option<usize> {
        let t = decode_tick(payload, &mut self.received, &mut self.sensed)?;
        let ctrl = self.drones.get_mut(usize::from(t.drone))?.as_mut()?;
        let obs = Observation {
            time: t.time,
            own: t.own,
            received: self.received.get(..t.received)?,
            sensed: self.sensed.get(..t.sensed)?,
            obstacles: &[],
            target: None,
            leader: None,
        };
        let command = ctrl.tick(&obs, t.dt);
        let d_hat = ctrl.disturbance_estimate().unwrap_or_else(Vec3::zeros);
        encode_command(t.drone, &command, &d_hat, out)
    }
}

/// A frame of `kind` carrying `bytes`.
fn short(kind: Kind, bytes: &[u8], out: &mut [u8]) -> Option<usize> {
    frame(kind, out, |w| w.bytes(bytes))
}
