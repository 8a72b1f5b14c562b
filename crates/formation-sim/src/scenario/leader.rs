//! The `[leader]` section: P1's virtual leader, flying straight at constant speed, heading and
//! path angle, and the drones pinned to it (the only ones that receive its state).

use formation_core::model::velocity_of;
use formation_core::{LeaderReading, Vec3};
use serde::{Deserialize, Serialize};

use super::simulation_settings::{finite3, positive};
use crate::ConfigError;

/// A virtual leader `xi_d^L(t)` and its direct links.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeaderConfig {
    /// initial position (x, y, z up) [m]
    pub position: [f64; 3],
    /// speed `V_L` [m/s]
    pub speed: f64,
    /// heading `chi_L`, from the x axis towards y [deg]
    #[serde(default)]
    pub heading_deg: f64,
    /// flight-path angle `gamma_L`, positive climbing [deg]
    #[serde(default)]
    pub path_angle_deg: f64,
    /// the drones with a direct link to the leader (P1's set `L`), by index
    pub pinned: Vec<usize>,
}

impl LeaderConfig {
    /// The leader's state at time `t` [s].
    pub fn at(&self, t: f64) -> LeaderReading<f64> {
        let (chi, gamma) = (self.heading_deg.to_radians(), self.path_angle_deg.to_radians());
        let v = velocity_of(self.speed, chi, gamma);
        LeaderReading {
            position: Vec3::from(self.position) + v * t,
            speed: self.speed,
            heading: chi,
            path_angle: gamma,
        }
    }

    /// Whether drone `i` is pinned.
    pub fn is_pinned(&self, i: usize) -> bool {
        self.pinned.contains(&i)
    }

    /// Checks values for `n` agents; paths are relative to `[leader]`.
    pub fn validate(&self, n: usize) -> Result<(), ConfigError> {
        finite3("position", &self.position)?;
        positive("speed", self.speed)?;
        for (k, a) in [("heading_deg", self.heading_deg), ("path_angle_deg", self.path_angle_deg)] {
            if !a.is_finite() {
                return Err(ConfigError::new(k, format!("must be finite, got {a}")));
            }
        }
        if self.path_angle_deg.abs() >= 90.0 {
            return Err(ConfigError::new("path_angle_deg", "must lie strictly between -90 and 90 degrees"));
        }
        if self.pinned.is_empty() {
            return Err(ConfigError::new(
                "pinned",
                "no drone is pinned to the leader: at least one drone must receive its state (P1's set L)",
            ));
        }
        for (k, &i) in self.pinned.iter().enumerate() {
            if i >= n {
                return Err(ConfigError::new(
                    format!("pinned[{k}]"),
                    format!("agent index {i} out of range: the scenario has {n} agents"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leader() -> LeaderConfig {
        LeaderConfig { position: [800.0; 3], speed: 27.0, heading_deg: 90.0, path_angle_deg: 0.0, pinned: vec![0, 4] }
    }

    #[test]
    fn the_leader_flies_straight() {
        let l = leader().at(10.0);
        assert!((l.position.y - 1070.0).abs() < 1e-9 && (l.position.x - 800.0).abs() < 1e-9);
    }

    #[test]
    fn an_empty_pinned_set_is_refused() {
        let e = LeaderConfig { pinned: vec![], ..leader() }.validate(5).unwrap_err();
        assert_eq!(e.path, "pinned");
        assert_eq!(LeaderConfig { pinned: vec![7], ..leader() }.validate(5).unwrap_err().path, "pinned[0]");
    }
}
