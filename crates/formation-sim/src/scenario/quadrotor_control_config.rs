//! P4's controller tables, `[controller.cascade_pid]` and `[controller.delay_synchronization]`,
//! and the shared reference (setpoint schedule and super-elliptic formation) they carry.

use formation_core::Vec3;
use formation_core::control::attitude_loop::AttitudeLoopParams;
use formation_core::control::{CascadePidParams, DelaySynchronizationParams, PidParams};
use formation_core::formation::{FormationReferenceParams, SuperEllipseParams};
use formation_core::signal::Schedule;
use serde::{Deserialize, Serialize};

/// Keyframes `[[t, value], ...]` of a piecewise-linear command [s, unit].
pub type Keyframes = Vec<[f64; 2]>;

fn zero_frames() -> Keyframes {
    vec![[0.0, 0.0]]
}

/// The formation reference every drone holds on board (mission data).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceConfig {
    /// centre at t = 0 [m]
    pub centre: [f64; 3],
    /// commanded speed of the centre [[s, m/s]]
    #[serde(default = "zero_frames")]
    pub speed: Keyframes,
    /// commanded heading (yaw) [[s, deg]]
    #[serde(default = "zero_frames")]
    pub heading_deg: Keyframes,
    /// commanded flight-path angle (pitch) [[s, deg]]
    #[serde(default = "zero_frames")]
    pub path_angle_deg: Keyframes,
    /// the super-elliptic shape; absent: every drone flies the centre
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<SuperEllipseConfig>,
}

/// P4's super-ellipse `x_i = a sgn(cos alpha_i)|cos alpha_i|^m`, `y_i = b sgn(sin alpha_i)|sin alpha_i|^m`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuperEllipseConfig {
    /// semi-axis a(t) [[s, m]]
    pub a: Keyframes,
    /// semi-axis b(t) [[s, m]]
    pub b: Keyframes,
    /// shape exponent m(t) [[s, -]]
    pub exponent: Keyframes,
    /// phase alpha_i(0) of each agent [deg]; default 360 i / n
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phases_deg: Option<Vec<f64>>,
    /// rate of the phases [deg/s]
    #[serde(default)]
    pub phase_rate_deg: f64,
}

/// A three-axis PID (P4 Table 1 rows).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidConfig {
    /// proportional gains
    pub kp: [f64; 3],
    /// integral gains
    pub ki: [f64; 3],
    /// derivative gains
    pub kd: [f64; 3],
    /// clamp of the integral term [output unit]
    pub integral_limit: [f64; 3],
    /// derivative filter time constant [s]
    pub derivative_filter: f64,
    /// clamp of the output [output unit]
    pub output_limit: [f64; 3],
}

/// The attitude loop (P4 Table 1 angle and rate rows).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeConfig {
    /// angle P gains (roll, pitch, yaw) [1/s]
    pub angle_gain: [f64; 3],
    /// rate PID to torque [N m s/rad]
    pub rate: PidConfig,
}

/// `[controller.cascade_pid]`: P4's dual-PID quadrotor controller, uncompensated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CascadePidConfig {
    /// position P gains `C1` [1/s]
    pub position_gain: [f64; 3],
    /// velocity PID `C2`, output in g
    pub velocity: PidConfig,
    /// attitude loop `C3`, `C4`
    pub attitude: AttitudeConfig,
    /// delay on the position/velocity measurement [s]
    #[serde(default)]
    pub position_delay: f64,
    /// delay on the attitude/rate measurement [s]
    #[serde(default)]
    pub attitude_delay: f64,
    /// largest commanded tilt [deg]
    #[serde(default = "max_tilt_deg")]
    pub max_tilt_deg: f64,
    /// the setpoints
    pub reference: ReferenceConfig,
}

/// `[controller.delay_synchronization]`: P4's synchronisation law with delay compensation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DelaySynchronizationConfig {
    /// `lambda1` [N s/m]
    pub lambda1: [f64; 3],
    /// `lambda2` [N/m]
    pub lambda2: [f64; 3],
    /// `lambda3` [N/m]
    pub lambda3: [f64; 3],
    /// `chi` in (0, 1)
    pub chi: f64,
    /// clamp of `int (xi_i - xi_{i-1})` [m s]
    #[serde(default = "sync_integral_limit")]
    pub sync_integral_limit: f64,
    /// window of that integral [s] (P4's `int_0^1` read as the last 1 s, R5)
    #[serde(default = "sync_window")]
    pub sync_window: f64,
    /// filter of the derivative in `eta'` [s]
    #[serde(default = "derivative_filter")]
    pub derivative_filter: f64,
    /// predict the state across the loop delay (reading R6); false: the law on delayed data alone
    #[serde(default = "yes")]
    pub predict: bool,
    /// attitude loop realising the force
    pub attitude: AttitudeConfig,
    /// delay on the position/velocity measurement [s]
    #[serde(default)]
    pub position_delay: f64,
    /// delay on the attitude/rate measurement [s]
    #[serde(default)]
    pub attitude_delay: f64,
    /// largest commanded tilt [deg]
    #[serde(default = "max_tilt_deg")]
    pub max_tilt_deg: f64,
    /// the formation
    pub reference: ReferenceConfig,
}

fn max_tilt_deg() -> f64 {
    35.0
}
fn sync_integral_limit() -> f64 {
    10.0
}
fn sync_window() -> f64 {
    1.0
}
fn derivative_filter() -> f64 {
    0.05
}
fn yes() -> bool {
    true
}

fn schedule(name: &'static str, frames: &[[f64; 2]], scale: f64) -> Result<Schedule<f64>, formation_core::ParamError> {
    let scaled: Vec<[f64; 2]> = frames.iter().map(|f| [f[0], f[1] * scale]).collect();
    Schedule::new(name, &scaled)
}

impl ReferenceConfig {
    /// The reference of agent `i` of `n`.
    pub fn params(&self, i: usize, n: usize) -> Result<FormationReferenceParams<f64>, formation_core::ParamError> {
        let deg = 1f64.to_radians();
        let shape = match &self.shape {
            None => None,
            Some(s) => Some(SuperEllipseParams {
                a: schedule("a", &s.a, 1.0)?,
                b: schedule("b", &s.b, 1.0)?,
                exponent: schedule("exponent", &s.exponent, 1.0)?,
                phase: s.phases_deg.as_ref().and_then(|p| p.get(i).copied()).unwrap_or(360.0 * i as f64 / n as f64)
                    * deg,
                phase_rate: s.phase_rate_deg * deg,
            }),
        };
        Ok(FormationReferenceParams {
            centre: Vec3::from(self.centre),
            speed: schedule("speed", &self.speed, 1.0)?,
            heading: schedule("heading_deg", &self.heading_deg, deg)?,
            path_angle: schedule("path_angle_deg", &self.path_angle_deg, deg)?,
            shape,
        })
    }
}

impl PidConfig {
    /// As the core's parameters.
    pub fn params(&self) -> PidParams<f64> {
        PidParams {
            kp: Vec3::from(self.kp),
            ki: Vec3::from(self.ki),
            kd: Vec3::from(self.kd),
            integral_limit: Vec3::from(self.integral_limit),
            derivative_filter: self.derivative_filter,
            output_limit: Vec3::from(self.output_limit),
        }
    }
}

impl AttitudeConfig {
    /// As the core's parameters with the delay `delay` [s].
    pub fn params(&self, delay: f64) -> AttitudeLoopParams<f64> {
        AttitudeLoopParams { angle_gain: Vec3::from(self.angle_gain), rate: self.rate.params(), delay }
    }
}

/// The airframe numbers a controller needs: mass [kg], gravity [m/s^2], largest thrust [N].
#[derive(Clone, Copy, Debug)]
pub struct Airframe {
    /// mass [kg]
    pub mass: f64,
    /// gravity [m/s^2]
    pub gravity: f64,
    /// largest collective thrust [N]
    pub max_thrust: f64,
    /// control period [s]
    pub period: f64,
}

impl CascadePidConfig {
    /// The core parameters of agent `i` of `n`.
    pub fn params(
        &self,
        i: usize,
        n: usize,
        air: Airframe,
    ) -> Result<CascadePidParams<f64>, formation_core::ParamError> {
        Ok(CascadePidParams {
            reference: self.reference.params(i, n)?,
            mass: air.mass,
            gravity: air.gravity,
            position_gain: Vec3::from(self.position_gain),
            velocity: self.velocity.params(),
            attitude: self.attitude.params(self.attitude_delay),
            position_delay: self.position_delay,
            period: air.period,
            max_tilt: self.max_tilt_deg.to_radians(),
            max_thrust: air.max_thrust,
        })
    }
}

impl DelaySynchronizationConfig {
    /// The core parameters of agent `i` of `n`; agents are chained in index order on a ring.
    pub fn params(
        &self,
        i: usize,
        n: usize,
        air: Airframe,
    ) -> Result<DelaySynchronizationParams<f64>, formation_core::ParamError> {
        let (previous, next) = match n {
            0 | 1 => (None, None),
            2 => (None, Some((1 - i) as u16)),
            _ => (Some(((i + n - 1) % n) as u16), Some(((i + 1) % n) as u16)),
        };
        Ok(DelaySynchronizationParams {
            reference: self.reference.params(i, n)?,
            mass: air.mass,
            gravity: air.gravity,
            lambda1: Vec3::from(self.lambda1),
            lambda2: Vec3::from(self.lambda2),
            lambda3: Vec3::from(self.lambda3),
            chi: self.chi,
            sync_integral_limit: self.sync_integral_limit,
            sync_window: self.sync_window,
            derivative_filter: self.derivative_filter,
            previous,
            next,
            attitude: self.attitude.params(self.attitude_delay),
            position_delay: self.position_delay,
            predict: self.predict,
            period: air.period,
            max_tilt: self.max_tilt_deg.to_radians(),
            max_thrust: air.max_thrust,
        })
    }
}

/// The scenario key (below the controller's table) of a core parameter name.
pub fn key_of(name: &str) -> String {
    match name {
        "a" | "b" | "exponent" | "phase" | "phase_rate" => format!("reference.shape.{name}"),
        "centre" | "speed" | "heading_deg" | "path_angle_deg" => format!("reference.{name}"),
        "angle_gain" => "attitude.angle_gain".to_string(),
        n if n.starts_with("rate.") => format!("attitude.{n}"),
        "max_tilt" => "max_tilt_deg".to_string(),
        n => n.to_string(),
    }
}
