//! The payloads: configure a drone's P0 controller, tick it, and the image's replies.

use formation_core::control::{
    AntiWindupLaw, CollisionFreeFormationParams, DisturbanceSign, FormationCommand, SaturationScope,
};
use formation_core::model::{FixedWingParams, OnboardModel};
use formation_core::observer::{EsoGainForm, EsoParams};
use formation_core::potential::BarrierParams;
use formation_core::saturation::AntiWindupParams;
use formation_core::{Actuation, Message, Observation, OwnState, Received, SensedNeighbour, TickFlags, Vec3};

use crate::bytes::{Reader, Writer};
use crate::frame::{PAYLOAD_AT, seal};

/// Drones one image serves.
pub const MAX_DRONES: usize = 16;
/// Neighbours of each kind (received, sensed) one tick carries.
pub const MAX_NEIGHBOURS: usize = 32;

/// The kind byte of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Kind {
    /// host → image: build drone `i`'s controller ([`Configure`])
    Configure = 0x01,
    /// host → image: tick drone `i` ([`TickRequest`] and its neighbours)
    Tick = 0x02,
    /// image → host, once at reset: the size example's tick ([`Boot`])
    Boot = 0x80,
    /// image → host: drone `i` configured (payload: drone, 0 or the refusal's code)
    Configured = 0x81,
    /// image → host: drone `i`'s command
    Command = 0x82,
    /// image → host: a fault handler ran ([`Fault`]); the image stops
    Fault = 0x83,
    /// image → host: a frame was refused (payload: its kind)
    Refused = 0x84,
}

impl Kind {
    /// The kind of a kind byte.
    pub fn of(byte: u8) -> Option<Self> {
        [Self::Configure, Self::Tick, Self::Boot, Self::Configured, Self::Command, Self::Fault, Self::Refused]
            .into_iter()
            .find(|k| *k as u8 == byte)
    }
}

/// The reset report: the thrust command [N] of the size example's P0 tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boot {
    /// `applied.x` of the example's tick
    pub self_test: f32,
}

/// What a fault handler saw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fault {
    /// the exception number (IPSR): 2 NMI, 3 HardFault, 4 MemManage, 5 BusFault, 6 UsageFault
    pub exception: u32,
    /// the Configurable Fault Status Register
    pub cfsr: u32,
    /// the HardFault Status Register
    pub hfsr: u32,
}

/// Build drone `drone`'s P0 controller with `params`, warm-started at `warm_start` if given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Configure {
    /// the drone's slot, below [`MAX_DRONES`]
    pub drone: u8,
    /// the controller's parameters
    pub params: CollisionFreeFormationParams<f32>,
    /// the ESO's start (`warm_start`), or none
    pub warm_start: Option<OwnState<f32>>,
}

/// A tick's scalars; its neighbours are decoded into the caller's arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickRequest {
    /// the drone's slot
    pub drone: u8,
    /// control period [s]
    pub dt: f32,
    /// the observation's time [s]
    pub time: f32,
    /// position and velocity (P0 reads no attitude)
    pub own: OwnState<f32>,
    /// received messages decoded
    pub received: usize,
    /// sensed neighbours decoded
    pub sensed: usize,
}

/// A frame of `kind` written by `body` into `out`.
pub(crate) fn frame(kind: Kind, out: &mut [u8], body: impl FnOnce(&mut Writer<'_>)) -> Option<usize> {
    let mut w = Writer::new(out.get_mut(PAYLOAD_AT..)?);
    body(&mut w);
    let n = w.finish()?;
    seal(kind as u8, out, n)
}

/// A [`Configure`] frame.
pub fn encode_configure(c: &Configure, out: &mut [u8]) -> Option<usize> {
    frame(Kind::Configure, out, |w| {
        let p = &c.params;
        w.u8(c.drone);
        let fw = match p.model {
            OnboardModel::DoubleIntegrator { mass } => {
                w.u8(0);
                FixedWingParams { mass, wing_area: 0.0, cd0: 0.0, kd: 0.0, air_density: 0.0, gravity: 0.0 }
            }
            OnboardModel::FixedWing(f) => {
                w.u8(1);
                f
            }
        };
        for v in [fw.mass, fw.wing_area, fw.cd0, fw.kd, fw.air_density, fw.gravity, p.eso.delta] {
            w.f32(v);
        }
        p.eso.l.iter().for_each(|&v| w.f32(v));
        w.u8(u8::from(p.eso.gain_form == EsoGainForm::Bandwidth));
        w.f32(p.max_force);
        w.u8(u8::from(p.saturation_scope == SaturationScope::Total));
        w.f32(p.anti_windup.gain);
        p.anti_windup.initial.iter().for_each(|&v| w.f32(v));
        for v in [p.anti_windup.floor, p.formation_gain, p.barrier.gain, p.barrier.safety_distance] {
            w.f32(v);
        }
        w.u8(u8::from(p.disturbance_sign == DisturbanceSign::AsPrinted));
        w.u8(u8::from(p.anti_windup_law == AntiWindupLaw::Auxiliary));
        w.f32(p.anti_windup_threshold);
        w.u8(u8::from(c.warm_start.is_some()));
        let s = c.warm_start.unwrap_or(OwnState::new(Vec3::zeros(), Vec3::zeros()));
        w.vec3(&s.position);
        w.vec3(&s.velocity);
    })
}

/// A two-valued field: 0 or 1.
fn flag(r: &mut Reader<'_>) -> Option<bool> {
    match r.u8()? {
        0 => Some(false),
        1 => Some(true),
        _ => None,
    }
}

/// The [`Configure`] of a payload, or `None` if malformed.
pub fn decode_configure(payload: &[u8]) -> Option<Configure> {
    let mut r = Reader::new(payload);
    let drone = r.u8()?;
    let fixed_wing = flag(&mut r)?;
    let fw = FixedWingParams {
        mass: r.f32()?,
        wing_area: r.f32()?,
        cd0: r.f32()?,
        kd: r.f32()?,
        air_density: r.f32()?,
        gravity: r.f32()?,
    };
    let model = if fixed_wing { OnboardModel::FixedWing(fw) } else { OnboardModel::DoubleIntegrator { mass: fw.mass } };
    let delta = r.f32()?;
    let l = [r.f32()?, r.f32()?, r.f32()?];
    let gain_form = if flag(&mut r)? { EsoGainForm::Bandwidth } else { EsoGainForm::HighGain };
    let max_force = r.f32()?;
    let saturation_scope = if flag(&mut r)? { SaturationScope::Total } else { SaturationScope::Manoeuvre };
    let aw_gain = r.f32()?;
    let initial = [r.f32()?, r.f32()?, r.f32()?];
    let anti_windup = AntiWindupParams { gain: aw_gain, initial, floor: r.f32()? };
    let formation_gain = r.f32()?;
    let barrier = BarrierParams { gain: r.f32()?, safety_distance: r.f32()? };
    let disturbance_sign = if flag(&mut r)? { DisturbanceSign::AsPrinted } else { DisturbanceSign::Oppose };
    let anti_windup_law = if flag(&mut r)? { AntiWindupLaw::Auxiliary } else { AntiWindupLaw::PrintedDirection };
    let anti_windup_threshold = r.f32()?;
    let warm = flag(&mut r)?;
    let start = OwnState::new(r.vec3()?, r.vec3()?);
    let params = CollisionFreeFormationParams {
        model,
        eso: EsoParams { delta, l, gain_form },
        max_force,
        saturation_scope,
        anti_windup,
        anti_windup_law,
        anti_windup_threshold,
        formation_gain,
        barrier,
        disturbance_sign,
    };
    r.at_end().then_some(Configure { drone, params, warm_start: warm.then_some(start) })
}

/// A tick frame for drone `drone`: `None` if the observation has more than
/// [`MAX_NEIGHBOURS`] of a kind, or obstacles, a target or a leader (P0 reads none).
pub fn encode_tick(drone: u8, dt: f32, obs: &Observation<'_, f32>, out: &mut [u8]) -> Option<usize> {
    if obs.received.len() > MAX_NEIGHBOURS
        || obs.sensed.len() > MAX_NEIGHBOURS
        || !obs.obstacles.is_empty()
        || obs.target.is_some()
        || obs.leader.is_some()
    {
        return None;
    }
    frame(Kind::Tick, out, |w| {
        w.u8(drone);
        w.f32(dt);
        w.f32(obs.time);
        w.vec3(&obs.own.position);
        w.vec3(&obs.own.velocity);
        w.u8(obs.received.len() as u8);
        w.u8(obs.sensed.len() as u8);
        for r in obs.received {
            w.f32(r.weight);
            w.u16(r.message.sender);
            w.f32(r.message.stamp);
            w.vec3(&r.message.position);
            w.vec3(&r.message.velocity);
        }
        for s in obs.sensed {
            w.u16(s.id);
            w.vec3(&s.relative_position);
            w.vec3(&s.relative_velocity);
        }
    })
}

/// The [`TickRequest`] of a payload, its neighbours into `received` and `sensed`.
pub fn decode_tick(
    payload: &[u8],
    received: &mut [Received<f32>; MAX_NEIGHBOURS],
    sensed: &mut [SensedNeighbour<f32>; MAX_NEIGHBOURS],
) -> Option<TickRequest> {
    let mut r = Reader::new(payload);
    let (drone, dt, time) = (r.u8()?, r.f32()?, r.f32()?);
    let own = OwnState::new(r.vec3()?, r.vec3()?);
    let (n_received, n_sensed) = (usize::from(r.u8()?), usize::from(r.u8()?));
    for slot in received.get_mut(..n_received)? {
        let weight = r.f32()?;
        let (sender, stamp) = (r.u16()?, r.f32()?);
        let message = Message::new(sender, stamp, r.vec3()?, r.vec3()?);
        *slot = Received { weight, message };
    }
    for slot in sensed.get_mut(..n_sensed)? {
        *slot = SensedNeighbour { id: r.u16()?, relative_position: r.vec3()?, relative_velocity: r.vec3()? };
    }
    r.at_end().then_some(TickRequest { drone, dt, time, own, received: n_received, sensed: n_sensed })
}

/// The bits of [`TickFlags`] on the wire.
const SATURATED: u8 = 1;
/// See [`SATURATED`].
const NON_FINITE_INPUT: u8 = 2;
/// See [`SATURATED`].
const BARRIER_BREACHED: u8 = 4;

/// A command frame: drone, the whole [`FormationCommand`] and the ESO's `d_hat` [N].
pub fn encode_command(drone: u8, c: &FormationCommand<f32>, d_hat: &Vec3<f32>, out: &mut [u8]) -> Option<usize> {
    frame(Kind::Command, out, |w| {
        w.u8(drone);
        w.u8(u8::from(matches!(c.actuation, Actuation::WindAxisForce(_))));
        for v in [
            &c.applied,
            &c.feedback_linearisation,
            &c.trim,
            &c.consensus,
            &c.repulsion,
            &c.anti_windup,
            &c.disturbance_compensation,
            &c.deficiency,
            d_hat,
        ] {
            w.vec3(v);
        }
        let f = c.flags;
        let mut bits = 0;
        for (set, bit) in
            [(f.saturated, SATURATED), (f.non_finite_input, NON_FINITE_INPUT), (f.barrier_breached, BARRIER_BREACHED)]
        {
            if set {
                bits |= bit;
            }
        }
        w.u8(bits);
    })
}

/// Drone, command and `d_hat` of a command payload.
pub fn decode_command(payload: &[u8]) -> Option<(u8, FormationCommand<f32>, Vec3<f32>)> {
    let mut r = Reader::new(payload);
    let drone = r.u8()?;
    let wind_axes = flag(&mut r)?;
    let applied = r.vec3()?;
    let actuation = if wind_axes { Actuation::WindAxisForce(applied) } else { Actuation::Force(applied) };
    let mut c = FormationCommand {
        actuation,
        applied,
        feedback_linearisation: r.vec3()?,
        trim: r.vec3()?,
        consensus: r.vec3()?,
        repulsion: r.vec3()?,
        anti_windup: r.vec3()?,
        disturbance_compensation: r.vec3()?,
        deficiency: r.vec3()?,
        flags: TickFlags::default(),
    };
    let d_hat = r.vec3()?;
    let bits = r.u8()?;
    c.flags = TickFlags {
        saturated: bits & SATURATED != 0,
        non_finite_input: bits & NON_FINITE_INPUT != 0,
        barrier_breached: bits & BARRIER_BREACHED != 0,
    };
    r.at_end().then_some((drone, c, d_hat))
}
