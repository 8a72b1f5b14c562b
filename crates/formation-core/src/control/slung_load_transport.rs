//! P2: the cooperative slung-load transport controller of one quadrotor: the formation
//! generator (section 2.1) gives `zeta_i^d`; IBSMC on the IPPC-transformed errors (2.2-2.3.4)
//! gives the horizontal forces `u_x, u_y` and, with the auxiliary system (2.3.5), the thrust `U1`;
//! the attitude references (2.3.6) feed the same law on roll, pitch and yaw (`U2, U3, U4`);
//! EDOs (2.3.3) estimate the lumped disturbances of both subsystems.
//! The baselines of P2 Table 4 are the same structure with the parts switched off:
//! PPC+SMC (fixed boundary, no observer, no integral, no auxiliary system) and SMC (no envelope either).
//!
//! Broadcast (`shared`): `[zeta_i^d (3), delta_i (3), 0, 0, 0]`.

use crate::actuation::Actuation;
use crate::controller::{Controller, TermSink};
use crate::error::{ParamError, positive};
use crate::flags::TickFlags;
use crate::formation::{FormationSetpoint, LoadTrajectoryParams, NeighbourSlot, SlungLoadFormation};
use crate::math::{Vec3, clamp, cst};
use crate::message::SHARED_LEN;
use crate::model::attitude_reference;
use crate::observation::Observation;
use crate::observer::{DisturbanceObserver, EdoParams};
use crate::performance::{Envelope, EnvelopeKind, EnvelopeParams};
use crate::real::Real;
use crate::safety::{AccelerationFilter, FilteredTick, Unfiltered};
use crate::saturation::{AuxiliarySystem, BoundaryLayer};
use crate::state::OwnState;

use super::integral_backstepping_smc::{ChannelInput, ChannelOutput, IbsmcChannel, IbsmcGains};

/// Every parameter of one drone's controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlungLoadTransportParams<T: Real> {
    /// drone mass `m_i` [kg]
    pub mass: T,
    /// gravity [m/s^2]
    pub gravity: T,
    /// moments of inertia `[J_x, J_y, J_z]` [kg m^2]
    pub inertia: [T; 3],
    /// arm length `l` [m] (`U2, U3` act through it)
    pub arm_length: T,
    /// the load's mission path
    pub load: LoadTrajectoryParams<T>,
    /// formation offset `delta_i` from the load [m]
    pub offset: Vec3<T>,
    /// leader coupling `c_w` of the generator [1/s]
    pub coupling: T,
    /// envelope function (`None`: plain SMC, no envelope)
    pub envelope: Option<EnvelopeKind>,
    /// Table 2 rows: `x, y`; `z`; `phi, theta`; `psi`
    pub envelopes: [EnvelopeParams<T>; 4],
    /// Table 3: translational, roll/pitch, yaw gains
    pub gains: [IbsmcGains<T>; 3],
    /// switching function of the translational and the rotational laws (`tanh(s/mu)` in P2)
    pub switching: [BoundaryLayer<T>; 2],
    /// integral action `xi_0` on
    pub integral: bool,
    /// EDO gains (translational, rotational); `None`: no observer
    pub observer: Option<[EdoParams<T>; 2]>,
    /// auxiliary-system gain `K_h` (`None`: no auxiliary system)
    pub aux_gain: Option<T>,
    /// the tanh saturation limits the controller knows: `U1` [N], `U2, U3` [N], `U4` [N m]
    pub input_limits: [T; 4],
    /// yaw reference `psi_d` [rad]
    pub yaw: T,
    /// largest roll or pitch reference [rad]
    pub max_tilt: T,
    /// time constant of the filtered differences (`beta'`, attitude-reference rates) [s]
    pub derivative_filter: T,
}

/// One tick with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlungLoadCommand<T: Real> {
    /// the input to apply (`torque = (l U2, l U3, U4)`)
    pub actuation: Actuation<T>,
    /// `[U1, U2, U3, U4]` [N, N, N, N m]
    pub inputs: [T; 4],
    /// horizontal forces `[u_x, u_y]` asked of the tilt [N]
    pub horizontal_force: [T; 2],
    /// `zeta_i^d` [m]
    pub desired_position: Vec3<T>,
    /// position error `zeta_i^d - zeta_i` [m]
    pub position_error: Vec3<T>,
    /// upper edges of the position envelopes [m]
    pub position_upper: Vec3<T>,
    /// lower edges of the position envelopes [m]
    pub position_lower: Vec3<T>,
    /// attitude reference `(phi_d, theta_d, psi_d)` [rad]
    pub attitude_reference: Vec3<T>,
    /// attitude error [rad]
    pub attitude_error: Vec3<T>,
    /// upper edges of the attitude envelopes [rad]
    pub attitude_upper: Vec3<T>,
    /// lower edges of the attitude envelopes [rad]
    pub attitude_lower: Vec3<T>,
    /// translational disturbance estimate `m d_hat_1` [N]
    pub disturbance: Vec3<T>,
    /// rotational disturbance estimate [rad/s^2]
    pub attitude_disturbance: Vec3<T>,
    /// sliding variables of x, y, z
    pub sliding: Vec3<T>,
    /// auxiliary states of `z, phi, theta` (the `psi` one is in `aux_yaw`)
    pub aux: Vec3<T>,
    /// auxiliary state of `psi`
    pub aux_yaw: T,
    /// per channel (x, y, z), (phi, theta, psi): 1 where the error reached its envelope
    pub envelope_breached: [Vec3<T>; 2],
    /// limits hit, inputs refused
    pub flags: TickFlags,
}

/// The controller of one drone.
#[derive(Clone, Copy, Debug)]
pub struct SlungLoadTransport<T: Real> {
    params: SlungLoadTransportParams<T>,
    generator: SlungLoadFormation<T>,
    position: [IbsmcChannel<T>; 3],
    attitude: [IbsmcChannel<T>; 3],
    edo: Option<[DisturbanceObserver<T>; 2]>,
    aux: Option<[AuxiliarySystem<T>; 2]>,
    last: [T; 4],
    reference_prev: Option<(T, Vec3<T>)>,
    reference_rate: Vec3<T>,
    /// `tan(max_tilt) / sqrt 2`: the tilt pyramid's horizontal reach per unit of specific thrust
    pyramid_slope: T,
}

/// The floor of `tilt_cosine`: the z channel's gain stays away from zero however far the drone tilts.
pub const MIN_TILT_COSINE: f64 = 0.2;

/// `cos(theta) cos(phi)` of `attitude` (roll, pitch, yaw), floored at `MIN_TILT_COSINE`: the
/// thrust's share along `e_z` in the z channel's gain `c / m` (section 2.3.4).
pub fn tilt_cosine<T: Real>(attitude: &Vec3<T>) -> T {
    clamp(attitude.y.cos() * attitude.x.cos(), cst(MIN_TILT_COSINE), T::one())
}

/// The floor of `|cos theta|` in the Euler-angle rates (their singularity at `theta = +-90 deg`).
const GIMBAL_COSINE_FLOOR: f64 = 1e-3;

/// The smallest cut of the position loop's acceleration toward its reference [m/s^2] by which
/// a safety filter holds a channel back (`IbsmcChannel::hold`).
pub const HOLD_TOLERANCE: f64 = 1e-3;

/// `x` through `limit tanh(x / limit)`: the saturation the plant applies (P2 Table 1).
pub fn tanh_saturation<T: Real>(x: T, limit: T) -> T {
    limit * (x / limit).tanh()
}

impl<T: Real> SlungLoadTransport<T> {
    /// Checks every parameter.
    pub fn new(params: SlungLoadTransportParams<T>) -> Result<Self, ParamError> {
        let p = &params;
        positive("mass", p.mass)?;
        positive("gravity", p.gravity)?;
        for (name, j) in ["inertia_x", "inertia_y", "inertia_z"].into_iter().zip(p.inertia) {
            positive(name, j)?;
        }
        positive("arm_length", p.arm_length)?;
        positive("max_tilt", p.max_tilt)?;
        for (name, u) in ["limit_u1", "limit_u2", "limit_u3", "limit_u4"].into_iter().zip(p.input_limits) {
            positive(name, u)?;
        }
        p.load.validate()?;
        if !p.yaw.is_finite() {
            return Err(ParamError::NotFinite { name: "yaw" });
        }
        for e in &p.envelopes {
            e.validate()?;
        }
        let env = |k: usize| match p.envelope {
            Some(kind) => Envelope::new(p.envelopes[k], kind).map(Some),
            None => Ok(None),
        };
        let ch = |g: usize, e: usize, sw: usize| {
            IbsmcChannel::new(p.gains[g], env(e)?, p.switching[sw], p.integral, p.derivative_filter)
        };
        let position = [ch(0, 0, 0)?, ch(0, 0, 0)?, ch(0, 1, 0)?];
        let attitude = [ch(1, 2, 1)?, ch(1, 2, 1)?, ch(2, 3, 1)?];
        let edo = match p.observer {
            Some([a, b]) => Some([DisturbanceObserver::new(a)?, DisturbanceObserver::new(b)?]),
            None => None,
        };
        let aux = match p.aux_gain {
            Some(k) => Some([AuxiliarySystem::new(k)?, AuxiliarySystem::new(k)?]),
            None => None,
        };
        let hover = p.mass * p.gravity;
        Ok(Self {
            generator: SlungLoadFormation::new(p.offset, p.coupling)?,
            params,
            position,
            attitude,
            edo,
            aux,
            last: [hover, T::zero(), T::zero(), T::zero()],
            reference_prev: None,
            reference_rate: Vec3::zeros(),
            pyramid_slope: p.max_tilt.tan() / cst::<T>(2.0).sqrt(),
        })
    }

    /// The position loop's acceleration `a` within the controller's own limits, as the filter is
    /// handed it: the specific thrust `a_z + g` into `[0.2 g, c limit_u1 / m]` (the polytope of
    /// `slung_load_polytope`, `c` = `tilt_cosine`), then each horizontal axis into the tilt pyramid
    /// `|a_x|, |a_y| <= (a_z + g) tan(max_tilt) / sqrt 2` at that thrust. Without it the filter's
    /// nearest point to a command beyond the tilt raises the thrust to its cap (the pyramid's faces
    /// lean outwards) and the cables went slack (docs/safety.md, "P2's slung load").
    fn within_limits(&self, a: Vec3<T>, tilt_cosine: T) -> Vec3<T> {
        let p = &self.params;
        let floor = p.gravity * cst(crate::safety::tilt_thrust_polytope::MIN_UPWARD_FRACTION);
        let up = clamp(a.z + p.gravity, floor, tilt_cosine * p.input_limits[0] / p.mass);
        let side = up * self.pyramid_slope;
        Vec3::new(clamp(a.x, -side, side), clamp(a.y, -side, side), up - p.gravity)
    }

    /// Euler-angle rates from body rates (ZYX).
    fn euler_rates(att: &Vec3<T>, w: &Vec3<T>) -> Vec3<T> {
        let (sp, cp) = (att.x.sin(), att.x.cos());
        let ct = att.y.cos();
        let ct = if ct.abs() > cst(GIMBAL_COSINE_FLOOR) { ct } else { cst(GIMBAL_COSINE_FLOOR) };
        let tt = att.y.sin() / ct;
        Vec3::new(w.x + sp * tt * w.y + cp * tt * w.z, cp * w.y - sp * w.z, (sp * w.y + cp * w.z) / ct)
    }

    fn hover(&self, flags: TickFlags) -> SlungLoadCommand<T> {
        let u1 = self.params.mass * self.params.gravity;
        let z = Vec3::zeros();
        SlungLoadCommand {
            actuation: Actuation::ThrustTorque { thrust: u1, torque: z },
            inputs: [u1, T::zero(), T::zero(), T::zero()],
            horizontal_force: [T::zero(); 2],
            desired_position: self.generator.desired().unwrap_or(z),
            position_error: z,
            position_upper: z,
            position_lower: z,
            attitude_reference: z,
            attitude_error: z,
            attitude_upper: z,
            attitude_lower: z,
            disturbance: z,
            attitude_disturbance: z,
            sliding: z,
            aux: z,
            aux_yaw: T::zero(),
            envelope_breached: [z; 2],
            flags,
        }
    }
}

impl<T: Real> Controller<T> for SlungLoadTransport<T> {
    type Output = SlungLoadCommand<T>;

    fn tick(&mut self, obs: &Observation<'_, T>, dt: T) -> SlungLoadCommand<T> {
        self.tick_filtered(obs, dt, &mut Unfiltered)
    }

    fn actuation(output: &SlungLoadCommand<T>) -> Actuation<T> {
        output.actuation
    }

    fn flags(output: &SlungLoadCommand<T>) -> TickFlags {
        output.flags
    }

    fn terms(o: &SlungLoadCommand<T>, sink: &mut TermSink<'_, T>) {
        sink("desired_position", o.desired_position);
        sink("position_error", o.position_error);
        sink("position_upper", o.position_upper);
        sink("position_lower", o.position_lower);
        sink("attitude_reference", o.attitude_reference);
        sink("attitude_error", o.attitude_error);
        sink("attitude_upper", o.attitude_upper);
        sink("attitude_lower", o.attitude_lower);
        sink("disturbance_estimate", o.disturbance);
        sink("attitude_disturbance", o.attitude_disturbance);
        sink("inputs_u1_u2_u3", Vec3::new(o.inputs[0], o.inputs[1], o.inputs[2]));
        sink("input_u4", Vec3::new(o.inputs[3], o.horizontal_force[0], o.horizontal_force[1]));
        sink("sliding_variable", o.sliding);
        sink("aux_state", o.aux);
        sink("position_breached", o.envelope_breached[0]);
        sink("attitude_breached", o.envelope_breached[1]);
    }

    fn shared(&self, _own: &OwnState<T>) -> [T; SHARED_LEN] {
        let mut s = [T::zero(); SHARED_LEN];
        let d = self.generator.desired().unwrap_or(self.params.load.at(T::zero()).position + self.params.offset);
        let o = self.params.offset;
        s[..6].copy_from_slice(&[d.x, d.y, d.z, o.x, o.y, o.z]);
        s
    }

    fn disturbance_estimate(&self) -> Option<Vec3<T>> {
        self.edo.as_ref().map(|[a, _]| a.estimate().disturbance * self.params.mass)
    }
}

/// The plant model of sections 2.3.3-2.3.4 at this tick's state, with last period's inputs.
#[derive(Clone, Copy, Debug)]
struct TickModel<T: Real> {
    /// Euler-angle rates `(phi', theta', psi')` [rad/s]
    rates: Vec3<T>,
    /// `tilt_cosine` of the attitude
    tilt_cosine: T,
    /// the translational model `U1 b_z / m - g e_z` at the saturated `U1` [m/s^2]
    translational: Vec3<T>,
    /// the rotational drift `f` of roll, pitch, yaw [rad/s^2]
    rotational_drift: Vec3<T>,
    /// the rotational input gains `(l / J_x, l / J_y, 1 / J_z)`
    rotational_gain: Vec3<T>,
    /// the rotational model `f + g sat(U)` [rad/s^2]
    rotational: Vec3<T>,
    /// `sat(U_k) - U_k` of last period's inputs (the auxiliary system's drive, section 2.3.5)
    saturation_gap: [T; 4],
}

/// The estimates of this tick: EDOs (section 2.3.3) and auxiliary systems (section 2.3.5).
#[derive(Clone, Copy, Debug)]
struct TickEstimates<T: Real> {
    /// translational disturbance `d_t` [m/s^2]
    translational: Vec3<T>,
    /// rotational disturbance `d_r` [rad/s^2]
    rotational: Vec3<T>,
    /// auxiliary states of `z, phi, theta`
    aux: Vec3<T>,
    /// auxiliary state of `psi`
    aux_yaw: T,
}

/// The model terms of one IBSMC channel `y'' = drift + gain u + disturbance` (section 2.3.4).
#[derive(Clone, Copy, Debug)]
struct ChannelModel<T: Real> {
    drift: T,
    gain: T,
    disturbance: T,
    /// the auxiliary state `h` of the channels with an auxiliary system (`None`: x, y)
    aux: Option<T>,
}

/// What every channel of one tick shares: the time and `K_h`.
#[derive(Clone, Copy, Debug)]
struct ChannelClock<T: Real> {
    time: T,
    aux_gain: T,
}

impl<T: Real> ChannelClock<T> {
    /// The input of one channel tracking `reference` (value, rate) from `output` (value, rate).
    #[inline]
    fn input(self, reference: (T, T), output: (T, T), model: ChannelModel<T>) -> ChannelInput<T> {
        let (aux, aux_gain) = match model.aux {
            Some(h) => (h, self.aux_gain),
            None => (T::zero(), T::zero()),
        };
        ChannelInput {
            time: self.time,
            reference,
            output,
            drift: model.drift,
            gain: model.gain,
            disturbance: model.disturbance,
            aux,
            aux_gain,
        }
    }
}

/// The commands are clamped to this multiple of their tanh limit before the plant's saturation:
/// `tanh 3 = 0.995`, beyond it the plant's input hardly changes while `sat(U) - U` (the auxiliary
/// system's drive) keeps growing.
const COMMAND_LIMIT_MULTIPLE: f64 = 3.0;

/// An input counts as saturated when the tanh saturation moves it by more than this share of it.
const SATURATION_FLAG_SHARE: f64 = 0.05;

/// The magnitude under which an input counts as zero in the saturation flag [N or N m].
const SATURATION_FLAG_FLOOR: f64 = 1e-9;

/// `f(a), f(b), f(c)` of three channels' outputs.
#[inline]
fn per_axis<T: Real>(o: &[ChannelOutput<T>; 3], f: fn(&ChannelOutput<T>) -> T) -> Vec3<T> {
    Vec3::new(f(&o[0]), f(&o[1]), f(&o[2]))
}

/// 1 where the channel's error reached its envelope, 0 else.
#[inline]
fn breach<T: Real>(o: &ChannelOutput<T>) -> T {
    if o.breached { T::one() } else { T::zero() }
}

/// Some input the tanh saturation changes by more than `SATURATION_FLAG_SHARE` of it.
#[inline]
fn any_saturated<T: Real>(inputs: &[T; 4], limits: [T; 4]) -> bool {
    inputs.iter().zip(limits).any(|(u, lim)| {
        (tanh_saturation(*u, lim) - *u).abs()
            > cst::<T>(SATURATION_FLAG_SHARE) * u.abs().max(cst(SATURATION_FLAG_FLOOR))
    })
}

/// The body `z` axis `b_z` in the world frame at roll, pitch, yaw `att` (ZYX).
#[inline]
fn body_z<T: Real>(att: &Vec3<T>) -> Vec3<T> {
    let (ph, th, ps) = (att.x, att.y, att.z);
    Vec3::new(
        ps.cos() * th.sin() * ph.cos() + ps.sin() * ph.sin(),
        ps.sin() * th.sin() * ph.cos() - ps.cos() * ph.sin(),
        th.cos() * ph.cos(),
    )
}

impl<T: Real> SlungLoadTransport<T> {
    /// The translational and rotational models at `own` with last period's inputs as the
    /// controller models them (tanh saturation, P2 Table 1).
    #[inline]
    fn model(&self, own: &OwnState<T>) -> TickModel<T> {
        let p = &self.params;
        let att = own.attitude;
        let rates = Self::euler_rates(&att, &own.angular_rate);
        let (c_tilt, bz) = (tilt_cosine(&att), body_z(&att));
        let sat: [T; 4] = core::array::from_fn(|k| tanh_saturation(self.last[k], p.input_limits[k]));
        let saturation_gap: [T; 4] = core::array::from_fn(|k| sat[k] - self.last[k]);
        // translational model: zeta'' = U1 bz / m - g e_z + d
        let translational = bz * (sat[0] / p.mass) - Vec3::new(T::zero(), T::zero(), p.gravity);
        let (j, l) = (p.inertia, p.arm_length);
        let rotational_drift = Vec3::new(
            (j[1] - j[2]) / j[0] * rates.y * rates.z,
            (j[2] - j[0]) / j[1] * rates.x * rates.z,
            (j[0] - j[1]) / j[2] * rates.x * rates.y,
        );
        let rotational_gain = Vec3::new(l / j[0], l / j[1], T::one() / j[2]);
        let rotational = rotational_drift + rotational_gain.component_mul(&Vec3::new(sat[1], sat[2], sat[3]));
        TickModel {
            rates,
            tilt_cosine: c_tilt,
            translational,
            rotational_drift,
            rotational_gain,
            rotational,
            saturation_gap,
        }
    }

    /// Steps the EDOs (warm-started on the first tick) and the auxiliary systems.
    #[inline]
    fn estimate(&mut self, velocity: Vec3<T>, model: &TickModel<T>, dt: T, flags: &mut TickFlags) -> TickEstimates<T> {
        let (translational, rotational) = match self.edo.as_mut() {
            Some([a, b]) => {
                if self.reference_prev.is_none() {
                    a.warm_start(velocity);
                    b.warm_start(model.rates);
                }
                let ea = a.update(velocity, model.translational, dt);
                let eb = b.update(model.rates, model.rotational, dt);
                flags.non_finite_input |= ea.non_finite_input || eb.non_finite_input;
                (ea.disturbance, eb.disturbance)
            }
            None => (Vec3::zeros(), Vec3::zeros()),
        };
        let g_z = model.tilt_cosine / self.params.mass;
        let (gain_r, gap) = (model.rotational_gain, model.saturation_gap);
        let (aux, aux_yaw) = match self.aux.as_mut() {
            Some([a, b]) => {
                let ha = a.update(Vec3::new(g_z, gain_r.x, gain_r.y), Vec3::new(gap[0], gap[1], gap[2]), dt);
                let hb =
                    b.update(Vec3::new(gain_r.z, T::zero(), T::zero()), Vec3::new(gap[3], T::zero(), T::zero()), dt);
                (ha, hb.x)
            }
            None => (Vec3::zeros(), T::zero()),
        };
        TickEstimates { translational, rotational, aux, aux_yaw }
    }

    /// Steps the x, y, z channels toward `set`.
    #[inline]
    fn step_position(
        &mut self,
        clock: ChannelClock<T>,
        set: &FormationSetpoint<T>,
        own: &OwnState<T>,
        model: &TickModel<T>,
        est: &TickEstimates<T>,
        dt: T,
    ) -> [ChannelOutput<T>; 3] {
        let (m, g) = (self.params.mass, self.params.gravity);
        let (pos, vel, d_t) = (own.position, own.velocity, est.translational);
        let horizontal = |d: T| ChannelModel { drift: T::zero(), gain: T::one() / m, disturbance: d, aux: None };
        let cx = self.position[0]
            .step(&clock.input((set.position.x, set.velocity.x), (pos.x, vel.x), horizontal(d_t.x)), dt);
        let cy = self.position[1]
            .step(&clock.input((set.position.y, set.velocity.y), (pos.y, vel.y), horizontal(d_t.y)), dt);
        let vertical =
            ChannelModel { drift: -g, gain: model.tilt_cosine / m, disturbance: d_t.z, aux: Some(est.aux.x) };
        let cz = self.position[2].step(&clock.input((set.position.z, set.velocity.z), (pos.z, vel.z), vertical), dt);
        [cx, cy, cz]
    }

    /// The channels whose progress the filter held back (its `change` of their acceleration
    /// against their error by more than `HOLD_TOLERANCE`): their envelope clocks and integrals wait.
    #[inline]
    fn hold_cut_channels(&mut self, change: Vec3<T>, position: &[ChannelOutput<T>; 3], dt: T) {
        let cut = [(change.x, position[0].error), (change.y, position[1].error), (change.z, position[2].error)];
        for (channel, (change, error)) in self.position.iter_mut().zip(cut) {
            channel.wait_for_the_error();
            if change * error.signum() < -cst::<T>(HOLD_TOLERANCE) {
                channel.hold(dt);
            }
        }
    }

    /// The filtered rate of the attitude reference `att_ref` at `t` (first-order filter of the
    /// differences, time constant `derivative_filter`).
    #[inline]
    fn reference_rate(&mut self, t: T, att_ref: Vec3<T>, dt: T) -> Vec3<T> {
        if let Some((t_prev, r_prev)) = self.reference_prev {
            let h = t - t_prev;
            if h > T::zero() {
                let raw = (att_ref - r_prev) / h;
                let a = dt / (self.params.derivative_filter + dt);
                self.reference_rate += (raw - self.reference_rate) * a;
            }
        }
        self.reference_prev = Some((t, att_ref));
        self.reference_rate
    }

    /// Steps the roll, pitch, yaw channels toward `att_ref`.
    #[inline]
    fn step_attitude(
        &mut self,
        clock: ChannelClock<T>,
        att_ref: Vec3<T>,
        own: &OwnState<T>,
        model: &TickModel<T>,
        est: &TickEstimates<T>,
        dt: T,
    ) -> [ChannelOutput<T>; 3] {
        let rr = self.reference_rate(clock.time, att_ref, dt);
        let (att, rates) = (own.attitude, model.rates);
        let (drift, gain, d_r) = (model.rotational_drift, model.rotational_gain, est.rotational);
        let c_phi = self.attitude[0].step(
            &clock.input(
                (att_ref.x, rr.x),
                (att.x, rates.x),
                ChannelModel { drift: drift.x, gain: gain.x, disturbance: d_r.x, aux: Some(est.aux.y) },
            ),
            dt,
        );
        let c_theta = self.attitude[1].step(
            &clock.input(
                (att_ref.y, rr.y),
                (att.y, rates.y),
                ChannelModel { drift: drift.y, gain: gain.y, disturbance: d_r.y, aux: Some(est.aux.z) },
            ),
            dt,
        );
        let c_psi = self.attitude[2].step(
            &clock.input(
                (att_ref.z, rr.z),
                (att.z, rates.z),
                ChannelModel { drift: drift.z, gain: gain.z, disturbance: d_r.z, aux: Some(est.aux_yaw) },
            ),
            dt,
        );
        [c_phi, c_theta, c_psi]
    }

    /// `u` clamped to `COMMAND_LIMIT_MULTIPLE` times input `k`'s limit.
    #[inline]
    fn limit_command(&self, u: T, k: usize) -> T {
        let bound = self.params.input_limits[k] * cst(COMMAND_LIMIT_MULTIPLE);
        clamp(u, -bound, bound)
    }
}

/// The safety filter's hook: the position channels' command `(u_x/m, u_y/m, g_z U1 - g)` and the
/// EDO's `d_t` go through `filter` before the attitude reference of section 2.3.6 (docs/safety.md,
/// "P2's slung load").
impl<T: Real> FilteredTick<T> for SlungLoadTransport<T> {
    fn tick_filtered<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        dt: T,
        filter: &mut F,
    ) -> SlungLoadCommand<T> {
        let own = obs.own;
        if !(own.is_finite() && obs.time.is_finite() && dt.is_finite() && dt > T::zero()) {
            return self.hover(TickFlags { non_finite_input: true, ..TickFlags::default() });
        }
        let p = self.params;
        let t = obs.time;
        let mut flags = TickFlags::default();
        // section 2.1: desired position from the load reference and the neighbours
        let load = p.load.at(t);
        let slots = obs.received.iter().map(|r| NeighbourSlot {
            weight: r.weight,
            desired: Vec3::new(r.message.shared[0], r.message.shared[1], r.message.shared[2]),
            offset: Vec3::new(r.message.shared[3], r.message.shared[4], r.message.shared[5]),
        });
        let set = self.generator.step(load.position, load.velocity, slots, dt);
        let (m, g) = (p.mass, p.gravity);
        let model = self.model(&own);
        let est = self.estimate(own.velocity, &model, dt, &mut flags);
        let g_z = model.tilt_cosine / m;
        let clock = ChannelClock { time: t, aux_gain: p.aux_gain.unwrap_or(T::zero()) };
        let position = self.step_position(clock, &set, &own, &model, &est, dt);
        let [cx, cy, cz] = position;
        // the safety filter's hook: the channels ask `a = (u_x/m, u_y/m, g_z U1 - g)` of the
        // thrust, the drone realises `a + d_t` (docs/safety.md, "P2's slung load")
        let asked = self.within_limits(Vec3::new(cx.u / m, cy.u / m, g_z * cz.u - g), model.tilt_cosine);
        let (u_x, u_y, u_z) = match filter.filter_disturbed(obs, asked, est.translational) {
            Some(a) if a.iter().all(|v| v.is_finite()) => {
                self.hold_cut_channels(a - asked, &position, dt);
                (a.x * m, a.y * m, (a.z + g) / g_z)
            }
            Some(_) => {
                flags.non_finite_input = true;
                (cx.u, cy.u, cz.u)
            }
            None => (cx.u, cy.u, cz.u),
        };
        let u1 = clamp(u_z, T::zero(), p.input_limits[0] * cst(COMMAND_LIMIT_MULTIPLE));
        // section 2.3.6: the tilt that realises u_x, u_y
        let reference = attitude_reference(u_x, u_y, tanh_saturation(u1, p.input_limits[0]), p.yaw, p.max_tilt);
        flags.saturated |= reference.clamped;
        let att_ref = Vec3::new(reference.roll, reference.pitch, p.yaw);
        let attitude = self.step_attitude(clock, att_ref, &own, &model, &est, dt);
        let inputs = [
            u1,
            self.limit_command(attitude[0].u, 1),
            self.limit_command(attitude[1].u, 2),
            self.limit_command(attitude[2].u, 3),
        ];
        flags.saturated |= any_saturated(&inputs, p.input_limits);
        self.last = inputs;
        let torque = Vec3::new(p.arm_length * inputs[1], p.arm_length * inputs[2], inputs[3]);
        SlungLoadCommand {
            actuation: Actuation::ThrustTorque { thrust: inputs[0], torque },
            inputs,
            horizontal_force: [u_x, u_y],
            desired_position: set.position,
            position_error: per_axis(&position, |o| o.error),
            position_upper: per_axis(&position, |o| o.upper),
            position_lower: per_axis(&position, |o| o.lower),
            attitude_reference: att_ref,
            attitude_error: per_axis(&attitude, |o| o.error),
            attitude_upper: per_axis(&attitude, |o| o.upper),
            attitude_lower: per_axis(&attitude, |o| o.lower),
            disturbance: est.translational * m,
            attitude_disturbance: est.rotational,
            sliding: per_axis(&position, |o| o.sliding),
            aux: est.aux,
            aux_yaw: est.aux_yaw,
            envelope_breached: [per_axis(&position, breach), per_axis(&attitude, breach)],
            flags,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::performance::prescribed_performance::table2_xy;

    fn params<T: Real>() -> SlungLoadTransportParams<T> {
        let c = cst::<T>;
        let row = |r0: f64, ri: f64, a: f64, g1: f64| EnvelopeParams {
            rho_0: c(r0),
            rho_inf: c(ri),
            alpha: c(a),
            gamma_1: c(g1),
            gamma_2: c(2.0),
            gamma_3: c(2.0),
            delta: c(0.8),
        };
        SlungLoadTransportParams {
            mass: c(1.8),
            gravity: c(9.81),
            inertia: [c(0.03), c(0.03), c(0.04)],
            arm_length: c(0.2),
            load: LoadTrajectoryParams {
                start: [T::zero(), T::zero(), c(2.0)],
                velocity: [c(0.2), T::zero(), T::zero()],
                amplitude: [T::zero(); 3],
                angular_frequency: [T::zero(); 3],
                phase: [T::zero(); 3],
            },
            offset: Vec3::new(c(1.5), T::zero(), c(2.598)),
            coupling: c(1.0),
            envelope: Some(EnvelopeKind::Adaptive),
            envelopes: [table2_xy(), row(1.0, 0.5, 0.5, 5.0), row(1.0, 0.5, 0.8, 10.0), row(0.2, 0.1, 0.8, 10.0)],
            gains: [
                IbsmcGains { k: [c(0.2), c(0.1), c(0.1), c(1.0), c(2.0)] },
                IbsmcGains { k: [c(20.0), c(15.0), c(2.0), c(1.0), c(2.0)] },
                IbsmcGains { k: [c(10.0), c(5.0), c(1.0), c(1.0), c(0.5)] },
            ],
            switching: [BoundaryLayer::Tanh { width: c(0.05) }, BoundaryLayer::Tanh { width: c(0.05) }],
            integral: true,
            observer: Some([
                EdoParams { l: [c(5.0), c(50.0), c(100.0)], phi_gain: T::zero() },
                EdoParams { l: [c(5.0), c(50.0), c(100.0)], phi_gain: T::zero() },
            ]),
            aux_gain: Some(c(5.0)),
            input_limits: [c(1e6), c(1e6), c(1e6), c(1e6)],
            yaw: T::zero(),
            max_tilt: c(0.6),
            derivative_filter: c(0.02),
        }
    }

    #[test]
    fn a_drone_at_its_slot_hovers_with_its_weight_and_a_level_attitude() {
        let mut c = SlungLoadTransport::<f64>::new(params()).expect("valid");
        let own = OwnState::new(Vec3::new(1.5, 0.0, 4.598), Vec3::new(0.2, 0.0, 0.0));
        let out = c.tick(&Observation::alone(0.0, own), 0.01);
        assert!(out.position_error.norm() < 1e-9);
        assert!((out.inputs[0] - 1.8 * 9.81).abs() < 1e-6, "{:?}", out.inputs);
        assert!(out.attitude_reference.norm() < 1e-9);
        assert!(!out.flags.any());
    }

    /// Asks for a fixed realised acceleration whatever the controller wants.
    struct Realise(Vec3<f64>);
    impl AccelerationFilter<f64> for Realise {
        fn filter(&mut self, _obs: &Observation<'_, f64>, _desired: Vec3<f64>) -> Vec3<f64> {
            self.0
        }
    }

    #[test]
    fn the_filter_hook_sets_the_horizontal_forces_and_the_thrust_and_unfiltered_is_tick() {
        let own = OwnState::new(Vec3::new(1.4, 0.1, 4.5), Vec3::new(0.2, 0.0, 0.0));
        let obs = Observation::alone(0.0, own);
        let (mut a, mut b) =
            (SlungLoadTransport::<f64>::new(params()).unwrap(), SlungLoadTransport::new(params()).unwrap());
        assert_eq!(a.tick(&obs, 0.01), b.tick_filtered(&obs, 0.01, &mut Unfiltered));
        let mut c = SlungLoadTransport::<f64>::new(params()).unwrap();
        let out = c.tick_filtered(&obs, 0.01, &mut Realise(Vec3::new(1.0, -0.5, 0.2)));
        // level drone, EDO warm-started at zero: the command is the realised acceleration
        let d = out.disturbance / 1.8;
        assert!((out.horizontal_force[0] - 1.8 * (1.0 - d.x)).abs() < 1e-9, "{out:?}");
        assert!((out.horizontal_force[1] - 1.8 * (-0.5 - d.y)).abs() < 1e-9);
        assert!((out.inputs[0] - 1.8 * (0.2 - d.z + 9.81)).abs() < 1e-9, "{:?}", out.inputs);
    }

    #[test]
    fn channels_the_filter_holds_back_keep_their_envelopes() {
        // the load held at (0, 0, 2); the drone off its slot (1.5, 0, 4.598) on every axis, kept there 2 s
        let mut p = params::<f64>();
        p.load.velocity = [0.0; 3];
        let own = OwnState::new(Vec3::new(1.2, 0.2, 4.4), Vec3::zeros());
        let (mut held, mut free) = (SlungLoadTransport::new(p).unwrap(), SlungLoadTransport::new(p).unwrap());
        let first = held.tick_filtered(&Observation::alone(0.0, own), 0.01, &mut Realise(Vec3::zeros()));
        let (mut h, mut f) = (first, first);
        for k in 1..200 {
            let obs = Observation::alone(k as f64 * 0.01, own);
            // the filter gives no acceleration at all: every channel's progress is cut
            h = held.tick_filtered(&obs, 0.01, &mut Realise(Vec3::zeros()));
            f = free.tick(&obs, 0.01);
        }
        for k in 0..3 {
            assert!((h.position_upper[k] - first.position_upper[k]).abs() < 1e-9, "{k}: {h:?}");
            assert!(f.position_upper[k] < first.position_upper[k] - 0.01, "{k}: {f:?}");
        }
        // a filter that lets the command through, near the slot: nothing held or waited for, the
        // plain tick's envelopes
        let near = OwnState::new(Vec3::new(1.45, 0.03, 4.57), Vec3::zeros());
        let (mut through, mut plain) = (SlungLoadTransport::new(p).unwrap(), SlungLoadTransport::new(p).unwrap());
        let start = through.tick_filtered(&Observation::alone(0.0, near), 0.01, &mut PassThrough);
        let mut b = plain.tick(&Observation::alone(0.0, near), 0.01);
        let mut a = start;
        for k in 1..200 {
            let obs = Observation::alone(k as f64 * 0.01, near);
            a = through.tick_filtered(&obs, 0.01, &mut PassThrough);
            b = plain.tick(&obs, 0.01);
        }
        assert_eq!(a.position_upper, b.position_upper);
        // and its clock ran: the envelope shrank
        assert!(a.position_upper.x < start.position_upper.x - 0.005, "{a:?}");
    }

    /// Hands the command back as it is (the filter's hook taken, nothing changed).
    struct PassThrough;
    impl AccelerationFilter<f64> for PassThrough {
        fn filter(&mut self, _obs: &Observation<'_, f64>, desired: Vec3<f64>) -> Vec3<f64> {
            desired
        }
        fn filter_disturbed(
            &mut self,
            _o: &Observation<'_, f64>,
            commanded: Vec3<f64>,
            _d: Vec3<f64>,
        ) -> Option<Vec3<f64>> {
            Some(commanded)
        }
    }

    #[test]
    fn non_finite_state_gives_hover_and_a_flag_in_f32() {
        let mut c = SlungLoadTransport::<f32>::new(params()).expect("valid");
        let own = OwnState::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::zeros());
        let out = c.tick(&Observation::alone(0.0, own), 0.01);
        assert!(out.flags.non_finite_input && out.inputs.iter().all(|u| u.is_finite()));
    }

    #[test]
    fn bad_parameters_are_named() {
        let p = params::<f64>();
        let e = SlungLoadTransport::new(SlungLoadTransportParams { inertia: [0.03, -1.0, 0.04], ..p }).unwrap_err();
        assert_eq!(e.parameter(), "inertia_y");
        let mut bad = p;
        bad.envelopes[1].rho_inf = 2.0;
        assert_eq!(SlungLoadTransport::new(bad).unwrap_err().parameter(), "rho_inf");
    }
}
