//! P4, experiment section: the formation's reference, mission data each drone holds on
//! board: a centre flown at commanded speed `V(t)`, yaw (heading) `psi(t)` and pitch
//! (flight-path angle) `gamma(t)`, plus this drone's slot on a super-ellipse about it.

use crate::error::ParamError;
use crate::math::Vec3;
use crate::real::Real;
use crate::signal::Schedule;

use super::super_ellipse::{SuperEllipse, SuperEllipseParams};

/// The reference of one drone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FormationReferenceParams<T: Real> {
    /// centre of the formation at t = 0 [m]
    pub centre: Vec3<T>,
    /// commanded speed of the centre `V(t)` [m/s]
    pub speed: Schedule<T>,
    /// commanded heading (yaw) `psi(t)`, from x towards y [rad]
    pub heading: Schedule<T>,
    /// commanded flight-path (pitch) angle `gamma(t)`, positive climbing [rad]
    pub path_angle: Schedule<T>,
    /// the drone's slot on the shape; `None`: the drone flies the centre itself
    pub shape: Option<SuperEllipseParams<T>>,
}

/// The reference at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferencePoint<T: Real> {
    /// `p_hat_i` [m]
    pub position: Vec3<T>,
    /// `dp_hat_i/dt` [m/s]
    pub velocity: Vec3<T>,
    /// `d^2 p_hat_i/dt^2` [m/s^2]
    pub acceleration: Vec3<T>,
    /// yaw setpoint: the commanded heading [rad]
    pub yaw: T,
    /// diagonal of P4's `c_i` [-]
    pub scale: Vec3<T>,
    /// diagonal of `dc_i/dt` [1/s]
    pub scale_rate: Vec3<T>,
}

/// The reference generator: the centre is integrated on board, tick by tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FormationReference<T: Real> {
    params: FormationReferenceParams<T>,
    shape: Option<SuperEllipse<T>>,
    centre: Vec3<T>,
}

impl<T: Real> FormationReference<T> {
    /// Checks the centre and the shape.
    pub fn new(params: FormationReferenceParams<T>) -> Result<Self, ParamError> {
        if !crate::math::is_finite3(&params.centre) {
            return Err(ParamError::NotFinite { name: "centre" });
        }
        let shape = match params.shape {
            Some(s) => Some(SuperEllipse::new(s)?),
            None => None,
        };
        Ok(Self { params, shape, centre: params.centre })
    }

    /// Velocity and acceleration of the centre at `t`.
    fn centre_motion(&self, t: T) -> (Vec3<T>, Vec3<T>) {
        let p = &self.params;
        let ((v, dv), (psi, dpsi), (g, dg)) = (p.speed.eval(t), p.heading.eval(t), p.path_angle.eval(t));
        let dir = Vec3::new(g.cos() * psi.cos(), g.cos() * psi.sin(), g.sin());
        let d_psi = Vec3::new(-g.cos() * psi.sin(), g.cos() * psi.cos(), T::zero());
        let d_g = Vec3::new(-g.sin() * psi.cos(), -g.sin() * psi.sin(), g.cos());
        (dir * v, dir * dv + (d_psi * dpsi + d_g * dg) * v)
    }

    /// The reference at `t` (the centre as integrated so far).
    pub fn sample(&self, t: T) -> ReferencePoint<T> {
        let (vc, ac) = self.centre_motion(t);
        let (offset, doffset, ddoffset, scale, scale_rate) = match &self.shape {
            Some(s) => {
                let (o, d, dd) = s.offset_derivatives(t);
                let (c, dc) = s.scaling(t);
                (o, d, dd, c, dc)
            }
            None => (Vec3::zeros(), Vec3::zeros(), Vec3::zeros(), Vec3::repeat(T::one()), Vec3::zeros()),
        };
        ReferencePoint {
            position: self.centre + offset,
            velocity: vc + doffset,
            acceleration: ac + ddoffset,
            yaw: self.params.heading.eval(t).0,
            scale,
            scale_rate,
        }
    }

    /// Moves the centre from `t` to `t + dt` (midpoint rule).
    pub fn advance(&mut self, t: T, dt: T) {
        let half = dt / (T::one() + T::one());
        self.centre += self.centre_motion(t + half).0 * dt;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_flies_the_commanded_speed_and_heading() {
        let params = FormationReferenceParams {
            centre: Vec3::zeros(),
            speed: Schedule::constant(36.0),
            heading: Schedule::constant(43.0_f64.to_radians()),
            path_angle: Schedule::constant(0.0),
            shape: None,
        };
        let mut r = FormationReference::new(params).unwrap();
        for k in 0..1000 {
            r.advance(k as f64 * 0.01, 0.01);
        }
        let p = r.sample(10.0);
        assert!((p.position.norm() - 360.0).abs() < 1e-9);
        assert!((p.position.y.atan2(p.position.x) - 43.0_f64.to_radians()).abs() < 1e-12);
        assert!(p.acceleration.norm() < 1e-12);
    }
}
