//! The `[safety]` section resolved for one controller kind on one plant: which bound the CBF
//! filter holds (the plant's input set where the kind's command enters it), the separation
//! and the acceleration defaults (docs/safety.md).

use formation_core::model::{KinematicLimits, ThrustLoadBankModel};
use formation_core::safety::{BarrierKind, CbfFilter, CbfFilterParams, InputPolytope, RightHandRule};

use super::controller_kind::{ControllerKind, FilterPoint};
use crate::ConfigError;
use crate::safety::safety_config::{
    FILTER_CAPACITY, FilterKind, ResolvedSafety, SafetyBound, SafetyConfig, SlungLoadBound, WindAxisBound,
};
use crate::scenario::{PlantConfig, Scenario};

/// The plant's input set where the kind's command enters it, before the force bound is known.
enum PlantSet {
    /// no set of the plant's own: a per-axis force box
    ForceBox,
    /// P0's wind axes
    WindAxis(WindAxisBound),
    /// P3's `T, n, phi`
    ThrustLoadBank(ThrustLoadBankModel<f64>),
    /// P4's tilt and thrust polytope, with its gravity, tilt [rad] and specific thrust [m/s^2]
    Quadrotor(InputPolytope<f64>, (f64, f64, f64)),
    /// P1's lags and limits
    Kinematic(KinematicLimits<f64>),
    /// P2's `U1` and tilt limits
    SlungLoad(SlungLoadBound),
}

impl PlantSet {
    /// The filter's bound, given the per-axis force bound (used by the force box and the wind axes).
    fn with_force(self, max_force: f64) -> SafetyBound {
        match self {
            PlantSet::ForceBox => SafetyBound::ForceBox { max_force },
            PlantSet::WindAxis(plant) => SafetyBound::WindAxis { plant, max_force },
            PlantSet::ThrustLoadBank(m) => SafetyBound::ThrustLoadBank(m),
            PlantSet::Quadrotor(p, _) => SafetyBound::Quadrotor(p),
            PlantSet::Kinematic(l) => SafetyBound::Kinematic(l),
            PlantSet::SlungLoad(b) => SafetyBound::SlungLoad(b),
        }
    }

    /// Whether the set is the plant's own rather than bounded by a force.
    fn is_plant_set(&self) -> bool {
        !matches!(self, PlantSet::ForceBox | PlantSet::WindAxis(_))
    }
}

/// Checks `section` against the scenario and the controller's `kind`, and fills the defaults;
/// paths relative to `[safety]` (`None` when `filter = "none"`).
pub fn resolve_safety(
    section: &SafetyConfig,
    s: &Scenario,
    kind: &dyn ControllerKind,
) -> Result<Option<ResolvedSafety>, ConfigError> {
    if section.filter == FilterKind::None {
        return Ok(None);
    }
    let set = plant_set(s, kind)?;
    let (safety_distance, max_force) = distance_and_force(section, kind, &set)?;
    let (neighbour, braking) = acceleration_defaults(section, s, &set, max_force)?;
    let params = CbfFilterParams {
        safety_distance,
        obstacle_clearance: section.obstacle_clearance,
        rate: section.rate,
        share: section.share,
        neighbour_max_acceleration: section.neighbour_max_acceleration.unwrap_or(neighbour),
        fallback: section.fallback,
        slack_weight: section.slack_weight,
        max_iterations: section.max_iterations,
        barrier: section.barrier,
        braking_acceleration: section.braking_acceleration.unwrap_or(braking),
    };
    CbfFilter::<f64, FILTER_CAPACITY>::new(params).map_err(|e| {
        let key = match e.parameter() {
            "neighbour_max_acceleration" if section.neighbour_max_acceleration.is_none() => "max_force",
            "braking_acceleration" if section.braking_acceleration.is_none() => "max_force",
            k => k,
        };
        ConfigError::new(key, e.to_string())
    })?;
    let on_quadrotor = matches!(set, PlantSet::Quadrotor(..));
    let (attitude_lag_time_constant, deadlock) = quadrotor_extras(section, s, kind, on_quadrotor)?;
    Ok(Some(ResolvedSafety {
        params,
        solver: section.solver,
        bound: set.with_force(max_force),
        attitude_lag_time_constant,
        deadlock,
    }))
}

/// The plant's set where `kind`'s command enters it, or the refusal of a pairing the filter does not serve.
fn plant_set(s: &Scenario, kind: &dyn ControllerKind) -> Result<PlantSet, ConfigError> {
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
    let point = kind.filter_point();
    let quadrotor_limits = quadrotor_limits(s, point).unwrap_or((0.0, 0.0, 0.0));
    let quadrotor = quadrotor_bound(s, kind, quadrotor_limits)?;
    let kinematic = kinematic_bound(s, kind, point)?;
    let slung_load = slung_load_bound(s, kind, point)?;
    let wind_axis = match (&s.plant, point) {
        (PlantConfig::FixedWingPointMass(plant), FilterPoint::WindAxisForce { around_trim }) => {
            Some(WindAxisBound { airframe: plant.airframe(first_mass), around_trim })
        }
        (PlantConfig::FixedWingPointMass(_), _) => {
            return Err(ConfigError::new(
                "filter",
                format!(
                    "on `[plant.fixed_wing_point_mass]` the CBF filter maps P0's wind-axis force command to inertial acceleration: it needs `[controller.collision_free_formation]`, not `{}`",
                    kind.name()
                ),
            ));
        }
        _ => None,
    };
    // the plant decides which (at most one) is set
    Ok(match (thrust_load_bank, quadrotor, kinematic, slung_load, wind_axis) {
        (Some(m), ..) => PlantSet::ThrustLoadBank(m),
        (_, Some(p), ..) => PlantSet::Quadrotor(p, quadrotor_limits),
        (_, _, Some(l), ..) => PlantSet::Kinematic(l),
        (_, _, _, Some(b), _) => PlantSet::SlungLoad(b),
        (_, _, _, _, Some(w)) => PlantSet::WindAxis(w),
        _ => PlantSet::ForceBox,
    })
}

/// The separation to keep and the per-axis force bound, from the section or the kind.
fn distance_and_force(
    section: &SafetyConfig,
    kind: &dyn ControllerKind,
    set: &PlantSet,
) -> Result<(f64, f64), ConfigError> {
    let Some(safety_distance) = section.safety_distance.or(kind.safety_distance()) else {
        return Err(ConfigError::new(
            "safety_distance",
            format!("`{}` has no safety distance of its own: give one here", kind.name()),
        ));
    };
    let max_force = match section.max_force.or(kind.command_limit().map(|f| f / 3f64.sqrt())) {
        Some(f) => f,
        // the bound is the plant's own set (T, n, phi; tilt and thrust; lags and limits; U1 and
        // tilt), not a force box: the force bound is unused there
        None if set.is_plant_set() => 1.0,
        None => {
            return Err(ConfigError::new(
                "max_force",
                format!("`{}` has no force limit of its own: give the per-axis bound here", kind.name()),
            ));
        }
    };
    for (key, v) in [("safety_distance", safety_distance), ("max_force", max_force)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ConfigError::new(key, format!("must be finite and positive, got {v}")));
        }
    }
    Ok((safety_distance, max_force))
}

/// The defaults of a neighbour's largest acceleration and of this drone's braking acceleration [m/s^2].
fn acceleration_defaults(
    section: &SafetyConfig,
    s: &Scenario,
    set: &PlantSet,
    max_force: f64,
) -> Result<(f64, f64), ConfigError> {
    let lightest = s.agents.iter().map(|a| a.mass).fold(f64::INFINITY, f64::min);
    let heaviest = s.agents.iter().map(|a| a.mass).fold(0.0, f64::max);
    match set {
        PlantSet::ThrustLoadBank(m) => {
            // |a + g e_z| <= g n_max (normal) + T_max / m (path): a bound on any neighbour's
            if section.barrier == BarrierKind::Braking && section.braking_acceleration.is_none() {
                return Err(ConfigError::new(
                    "braking_acceleration",
                    "on `[plant.fixed_wing_load_factor]` the braking barrier needs the braking acceleration its T, n, phi bounds guarantee: give it here (docs/safety.md)",
                ));
            }
            let g = m.airframe.gravity;
            let l = &m.limits;
            Ok((g * (l.load_factor[1].abs().max(l.load_factor[0].abs()) + 1.0) + l.thrust[1] / lightest, 1.0))
        }
        PlantSet::Quadrotor(_, limits) => Ok(quadrotor_defaults(*limits)),
        PlantSet::Kinematic(l) => kinematic_defaults(section, Some(l)),
        PlantSet::SlungLoad(b) => Ok(slung_load_defaults(b, lightest, heaviest)),
        PlantSet::ForceBox | PlantSet::WindAxis(_) => Ok((3f64.sqrt() * max_force / lightest, max_force / heaviest)),
    }
}

/// Gravity, largest tilt [rad] and specific thrust [m/s^2] of the quadrotors under P4's controllers.
fn quadrotor_limits(s: &Scenario, point: FilterPoint) -> Option<(f64, f64, f64)> {
    let PlantConfig::Quadrotor(q) = &s.plant else { return None };
    let FilterPoint::QuadrotorAcceleration { max_tilt_deg, .. } = point else { return None };
    Some((q.gravity, max_tilt_deg.to_radians(), q.thrust_to_weight * q.gravity))
}

/// The quadrotor's inner polytope (docs/safety.md, "Quadrotors"), or the refusal of the
/// quadrotor plants and controllers the filter does not serve.
fn quadrotor_bound(
    s: &Scenario,
    kind: &dyn ControllerKind,
    limits: (f64, f64, f64),
) -> Result<Option<InputPolytope<f64>>, ConfigError> {
    let PlantConfig::Quadrotor(_) = &s.plant else { return Ok(None) };
    let FilterPoint::QuadrotorAcceleration { .. } = kind.filter_point() else {
        return Err(ConfigError::new(
            "filter",
            format!(
                "on `[plant.quadrotor]` the CBF filter acts on the desired acceleration of P4's position loop: it needs `[controller.cascade_pid]` or `[controller.delay_synchronization]`, not `{}`",
                kind.name()
            ),
        ));
    };
    let (g, tilt, thrust) = limits;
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

/// P2's limits for the filter on `[plant.quadrotor_slung_load]` (docs/safety.md, "P2's slung load"):
/// the thrust limit must hold every drone's weight at the controller's least tilt cosine 0.2.
fn slung_load_bound(
    s: &Scenario,
    kind: &dyn ControllerKind,
    point: FilterPoint,
) -> Result<Option<SlungLoadBound>, ConfigError> {
    let PlantConfig::QuadrotorSlungLoad(plant) = &s.plant else { return Ok(None) };
    let FilterPoint::SlungLoadAcceleration { max_tilt_deg } = point else {
        return Err(ConfigError::new(
            "filter",
            format!(
                "on `[plant.quadrotor_slung_load]` the CBF filter acts on the desired acceleration of P2's transport controller: it needs `[controller.slung_load_transport]`, not `{}`",
                kind.name()
            ),
        ));
    };
    let b = SlungLoadBound {
        gravity: plant.gravity,
        max_tilt: max_tilt_deg.to_radians(),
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
fn quadrotor_defaults((g, tilt, thrust): (f64, f64, f64)) -> (f64, f64) {
    (thrust + g, formation_core::safety::tilt_thrust_braking_acceleration(g, tilt, thrust).unwrap_or(0.0))
}

/// P1's lags and limits when P1's controllers run on `[plant.kinematic_fixed_wing]`
/// (docs/safety.md, "P1's kinematic fixed-wing"), or the refusal of any other controller there.
fn kinematic_bound(
    s: &Scenario,
    kind: &dyn ControllerKind,
    point: FilterPoint,
) -> Result<Option<KinematicLimits<f64>>, ConfigError> {
    match (&s.plant, point) {
        (PlantConfig::KinematicFixedWing(l), FilterPoint::KinematicAcceleration) => Ok(Some(*l)),
        (PlantConfig::KinematicFixedWing(_), _) => Err(ConfigError::new(
            "filter",
            format!(
                "on `[plant.kinematic_fixed_wing]` the CBF filter acts on the desired acceleration of P1's controllers before their lag inversion: it needs `pbsmc`, `consensus_formation`, `improved_smc` or `dmpc`, not `{}`",
                kind.name()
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
    if section.barrier == BarrierKind::Braking && section.braking_acceleration.is_none() {
        return Err(ConfigError::new(
            "braking_acceleration",
            "on `[plant.kinematic_fixed_wing]` the braking barrier needs the braking acceleration to assume: the lags and limits guarantee none in every direction (at `min_speed` the aircraft cannot slow along its path); give it here (docs/safety.md)",
        ));
    }
    let neighbour = limits.map_or(0.0, formation_core::safety::speed_heading_path_max_acceleration);
    Ok((neighbour, 1.0))
}

/// The attitude-lag margin's time constant and the deadlock rule, quadrotors only.
fn quadrotor_extras(
    section: &SafetyConfig,
    s: &Scenario,
    kind: &dyn ControllerKind,
    on_quadrotor: bool,
) -> Result<(Option<f64>, Option<RightHandRule<f64>>), ConfigError> {
    let only_quadrotor = |key: &str| {
        ConfigError::new(
            key,
            format!("`{key}` acts on P4's quadrotor controllers (`[plant.quadrotor]`), not on `{}`", s.plant.name()),
        )
    };
    let lag = if section.attitude_lag_margin {
        if !on_quadrotor {
            return Err(only_quadrotor("attitude_lag_margin"));
        }
        let FilterPoint::QuadrotorAcceleration { attitude_rate: k, .. } = kind.filter_point() else {
            return Err(only_quadrotor("attitude_lag_margin"));
        };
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
    let rule = RightHandRule::new(section.deadlock_bias, section.deadlock_stall_speed)
        .map_err(|e| ConfigError::new(e.parameter(), format!("must be finite and non-negative ({e})")))?;
    let deadlock = if section.deadlock_bias > 0.0 {
        if !on_quadrotor {
            return Err(only_quadrotor("deadlock_bias"));
        }
        Some(rule)
    } else {
        None
    };
    Ok((lag, deadlock))
}
