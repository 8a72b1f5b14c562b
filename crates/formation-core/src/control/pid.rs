//! P4, dual-PID structure (Table 1): a three-axis PID with a clamped integrator and a
//! first-order filtered derivative, `u = kp e + sat(ki int e) + kd (d e/dt)_filtered`, `|u| <= limit`.

use crate::error::{ParamError, non_negative, positive};
use crate::math::{Vec3, clamp};
use crate::real::Real;

/// Gains and limits, per axis (x, y, z or roll, pitch, yaw).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidParams<T: Real> {
    /// proportional gain [output unit / error unit]
    pub kp: Vec3<T>,
    /// integral gain [output unit / (error unit s)]
    pub ki: Vec3<T>,
    /// derivative gain [output unit s / error unit]
    pub kd: Vec3<T>,
    /// the integral term is clamped to `+-integral_limit` [output unit]
    pub integral_limit: Vec3<T>,
    /// time constant of the derivative's first-order filter [s] (0: unfiltered)
    pub derivative_filter: T,
    /// the output is clamped to `+-output_limit` [output unit]
    pub output_limit: Vec3<T>,
}

/// The parameter names of one loop, for errors (`velocity.kp`, `rate.ki`, ...).
pub type PidNames = [&'static str; 6];

/// One update with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidTerms<T: Real> {
    /// `kp e`
    pub p: Vec3<T>,
    /// the clamped integral term
    pub i: Vec3<T>,
    /// the filtered derivative term
    pub d: Vec3<T>,
    /// `p + i + d`, clamped
    pub output: Vec3<T>,
    /// the output or the integral hit its clamp
    pub saturated: bool,
}

/// A three-axis PID.
#[derive(Clone, Copy, Debug)]
pub struct Pid3<T: Real> {
    params: PidParams<T>,
    integral: Vec3<T>,
    previous: Option<Vec3<T>>,
    derivative: Vec3<T>,
}

fn non_negative3<T: Real>(name: &'static str, v: &Vec3<T>) -> Result<(), ParamError> {
    v.iter().try_for_each(|x| non_negative(name, *x).map(|_| ()))
}

impl<T: Real> Pid3<T> {
    /// Gains finite and not negative, limits positive; errors named by `names`
    /// (kp, ki, kd, integral_limit, derivative_filter, output_limit).
    pub fn new(params: PidParams<T>, names: PidNames) -> Result<Self, ParamError> {
        non_negative3(names[0], &params.kp)?;
        non_negative3(names[1], &params.ki)?;
        non_negative3(names[2], &params.kd)?;
        non_negative3(names[3], &params.integral_limit)?;
        non_negative(names[4], params.derivative_filter)?;
        params.output_limit.iter().try_for_each(|x| positive(names[5], *x).map(|_| ()))?;
        Ok(Self { params, integral: Vec3::zeros(), previous: None, derivative: Vec3::zeros() })
    }

    /// One period `dt` [s] with error `e`; a non-finite error leaves the state unchanged
    /// and gives the last integral term alone.
    pub fn update(&mut self, e: Vec3<T>, dt: T) -> PidTerms<T> {
        let p = &self.params;
        if !crate::math::is_finite3(&e) || !dt.is_finite() || dt <= T::zero() {
            return PidTerms {
                p: Vec3::zeros(),
                i: self.integral,
                d: Vec3::zeros(),
                output: self.integral,
                saturated: false,
            };
        }
        let mut saturated = false;
        let mut integral = self.integral + p.ki.component_mul(&e) * dt;
        for k in 0..3 {
            let lim = p.integral_limit[k];
            let c = clamp(integral[k], -lim, lim);
            saturated |= c != integral[k];
            integral[k] = c;
        }
        self.integral = integral;
        let raw = self.previous.map_or(Vec3::zeros(), |prev| (e - prev) / dt);
        self.previous = Some(e);
        let alpha = dt / (p.derivative_filter + dt);
        self.derivative += (raw - self.derivative) * alpha;
        let (pt, dt_) = (p.kp.component_mul(&e), p.kd.component_mul(&self.derivative));
        let mut output = pt + integral + dt_;
        for k in 0..3 {
            let lim = p.output_limit[k];
            let c = clamp(output[k], -lim, lim);
            saturated |= c != output[k];
            output[k] = c;
        }
        PidTerms { p: pt, i: integral, d: dt_, output, saturated }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: PidNames = ["kp", "ki", "kd", "integral_limit", "derivative_filter", "output_limit"];

    fn params() -> PidParams<f64> {
        PidParams {
            kp: Vec3::repeat(1.0),
            ki: Vec3::repeat(10.0),
            kd: Vec3::zeros(),
            integral_limit: Vec3::repeat(0.5),
            derivative_filter: 0.0,
            output_limit: Vec3::repeat(100.0),
        }
    }

    #[test]
    fn integrator_is_clamped() {
        let mut pid = Pid3::new(params(), NAMES).unwrap();
        let mut last = pid.update(Vec3::repeat(1.0), 0.01);
        for _ in 0..100 {
            last = pid.update(Vec3::repeat(1.0), 0.01);
        }
        assert_eq!(last.i, Vec3::repeat(0.5));
        assert!(last.saturated);
    }

    #[test]
    fn filtered_derivative_responds_to_a_ramp_with_a_lag() {
        let mut p = params();
        p.ki = Vec3::zeros();
        p.kp = Vec3::zeros();
        p.kd = Vec3::repeat(1.0);
        p.derivative_filter = 0.1;
        let mut pid = Pid3::new(p, NAMES).unwrap();
        let outs: std::vec::Vec<f64> = (0..200).map(|k| pid.update(Vec3::repeat(k as f64 * 0.01), 0.01).d.x).collect();
        assert!(outs[2] < 0.5, "filtered");
        assert!((outs[199] - 1.0).abs() < 1e-6, "slope 1 reached: {}", outs[199]);
    }

    #[test]
    fn a_non_finite_gain_is_refused_by_name() {
        let mut p = params();
        p.kd.y = f64::INFINITY;
        assert_eq!(Pid3::new(p, NAMES).unwrap_err(), ParamError::NotFinite { name: "kd" });
        let mut p = params();
        p.output_limit.z = 0.0;
        assert_eq!(Pid3::new(p, NAMES).unwrap_err(), ParamError::NotPositive { name: "output_limit" });
    }
}
