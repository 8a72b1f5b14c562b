//! P4, dual-PID structure: `P = C1 e1` (position P to a velocity setpoint), `P' = C2 e2`
//! (velocity PID to an acceleration, in g), then the attitude loop `omega = C3 e3`,
//! `omega' = C4 e4`, with a delay `tau_p` inserted on the position/velocity measurement
//! and `tau_a` on the attitude measurement. The uncompensated baseline of P4.

use crate::actuation::Actuation;
use crate::controller::{Controller, TermSink};
use crate::error::{ParamError, non_negative, positive};
use crate::flags::TickFlags;
use crate::formation::{FormationReference, FormationReferenceParams};
use crate::math::Vec3;
use crate::model::thrust_vector;
use crate::observation::Observation;
use crate::real::Real;
use crate::safety::{AccelerationFilter, FilteredTick, Unfiltered};
use crate::signal::{DelayLine, delay_samples};

use super::attitude_loop::{AttitudeLoop, AttitudeLoopParams};
use super::pid::{Pid3, PidNames, PidParams};

/// Names of the velocity PID's parameters in errors.
pub const VELOCITY_NAMES: PidNames = [
    "velocity.kp",
    "velocity.ki",
    "velocity.kd",
    "velocity.integral_limit",
    "velocity.derivative_filter",
    "velocity.output_limit",
];

/// Parameters of the cascade PID (P4 Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadePidParams<T: Real> {
    /// the setpoint schedule (mission data held on board)
    pub reference: FormationReferenceParams<T>,
    /// mass [kg]
    pub mass: T,
    /// gravity [m/s^2]
    pub gravity: T,
    /// position P gains `C1` (x, y, z): velocity setpoint per position error [1/s]
    pub position_gain: Vec3<T>,
    /// velocity PID `C2`: output in units of g per m/s of error (reading R1)
    pub velocity: PidParams<T>,
    /// attitude loop `C3`, `C4`
    pub attitude: AttitudeLoopParams<T>,
    /// delay inserted on the position/velocity measurement `tau_p` [s]
    pub position_delay: T,
    /// control period the delays are counted in [s]
    pub period: T,
    /// largest tilt commanded [rad]
    pub max_tilt: T,
    /// largest collective thrust [N]
    pub max_thrust: T,
}

/// One tick of the cascade with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeCommand<T: Real> {
    /// the input to apply
    pub actuation: Actuation<T>,
    /// `p_hat_i(t)` [m]
    pub reference: Vec3<T>,
    /// velocity setpoint `C1 e1` [m/s]
    pub velocity_setpoint: Vec3<T>,
    /// velocity PID terms p, i, d [g]
    pub velocity_p: Vec3<T>,
    /// integral term [g]
    pub velocity_i: Vec3<T>,
    /// derivative term [g]
    pub velocity_d: Vec3<T>,
    /// acceleration asked for after limits [m/s^2]
    pub acceleration: Vec3<T>,
    /// (roll, pitch, yaw) setpoint [rad]
    pub attitude_setpoint: Vec3<T>,
    /// body rate setpoint [rad/s]
    pub rate_setpoint: Vec3<T>,
    /// body torque [N m]
    pub torque: Vec3<T>,
    /// collective thrust [N]
    pub thrust: T,
    /// limits hit, inputs refused
    pub flags: TickFlags,
}

/// The cascade PID of one drone; `N` is the capacity of each delay ring [samples].
#[derive(Clone, Copy, Debug)]
pub struct CascadePid<T: Real, const N: usize> {
    params: CascadePidParams<T>,
    reference: FormationReference<T>,
    velocity: Pid3<T>,
    attitude: AttitudeLoop<T, N>,
    measurement: DelayLine<(Vec3<T>, Vec3<T>), N>,
    last: Option<CascadeCommand<T>>,
}

impl<T: Real, const N: usize> CascadePid<T, N> {
    /// Checks every gain and limit, and that each delay fits in `N` control periods.
    pub fn new(params: CascadePidParams<T>) -> Result<Self, ParamError> {
        positive("mass", params.mass)?;
        positive("gravity", params.gravity)?;
        positive("max_thrust", params.max_thrust)?;
        positive("max_tilt", params.max_tilt)?;
        params.position_gain.iter().try_for_each(|g| non_negative("position_gain", *g).map(|_| ()))?;
        let samples = delay_samples("position_delay", params.position_delay, params.period, N)?;
        Ok(Self {
            reference: FormationReference::new(params.reference)?,
            velocity: Pid3::new(params.velocity, VELOCITY_NAMES)?,
            attitude: AttitudeLoop::new(params.attitude, params.period)?,
            measurement: DelayLine::new("position_delay", samples, (Vec3::zeros(), Vec3::zeros()))?,
            params,
            last: None,
        })
    }

    fn hover(&self) -> CascadeCommand<T> {
        let p = &self.params;
        let mut cmd = self.last.unwrap_or(CascadeCommand {
            actuation: Actuation::ThrustTorque { thrust: p.mass * p.gravity, torque: Vec3::zeros() },
            reference: Vec3::zeros(),
            velocity_setpoint: Vec3::zeros(),
            velocity_p: Vec3::zeros(),
            velocity_i: Vec3::zeros(),
            velocity_d: Vec3::zeros(),
            acceleration: Vec3::zeros(),
            attitude_setpoint: Vec3::zeros(),
            rate_setpoint: Vec3::zeros(),
            torque: Vec3::zeros(),
            thrust: p.mass * p.gravity,
            flags: TickFlags::default(),
        });
        cmd.flags.non_finite_input = true;
        cmd
    }
}

impl<T: Real, const N: usize> Controller<T> for CascadePid<T, N> {
    type Output = CascadeCommand<T>;

    fn tick(&mut self, obs: &Observation<'_, T>, dt: T) -> CascadeCommand<T> {
        self.tick_filtered(obs, dt, &mut Unfiltered)
    }

    fn actuation(output: &CascadeCommand<T>) -> Actuation<T> {
        output.actuation
    }

    fn flags(output: &CascadeCommand<T>) -> TickFlags {
        output.flags
    }

    /// The acceleration asked for beyond hover `|a|` [m/s^2].
    fn effort(output: &CascadeCommand<T>) -> T {
        output.acceleration.norm()
    }

    fn terms(output: &CascadeCommand<T>, sink: &mut TermSink<'_, T>) {
        sink("reference_position", output.reference);
        sink("velocity_setpoint", output.velocity_setpoint);
        sink("velocity_p", output.velocity_p);
        sink("velocity_i", output.velocity_i);
        sink("velocity_d", output.velocity_d);
        sink("acceleration", output.acceleration);
        sink("attitude_setpoint", output.attitude_setpoint);
        sink("rate_setpoint", output.rate_setpoint);
        sink("torque", output.torque);
    }
}

/// The safety filter's hook: the velocity loop's acceleration `v.output * g` goes through
/// `filter` before `thrust_vector` and the attitude loop (docs/safety.md, "Quadrotors").
impl<T: Real, const N: usize> FilteredTick<T> for CascadePid<T, N> {
    fn tick_filtered<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        dt: T,
        filter: &mut F,
    ) -> CascadeCommand<T> {
        if !obs.own.is_finite() || !obs.time.is_finite() {
            return self.hover();
        }
        let p = self.params;
        let r = self.reference.sample(obs.time);
        self.reference.advance(obs.time, dt);
        let (pos, vel) = self.measurement.push((obs.own.position, obs.own.velocity));
        let velocity_setpoint = p.position_gain.component_mul(&(r.position - pos));
        let v = self.velocity.update(velocity_setpoint - vel, dt);
        let tv = thrust_vector(
            filter.filter(obs, v.output * p.gravity),
            r.yaw,
            &obs.own.attitude,
            p.mass,
            p.gravity,
            p.max_tilt,
            p.max_thrust,
        );
        let a = self.attitude.update(&tv.attitude, &obs.own.attitude, &obs.own.angular_rate, dt);
        let torque = a.rate.output;
        let cmd = CascadeCommand {
            actuation: Actuation::ThrustTorque { thrust: tv.thrust, torque },
            reference: r.position,
            velocity_setpoint,
            velocity_p: v.p,
            velocity_i: v.i,
            velocity_d: v.d,
            acceleration: tv.acceleration,
            attitude_setpoint: tv.attitude,
            rate_setpoint: a.rate_setpoint,
            torque,
            thrust: tv.thrust,
            flags: TickFlags { saturated: tv.saturated || v.saturated || a.rate.saturated, ..Default::default() },
        };
        self.last = Some(cmd);
        cmd
    }
}

/// P4 Table 1 with the readings of docs/papers.md (P4), for a drone of `mass` [kg] holding `reference`.
pub fn p4_table1<T: Real>(reference: FormationReferenceParams<T>, mass: T, period: T) -> CascadePidParams<T> {
    let c = crate::math::cst::<T>;
    CascadePidParams {
        reference,
        mass,
        gravity: c(9.81),
        position_gain: Vec3::new(c(1.3), c(1.3), c(3.1)),
        velocity: PidParams {
            kp: Vec3::new(c(0.1), c(0.1), c(0.1)),
            ki: Vec3::new(c(0.005), c(0.005), c(0.0)),
            kd: Vec3::new(c(0.01), c(0.01), c(0.0)),
            integral_limit: Vec3::repeat(c(0.2)),
            derivative_filter: c(0.05),
            output_limit: Vec3::repeat(c(2.0)),
        },
        attitude: AttitudeLoopParams {
            angle_gain: Vec3::new(c(6.0), c(6.0), c(2.5)),
            rate: PidParams {
                kp: Vec3::new(c(0.1), c(0.1), c(0.2)),
                ki: Vec3::new(c(0.0), c(0.0), c(0.05)),
                kd: Vec3::new(c(0.002), c(0.002), c(0.0)),
                integral_limit: Vec3::repeat(c(0.05)),
                derivative_filter: c(0.01),
                output_limit: Vec3::repeat(c(1.0)),
            },
            delay: T::zero(),
        },
        position_delay: T::zero(),
        period,
        max_tilt: c(35.0_f64.to_radians()),
        max_thrust: mass * c(9.81 * 2.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::Schedule;
    use crate::state::OwnState;

    fn hold<T: Real>(at: Vec3<T>) -> FormationReferenceParams<T> {
        FormationReferenceParams {
            centre: at,
            speed: Schedule::constant(T::zero()),
            heading: Schedule::constant(T::zero()),
            path_angle: Schedule::constant(T::zero()),
            shape: None,
        }
    }

    #[test]
    fn at_the_setpoint_the_command_is_hover() {
        let mut c = CascadePid::<f64, 8>::new(p4_table1(hold(Vec3::new(1.0, 2.0, 3.0)), 0.25, 0.002)).unwrap();
        let own = OwnState::new(Vec3::new(1.0, 2.0, 3.0), Vec3::zeros());
        let cmd = c.tick(&Observation::alone(0.0, own), 0.002);
        assert!((cmd.thrust - 0.25 * 9.81).abs() < 1e-12 && cmd.torque.norm() < 1e-12);
    }

    #[test]
    fn a_position_error_tilts_towards_the_setpoint() {
        let mut c = CascadePid::<f32, 8>::new(p4_table1(hold(Vec3::new(1.3, 0.0, 0.0)), 0.25, 0.002)).unwrap();
        let cmd = c.tick(&Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::zeros())), 0.002);
        assert!(cmd.attitude_setpoint.y > 0.0 && cmd.torque.y > 0.0);
    }

    /// A filter that keeps only the vertical part of the desired acceleration.
    struct Vertical;
    impl AccelerationFilter<f64> for Vertical {
        fn filter(&mut self, _obs: &Observation<'_, f64>, desired: Vec3<f64>) -> Vec3<f64> {
            Vec3::new(0.0, 0.0, desired.z)
        }
    }

    #[test]
    fn the_filter_hook_acts_before_the_attitude_loop_and_tick_is_the_unfiltered_hook() {
        let params = p4_table1(hold(Vec3::new(1.3, 0.0, 1.0)), 0.25, 0.002);
        let (mut a, mut b, mut c) = (
            CascadePid::<f64, 8>::new(params).unwrap(),
            CascadePid::<f64, 8>::new(params).unwrap(),
            CascadePid::<f64, 8>::new(params).unwrap(),
        );
        let obs = Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::zeros()));
        let (plain, hooked, vertical) = (
            a.tick(&obs, 0.002),
            b.tick_filtered(&obs, 0.002, &mut Unfiltered),
            c.tick_filtered(&obs, 0.002, &mut Vertical),
        );
        assert_eq!(plain, hooked);
        // the position error along x tilts the plain command, not the filtered one
        assert!(plain.attitude_setpoint.y > 0.0 && vertical.attitude_setpoint.y == 0.0);
        assert!(vertical.acceleration.x == 0.0 && vertical.acceleration.z > 0.0);
    }

    #[test]
    fn a_delay_longer_than_the_ring_is_refused() {
        let mut p = p4_table1(hold(Vec3::zeros()), 0.25, 0.002);
        p.position_delay = 0.5;
        assert_eq!(CascadePid::<f64, 200>::new(p).unwrap_err().parameter(), "position_delay");
        assert!(CascadePid::<f64, 256>::new(p).is_ok());
    }

    #[test]
    fn non_finite_state_gives_a_hover_command_and_a_flag() {
        let mut c = CascadePid::<f64, 8>::new(p4_table1(hold(Vec3::zeros()), 0.25, 0.002)).unwrap();
        let mut own = OwnState::new(Vec3::zeros(), Vec3::zeros());
        own.attitude.x = f64::NAN;
        let cmd = c.tick(&Observation::alone(0.0, own), 0.002);
        assert!(cmd.flags.non_finite_input && cmd.thrust.is_finite());
    }
}
