//! P4, dual-PID structure, second block: `omega = C3 e3` (angle P, Table 1 "angle" rows)
//! then `omega' = C4 e4` (rate PID to body torque, Table 1 "rate" rows), with a delay
//! `tau_a` inserted on the attitude measurement.

use crate::error::{ParamError, non_negative};
use crate::math::Vec3;
use crate::real::Real;
use crate::signal::{DelayLine, delay_samples};

use super::pid::{Pid3, PidParams, PidTerms};

/// Parameters of the attitude loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeLoopParams<T: Real> {
    /// angle gains (roll, pitch, yaw): rate setpoint per angle error [1/s]
    pub angle_gain: Vec3<T>,
    /// rate PID: torque per rate error [N m s/rad]
    pub rate: PidParams<T>,
    /// delay inserted on the attitude and rate measurement `tau_a` [s]
    pub delay: T,
}

/// The attitude loop's output with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeTerms<T: Real> {
    /// body rate setpoint [rad/s]
    pub rate_setpoint: Vec3<T>,
    /// the rate PID
    pub rate: PidTerms<T>,
}

/// The attitude loop of one drone; `N` is the capacity of its delay ring [samples].
#[derive(Clone, Copy, Debug)]
pub struct AttitudeLoop<T: Real, const N: usize> {
    angle_gain: Vec3<T>,
    rate: Pid3<T>,
    delay: DelayLine<(Vec3<T>, Vec3<T>), N>,
}

/// Names of the rate PID's parameters in errors.
pub const RATE_NAMES: super::pid::PidNames =
    ["rate.kp", "rate.ki", "rate.kd", "rate.integral_limit", "rate.derivative_filter", "rate.output_limit"];

/// `x` wrapped to `(-pi, pi]`.
fn wrap<T: Real>(x: T) -> T {
    let two_pi = T::two_pi();
    let mut y = x % two_pi;
    if y > T::pi() {
        y -= two_pi;
    } else if y <= -T::pi() {
        y += two_pi;
    }
    y
}

impl<T: Real, const N: usize> AttitudeLoop<T, N> {
    /// Checks the gains and that the delay fits in `N` samples of `period` [s].
    pub fn new(params: AttitudeLoopParams<T>, period: T) -> Result<Self, ParamError> {
        params.angle_gain.iter().try_for_each(|g| non_negative("angle_gain", *g).map(|_| ()))?;
        let samples = delay_samples("attitude_delay", params.delay, period, N)?;
        Ok(Self {
            angle_gain: params.angle_gain,
            rate: Pid3::new(params.rate, RATE_NAMES)?,
            delay: DelayLine::new("attitude_delay", samples, (Vec3::zeros(), Vec3::zeros()))?,
        })
    }

    /// Torque [N m] for the attitude `setpoint` given the measured attitude and body rates.
    pub fn update(&mut self, setpoint: &Vec3<T>, attitude: &Vec3<T>, rates: &Vec3<T>, dt: T) -> AttitudeTerms<T> {
        let (att, w) = self.delay.push((*attitude, *rates));
        let e = (setpoint - att).map(wrap);
        let rate_setpoint = self.angle_gain.component_mul(&e);
        AttitudeTerms { rate_setpoint, rate: self.rate.update(rate_setpoint - w, dt) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_error_takes_the_short_way_round() {
        assert!((wrap(1.9 * core::f64::consts::PI) + 0.1 * core::f64::consts::PI).abs() < 1e-12);
        let p = AttitudeLoopParams {
            angle_gain: Vec3::repeat(1.0),
            rate: PidParams {
                kp: Vec3::repeat(1.0),
                ki: Vec3::zeros(),
                kd: Vec3::zeros(),
                integral_limit: Vec3::zeros(),
                derivative_filter: 0.0,
                output_limit: Vec3::repeat(10.0),
            },
            delay: 0.0,
        };
        let mut l = AttitudeLoop::<f64, 4>::new(p, 0.01).unwrap();
        let t = l.update(&Vec3::new(0.0, 0.0, 3.0), &Vec3::new(0.0, 0.0, -3.0), &Vec3::zeros(), 0.01);
        assert!(t.rate.output.z < 0.0);
        assert!(AttitudeLoop::<f64, 4>::new(AttitudeLoopParams { delay: 0.05, ..p }, 0.01).is_err());
    }
}
