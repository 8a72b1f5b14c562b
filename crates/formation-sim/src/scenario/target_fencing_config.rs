//! `[controller.target_fencing]`: P3's cooperative target fencing (eq. (22) and its blocks),
//! and drone `i`'s core controller from it.

use formation_core::ParamError;
use formation_core::control::{FencingActuator, TargetFencing, TargetFencingParams};
use formation_core::graph::RangeWeightParams;
use formation_core::observer::{FixedTimeDifferentiatorParams, TargetEstimate};
use formation_core::potential::{CollisionConnectivityParams, ObstaclePotentialParams, PairPotentialForm};
use serde::{Deserialize, Serialize};

use super::target_config::TargetConfig;
use super::{AgentConfig, PlantConfig};
use crate::ConfigError;

/// The section's key from the document root.
const KEY: &str = "controller.target_fencing";

fn yes() -> bool {
    true
}
fn one() -> f64 {
    1.0
}

/// Which distance P3 eq. (20)'s margin `chi` scales (docs/papers.md, P3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarginOn {
    /// `chi r_in + r_o` from a sphere's centre: the barrier at a surface clearance `chi r_in`
    #[default]
    Body,
    /// `chi (r_in + r_o)` from a sphere's centre: the drones sense every obstacle enlarged by
    /// `chi` about its centre, the barrier at `chi r_in` from that enlarged surface
    BodyAndObstacle,
}

/// The obstacle part of eq. (22).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleAvoidanceConfig {
    /// margin `chi >= 1`: the potential's barrier is at a surface clearance `chi r_in` [-]
    pub margin: f64,
    /// `varpi` [-]
    pub varpi: f64,
    /// `k_o` [m^2/s^2] (P3 gives none: 1)
    #[serde(default = "one")]
    pub gain: f64,
    /// what `chi` scales: the body (`chi r_in + r_o`, default) or both radii (`chi (r_in + r_o)`)
    #[serde(default)]
    pub margin_on: MarginOn,
}

/// `[controller.target_fencing]`: P3 eq. (22).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetFencingConfig {
    /// `c1` [1/s^2]
    pub c1: f64,
    /// `c2` [1/s]
    pub c2: f64,
    /// `c3` [1/s]
    pub c3: f64,
    /// `k_c` [-]
    pub kc: f64,
    /// communication decay rate `tau` in (0, 1) [-]
    pub decay_rate: f64,
    /// sensing range `mu` for neighbours and obstacles [m]
    pub sensing_range: f64,
    /// body radius `r_in` [m]
    pub body_radius: f64,
    /// collision-avoidance radius `D_s` (P3 gives none) [m]
    pub avoidance_radius: f64,
    /// keep the attractive (connectivity) branch; `false` is the ablation of P3 Figure 20b
    #[serde(default = "yes")]
    pub attraction: bool,
    /// the reading of eq. (17): `exponent_of_ratio` (as printed, default) or
    /// `ratio_of_exponential` (the earlier reconstruction)
    #[serde(default)]
    pub pair_potential: PairPotentialForm,
    /// obstacle avoidance (`margin` = chi, `varpi`, `gain` = k_o)
    pub obstacle: ObstacleAvoidanceConfig,
    /// fixed-time differentiator of eq. (8) (`alpha`, `beta`, `kappa`, `kappa_bar`, `substeps`)
    #[serde(default)]
    pub observer: FixedTimeDifferentiatorParams<f64>,
    /// start every observer at the target's true state instead of its first measurement
    #[serde(default)]
    pub warm_start_observer: bool,
}

impl TargetFencingConfig {
    /// Drone `i`'s P3 controller on `plant` (`target` warm-starts its observer); errors name their key.
    pub fn controller(
        &self,
        agent: &AgentConfig,
        i: usize,
        plant: &PlantConfig,
        target: Option<&TargetConfig>,
    ) -> Result<TargetFencing<f64>, ConfigError> {
        let c = self;
        let key = KEY;
        if c.sensing_range.is_nan() || c.sensing_range <= 2.0 * c.body_radius {
            return Err(ConfigError::new(
                format!("{key}.sensing_range"),
                format!(
                    "mu = {} m must exceed 2 r_in = {} m (P3 (C3): 2 r_in < |p_ij| <= mu)",
                    c.sensing_range,
                    2.0 * c.body_radius
                ),
            ));
        }
        let actuator = match plant {
            PlantConfig::DoubleIntegrator(_) => FencingActuator::DoubleIntegrator { mass: agent.mass },
            PlantConfig::FixedWingLoadFactor(p) => FencingActuator::FixedWing(p.model(agent.mass)),
            other => {
                return Err(ConfigError::new(
                    "plant",
                    format!(
                        "`target_fencing` commands an acceleration realised as a force (`[plant.double_integrator]`) or as thrust, load factor and bank (`[plant.fixed_wing_load_factor]`), not `{}`",
                        other.name()
                    ),
                ));
            }
        };
        let params = TargetFencingParams {
            c1: c.c1,
            c2: c.c2,
            c3: c.c3,
            kc: c.kc,
            weight: RangeWeightParams { sensing_range: c.sensing_range, decay_rate: c.decay_rate },
            pair: CollisionConnectivityParams {
                body_radius: c.body_radius,
                avoidance_radius: c.avoidance_radius,
                sensing_range: c.sensing_range,
                attraction: c.attraction,
                form: c.pair_potential,
            },
            obstacle: ObstaclePotentialParams {
                body_radius: c.body_radius,
                margin: c.obstacle.margin,
                sensing_range: c.sensing_range,
                gain: c.obstacle.gain,
                varpi: c.obstacle.varpi,
            },
            observer: c.observer,
            actuator,
        };
        let mut ctrl = TargetFencing::new(params).map_err(|e| fencing_error(i, e))?;
        if c.warm_start_observer
            && let Some(t) = target
        {
            let x = t.at(0.0);
            ctrl.warm_start(TargetEstimate {
                position: x.position,
                velocity: x.velocity,
                acceleration: x.acceleration,
            });
        }
        Ok(ctrl)
    }
}

fn fencing_error(i: usize, e: ParamError) -> ConfigError {
    let key = KEY;
    let path = match e.parameter() {
        "alpha" | "beta" | "kappa" | "kappa_bar" | "substeps" => format!("{key}.observer.{}", e.parameter()),
        "margin" => format!("{key}.obstacle.margin"),
        "varpi" => format!("{key}.obstacle.varpi"),
        "gain" => format!("{key}.obstacle.gain"),
        "mass" => format!("agents[{i}].mass"),
        "thrust_min"
        | "load_factor_min"
        | "bank"
        | "wing_area"
        | "cd0"
        | "kd"
        | "air_density"
        | "gravity"
        | "load_factor_effectiveness" => "plant.fixed_wing_load_factor".to_string(),
        name => format!("{key}.{name}"),
    };
    let hint = match e {
        ParamError::OutOfRange { name: "alpha", .. } => {
            " (P3 eq. (8): a_k = k alpha - (k - 1) in (0, 1) needs alpha > 2/3)"
        }
        ParamError::NotBelow { name: "avoidance_radius", .. } => " (r_in + D_s must stay below mu)",
        _ => "",
    };
    ConfigError::new(path, format!("{e}{hint} (agent {i})"))
}
