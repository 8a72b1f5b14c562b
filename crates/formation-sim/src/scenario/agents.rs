//! The `[[agents]]` array: each drone's mass and initial state.

use formation_core::Vec3;
use serde::{Deserialize, Serialize};

use super::simulation_settings::{finite3, positive};
use crate::ConfigError;

/// The largest start coordinate or formation offset accepted [m]: beyond it a run's
/// distances lose their metre digits to rounding, and no formation of this field spans it.
pub const MAX_START_COORDINATE: f64 = 1e6;

/// The largest start speed accepted [m/s], far above any aircraft the plants model.
pub const MAX_START_SPEED: f64 = 1e4;

/// Refuses a vector with a component beyond [`MAX_START_COORDINATE`].
fn within_reach(key: &str, v: &[f64; 3]) -> Result<(), ConfigError> {
    finite3(key, v)?;
    match v.iter().find(|x| x.abs() > MAX_START_COORDINATE) {
        Some(x) => {
            Err(ConfigError::new(key, format!("{x} m is beyond the {MAX_START_COORDINATE:e} m the simulator accepts")))
        }
        None => Ok(()),
    }
}

/// One drone at the start of the run. The velocity is given either as a vector or as
/// speed, heading and flight-path angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentConfig {
    /// mass `m_i` [kg]
    pub mass: f64,
    /// initial position (x, y, z up) [m]
    pub position: [f64; 3],
    /// initial velocity [m/s]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
    /// initial speed `V` [m/s] (with `heading_deg`, `path_angle_deg`)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// initial heading `chi`, from the x axis towards y [deg]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
    /// initial flight-path angle `gamma`, positive climbing [deg]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_angle_deg: Option<f64>,
    /// formation offset `delta_i` from the virtual leader (P1's `xi_id`, position part) [m]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formation_offset: Option<[f64; 3]>,
}

impl AgentConfig {
    /// Initial position [m].
    pub fn initial_position(&self) -> Vec3<f64> {
        Vec3::from(self.position)
    }

    /// Initial velocity [m/s] (valid after `validate`).
    pub fn initial_velocity(&self) -> Vec3<f64> {
        if let Some(v) = self.velocity {
            return Vec3::from(v);
        }
        let speed = self.speed.unwrap_or(0.0);
        let chi = self.heading_deg.unwrap_or(0.0).to_radians();
        let gamma = self.path_angle_deg.unwrap_or(0.0).to_radians();
        Vec3::new(speed * chi.cos() * gamma.cos(), speed * chi.sin() * gamma.cos(), speed * gamma.sin())
    }

    /// Initial `[V, chi, gamma]` [m/s, rad, rad] (valid after `validate`).
    pub fn initial_kinematics(&self) -> Vec3<f64> {
        if self.velocity.is_some() {
            let v = self.initial_velocity();
            let speed = v.norm();
            let path = if speed > 0.0 { (v.z / speed).clamp(-1.0, 1.0).asin() } else { 0.0 };
            return Vec3::new(speed, v.y.atan2(v.x), path);
        }
        Vec3::new(
            self.speed.unwrap_or(0.0),
            self.heading_deg.unwrap_or(0.0).to_radians(),
            self.path_angle_deg.unwrap_or(0.0).to_radians(),
        )
    }

    /// Formation offset `delta_i` [m] (zero when not given).
    pub fn offset(&self) -> Vec3<f64> {
        Vec3::from(self.formation_offset.unwrap_or([0.0; 3]))
    }

    /// Checks the values; paths are relative to this agent's table.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("mass", self.mass)?;
        within_reach("position", &self.position)?;
        if let Some(o) = &self.formation_offset {
            within_reach("formation_offset", o)?;
        }
        match (self.velocity, self.speed) {
            (Some(v), None) => {
                finite3("velocity", &v)?;
                let speed = Vec3::from(v).norm();
                if speed > MAX_START_SPEED {
                    return Err(ConfigError::new(
                        "velocity",
                        format!("speed {speed:e} m/s is above the {MAX_START_SPEED:e} m/s the simulator accepts"),
                    ));
                }
                if self.heading_deg.is_some() || self.path_angle_deg.is_some() {
                    return Err(ConfigError::new(
                        "velocity",
                        "give either `velocity` or `speed` with angles, not both",
                    ));
                }
            }
            (None, Some(speed)) => {
                if !(speed.is_finite() && speed >= 0.0) {
                    return Err(ConfigError::new("speed", format!("must be finite and not negative, got {speed}")));
                }
                if speed > MAX_START_SPEED {
                    return Err(ConfigError::new(
                        "speed",
                        format!("{speed:e} m/s is above the {MAX_START_SPEED:e} m/s the simulator accepts"),
                    ));
                }
                for (key, angle) in [("heading_deg", self.heading_deg), ("path_angle_deg", self.path_angle_deg)] {
                    if let Some(a) = angle.filter(|a| !a.is_finite()) {
                        return Err(ConfigError::new(key, format!("must be finite, got {a}")));
                    }
                }
                if self.path_angle_deg.is_some_and(|g| g.abs() >= 90.0) {
                    return Err(ConfigError::new("path_angle_deg", "must lie strictly between -90 and 90 degrees"));
                }
            }
            (Some(_), Some(_)) => {
                return Err(ConfigError::new("speed", "give either `velocity` or `speed` with angles, not both"));
            }
            (None, None) => {
                return Err(ConfigError::new("velocity", "missing: give `velocity = [vx, vy, vz]` or `speed`"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn agent() -> AgentConfig {
        AgentConfig {
            mass: 205.0,
            position: [0.0; 3],
            velocity: None,
            speed: Some(60.0),
            heading_deg: Some(90.0),
            path_angle_deg: None,
            formation_offset: None,
        }
    }

    #[test]
    fn speed_and_angles_give_the_velocity_vector() {
        let v = agent().initial_velocity();
        assert!(v.x.abs() < 1e-9 && (v.y - 60.0).abs() < 1e-9 && v.z == 0.0);
    }

    #[test]
    fn bad_values_are_named() {
        assert_eq!(AgentConfig { mass: 0.0, ..agent() }.validate().unwrap_err().path, "mass");
        assert_eq!(AgentConfig { velocity: Some([1.0; 3]), ..agent() }.validate().unwrap_err().path, "speed");
        assert_eq!(AgentConfig { speed: None, heading_deg: None, ..agent() }.validate().unwrap_err().path, "velocity");
        assert_eq!(
            AgentConfig { position: [0.0, f64::NAN, 0.0], ..agent() }.validate().unwrap_err().path,
            "position[1]"
        );
    }
}
