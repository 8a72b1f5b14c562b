//! The box of commands a plant accepts from outside the simulator (a Python controller, a
//! learning agent): one drone's lowest and highest value of each input variable.

use formation_core::model::KinematicLimits;

use crate::scenario::{AgentConfig, DoubleIntegratorConfig, FixedWingConfig, QuadrotorConfig};

/// Half-width of the force box per unit of weight where neither the controller nor the
/// plant bounds the force (P3's double integrator: "no input bound") [-]: 5 g.
const UNBOUNDED_FORCE_PER_WEIGHT: f64 = 5.0;

/// Standard gravity for that weight where the plant has no gravity of its own [m/s^2].
const STANDARD_GRAVITY: f64 = 9.81;

/// One drone's lowest and highest command, one number per input variable.
pub type CommandBounds = (Vec<f64>, Vec<f64>);

/// The quadrotor's rotor limits: `T in [0, T_max]`, roll and pitch torques within
/// `arm T_max / 2`, yaw within its limit.
pub fn quadrotor(q: &QuadrotorConfig, a: &AgentConfig) -> CommandBounds {
    let t = q.max_thrust(a.mass);
    let rp = q.arm_length * t / 2.0;
    (vec![0.0, -rp, -rp, -q.max_yaw_torque], vec![t, rp, rp, q.max_yaw_torque])
}

/// P1's Table 1 speed and path-angle bounds, with any heading in `[-pi, pi]`.
pub fn kinematic(k: &KinematicLimits<f64>) -> CommandBounds {
    (
        vec![k.min_speed, -std::f64::consts::PI, k.min_path_angle],
        vec![k.max_speed, std::f64::consts::PI, k.max_path_angle],
    )
}

/// P0's fixed-wing: the level-flight lift `m g` widened by the controller's `F_max` (else by
/// one weight) each way on every axis; the controller then clips to trim + `F_max`.
pub fn fixed_wing(p: &FixedWingConfig, a: &AgentConfig, force_limit: Option<f64>) -> CommandBounds {
    let weight = a.mass * p.gravity;
    let half = weight + force_limit.unwrap_or(weight);
    (vec![-half, -half, weight - half], vec![half, half, weight + half])
}

/// The double integrator: `+-F_max`, or [`UNBOUNDED_FORCE_PER_WEIGHT`] weights when nothing
/// bounds the force.
pub fn double_integrator(_: &DoubleIntegratorConfig, a: &AgentConfig, force_limit: Option<f64>) -> CommandBounds {
    let half = force_limit.unwrap_or(UNBOUNDED_FORCE_PER_WEIGHT * a.mass * STANDARD_GRAVITY);
    (vec![-half; 3], vec![half; 3])
}
