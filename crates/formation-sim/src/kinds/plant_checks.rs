//! Each plant kind's checks against the rest of the scenario: the drones start inside the
//! plant's speed envelope, wind only reaches a plant with aerodynamics, and the slung load
//! is carried by its own controller. Each plant kind's [`super::PlantKind::check`] calls its own.

use formation_core::model::KinematicLimits;

use crate::ConfigError;
use crate::plant::quadrotor_slung_load::MAX_SLUNG_DRONES;
use crate::scenario::disturbance_config::WindConfig;
use crate::scenario::slung_load_config::SlungLoadPlantConfig;
use crate::scenario::{
    AgentConfig, ControllerConfig, DoubleIntegratorConfig, FixedWingConfig, FixedWingLoadFactorConfig, QuadrotorConfig,
    Scenario,
};

/// The key of drone `i`'s start speed: `velocity` or `speed`, whichever the file gives.
fn speed_key(i: usize, a: &AgentConfig) -> String {
    format!("agents[{i}].{}", if a.velocity.is_some() { "velocity" } else { "speed" })
}

/// Refuses a start speed above the plant's `max_speed`.
fn check_max_speed(s: &Scenario, max_speed: f64) -> Result<(), ConfigError> {
    for (i, a) in s.agents.iter().enumerate() {
        let speed = a.initial_velocity().norm();
        if speed > max_speed {
            return Err(ConfigError::new(
                speed_key(i, a),
                format!("initial speed {speed:.2} m/s is above the plant's `max_speed` {max_speed} m/s"),
            ));
        }
    }
    Ok(())
}

/// True when the wind section asks for no wind at all.
pub(crate) fn is_calm(wind: &WindConfig) -> bool {
    wind.mean == [0.0; 3] && wind.gusts.is_empty() && wind.turbulence.is_none()
}

/// Refuses any wind for a plant without an air-relative model: `why` says what to give instead.
fn calm_air_only(s: &Scenario, why: &str) -> Result<(), ConfigError> {
    if is_calm(&s.disturbance.wind) { Ok(()) } else { Err(ConfigError::new("disturbance.wind", why)) }
}

/// The message for the plants without aerodynamics.
fn no_aerodynamics(s: &Scenario) -> String {
    format!(
        "the {} has no aerodynamics, so wind cannot act on it: give the disturbance as `forces`",
        s.plant.name().replace('_', " ")
    )
}

/// P0's fixed-wing point mass: every drone starts within `[min_speed, max_speed]`.
pub(super) fn fixed_wing(c: &FixedWingConfig, s: &Scenario) -> Result<(), ConfigError> {
    for (i, a) in s.agents.iter().enumerate() {
        let speed = a.initial_velocity().norm();
        if speed < c.min_speed {
            return Err(ConfigError::new(
                speed_key(i, a),
                format!(
                    "initial speed {speed:.2} m/s is below the plant's `min_speed` {} m/s: the aircraft would stall",
                    c.min_speed
                ),
            ));
        }
    }
    check_max_speed(s, c.max_speed)
}

/// The double integrator: calm air, start speeds up to `max_speed`.
pub(super) fn double_integrator(c: &DoubleIntegratorConfig, s: &Scenario) -> Result<(), ConfigError> {
    calm_air_only(s, &no_aerodynamics(s))?;
    check_max_speed(s, c.max_speed)
}

/// The quadrotor: calm air, start speeds up to `max_speed`.
pub(super) fn quadrotor(c: &QuadrotorConfig, s: &Scenario) -> Result<(), ConfigError> {
    calm_air_only(s, &no_aerodynamics(s))?;
    check_max_speed(s, c.max_speed)
}

/// P2's quadrotors with a slung load: calm air, at most [`MAX_SLUNG_DRONES`] drones, flown by
/// `slung_load_transport`, start speeds up to `max_speed`.
pub(super) fn slung_load(c: &SlungLoadPlantConfig, s: &Scenario) -> Result<(), ConfigError> {
    calm_air_only(s, &no_aerodynamics(s))?;
    if s.agents.len() > MAX_SLUNG_DRONES {
        return Err(ConfigError::new("agents", format!("at most {MAX_SLUNG_DRONES} drones carry one load")));
    }
    if !matches!(s.controller, ControllerConfig::SlungLoadTransport(_)) {
        return Err(ConfigError::new(
            "plant",
            format!("`[plant.quadrotor_slung_load]` is flown by `slung_load_transport`, not `{}`", s.controller.name()),
        ));
    }
    check_max_speed(s, c.max_speed)
}

/// P1's kinematic fixed-wing: calm air, every drone starts within `[V_min, V_max]` and
/// `[gamma_min, gamma_max]` (P1 Table 1).
pub(super) fn kinematic(lim: &KinematicLimits<f64>, s: &Scenario) -> Result<(), ConfigError> {
    calm_air_only(
        s,
        "the kinematic fixed-wing has no aerodynamics, so wind cannot act on it: give input disturbances as `forces`",
    )?;
    for (i, a) in s.agents.iter().enumerate() {
        let k = a.initial_kinematics();
        if k.x < lim.min_speed || k.x > lim.max_speed {
            return Err(ConfigError::new(
                speed_key(i, a),
                format!(
                    "initial speed {} m/s is outside [V_min, V_max] = [{}, {}] m/s",
                    k.x, lim.min_speed, lim.max_speed
                ),
            ));
        }
        if k.z < lim.min_path_angle || k.z > lim.max_path_angle {
            return Err(ConfigError::new(
                format!("agents[{i}].path_angle_deg"),
                "initial path angle is outside [gamma_min, gamma_max]",
            ));
        }
    }
    Ok(())
}

/// P3's fixed-wing: no wind model, every drone starts above `stall_speed` and up to `max_speed`.
pub(super) fn load_factor(c: &FixedWingLoadFactorConfig, s: &Scenario) -> Result<(), ConfigError> {
    calm_air_only(
        s,
        "P3's fixed-wing takes drag along the inertial velocity (no wind model): give disturbances as `forces`",
    )?;
    for (i, a) in s.agents.iter().enumerate() {
        let v = a.initial_velocity().norm();
        if v <= c.stall_speed {
            return Err(ConfigError::new(
                speed_key(i, a),
                format!("initial speed {v:.2} m/s is at or below the plant's `stall_speed` {} m/s", c.stall_speed),
            ));
        }
    }
    check_max_speed(s, c.max_speed)
}
