//! P1, section 2.1 and Table 1: the kinematic fixed-wing with first-order lags,
//! `x' = V cos(gamma) cos(chi)`, `y' = V cos(gamma) sin(chi)`, `h' = V sin(gamma)`,
//! `V' = k_V (V^c - V)`, `chi' = k_chi (chi^c - chi)`, `gamma' = k_gamma (gamma^c - gamma)`,
//! with every limit of Table 1 enforced (z up: `h` is the altitude).
//!
//! Order of the limits: the commanded speed and path angle (plus any input disturbance) are
//! clamped to `[V_min, V_max]` and `[gamma_min, gamma_max]`; then `|V'| <= a_max` and
//! `|chi'|, |gamma'| <= omega_max`. A first-order lag towards a target inside the bounds never
//! leaves them, so `V` and `gamma` stay inside too. The heading error is wrapped to `(-pi, pi]`.
//!
//! Disturbances: the world's "force" of a drone is read, for this plant, as the input
//! disturbance `d_i = [d_V, d_chi, d_gamma]` added to the commands (P1 section 5.4) [m/s, rad, rad];
//! wind is not modelled (refused at validation).

use formation_core::model::{KinematicLimits, velocity_of, wrap_angle};
use formation_core::{Actuation, OwnState, Vec3};
use serde::Serialize;

use super::AgentModel;

/// One kinematic fixed-wing aircraft.
#[derive(Clone, Debug, PartialEq)]
pub struct KinematicFixedWing {
    /// lags and Table 1 limits
    pub limits: KinematicLimits<f64>,
    /// initial position [m]
    pub position: Vec3<f64>,
    /// initial `[V, chi, gamma]` [m/s, rad, rad]
    pub kinematics: Vec3<f64>,
}

/// Which Table 1 limits are active at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct LimitActivity {
    /// the speed target is held at `V_min`
    pub speed_min: bool,
    /// the speed target is held at `V_max`
    pub speed_max: bool,
    /// `|V'| = a_max`
    pub acceleration: bool,
    /// the path-angle target is held at `gamma_min`
    pub path_min: bool,
    /// the path-angle target is held at `gamma_max`
    pub path_max: bool,
    /// `|chi'| = omega_max`
    pub heading_rate: bool,
    /// `|gamma'| = omega_max`
    pub path_rate: bool,
}

impl LimitActivity {
    /// The flags in the order of [`LIMIT_NAMES`].
    pub fn as_array(&self) -> [bool; 7] {
        [
            self.speed_min,
            self.speed_max,
            self.acceleration,
            self.path_min,
            self.path_max,
            self.heading_rate,
            self.path_rate,
        ]
    }
}

/// Names of the limits, as in the summary.
pub const LIMIT_NAMES: [&str; 7] =
    ["speed_min", "speed_max", "acceleration", "path_min", "path_max", "heading_rate", "path_rate"];

/// The rates `[V', chi', gamma']` of state `x` under `input` plus disturbance `d`, and which limits act.
fn rates(l: &KinematicLimits<f64>, x: &[f64], input: &Actuation<f64>, d: Vec3<f64>) -> (Vec3<f64>, LimitActivity) {
    let (v, chi, gamma) = (x[3], x[4], x[5]);
    let u = match input {
        Actuation::SpeedHeadingPath(u) => *u,
        // other kinds cannot be realised: hold the current state (refused at validation)
        _ => Vec3::new(v, chi, gamma),
    } + d;
    let mut a = LimitActivity::default();
    let v_target = u.x.clamp(l.min_speed, l.max_speed);
    a.speed_min = u.x <= l.min_speed;
    a.speed_max = u.x >= l.max_speed;
    let g_target = u.z.clamp(l.min_path_angle, l.max_path_angle);
    a.path_min = u.z <= l.min_path_angle;
    a.path_max = u.z >= l.max_path_angle;
    let v_dot = l.k_speed * (v_target - v);
    let chi_dot = l.k_heading * wrap_angle(u.y - chi);
    let g_dot = l.k_path * (g_target - gamma);
    a.acceleration = v_dot.abs() >= l.max_acceleration;
    a.heading_rate = chi_dot.abs() >= l.max_rate;
    a.path_rate = g_dot.abs() >= l.max_rate;
    let r = Vec3::new(
        v_dot.clamp(-l.max_acceleration, l.max_acceleration),
        chi_dot.clamp(-l.max_rate, l.max_rate),
        g_dot.clamp(-l.max_rate, l.max_rate),
    );
    (r, a)
}

impl KinematicFixedWing {
    /// The limits active at state `x` (one agent) under `input` with input disturbance `d`.
    pub fn limit_activity(&self, x: &[f64], input: &Actuation<f64>, d: Vec3<f64>) -> LimitActivity {
        rates(&self.limits, x, input, d).1
    }
}

impl AgentModel for KinematicFixedWing {
    const STATE_LEN: usize = 6;
    const NAME: &'static str = "kinematic_fixed_wing";
    const ATTITUDE: super::AttitudeAngles = super::AttitudeAngles::Path;

    fn initial_state(&self) -> Vec<f64> {
        let (p, k) = (self.position, self.kinematics);
        vec![p.x, p.y, p.z, k.x, k.y, k.z]
    }

    fn derivative(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>, _wind: Vec3<f64>, dx: &mut [f64]) {
        let vel = velocity_of(x[3], x[4], x[5]);
        let (r, _) = rates(&self.limits, x, input, force);
        dx[0] = vel.x;
        dx[1] = vel.y;
        dx[2] = vel.z;
        dx[3] = r.x;
        dx[4] = r.y;
        dx[5] = r.z;
    }

    fn own_state(&self, x: &[f64]) -> OwnState<f64> {
        OwnState {
            position: Vec3::new(x[0], x[1], x[2]),
            velocity: velocity_of(x[3], x[4], x[5]),
            attitude: Vec3::new(0.0, x[5], wrap_angle(x[4])),
            angular_rate: Vec3::zeros(),
        }
    }

    /// The input disturbance `d_i` itself (it is what the plant adds to the commands).
    fn unknown_force(&self, _x: &[f64], _input: &Actuation<f64>, force: Vec3<f64>, _wind: Vec3<f64>) -> Vec3<f64> {
        force
    }

    fn fault(&self, x: &[f64]) -> Option<String> {
        let slack = 1e-6;
        let l = &self.limits;
        if x[3] < l.min_speed - slack || x[3] > l.max_speed + slack {
            Some(format!("speed {} m/s left [{}, {}] m/s", x[3], l.min_speed, l.max_speed))
        } else if x[5] < l.min_path_angle - slack || x[5] > l.max_path_angle + slack {
            Some(format!("path angle {} rad left its bounds", x[5]))
        } else {
            None
        }
    }

    fn limits(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>) -> Option<LimitActivity> {
        Some(self.limit_activity(x, input, force))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane() -> KinematicFixedWing {
        KinematicFixedWing {
            limits: KinematicLimits::default(),
            position: Vec3::zeros(),
            kinematics: Vec3::new(30.0, 0.0, 0.0),
        }
    }

    #[test]
    fn small_commands_follow_the_first_order_lags() {
        let p = plane();
        let mut dx = [0.0; 6];
        let u = Actuation::SpeedHeadingPath(Vec3::new(32.0, 0.1, 0.05));
        p.derivative(&p.initial_state(), &u, Vec3::zeros(), Vec3::zeros(), &mut dx);
        assert!((dx[0] - 30.0).abs() < 1e-12 && dx[1].abs() < 1e-12);
        assert!((dx[3] - 2.0).abs() < 1e-12 && (dx[4] - 0.06).abs() < 1e-12 && (dx[5] - 0.04).abs() < 1e-12);
        assert_eq!(p.limit_activity(&p.initial_state(), &u, Vec3::zeros()), LimitActivity::default());
    }

    #[test]
    fn every_table_1_limit_is_enforced_and_reported() {
        let p = plane();
        let mut dx = [0.0; 6];
        let u = Actuation::SpeedHeadingPath(Vec3::new(80.0, 3.0, 1.2));
        p.derivative(&p.initial_state(), &u, Vec3::zeros(), Vec3::zeros(), &mut dx);
        assert_eq!((dx[3], dx[4], dx[5]), (7.0, 0.2, 0.2));
        let a = p.limit_activity(&p.initial_state(), &u, Vec3::zeros());
        assert!(a.speed_max && a.acceleration && a.heading_rate && a.path_rate && a.path_max);
        // at V_max a command above it holds the speed
        let x = [0.0, 0.0, 0.0, 50.0, 0.0, 0.0];
        p.derivative(&x, &u, Vec3::zeros(), Vec3::zeros(), &mut dx);
        assert_eq!(dx[3], 0.0);
        let low = Actuation::SpeedHeadingPath(Vec3::new(5.0, 0.0, -2.0));
        let a = p.limit_activity(&x, &low, Vec3::zeros());
        assert!(a.speed_min && a.path_min);
    }

    #[test]
    fn the_input_disturbance_adds_to_the_commands() {
        let p = plane();
        let mut dx = [0.0; 6];
        let u = Actuation::SpeedHeadingPath(Vec3::new(30.0, 0.0, 0.0));
        p.derivative(&p.initial_state(), &u, Vec3::new(0.3, 0.03, 0.01), Vec3::zeros(), &mut dx);
        assert!((dx[3] - 0.3).abs() < 1e-12 && (dx[4] - 0.018).abs() < 1e-12 && (dx[5] - 0.008).abs() < 1e-12);
    }
}
