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
use crate::formation::{LoadTrajectoryParams, NeighbourSlot, SlungLoadFormation};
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

/// `cos(theta) cos(phi)` of `attitude` (roll, pitch, yaw), floored at 0.2: the thrust's share
/// along `e_z` in the z channel's gain `c / m` (section 2.3.4).
pub fn tilt_cosine<T: Real>(attitude: &Vec3<T>) -> T {
    clamp(attitude.y.cos() * attitude.x.cos(), cst(0.2), T::one())
}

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
        let tt = att.y.sin() / if ct.abs() > cst(1e-3) { ct } else { cst(1e-3) };
        Vec3::new(
            w.x + sp * tt * w.y + cp * tt * w.z,
            cp * w.y - sp * w.z,
            (sp * w.y + cp * w.z) / if ct.abs() > cst(1e-3) { ct } else { cst(1e-3) },
        )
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
        let att = own.attitude;
        let rates = Self::euler_rates(&att, &own.angular_rate);
        let (m, g) = (p.mass, p.gravity);
        let (c_tilt, bz) = {
            let (ph, th, ps) = (att.x, att.y, att.z);
            let bz = Vec3::new(
                ps.cos() * th.sin() * ph.cos() + ps.sin() * ph.sin(),
                ps.sin() * th.sin() * ph.cos() - ps.cos() * ph.sin(),
                th.cos() * ph.cos(),
            );
            (tilt_cosine(&att), bz)
        };
        // applied inputs of the last period as the controller models them (tanh saturation)
        let sat: [T; 4] = core::array::from_fn(|k| tanh_saturation(self.last[k], p.input_limits[k]));
        let delta_u: [T; 4] = core::array::from_fn(|k| sat[k] - self.last[k]);
        // translational model: zeta'' = U1 bz / m - g e_z + d
        let model_t = bz * (sat[0] / m) - Vec3::new(T::zero(), T::zero(), g);
        let (j, l) = (p.inertia, p.arm_length);
        let drift_r = Vec3::new(
            (j[1] - j[2]) / j[0] * rates.y * rates.z,
            (j[2] - j[0]) / j[1] * rates.x * rates.z,
            (j[0] - j[1]) / j[2] * rates.x * rates.y,
        );
        let gain_r = Vec3::new(l / j[0], l / j[1], T::one() / j[2]);
        let model_r = drift_r + gain_r.component_mul(&Vec3::new(sat[1], sat[2], sat[3]));
        let (d_t, d_r) = match self.edo.as_mut() {
            Some([a, b]) => {
                if self.reference_prev.is_none() {
                    a.warm_start(own.velocity);
                    b.warm_start(rates);
                }
                let ea = a.update(own.velocity, model_t, dt);
                let eb = b.update(rates, model_r, dt);
                flags.non_finite_input |= ea.non_finite_input || eb.non_finite_input;
                (ea.disturbance, eb.disturbance)
            }
            None => (Vec3::zeros(), Vec3::zeros()),
        };
        let g_z = c_tilt / m;
        let (h_a, h_y) = match self.aux.as_mut() {
            Some([a, b]) => {
                let ha =
                    a.update(Vec3::new(g_z, gain_r.x, gain_r.y), Vec3::new(delta_u[0], delta_u[1], delta_u[2]), dt);
                let hb = b.update(
                    Vec3::new(gain_r.z, T::zero(), T::zero()),
                    Vec3::new(delta_u[3], T::zero(), T::zero()),
                    dt,
                );
                (ha, hb.x)
            }
            None => (Vec3::zeros(), T::zero()),
        };
        let k_h = p.aux_gain.unwrap_or(T::zero());
        let input = |k: usize, r: (T, T), y: (T, T), drift: T, gain: T, d: T, h: T| ChannelInput {
            time: t,
            reference: r,
            output: y,
            drift,
            gain,
            disturbance: d,
            aux: h,
            aux_gain: if k == 0 { T::zero() } else { k_h },
        };
        let pos = own.position;
        let vel = own.velocity;
        let cx = self.position[0].step(
            &input(0, (set.position.x, set.velocity.x), (pos.x, vel.x), T::zero(), T::one() / m, d_t.x, T::zero()),
            dt,
        );
        let cy = self.position[1].step(
            &input(0, (set.position.y, set.velocity.y), (pos.y, vel.y), T::zero(), T::one() / m, d_t.y, T::zero()),
            dt,
        );
        let cz = self.position[2]
            .step(&input(1, (set.position.z, set.velocity.z), (pos.z, vel.z), -g, g_z, d_t.z, h_a.x), dt);
        // the safety filter's hook: the channels ask `a = (u_x/m, u_y/m, g_z U1 - g)` of the
        // thrust, the drone realises `a + d_t` (docs/safety.md, "P2's slung load")
        let asked = self.within_limits(Vec3::new(cx.u / m, cy.u / m, g_z * cz.u - g), c_tilt);
        let (u_x, u_y, u_z) = match filter.filter_disturbed(obs, asked, d_t) {
            Some(a) if a.iter().all(|v| v.is_finite()) => {
                // the channels whose progress the filter held back: their envelope clocks and integrals wait
                let cut = [(a.x - asked.x, cx.error), (a.y - asked.y, cy.error), (a.z - asked.z, cz.error)];
                for (channel, (change, error)) in self.position.iter_mut().zip(cut) {
                    channel.wait_for_the_error();
                    if change * error.signum() < -cst::<T>(HOLD_TOLERANCE) {
                        channel.hold(dt);
                    }
                }
                (a.x * m, a.y * m, (a.z + g) / g_z)
            }
            Some(_) => {
                flags.non_finite_input = true;
                (cx.u, cy.u, cz.u)
            }
            None => (cx.u, cy.u, cz.u),
        };
        let limit_cmd = |u: T, k: usize| clamp(u, -p.input_limits[k] * cst(3.0), p.input_limits[k] * cst(3.0));
        let u1 = clamp(u_z, T::zero(), p.input_limits[0] * cst(3.0));
        // section 2.3.6: the tilt that realises u_x, u_y
        let reference = attitude_reference(u_x, u_y, tanh_saturation(u1, p.input_limits[0]), p.yaw, p.max_tilt);
        flags.saturated |= reference.clamped;
        let att_ref = Vec3::new(reference.roll, reference.pitch, p.yaw);
        if let Some((t_prev, r_prev)) = self.reference_prev {
            let h = t - t_prev;
            if h > T::zero() {
                let raw = (att_ref - r_prev) / h;
                let a = dt / (p.derivative_filter + dt);
                self.reference_rate += (raw - self.reference_rate) * a;
            }
        }
        self.reference_prev = Some((t, att_ref));
        let rr = self.reference_rate;
        let c_phi = self.attitude[0]
            .step(&input(1, (att_ref.x, rr.x), (att.x, rates.x), drift_r.x, gain_r.x, d_r.x, h_a.y), dt);
        let c_theta = self.attitude[1]
            .step(&input(1, (att_ref.y, rr.y), (att.y, rates.y), drift_r.y, gain_r.y, d_r.y, h_a.z), dt);
        let c_psi =
            self.attitude[2].step(&input(1, (att_ref.z, rr.z), (att.z, rates.z), drift_r.z, gain_r.z, d_r.z, h_y), dt);
        let inputs = [u1, limit_cmd(c_phi.u, 1), limit_cmd(c_theta.u, 2), limit_cmd(c_psi.u, 3)];
        for (u, lim) in inputs.iter().zip(p.input_limits) {
            if (tanh_saturation(*u, lim) - *u).abs() > cst::<T>(0.05) * u.abs().max(cst(1e-9)) {
                flags.saturated = true;
            }
        }
        self.last = inputs;
        let ch3 = |a: &ChannelOutput<T>, b: &ChannelOutput<T>, c: &ChannelOutput<T>, f: fn(&ChannelOutput<T>) -> T| {
            Vec3::new(f(a), f(b), f(c))
        };
        let breach = |o: &ChannelOutput<T>| if o.breached { T::one() } else { T::zero() };
        let torque = Vec3::new(l * inputs[1], l * inputs[2], inputs[3]);
        SlungLoadCommand {
            actuation: Actuation::ThrustTorque { thrust: inputs[0], torque },
            inputs,
            horizontal_force: [u_x, u_y],
            desired_position: set.position,
            position_error: ch3(&cx, &cy, &cz, |o| o.error),
            position_upper: ch3(&cx, &cy, &cz, |o| o.upper),
            position_lower: ch3(&cx, &cy, &cz, |o| o.lower),
            attitude_reference: att_ref,
            attitude_error: ch3(&c_phi, &c_theta, &c_psi, |o| o.error),
            attitude_upper: ch3(&c_phi, &c_theta, &c_psi, |o| o.upper),
            attitude_lower: ch3(&c_phi, &c_theta, &c_psi, |o| o.lower),
            disturbance: d_t * m,
            attitude_disturbance: d_r,
            sliding: ch3(&cx, &cy, &cz, |o| o.sliding),
            aux: h_a,
            aux_yaw: h_y,
            envelope_breached: [
                Vec3::new(breach(&cx), breach(&cy), breach(&cz)),
                Vec3::new(breach(&c_phi), breach(&c_theta), breach(&c_psi)),
            ],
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
