//! The `[controller.slung_load_transport]` table (P2 Tables 2 and 3) and the checks that need
//! the plant and the agents: cable long enough for the offsets, initial cables taut, initial
//! errors inside their envelopes.

use formation_core::control::integral_backstepping_smc::default_filter;
use formation_core::control::{SlungLoadTransport, SlungLoadTransportParams};
use formation_core::formation::LoadTrajectoryParams;
use formation_core::observer::EdoParams;
use formation_core::performance::{Envelope, EnvelopeKind, EnvelopeParams, ErrorSide};
use formation_core::saturation::BoundaryLayer;
use formation_core::{ParamError, Vec3};
use serde::{Deserialize, Serialize};

use super::slung_load_config::SlungLoadPlantConfig;
use super::{AgentConfig, PlantConfig};
use crate::ConfigError;

/// Which envelope the law enforces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum EnvelopeChoice {
    /// P2's improved function (IPPC)
    #[default]
    Adaptive,
    /// the traditional fixed boundary (PPC baseline)
    Fixed,
    /// none: plain SMC on the raw error
    None,
}

fn tanh_layer() -> BoundaryLayer<f64> {
    BoundaryLayer::Tanh { width: 0.05 }
}
fn yes() -> bool {
    true
}
fn filter() -> f64 {
    default_filter()
}
fn coupling() -> f64 {
    1.0
}
fn max_tilt_deg() -> f64 {
    35.0
}

/// P2's controller: formation generator, IPPC, IBSMC, EDO, auxiliary system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlungLoadTransportConfig {
    /// the load's desired trajectory `zeta_l^d(t)`
    pub load_trajectory: LoadTrajectoryParams<f64>,
    /// leader coupling `c_w` of the formation generator [1/s]
    #[serde(default = "coupling")]
    pub coupling: f64,
    /// `adaptive` (IPPC, default), `fixed` (PPC) or `none` (SMC)
    #[serde(default)]
    pub envelope: EnvelopeChoice,
    /// Table 2 row `x, y`
    pub envelope_xy: EnvelopeParams<f64>,
    /// Table 2 row `z`
    pub envelope_z: EnvelopeParams<f64>,
    /// Table 2 row `phi, theta`
    pub envelope_roll_pitch: EnvelopeParams<f64>,
    /// Table 2 row `psi`
    pub envelope_yaw: EnvelopeParams<f64>,
    /// Table 3 `[K0, K1, K2, K3, K4]`, translational
    pub gains_translational: [f64; 5],
    /// Table 3, `phi, theta`
    pub gains_roll_pitch: [f64; 5],
    /// Table 3, `psi`
    pub gains_yaw: [f64; 5],
    /// switching function of the translational law (default `tanh`, width `mu = 0.05`)
    #[serde(default = "tanh_layer")]
    pub switching_translational: BoundaryLayer<f64>,
    /// switching function of the rotational law
    #[serde(default = "tanh_layer")]
    pub switching_rotational: BoundaryLayer<f64>,
    /// integral action `xi_0`
    #[serde(default = "yes")]
    pub integral: bool,
    /// EDO of the translational subsystem (`l = [l0, l1, l2]`); absent: no observer
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observer_translational: Option<EdoParams<f64>>,
    /// EDO of the rotational subsystem; absent: no observer
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observer_rotational: Option<EdoParams<f64>>,
    /// auxiliary-system gain `K_h` [1/s]; absent: no auxiliary system
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aux_gain: Option<f64>,
    /// yaw reference `psi_d` [rad]
    #[serde(default)]
    pub yaw: f64,
    /// largest roll or pitch reference [deg]
    #[serde(default = "max_tilt_deg")]
    pub max_tilt_deg: f64,
    /// time constant of the filtered differences [s]
    #[serde(default = "filter")]
    pub derivative_filter: f64,
}

/// Key of a core parameter inside the table.
fn key_of(e: &ParamError) -> String {
    match e.parameter() {
        "k0" | "k1" | "k2" | "k3" | "k4" => "gains_translational".into(),
        "l0" | "l1" | "l2" | "phi_gain" => "observer_translational".into(),
        "k_h" => "aux_gain".into(),
        "max_tilt" => "max_tilt_deg".into(),
        "width" => "switching_translational".into(),
        "start" | "velocity" | "amplitude" | "angular_frequency" | "phase" => {
            format!("load_trajectory.{}", e.parameter())
        }
        other => other.to_string(),
    }
}

impl SlungLoadTransportConfig {
    fn rows(&self) -> [(&'static str, EnvelopeParams<f64>); 4] {
        [
            ("envelope_xy", self.envelope_xy),
            ("envelope_z", self.envelope_z),
            ("envelope_roll_pitch", self.envelope_roll_pitch),
            ("envelope_yaw", self.envelope_yaw),
        ]
    }

    /// The core parameters of `agent` on plant `plant` (paths from the document root).
    pub fn params(
        &self,
        agent: &AgentConfig,
        plant: &SlungLoadPlantConfig,
    ) -> Result<SlungLoadTransportParams<f64>, ConfigError> {
        let key = "controller.slung_load_transport";
        for (name, row) in self.rows() {
            row.validate().map_err(|e| ConfigError::new(format!("{key}.{name}.{}", e.parameter()), e.to_string()))?;
        }
        for (name, obs) in
            [("observer_translational", self.observer_translational), ("observer_rotational", self.observer_rotational)]
        {
            if let Some(o) = obs {
                o.validate().map_err(|e| ConfigError::new(format!("{key}.{name}.l"), e.to_string()))?;
            }
        }
        for (name, g) in [
            ("gains_translational", self.gains_translational),
            ("gains_roll_pitch", self.gains_roll_pitch),
            ("gains_yaw", self.gains_yaw),
        ] {
            formation_core::control::IbsmcGains { k: g }
                .validate()
                .map_err(|e| ConfigError::new(format!("{key}.{name}"), e.to_string()))?;
        }
        let observer = match (self.observer_translational, self.observer_rotational) {
            (Some(a), Some(b)) => Some([a, b]),
            (None, None) => None,
            _ => {
                return Err(ConfigError::new(format!("{key}.observer_rotational"), "give both observers or neither"));
            }
        };
        Ok(SlungLoadTransportParams {
            mass: agent.mass,
            gravity: plant.gravity,
            inertia: plant.inertia,
            arm_length: plant.arm_length,
            load: self.load_trajectory,
            offset: agent.offset(),
            coupling: self.coupling,
            envelope: match self.envelope {
                EnvelopeChoice::Adaptive => Some(EnvelopeKind::Adaptive),
                EnvelopeChoice::Fixed => Some(EnvelopeKind::Fixed),
                EnvelopeChoice::None => None,
            },
            envelopes: [self.envelope_xy, self.envelope_z, self.envelope_roll_pitch, self.envelope_yaw],
            gains: [
                formation_core::control::IbsmcGains { k: self.gains_translational },
                formation_core::control::IbsmcGains { k: self.gains_roll_pitch },
                formation_core::control::IbsmcGains { k: self.gains_yaw },
            ],
            switching: [self.switching_translational, self.switching_rotational],
            integral: self.integral,
            observer,
            aux_gain: self.aux_gain,
            input_limits: plant.input_limits,
            yaw: self.yaw,
            max_tilt: self.max_tilt_deg.to_radians(),
            derivative_filter: self.derivative_filter,
        })
    }

    /// Agent `i`'s core controller (what `build` boxes; the safety filter wraps it), checked.
    pub fn controller(
        &self,
        agent: &AgentConfig,
        i: usize,
        plant: &PlantConfig,
    ) -> Result<SlungLoadTransport<f64>, ConfigError> {
        let PlantConfig::QuadrotorSlungLoad(plant) = plant else {
            return Err(ConfigError::new(
                "plant",
                format!("`slung_load_transport` needs `[plant.quadrotor_slung_load]`, not `{}`", plant.name()),
            ));
        };
        let key = "controller.slung_load_transport";
        if !(self.max_tilt_deg > 0.0 && self.max_tilt_deg < 90.0) {
            return Err(ConfigError::new(format!("{key}.max_tilt_deg"), "must lie strictly between 0 and 90 degrees"));
        }
        check_geometry(agent, i, plant)?;
        let params = self.params(agent, plant)?;
        if self.envelope != EnvelopeChoice::None {
            self.check_initial_error(agent, i)?;
        }
        SlungLoadTransport::new(params).map_err(|e| match e.parameter() {
            "mass" => ConfigError::new(format!("agents[{i}].mass"), e.to_string()),
            "inertia_x" | "inertia_y" | "inertia_z" | "arm_length" | "gravity" | "limit_u1" | "limit_u2"
            | "limit_u3" | "limit_u4" => ConfigError::new("plant.quadrotor_slung_load", e.to_string()),
            "offset" => ConfigError::new(format!("agents[{i}].formation_offset"), e.to_string()),
            _ => ConfigError::new(format!("{key}.{}", key_of(&e)), e.to_string()),
        })
    }

    /// `e(0) = zeta_l^d(0) + delta_i - zeta_i(0)` must lie inside its envelope on every axis.
    fn check_initial_error(&self, a: &AgentConfig, i: usize) -> Result<(), ConfigError> {
        let kind = if self.envelope == EnvelopeChoice::Fixed { EnvelopeKind::Fixed } else { EnvelopeKind::Adaptive };
        let e0 = self.load_trajectory.at(0.0).position + a.offset() - a.initial_position();
        for (k, row) in [(0, self.envelope_xy), (1, self.envelope_xy), (2, self.envelope_z)] {
            let env = Envelope::new(row, kind)
                .map_err(|e| ConfigError::new("controller.slung_load_transport", e.to_string()))?;
            let side = ErrorSide::of(e0[k]) == ErrorSide::Positive;
            if !env.contains(0.0, e0[k], side) {
                let name = if k == 2 { "envelope_z" } else { "envelope_xy" };
                return Err(ConfigError::new(
                    format!("agents[{i}].position"),
                    format!(
                        "the initial {} error {:.3} m lies outside its envelope rho(0) = {:.3} m (`controller.slung_load_transport.{name}`)",
                        ["x", "y", "z"][k],
                        e0[k],
                        env.at(0.0, e0[k], 0.0).rho
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Offsets reachable with taut cables, initial cables taut and not stretching, drones above the load.
fn check_geometry(a: &AgentConfig, i: usize, plant: &SlungLoadPlantConfig) -> Result<(), ConfigError> {
    let l = plant.cable_length;
    let tol = 1e-3 * l;
    let Some(offset) = a.formation_offset.map(Vec3::from) else {
        return Err(ConfigError::new(
            format!("agents[{i}].formation_offset"),
            "missing: the drone's place relative to the load",
        ));
    };
    let d = offset.norm();
    if d > l + tol {
        return Err(ConfigError::new(
            format!("agents[{i}].formation_offset"),
            format!(
                "|delta_i| = {d:.3} m, but the cable is only {l} m long (`plant.quadrotor_slung_load.cable_length`)"
            ),
        ));
    }
    if d < l - tol || offset.z <= 0.0 {
        return Err(ConfigError::new(
            format!("agents[{i}].formation_offset"),
            format!(
                "|delta_i| = {d:.3} m with delta_z = {:.3}: a rigid cable of {l} m needs |delta_i| = L and the drone above the load",
                offset.z
            ),
        ));
    }
    let rel = a.initial_position() - Vec3::from(plant.load.position);
    if (rel.norm() - l).abs() > tol {
        return Err(ConfigError::new(
            format!("agents[{i}].position"),
            format!("{:.3} m from the load, but the cable is {l} m long: the cables must start taut", rel.norm()),
        ));
    }
    let rel_v = a.initial_velocity() - Vec3::from(plant.load.velocity);
    if rel.dot(&rel_v).abs() > 1e-6 * l {
        return Err(ConfigError::new(
            format!("agents[{i}].velocity"),
            "the cable would stretch: the drone must start with no speed along its cable relative to the load",
        ));
    }
    Ok(())
}
