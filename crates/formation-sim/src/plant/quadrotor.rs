//! P2, P4: the quadrotor rigid body (Newton-Euler, ZYX Euler angles, no motor dynamics:
//! thrust and torques act the instant they are commanded, clamped to what four rotors on
//! arms of `arm_length` can give):
//! `p' = v`, `m v' = R(phi, theta, psi) [0, 0, T] - m g e_z + d`,
//! `(phi, theta, psi)' = W(phi, theta) omega`, `J omega' = tau - omega x J omega`.
//! No aerodynamic drag, so wind does not act on it (disturbances are given as forces).

use formation_core::{Actuation, OwnState, Vec3};

use super::AgentModel;
use crate::scenario::{AgentConfig, QuadrotorConfig};

/// One quadrotor.
#[derive(Clone, Debug, PartialEq)]
pub struct Quadrotor {
    /// mass [kg]
    pub mass: f64,
    /// principal moments of inertia `(I_xx, I_yy, I_zz)` [kg m^2]
    pub inertia: Vec3<f64>,
    /// rotor arm length (centre to rotor) [m]
    pub arm_length: f64,
    /// largest collective thrust [N]
    pub max_thrust: f64,
    /// largest yaw torque (rotor drag) [N m]
    pub max_yaw_torque: f64,
    /// gravity [m/s^2]
    pub gravity: f64,
    /// initial position [m]
    pub position: Vec3<f64>,
    /// initial velocity [m/s]
    pub velocity: Vec3<f64>,
    /// initial (roll, pitch, yaw) [rad]
    pub attitude: Vec3<f64>,
    /// above this speed the run is taken as diverged [m/s]
    pub max_speed: f64,
    /// beyond this roll or pitch the run is taken as diverged (Euler angles near 90 deg are singular) [rad]
    pub max_tilt: f64,
}

impl Quadrotor {
    /// Thrust and torques as the rotors realise them: `T in [0, T_max]`, roll and pitch
    /// torques within `arm_length T_max / 2` (two rotors from zero to full), yaw within its limit.
    pub fn realised(&self, input: &Actuation<f64>) -> (f64, Vec3<f64>) {
        match input {
            Actuation::ThrustTorque { thrust, torque } => {
                let t = thrust.clamp(0.0, self.max_thrust);
                let rp = self.arm_length * self.max_thrust / 2.0;
                let y = self.max_yaw_torque;
                (t, Vec3::new(torque.x.clamp(-rp, rp), torque.y.clamp(-rp, rp), torque.z.clamp(-y, y)))
            }
            // other kinds are refused at validation for this plant
            _ => (0.0, Vec3::zeros()),
        }
    }
}

impl QuadrotorConfig {
    /// The quadrotor of one agent: its velocity as given, level, yaw along its heading.
    pub fn quadrotor(&self, a: &AgentConfig) -> Quadrotor {
        Quadrotor {
            mass: a.mass,
            inertia: Vec3::from(self.inertia),
            arm_length: self.arm_length,
            max_thrust: self.max_thrust(a.mass),
            max_yaw_torque: self.max_yaw_torque,
            gravity: self.gravity,
            position: a.initial_position(),
            velocity: a.initial_velocity(),
            attitude: Vec3::new(0.0, 0.0, a.heading_deg.unwrap_or(0.0).to_radians()),
            max_speed: self.max_speed,
            max_tilt: self.max_tilt_deg.to_radians(),
        }
    }
}

/// Body z axis in the inertial frame for ZYX Euler angles.
pub fn body_z(phi: f64, theta: f64, psi: f64) -> Vec3<f64> {
    Vec3::new(
        psi.cos() * theta.sin() * phi.cos() + psi.sin() * phi.sin(),
        psi.sin() * theta.sin() * phi.cos() - psi.cos() * phi.sin(),
        theta.cos() * phi.cos(),
    )
}

impl AgentModel for Quadrotor {
    const STATE_LEN: usize = 12;
    const NAME: &'static str = "quadrotor";

    fn initial_state(&self) -> Vec<f64> {
        let (p, v, a) = (self.position, self.velocity, self.attitude);
        vec![p.x, p.y, p.z, v.x, v.y, v.z, a.x, a.y, a.z, 0.0, 0.0, 0.0]
    }

    fn derivative(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>, _wind: Vec3<f64>, dx: &mut [f64]) {
        let (thrust, tau) = self.realised(input);
        let (phi, theta, psi) = (x[6], x[7], x[8]);
        let w = Vec3::new(x[9], x[10], x[11]);
        let a = body_z(phi, theta, psi) * (thrust / self.mass) - Vec3::new(0.0, 0.0, self.gravity) + force / self.mass;
        dx[..3].copy_from_slice(&x[3..6]);
        dx[3] = a.x;
        dx[4] = a.y;
        dx[5] = a.z;
        let (sp, cp, tt, ct) = (phi.sin(), phi.cos(), theta.tan(), theta.cos());
        dx[6] = w.x + sp * tt * w.y + cp * tt * w.z;
        dx[7] = cp * w.y - sp * w.z;
        dx[8] = (sp * w.y + cp * w.z) / ct;
        let j = self.inertia;
        let jw = j.component_mul(&w);
        let dw = (tau - w.cross(&jw)).component_div(&j);
        dx[9] = dw.x;
        dx[10] = dw.y;
        dx[11] = dw.z;
    }

    fn own_state(&self, x: &[f64]) -> OwnState<f64> {
        OwnState {
            position: Vec3::new(x[0], x[1], x[2]),
            velocity: Vec3::new(x[3], x[4], x[5]),
            attitude: Vec3::new(x[6], x[7], x[8]),
            angular_rate: Vec3::new(x[9], x[10], x[11]),
        }
    }

    fn unknown_force(&self, _x: &[f64], _input: &Actuation<f64>, force: Vec3<f64>, _wind: Vec3<f64>) -> Vec3<f64> {
        force
    }

    fn fault(&self, x: &[f64]) -> Option<String> {
        let speed = Vec3::new(x[3], x[4], x[5]).norm();
        if speed > self.max_speed {
            Some(format!("speed {speed:.1} m/s exceeds {} m/s: the run diverged", self.max_speed))
        } else if x[6].abs() > self.max_tilt || x[7].abs() > self.max_tilt {
            Some(format!(
                "roll {:.1} deg or pitch {:.1} deg beyond {:.0} deg: the quadrotor lost its attitude",
                x[6].to_degrees(),
                x[7].to_degrees(),
                self.max_tilt.to_degrees()
            ))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drone() -> Quadrotor {
        Quadrotor {
            mass: 0.25,
            inertia: Vec3::repeat(1.04e-3),
            arm_length: 0.1,
            max_thrust: 4.905,
            max_yaw_torque: 0.05,
            gravity: 9.81,
            position: Vec3::zeros(),
            velocity: Vec3::new(36.0, 0.0, 0.0),
            attitude: Vec3::zeros(),
            max_speed: 100.0,
            max_tilt: 1.4,
        }
    }

    #[test]
    fn hover_thrust_holds_a_level_drone() {
        let q = drone();
        let mut dx = [0.0; 12];
        let hover = Actuation::ThrustTorque { thrust: 0.25 * 9.81, torque: Vec3::zeros() };
        q.derivative(&q.initial_state(), &hover, Vec3::zeros(), Vec3::new(5.0, 0.0, 0.0), &mut dx);
        assert!(dx[3..].iter().all(|v| v.abs() < 1e-12), "{dx:?}");
        assert_eq!(dx[0], 36.0);
    }

    #[test]
    fn roll_torque_spins_about_x_over_the_inertia_and_is_clamped() {
        let q = drone();
        let mut dx = [0.0; 12];
        let u = Actuation::ThrustTorque { thrust: 1.0, torque: Vec3::new(1e-3, 0.0, 0.0) };
        q.derivative(&q.initial_state(), &u, Vec3::zeros(), Vec3::zeros(), &mut dx);
        assert!((dx[9] - 1e-3 / 1.04e-3).abs() < 1e-9);
        let (_, tau) = q.realised(&Actuation::ThrustTorque { thrust: 99.0, torque: Vec3::new(5.0, -5.0, 5.0) });
        assert!((tau.x - 0.1 * 4.905 / 2.0).abs() < 1e-12 && tau.z == 0.05);
    }
}
