//! A drone's controller whose tick is served by the firmware image: the observation rounded
//! to `f32` goes out, the `f32` command comes back and is applied as the simulator's `f64`.

use std::sync::{Arc, Mutex};

use formation_core::control::{CollisionFreeFormation, CollisionFreeFormationParams, FormationCommand};
use formation_core::model::{FixedWingParams, OnboardModel};
use formation_core::observer::EsoParams;
use formation_core::potential::BarrierParams;
use formation_core::saturation::AntiWindupParams;
use formation_core::{Actuation, Message, Observation, OwnState, Received, SHARED_LEN, SensedNeighbour, Vec3};
use formation_wire::{Configure, Kind, MAX_DRONES, MAX_FRAME, decode_command, encode_configure, encode_tick};

use super::link::{FirmwareError, Link, unexpected};
use crate::agent::{AgentController, TickRecord, fill_record};

/// Drone `drone`'s P0 controller on the image.
pub struct FirmwareController {
    link: Arc<Mutex<Link>>,
    drone: u8,
    /// the same controller on the host in `f64`, for what the image does not serve
    /// (`shared`, always zero for P0, and `bound_external` of outside commands)
    host: CollisionFreeFormation<f64>,
    d_hat: Option<Vec3<f64>>,
    received: Vec<Received<f32>>,
    sensed: Vec<SensedNeighbour<f32>>,
    frame: Vec<u8>,
    failed: bool,
}

/// `f64` to the nearest `f32`.
fn narrow(v: &Vec3<f64>) -> Vec3<f32> {
    v.map(|x| x as f32)
}

/// The parameters rounded to `f32`, field by field.
pub fn narrow_params(p: &CollisionFreeFormationParams<f64>) -> CollisionFreeFormationParams<f32> {
    let f = |x: f64| x as f32;
    let model = match p.model {
        OnboardModel::DoubleIntegrator { mass } => OnboardModel::DoubleIntegrator { mass: f(mass) },
        OnboardModel::FixedWing(w) => OnboardModel::FixedWing(FixedWingParams {
            mass: f(w.mass),
            wing_area: f(w.wing_area),
            cd0: f(w.cd0),
            kd: f(w.kd),
            air_density: f(w.air_density),
            gravity: f(w.gravity),
        }),
    };
    CollisionFreeFormationParams {
        model,
        eso: EsoParams { delta: f(p.eso.delta), l: p.eso.l.map(f), gain_form: p.eso.gain_form },
        max_force: f(p.max_force),
        saturation_scope: p.saturation_scope,
        anti_windup: AntiWindupParams {
            gain: f(p.anti_windup.gain),
            initial: p.anti_windup.initial.map(f),
            floor: f(p.anti_windup.floor),
        },
        anti_windup_law: p.anti_windup_law,
        anti_windup_threshold: f(p.anti_windup_threshold),
        formation_gain: f(p.formation_gain),
        barrier: BarrierParams { gain: f(p.barrier.gain), safety_distance: f(p.barrier.safety_distance) },
        disturbance_sign: p.disturbance_sign,
    }
}

/// The command widened to `f64` (exact).
fn widen(c: &FormationCommand<f32>) -> FormationCommand<f64> {
    let w = |v: Vec3<f32>| v.map(f64::from);
    FormationCommand {
        actuation: match c.actuation {
            Actuation::Force(v) => Actuation::Force(w(v)),
            _ => Actuation::WindAxisForce(w(c.applied)),
        },
        applied: w(c.applied),
        feedback_linearisation: w(c.feedback_linearisation),
        trim: w(c.trim),
        consensus: w(c.consensus),
        repulsion: w(c.repulsion),
        anti_windup: w(c.anti_windup),
        disturbance_compensation: w(c.disturbance_compensation),
        deficiency: w(c.deficiency),
        flags: c.flags,
    }
}

impl FirmwareController {
    /// Configures drone `index` on the image with `params` (rounded to `f32`), its ESO
    /// started at `start` (position, velocity) if given.
    pub fn configure(
        link: Arc<Mutex<Link>>,
        index: usize,
        params: &CollisionFreeFormationParams<f64>,
        start: Option<(Vec3<f64>, Vec3<f64>)>,
        host: CollisionFreeFormation<f64>,
    ) -> Result<Self, FirmwareError> {
        let drone = u8::try_from(index).ok().filter(|&d| usize::from(d) < MAX_DRONES).ok_or_else(|| {
            FirmwareError::Unsupported(format!("{} drones (the image serves {MAX_DRONES})", index + 1))
        })?;
        let warm_start = start.map(|(p, v)| OwnState::new(narrow(&p), narrow(&v)));
        let mut frame = vec![0; MAX_FRAME];
        let n = encode_configure(&Configure { drone, params: narrow_params(params), warm_start }, &mut frame)
            .ok_or_else(|| FirmwareError::Link("the configure frame does not fit".into()))?;
        let (kind, payload) = lock(&link).exchange(&frame[..n])?;
        if kind != Kind::Configured as u8 || payload != [drone, 0] {
            return Err(FirmwareError::Link(format!("drone {index} not configured: {}", unexpected(kind, &payload))));
        }
        Ok(Self { link, drone, host, d_hat: None, received: Vec::new(), sensed: Vec::new(), frame, failed: false })
    }

    /// One round trip: the observation rounded to `f32` out, the command and `d_hat` back.
    pub fn round_trip(
        &mut self,
        obs: &Observation<'_, f64>,
        dt: f64,
    ) -> Result<(FormationCommand<f32>, Vec3<f32>), FirmwareError> {
        self.received.clear();
        self.received.extend(obs.received.iter().map(|r| Received {
            weight: r.weight as f32,
            message: Message::new(
                r.message.sender,
                r.message.stamp as f32,
                narrow(&r.message.position),
                narrow(&r.message.velocity),
            ),
        }));
        self.sensed.clear();
        self.sensed.extend(obs.sensed.iter().map(|s| SensedNeighbour {
            id: s.id,
            relative_position: narrow(&s.relative_position),
            relative_velocity: narrow(&s.relative_velocity),
        }));
        let narrow_obs = Observation {
            time: obs.time as f32,
            own: OwnState::new(narrow(&obs.own.position), narrow(&obs.own.velocity)),
            received: &self.received,
            sensed: &self.sensed,
            obstacles: &[],
            target: None,
            leader: None,
        };
        let n = encode_tick(self.drone, dt as f32, &narrow_obs, &mut self.frame)
            .ok_or_else(|| FirmwareError::Unsupported("more neighbours than a tick frame carries".into()))?;
        let (kind, payload) = lock(&self.link).exchange(&self.frame[..n])?;
        match decode_command(&payload) {
            Some((d, c, d_hat)) if kind == Kind::Command as u8 && d == self.drone => Ok((c, d_hat)),
            _ => Err(FirmwareError::Link(unexpected(kind, &payload))),
        }
    }
}

/// The link, even if another drone's thread panicked holding it.
fn lock(link: &Mutex<Link>) -> std::sync::MutexGuard<'_, Link> {
    link.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl AgentController for FirmwareController {
    /// The image's command; if the link fails, a non-finite command (the run stops as
    /// diverged) after the reason on standard error.
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord) {
        match self.round_trip(observation, dt) {
            Ok((command, d_hat)) => {
                self.d_hat = Some(d_hat.map(f64::from));
                fill_record::<CollisionFreeFormation<f64>>(&widen(&command), out);
            }
            Err(e) => {
                if !self.failed {
                    eprintln!("error: drone {}: {e}", self.drone);
                    self.failed = true;
                }
                out.actuation = Some(Actuation::WindAxisForce(Vec3::repeat(f64::NAN)));
            }
        }
    }

    fn shared(&self, own: &OwnState<f64>) -> [f64; SHARED_LEN] {
        AgentController::shared(&self.host, own)
    }

    fn disturbance_estimate(&self) -> Option<Vec3<f64>> {
        self.d_hat.or_else(|| AgentController::disturbance_estimate(&self.host))
    }

    fn bound_external(&mut self, own: &OwnState<f64>, actuation: Actuation<f64>) -> (Actuation<f64>, bool) {
        AgentController::bound_external(&mut self.host, own, actuation)
    }
}
