//! The `[safety]` section resolved against the scenario: the parameters of the CBF safety
//! filter around every drone's controller.

use formation_core::safety::{CbfFilterParams, InputPolytope, RightHandRule};

use formation_core::control::SaturationScope;
use formation_core::model::{FixedWingParams, KinematicLimits, ThrustLoadBankModel};

use crate::ConfigError;
pub use crate::scenario::safety_config::{FilterKind, SafetyConfig, SolverKind};
use crate::scenario::{ControllerConfig, PlantConfig, Scenario};

/// The filter parameters of one run, resolved against the scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolvedSafety {
    /// the core filter's parameters (accelerations in m/s^2)
    pub params: CbfFilterParams<f64>,
    /// per-axis force bound [N]
    pub max_force: f64,
    /// the solver
    pub solver: SolverKind,
    /// on P0's fixed-wing point mass: the airframe (its mass set per drone) and whether
    /// the bound is around the trim (`saturation_scope = "manoeuvre"`) or the whole input
    pub wind_axis: Option<WindAxisBound>,
    /// on P3's fixed-wing (`[plant.fixed_wing_load_factor]`): its model and `T, n, phi` bounds
    /// (mass: the first drone's; each wrapper sets its own)
    pub thrust_load_bank: Option<ThrustLoadBankModel<f64>>,
    /// on `[plant.quadrotor]` under P4's controllers: the inner polytope of the accelerations
    /// the tilt and thrust limits reach (the same for every drone: thrust-to-weight is common)
    pub quadrotor: Option<InputPolytope<f64>>,
    /// on P1's `[plant.kinematic_fixed_wing]` under P1's controllers: the lags and Table 1
    /// limits, whose box in the path frame is rebuilt from each drone's state every tick
    pub kinematic: Option<KinematicLimits<f64>>,
    /// on `[plant.quadrotor_slung_load]` (P2's controller): the limits of its polytope, built per
    /// tick from the drone's attitude and shifted by the EDO's estimate (docs/safety.md, "P2's slung load")
    pub slung_load: Option<SlungLoadBound>,
    /// on the quadrotor with `attitude_lag_margin`: the attitude loop's time constant
    /// `1 / angle_gain` (the slower of roll and pitch) [s]
    pub attitude_lag_time_constant: Option<f64>,
    /// on the quadrotor with `deadlock_bias > 0`: the right-hand rule
    pub deadlock: Option<RightHandRule<f64>>,
}

/// P2's input limits as the filter bounds them: `U1 <= thrust_limit` and the tilt limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlungLoadBound {
    /// gravity [m/s^2]
    pub gravity: f64,
    /// the controller's largest roll or pitch reference `max_tilt_deg` [rad]
    pub max_tilt: f64,
    /// P2's tanh limit of `U1` (`input_limits[0]`) [N]
    pub thrust_limit: f64,
}

/// The fixed-wing point mass's input, for filtering in inertial acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindAxisBound {
    /// the airframe (mass: the first drone's; each wrapper sets its own)
    pub airframe: FixedWingParams<f64>,
    /// true: `|F_k - trim_k| <= max_force`; false: `|F_k| <= max_force`
    pub around_trim: bool,
}

impl SafetyConfig {
    /// Checks the section against the scenario and fills the defaults; paths relative to `[safety]`
    /// (`None` when `filter = "none"`).
    pub fn resolve(&self, s: &Scenario) -> Result<Option<ResolvedSafety>, ConfigError> {
        if self.filter == FilterKind::None {
            return Ok(None);
        }
        let first_mass = s.agents.first().map_or(1.0, |a| a.mass);
        let thrust_load_bank = match &s.plant {
            PlantConfig::FixedWingLoadFactor(c) if c.load_factor[0] <= 0.0 => Some(c.model(first_mass)),
            PlantConfig::FixedWingLoadFactor(_) => {
                return Err(ConfigError::new(
                    "filter",
                    "on `[plant.fixed_wing_load_factor]` the filter's inner polytope needs zero lift to be reachable: `load_factor` must start at or below 0",
                ));
            }
            _ => None,
        };
        let quadrotor = quadrotor_bound(s)?;
        let kinematic = kinematic_bound(s)?;
        let slung_load = slung_load_bound(s)?;
        let wind_axis = match (&s.plant, &s.controller) {
            (
                PlantConfig::DoubleIntegrator(_)
                | PlantConfig::FixedWingLoadFactor(_)
                | PlantConfig::Quadrotor(_)
                | PlantConfig::QuadrotorSlungLoad(_),
                _,
            ) => None,
            (PlantConfig::FixedWingPointMass(plant), ControllerConfig::CollisionFreeFormation(c)) => {
                Some(WindAxisBound {
                    airframe: plant.airframe(s.agents.first().map_or(1.0, |a| a.mass)),
                    around_trim: c.saturation_scope == SaturationScope::Manoeuvre,
                })
            }
            (PlantConfig::KinematicFixedWing(_), _) => None,
            (PlantConfig::FixedWingPointMass(_), c) => {
                return Err(ConfigError::new(
                    "filter",
                    format!(
                        "on `[plant.fixed_wing_point_mass]` the CBF filter maps P0's wind-axis force command to inertial acceleration: it needs `[controller.collision_free_formation]`, not `{}`",
                        c.name()
                    ),
                ));
            }
        };
        let safety_distance = match self.safety_distance.or(s.controller.safety_distance()) {
            Some(d) => d,
            None => {
                return Err(ConfigError::new(
                    "safety_distance",
                    format!("`{}` has no safety distance of its own: give one here", s.controller.name()),
                ));
            }
        };
        let max_force = match self.max_force.or(s.controller.command_limit().map(|f| f / 3f64.sqrt())) {
            Some(f) => f,
            // P3's fixed-wing: the bound is its T, n, phi limits, not a force box
            None if thrust_load_bank.is_some() => 1.0,
            // quadrotors: the bound is the tilt and thrust polytope, not a force box
            None if quadrotor.is_some() => 1.0,
            // P1's kinematic fixed-wing: the bound is its lags and Table 1 limits
            None if kinematic.is_some() => 1.0,
            // P2's slung load: the bound is its U1 and tilt limits
            None if slung_load.is_some() => 1.0,
            None => {
                return Err(ConfigError::new(
                    "max_force",
                    format!("`{}` has no force limit of its own: give the per-axis bound here", s.controller.name()),
                ));
            }
        };
        for (key, v) in [("safety_distance", safety_distance), ("max_force", max_force)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ConfigError::new(key, format!("must be finite and positive, got {v}")));
            }
        }
        let lightest = s.agents.iter().map(|a| a.mass).fold(f64::INFINITY, f64::min);
        let heaviest = s.agents.iter().map(|a| a.mass).fold(0.0, f64::max);
        let (neighbour, braking) = match &thrust_load_bank {
            None if quadrotor.is_some() => quadrotor_defaults(s),
            None if kinematic.is_some() => kinematic_defaults(self, kinematic.as_ref())?,
            None if slung_load.is_some() => {
                slung_load.map_or((0.0, 0.0), |b| slung_load_defaults(&b, lightest, heaviest))
            }
            None => (3f64.sqrt() * max_force / lightest, max_force / heaviest),
            Some(m) => {
                // |a + g e_z| <= g n_max (normal) + T_max / m (path): a bound on any neighbour's
                if self.barrier == formation_core::safety::BarrierKind::Braking && self.braking_acceleration.is_none() {
                    return Err(ConfigError::new(
                        "braking_acceleration",
                        "on `[plant.fixed_wing_load_factor]` the braking barrier needs the braking acceleration its T, n, phi bounds guarantee: give it here (docs/safety.md)",
                    ));
                }
                let g = m.airframe.gravity;
                let l = &m.limits;
                (g * (l.load_factor[1].abs().max(l.load_factor[0].abs()) + 1.0) + l.thrust[1] / lightest, 1.0)
            }
        };
        let neighbour = self.neighbour_max_acceleration.unwrap_or(neighbour);
        let braking = self.braking_acceleration.unwrap_or(braking);
        let params = CbfFilterParams {
            safety_distance,
            obstacle_clearance: self.obstacle_clearance,
            rate: self.rate,
            share: self.share,
            neighbour_max_acceleration: neighbour,
            fallback: self.fallback,
            slack_weight: self.slack_weight,
            max_iterations: self.max_iterations,
            barrier: self.barrier,
            braking_acceleration: braking,
        };
        formation_core::safety::CbfFilter::<f64, FILTER_CAPACITY>::new(params).map_err(|e| {
            let key = match e.parameter() {
                "neighbour_max_acceleration" if self.neighbour_max_acceleration.is_none() => "max_force",
                "braking_acceleration" if self.braking_acceleration.is_none() => "max_force",
                k => k,
            };
            ConfigError::new(key, e.to_string())
        })?;
        let (attitude_lag_time_constant, deadlock) = self.quadrotor_extras(s, quadrotor.is_some())?;
        Ok(Some(ResolvedSafety {
            params,
            max_force,
            solver: self.solver,
            wind_axis,
            thrust_load_bank,
            quadrotor,
            kinematic,
            slung_load,
            attitude_lag_time_constant,
            deadlock,
        }))
    }

    /// The attitude-lag margin's time constant and the deadlock rule, quadrotors only.
    fn quadrotor_extras(
        &self,
        s: &Scenario,
        on_quadrotor: bool,
    ) -> Result<(Option<f64>, Option<RightHandRule<f64>>), ConfigError> {
        let only_quadrotor = |key: &str| {
            ConfigError::new(
                key,
                format!(
                    "`{key}` acts on P4's quadrotor controllers (`[plant.quadrotor]`), not on `{}`",
                    s.plant.name()
                ),
            )
        };
        let lag = if self.attitude_lag_margin {
            if !on_quadrotor {
                return Err(only_quadrotor("attitude_lag_margin"));
            }
            let gain = match &s.controller {
                ControllerConfig::CascadePid(c) => c.attitude.angle_gain,
                ControllerConfig::DelaySynchronization(c) => c.attitude.angle_gain,
                _ => return Err(only_quadrotor("attitude_lag_margin")),
            };
            let k = gain[0].min(gain[1]);
            if !(k.is_finite() && k > 0.0) {
                return Err(ConfigError::new(
                    "attitude_lag_margin",
                    format!("needs a positive roll and pitch `attitude.angle_gain` (the loop's rate), got {k}"),
                ));
            }
            Some(1.0 / k)
        } else {
            None
        };
        // both keys checked even when off, so a bad stall speed is refused where it is written
        let rule = RightHandRule::new(self.deadlock_bias, self.deadlock_stall_speed)
            .map_err(|e| ConfigError::new(e.parameter(), format!("must be finite and non-negative ({e})")))?;
        let deadlock = if self.deadlock_bias > 0.0 {
            if !on_quadrotor {
                return Err(only_quadrotor("deadlock_bias"));
            }
            Some(rule)
        } else {
            None
        };
        Ok((lag, deadlock))
    }
}

/// Constraints the simulator's filter holds: 6 input bounds, 1 slack bound, 57 barriers.
pub const FILTER_CAPACITY: usize = 64;

/// Gravity, largest tilt [rad] and specific thrust [m/s^2] of the quadrotors under P4's controllers.
fn quadrotor_limits(s: &Scenario) -> Option<(f64, f64, f64)> {
    let PlantConfig::Quadrotor(q) = &s.plant else { return None };
    let tilt_deg = match &s.controller {
        ControllerConfig::CascadePid(c) => c.max_tilt_deg,
        ControllerConfig::DelaySynchronization(c) => c.max_tilt_deg,
        _ => return None,
    };
    Some((q.gravity, tilt_deg.to_radians(), q.thrust_to_weight * q.gravity))
}

/// The quadrotor's inner polytope (docs/safety.md, "Quadrotors"), or the refusal of the
/// quadrotor plants and controllers the filter does not serve.
fn quadrotor_bound(s: &Scenario) -> Result<Option<InputPolytope<f64>>, ConfigError> {
    match (&s.plant, &s.controller) {
        (PlantConfig::Quadrotor(_), ControllerConfig::CascadePid(_) | ControllerConfig::DelaySynchronization(_)) => {
            let (g, tilt, thrust) = quadrotor_limits(s).unwrap_or((0.0, 0.0, 0.0));
            formation_core::safety::tilt_thrust_polytope(g, tilt, thrust).map(Some).ok_or_else(|| {
                ConfigError::new(
                    "filter",
                    format!(
                        "on `[plant.quadrotor]` the filter needs `max_tilt_deg` in (0, 90) and thrust to hold 0.2 g at full tilt (thrust-to-weight x cos(tilt) = {:.3} > 0.2)",
                        thrust / g.max(f64::MIN_POSITIVE) * tilt.cos()
                    ),
                )
            })
        }
        (PlantConfig::Quadrotor(_), c) => Err(ConfigError::new(
            "filter",
            format!(
                "on `[plant.quadrotor]` the CBF filter acts on the desired acceleration of P4's position loop: it needs `[controller.cascade_pid]` or `[controller.delay_synchronization]`, not `{}`",
                c.name()
            ),
        )),
        _ => Ok(None),
    }
}

/// P2's limits for the filter on `[plant.quadrotor_slung_load]` (docs/safety.md, "P2's slung load"):
/// the thrust limit must hold every drone's weight at the controller's least tilt cosine 0.2.
fn slung_load_bound(s: &Scenario) -> Result<Option<SlungLoadBound>, ConfigError> {
    let PlantConfig::QuadrotorSlungLoad(plant) = &s.plant else { return Ok(None) };
    let ControllerConfig::SlungLoadTransport(c) = &s.controller else {
        return Err(ConfigError::new(
            "filter",
            format!(
                "on `[plant.quadrotor_slung_load]` the CBF filter acts on the desired acceleration of P2's transport controller: it needs `[controller.slung_load_transport]`, not `{}`",
                s.controller.name()
            ),
        ));
    };
    let b = SlungLoadBound {
        gravity: plant.gravity,
        max_tilt: c.max_tilt_deg.to_radians(),
        thrust_limit: plant.input_limits[0],
    };
    let heaviest = s.agents.iter().map(|a| a.mass).fold(0.0, f64::max);
    let least = formation_core::safety::slung_load_polytope(b.gravity, b.max_tilt, b.thrust_limit / heaviest, 0.2);
    if least.is_none() {
        return Err(ConfigError::new(
            "filter",
            format!(
                "on `[plant.quadrotor_slung_load]` the filter needs `max_tilt_deg` in (0, 90) and `input_limits[0]` = {} N above the heaviest drone's weight {:.3} N",
                b.thrust_limit,
                heaviest * b.gravity
            ),
        ));
    }
    Ok(Some(b))
}

/// Defaults on P2's plant: a neighbour accelerates at most `limit_u1 / m + g` (thrust and gravity;
/// the cable tension is not in it); each drone brakes at the level polytope's inradius.
fn slung_load_defaults(b: &SlungLoadBound, lightest: f64, heaviest: f64) -> (f64, f64) {
    let braking =
        formation_core::safety::slung_load_braking_acceleration(b.gravity, b.max_tilt, b.thrust_limit / heaviest);
    (b.thrust_limit / lightest + b.gravity, braking.unwrap_or(0.0))
}

/// Defaults on the quadrotor: a neighbour accelerates at most `T/m + g` (thrust and gravity);
/// each drone can brake at the inradius of its polytope around hover.
fn quadrotor_defaults(s: &Scenario) -> (f64, f64) {
    let (g, tilt, thrust) = quadrotor_limits(s).unwrap_or((0.0, 0.0, 0.0));
    (thrust + g, formation_core::safety::tilt_thrust_braking_acceleration(g, tilt, thrust).unwrap_or(0.0))
}

/// P1's lags and limits when P1's controllers run on `[plant.kinematic_fixed_wing]`
/// (docs/safety.md, "P1's kinematic fixed-wing"), or the refusal of any other controller there.
fn kinematic_bound(s: &Scenario) -> Result<Option<KinematicLimits<f64>>, ConfigError> {
    match (&s.plant, &s.controller) {
        (
            PlantConfig::KinematicFixedWing(l),
            ControllerConfig::Pbsmc(_)
            | ControllerConfig::ConsensusFormation(_)
            | ControllerConfig::ImprovedSmc(_)
            | ControllerConfig::Dmpc(_),
        ) => Ok(Some(*l)),
        (PlantConfig::KinematicFixedWing(_), c) => Err(ConfigError::new(
            "filter",
            format!(
                "on `[plant.kinematic_fixed_wing]` the CBF filter acts on the desired acceleration of P1's controllers before their lag inversion: it needs `pbsmc`, `consensus_formation`, `improved_smc` or `dmpc`, not `{}`",
                c.name()
            ),
        )),
        _ => Ok(None),
    }
}

/// Defaults on P1's kinematic fixed-wing: a neighbour accelerates at most
/// `sqrt(a_max^2 + 2 (omega_max V_max)^2)`. The braking barrier's `a_i` has no default: at
/// `V_min` the aircraft cannot slow down along its path (nor climb at `gamma_max`), so the box
/// guarantees no deceleration in every direction; it must be given.
fn kinematic_defaults(
    section: &SafetyConfig,
    limits: Option<&KinematicLimits<f64>>,
) -> Result<(f64, f64), ConfigError> {
    if section.barrier == formation_core::safety::BarrierKind::Braking && section.braking_acceleration.is_none() {
        return Err(ConfigError::new(
            "braking_acceleration",
            "on `[plant.kinematic_fixed_wing]` the braking barrier needs the braking acceleration to assume: the lags and limits guarantee none in every direction (at `min_speed` the aircraft cannot slow along its path); give it here (docs/safety.md)",
        ));
    }
    let neighbour = limits.map_or(0.0, formation_core::safety::speed_heading_path_max_acceleration);
    Ok((neighbour, 1.0))
}
