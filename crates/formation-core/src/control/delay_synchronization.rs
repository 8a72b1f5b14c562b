//! P4, section on the control law: synchronisation with delay compensation.
//! `xi_i = c_i e_i(t - tau_i) - c_{i+1} e_{i+1}(t - tau_{i+1})`,
//! `Theta_i = c_i e_i + chi int_{t-1}^t (xi_i - xi_{i-1})` (P4's `int_0^1` read as a 1 s window, R5),
//! `eta_i = c_i p_hat_i' + c_i' e_i + chi (xi_i - xi_{i-1})`,
//! `u = c_i^-1 Lambda (eta_i' - c_i' q_i') + lambda1 c_i^-1 Theta_i' + lambda2 c_i^-1 Theta_i + lambda3 c_i^-1 (xi_i - xi_{i-1})`,
//! with `q = p`, `Lambda = m I` (u a force, reading R4) realised by the attitude loop.
//! The loop delay `tau_i` on the position measurement is compensated by a predictor
//! over the commands still in flight (reading R6).

use crate::actuation::Actuation;
use crate::controller::{Controller, TermSink};
use crate::error::{ParamError, non_negative, positive};
use crate::flags::TickFlags;
use crate::formation::{FormationReference, FormationReferenceParams, ReferencePoint};
use crate::math::{Vec3, clamp, is_finite3};
use crate::message::SHARED_LEN;
use crate::model::thrust_vector;
use crate::observation::Observation;
use crate::real::Real;
use crate::safety::{AccelerationFilter, FilteredTick, Unfiltered};
use crate::signal::{DelayLine, delay_samples};
use crate::state::OwnState;

use super::attitude_loop::{AttitudeLoop, AttitudeLoopParams};

/// Parameters of P4's synchronisation controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelaySynchronizationParams<T: Real> {
    /// this drone's reference (mission data held on board)
    pub reference: FormationReferenceParams<T>,
    /// mass [kg]; `Lambda = mass I`
    pub mass: T,
    /// gravity [m/s^2]
    pub gravity: T,
    /// `lambda1` (diagonal) [N s/m]
    pub lambda1: Vec3<T>,
    /// `lambda2` (diagonal) [N/m]
    pub lambda2: Vec3<T>,
    /// `lambda3` (diagonal) [N/m]
    pub lambda3: Vec3<T>,
    /// `chi`, in (0, 1) [1/s]
    pub chi: T,
    /// clamp of `int (xi_i - xi_{i-1})` per axis [m s]
    pub sync_integral_limit: T,
    /// length of the integration window of `xi_i - xi_{i-1}` [s] (P4's `int_0^1`: 1 s)
    pub sync_window: T,
    /// time constant of the filtered derivative in `eta_i'` [s]
    pub derivative_filter: T,
    /// index of drone `i-1`, whose `c e` arrives by message (`None`: no such term)
    pub previous: Option<u16>,
    /// index of drone `i+1`
    pub next: Option<u16>,
    /// the attitude loop realising the force
    pub attitude: AttitudeLoopParams<T>,
    /// delay inserted on the position/velocity measurement `tau_i` [s]
    pub position_delay: T,
    /// predict the state across `tau_i` from the commands in flight
    pub predict: bool,
    /// control period the delays are counted in [s]
    pub period: T,
    /// largest tilt commanded [rad]
    pub max_tilt: T,
    /// largest collective thrust [N]
    pub max_thrust: T,
}

/// One tick of the synchronisation controller with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelaySyncCommand<T: Real> {
    /// the input to apply
    pub actuation: Actuation<T>,
    /// `p_hat_i(t)` [m]
    pub reference: Vec3<T>,
    /// `c_i e_i(t - tau_i)`, as broadcast [m]
    pub delayed_error: Vec3<T>,
    /// `xi_i - xi_{i-1}` [m]
    pub sync: Vec3<T>,
    /// `Theta_i` [m]
    pub theta: Vec3<T>,
    /// `Theta_i'` [m/s]
    pub theta_rate: Vec3<T>,
    /// `c^-1 (eta' - c' q')`: the feed-forward acceleration [m/s^2]
    pub feedforward: Vec3<T>,
    /// `c^-1 (lambda1 Theta' + lambda2 Theta + lambda3 (xi_i - xi_{i-1})) / m` [m/s^2]
    pub feedback: Vec3<T>,
    /// acceleration asked for after limits [m/s^2]
    pub acceleration: Vec3<T>,
    /// (roll, pitch, yaw) setpoint [rad]
    pub attitude_setpoint: Vec3<T>,
    /// body torque [N m]
    pub torque: Vec3<T>,
    /// collective thrust [N]
    pub thrust: T,
    /// limits hit, inputs refused
    pub flags: TickFlags,
}

/// P4's controller for one drone; `N` is the capacity of each delay ring [samples].
#[derive(Clone, Copy, Debug)]
pub struct DelaySynchronization<T: Real, const N: usize> {
    params: DelaySynchronizationParams<T>,
    reference: FormationReference<T>,
    attitude: AttitudeLoop<T, N>,
    measurement: DelayLine<(Vec3<T>, Vec3<T>), N>,
    past_reference: DelayLine<(Vec3<T>, Vec3<T>), N>,
    past_model: DelayLine<(Vec3<T>, Vec3<T>), N>,
    model: (Vec3<T>, Vec3<T>),
    sync_integral: Vec3<T>,
    past_sync: DelayLine<Vec3<T>, N>,
    previous_eta_rest: Option<Vec3<T>>,
    eta_rest_rate: Vec3<T>,
    delayed_error: Vec3<T>,
    /// the loop delay as realised, a whole number of periods [s]
    tau: T,
    last: Option<DelaySyncCommand<T>>,
}

impl<T: Real, const N: usize> DelaySynchronization<T, N> {
    /// Checks every gain (finite, not negative), `0 < chi < 1`, and that each delay fits.
    pub fn new(params: DelaySynchronizationParams<T>) -> Result<Self, ParamError> {
        positive("mass", params.mass)?;
        positive("gravity", params.gravity)?;
        positive("max_thrust", params.max_thrust)?;
        positive("max_tilt", params.max_tilt)?;
        for (name, v) in [("lambda1", params.lambda1), ("lambda2", params.lambda2), ("lambda3", params.lambda3)] {
            v.iter().try_for_each(|g| non_negative(name, *g).map(|_| ()))?;
        }
        if !params.chi.is_finite() {
            return Err(ParamError::NotFinite { name: "chi" });
        }
        if !(params.chi > T::zero() && params.chi < T::one()) {
            return Err(ParamError::OutOfRange { name: "chi", min: 0.0, max: 1.0 });
        }
        non_negative("sync_integral_limit", params.sync_integral_limit)?;
        non_negative("derivative_filter", params.derivative_filter)?;
        let window = delay_samples("sync_window", params.sync_window, params.period, N)?;
        let samples = delay_samples("position_delay", params.position_delay, params.period, N)?;
        let zero = (Vec3::zeros(), Vec3::zeros());
        Ok(Self {
            reference: FormationReference::new(params.reference)?,
            attitude: AttitudeLoop::new(params.attitude, params.period)?,
            measurement: DelayLine::new("position_delay", samples, zero)?,
            past_reference: DelayLine::new("position_delay", samples, zero)?,
            past_model: DelayLine::new("position_delay", samples, zero)?,
            model: zero,
            sync_integral: Vec3::zeros(),
            past_sync: DelayLine::with_history("sync_window", window, Vec3::zeros())?,
            previous_eta_rest: None,
            eta_rest_rate: Vec3::zeros(),
            delayed_error: Vec3::zeros(),
            tau: params.period * nalgebra::convert::<f64, T>(samples as f64),
            params,
            last: None,
        })
    }

    fn hover(&self) -> DelaySyncCommand<T> {
        let p = &self.params;
        let mut cmd = self.last.unwrap_or(DelaySyncCommand {
            actuation: Actuation::ThrustTorque { thrust: p.mass * p.gravity, torque: Vec3::zeros() },
            reference: Vec3::zeros(),
            delayed_error: Vec3::zeros(),
            sync: Vec3::zeros(),
            theta: Vec3::zeros(),
            theta_rate: Vec3::zeros(),
            feedforward: Vec3::zeros(),
            feedback: Vec3::zeros(),
            acceleration: Vec3::zeros(),
            attitude_setpoint: Vec3::zeros(),
            torque: Vec3::zeros(),
            thrust: p.mass * p.gravity,
            flags: TickFlags::default(),
        });
        cmd.flags.non_finite_input = true;
        cmd
    }
}

impl<T: Real, const N: usize> Controller<T> for DelaySynchronization<T, N> {
    type Output = DelaySyncCommand<T>;

    fn tick(&mut self, obs: &Observation<'_, T>, dt: T) -> DelaySyncCommand<T> {
        self.tick_filtered(obs, dt, &mut Unfiltered)
    }

    fn actuation(output: &DelaySyncCommand<T>) -> Actuation<T> {
        output.actuation
    }

    fn flags(output: &DelaySyncCommand<T>) -> TickFlags {
        output.flags
    }

    /// The acceleration asked for beyond hover `|a|` [m/s^2].
    fn effort(output: &DelaySyncCommand<T>) -> T {
        output.acceleration.norm()
    }

    fn terms(output: &DelaySyncCommand<T>, sink: &mut TermSink<'_, T>) {
        sink("reference_position", output.reference);
        sink("delayed_error", output.delayed_error);
        sink("sync", output.sync);
        sink("theta", output.theta);
        sink("theta_rate", output.theta_rate);
        sink("feedforward", output.feedforward);
        sink("feedback", output.feedback);
        sink("acceleration", output.acceleration);
        sink("attitude_setpoint", output.attitude_setpoint);
        sink("torque", output.torque);
    }

    /// `[c_i e_i(t - tau_i), 0...]`: what the neighbours need for their `xi`.
    fn shared(&self, _own: &OwnState<T>) -> [T; SHARED_LEN] {
        let mut s = [T::zero(); SHARED_LEN];
        s[..3].copy_from_slice(self.delayed_error.as_slice());
        s
    }
}

/// The terms of P4's law at one tick.
#[derive(Clone, Copy, Debug)]
struct LawTerms<T: Real> {
    /// `Theta_i` [m]
    theta: Vec3<T>,
    /// `Theta_i'` [m/s]
    theta_rate: Vec3<T>,
    /// `c^-1 (eta' - c' q')` [m/s^2]
    feedforward: Vec3<T>,
    /// `c^-1 (lambda1 Theta' + lambda2 Theta + lambda3 (xi_i - xi_{i-1})) / m` [m/s^2]
    feedback: Vec3<T>,
}

impl<T: Real, const N: usize> DelaySynchronization<T, N> {
    /// `xi_i - xi_{i-1}` from this drone's delayed error `own` and the neighbours' broadcast
    /// `c_j e_j(t - tau_j)`; a non-finite broadcast is skipped and flagged.
    #[inline]
    fn sync_difference(&self, obs: &Observation<'_, T>, own: Vec3<T>, flags: &mut TickFlags) -> Vec3<T> {
        let p = &self.params;
        let (mut prev, mut next) = (None, None);
        for rx in obs.received {
            let v = Vec3::new(rx.message.shared[0], rx.message.shared[1], rx.message.shared[2]);
            if !is_finite3(&v) {
                flags.non_finite_input = true;
                continue;
            }
            if Some(rx.message.sender) == p.previous {
                prev = Some(v);
            } else if Some(rx.message.sender) == p.next {
                next = Some(v);
            }
        }
        let xi = next.map_or(Vec3::zeros(), |n| own - n);
        let xi_prev = prev.map_or(Vec3::zeros(), |q| q - own);
        xi - xi_prev
    }

    /// The state now from the measurement `tau_i` ago, predicted across `tau_i` from the commands
    /// in flight when `predict` is set (reading R6).
    #[inline]
    fn predict(&mut self, pos_d: Vec3<T>, vel_d: Vec3<T>) -> (Vec3<T>, Vec3<T>) {
        let (model_p_d, model_v_d) = self.past_model.push(self.model);
        // Smith-style: p(t) = p(t - tau) + v(t - tau) tau + the displacement of the commanded
        // velocity change since t - tau; v(t) = v(t - tau) + the commanded velocity change
        if self.params.predict {
            let lag = (self.model.0 - model_p_d) - model_v_d * self.tau;
            (pos_d + vel_d * self.tau + lag, vel_d + (self.model.1 - model_v_d))
        } else {
            (pos_d, vel_d)
        }
    }

    /// `Theta_i`, `Theta_i'` and the law's two accelerations at the (predicted) state `pos, vel`.
    #[inline]
    fn law(&mut self, r: &ReferencePoint<T>, pos: Vec3<T>, vel: Vec3<T>, sync: Vec3<T>, dt: T) -> LawTerms<T> {
        let p = self.params;
        let (c, dc) = (r.scale, r.scale_rate);
        let e = r.position - pos;
        let de = r.velocity - vel;
        let lim = p.sync_integral_limit;
        // int over the last `sync_window` seconds: add the newest sample, drop the oldest
        let dropped = if self.past_sync.delay() == 0 { Vec3::zeros() } else { self.past_sync.push(sync) };
        // (the running sum is kept exact; only the value used is clamped)
        self.sync_integral += (sync - dropped) * dt;
        let integral = self.sync_integral.map(|x| clamp(x, -lim, lim));
        let theta = c.component_mul(&e) + integral * p.chi;
        let theta_rate = dc.component_mul(&e) + c.component_mul(&de) + sync * p.chi;
        // eta' = c' p_hat' + c p_hat'' + d/dt(c' e + chi (xi_i - xi_{i-1})), the last filtered
        let rest = dc.component_mul(&e) + sync * p.chi;
        let raw = self.previous_eta_rest.map_or(Vec3::zeros(), |q| (rest - q) / dt);
        self.previous_eta_rest = Some(rest);
        self.eta_rest_rate += (raw - self.eta_rest_rate) * (dt / (p.derivative_filter + dt));
        let eta_rate = dc.component_mul(&r.velocity) + c.component_mul(&r.acceleration) + self.eta_rest_rate;
        let feedforward = (eta_rate - dc.component_mul(&vel)).component_div(&c);
        let feedback =
            (p.lambda1.component_mul(&theta_rate) + p.lambda2.component_mul(&theta) + p.lambda3.component_mul(&sync))
                .component_div(&c)
                / p.mass;
        LawTerms { theta, theta_rate, feedforward, feedback }
    }
}

/// The safety filter's hook: P4's `u / m` goes through `filter` before `thrust_vector` and
/// the attitude loop; the predictor integrates what is realised (docs/safety.md, "Quadrotors").
impl<T: Real, const N: usize> FilteredTick<T> for DelaySynchronization<T, N> {
    fn tick_filtered<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        dt: T,
        filter: &mut F,
    ) -> DelaySyncCommand<T> {
        if !obs.own.is_finite() || !obs.time.is_finite() || !dt.is_finite() || dt <= T::zero() {
            return self.hover();
        }
        let p = self.params;
        let mut flags = TickFlags::default();
        let r = self.reference.sample(obs.time);
        self.reference.advance(obs.time, dt);

        // what drone i knows of itself: its state tau_i ago, and its error then
        let (pos_d, vel_d) = self.measurement.push((obs.own.position, obs.own.velocity));
        let (ref_d, scale_d) = self.past_reference.push((r.position, r.scale));
        let own = scale_d.component_mul(&(ref_d - pos_d));
        self.delayed_error = own;
        let sync = self.sync_difference(obs, own, &mut flags);
        let (pos, vel) = self.predict(pos_d, vel_d);
        let law = self.law(&r, pos, vel, sync, dt);

        let tv = thrust_vector(
            filter.filter(obs, law.feedforward + law.feedback),
            r.yaw,
            &obs.own.attitude,
            p.mass,
            p.gravity,
            p.max_tilt,
            p.max_thrust,
        );
        let a = self.attitude.update(&tv.attitude, &obs.own.attitude, &obs.own.angular_rate, dt);
        // the on-board double integrator of the predictor, driven by what was asked
        self.model.1 += tv.acceleration * dt;
        self.model.0 += self.model.1 * dt;
        flags.saturated = tv.saturated || a.rate.saturated;
        let torque = a.rate.output;
        let cmd = DelaySyncCommand {
            actuation: Actuation::ThrustTorque { thrust: tv.thrust, torque },
            reference: r.position,
            delayed_error: own,
            sync,
            theta: law.theta,
            theta_rate: law.theta_rate,
            feedforward: law.feedforward,
            feedback: law.feedback,
            acceleration: tv.acceleration,
            attitude_setpoint: tv.attitude,
            torque,
            thrust: tv.thrust,
            flags,
        };
        self.last = Some(cmd);
        cmd
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::cascade_pid::p4_table1;
    use crate::message::{Message, Received};
    use crate::signal::Schedule;

    fn params(chi: f64) -> DelaySynchronizationParams<f64> {
        let reference = FormationReferenceParams {
            centre: Vec3::zeros(),
            speed: Schedule::constant(0.0),
            heading: Schedule::constant(0.0),
            path_angle: Schedule::constant(0.0),
            shape: None,
        };
        DelaySynchronizationParams {
            reference,
            mass: 0.25,
            gravity: 9.81,
            lambda1: Vec3::repeat(0.35),
            lambda2: Vec3::repeat(0.25),
            lambda3: Vec3::repeat(0.1),
            chi,
            sync_integral_limit: 5.0,
            sync_window: 1.0,
            derivative_filter: 0.05,
            previous: Some(0),
            next: Some(2),
            attitude: p4_table1(reference, 0.25, 0.002).attitude,
            position_delay: 0.5,
            predict: true,
            period: 0.002,
            max_tilt: 0.6,
            max_thrust: 5.0,
        }
    }

    #[test]
    fn chi_outside_the_open_unit_interval_is_refused() {
        for chi in [0.0, 1.0, -0.2, 1.5] {
            assert_eq!(
                DelaySynchronization::<f64, 512>::new(params(chi)).unwrap_err(),
                ParamError::OutOfRange { name: "chi", min: 0.0, max: 1.0 }
            );
        }
        assert_eq!(
            DelaySynchronization::<f64, 512>::new(params(f64::NAN)).unwrap_err(),
            ParamError::NotFinite { name: "chi" }
        );
        assert!(DelaySynchronization::<f64, 200>::new(params(0.5)).is_err(), "0.5 s does not fit 200 x 2 ms");
    }

    #[test]
    fn a_neighbour_with_a_larger_error_pulls_this_drone_along() {
        let mut c = DelaySynchronization::<f64, 512>::new(params(0.5)).unwrap();
        let own = OwnState::new(Vec3::zeros(), Vec3::zeros());
        let mut m = Message::new(2, 0.0, Vec3::zeros(), Vec3::zeros());
        m.shared[0] = 1.0; // drone i+1 is 1 m short of its slot along x
        let rx = [Received { weight: 1.0, message: m }];
        let cmd = c.tick(&Observation { received: &rx, ..Observation::alone(0.0, own) }, 0.002);
        // xi_i - xi_{i-1} = 2 c_i e_i - c_{i-1} e_{i-1} - c_{i+1} e_{i+1} = -1 along x
        assert!((cmd.sync.x + 1.0).abs() < 1e-12);
        assert!(cmd.feedback.x < 0.0 && cmd.shared_is_own_error(&c));
    }

    #[test]
    fn the_predictor_carries_the_delayed_state_across_tau() {
        // cruising at 10 m/s along x on a reference that moves with it: with the 0.5 s delay
        // the measurement is 5 m behind; predicted, the error is zero. The gains are zero so
        // that nothing is commanded (this fake drone does not respond to commands).
        let mut p = params(0.5);
        p.reference.speed = Schedule::constant(10.0);
        (p.lambda1, p.lambda2, p.lambda3) = (Vec3::zeros(), Vec3::zeros(), Vec3::zeros());
        p.previous = None;
        p.next = None;
        let mut c = DelaySynchronization::<f64, 512>::new(p).unwrap();
        let mut cmd = None;
        for k in 0..400 {
            let t = k as f64 * 0.002;
            let own = OwnState::new(Vec3::new(10.0 * t, 0.0, 0.0), Vec3::new(10.0, 0.0, 0.0));
            cmd = Some(c.tick(&Observation::alone(t, own), 0.002));
        }
        let cmd = cmd.unwrap();
        assert!(cmd.theta.norm() < 1e-9, "Theta = {}", cmd.theta);
        assert!(cmd.acceleration.norm() < 1e-9);
        let mut q = p;
        q.predict = false;
        let mut c = DelaySynchronization::<f32, 512>::new(params_f32(q)).unwrap();
        let mut last = None;
        for k in 0..400 {
            let t = k as f32 * 0.002;
            let own = OwnState::new(Vec3::new(10.0 * t, 0.0, 0.0), Vec3::new(10.0, 0.0, 0.0));
            last = Some(c.tick(&Observation::alone(t, own), 0.002));
        }
        // without prediction the delayed state looks 5 m behind
        assert!((last.unwrap().theta.x - 5.0).abs() < 1e-3, "{}", last.unwrap().theta.x);
    }

    fn params_f32(p: DelaySynchronizationParams<f64>) -> DelaySynchronizationParams<f32> {
        let r = |s: &Schedule<f64>| {
            let f: std::vec::Vec<[f32; 2]> = s.frames().iter().map(|f| [f[0] as f32, f[1] as f32]).collect();
            Schedule::new("s", &f).unwrap()
        };
        let v = |v: Vec3<f64>| v.map(|x| x as f32);
        let pid = |q: crate::control::PidParams<f64>| crate::control::PidParams {
            kp: v(q.kp),
            ki: v(q.ki),
            kd: v(q.kd),
            integral_limit: v(q.integral_limit),
            derivative_filter: q.derivative_filter as f32,
            output_limit: v(q.output_limit),
        };
        DelaySynchronizationParams {
            reference: FormationReferenceParams {
                centre: v(p.reference.centre),
                speed: r(&p.reference.speed),
                heading: r(&p.reference.heading),
                path_angle: r(&p.reference.path_angle),
                shape: None,
            },
            mass: p.mass as f32,
            gravity: p.gravity as f32,
            lambda1: v(p.lambda1),
            lambda2: v(p.lambda2),
            lambda3: v(p.lambda3),
            chi: p.chi as f32,
            sync_integral_limit: p.sync_integral_limit as f32,
            sync_window: p.sync_window as f32,
            derivative_filter: p.derivative_filter as f32,
            previous: p.previous,
            next: p.next,
            attitude: AttitudeLoopParams {
                angle_gain: v(p.attitude.angle_gain),
                rate: pid(p.attitude.rate),
                delay: p.attitude.delay as f32,
            },
            position_delay: p.position_delay as f32,
            predict: p.predict,
            period: p.period as f32,
            max_tilt: p.max_tilt as f32,
            max_thrust: p.max_thrust as f32,
        }
    }

    impl DelaySyncCommand<f64> {
        fn shared_is_own_error(&self, c: &DelaySynchronization<f64, 512>) -> bool {
            c.shared(&OwnState::new(Vec3::zeros(), Vec3::zeros()))[..3] == *self.delayed_error.as_slice()
        }
    }
}
