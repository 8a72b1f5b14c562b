//! The on-board controllers as the simulator drives them: one object per drone, built
//! from the scenario, behind one object-safe interface over `formation_core::Controller`.

use formation_core::control::{
    CascadePid, CollisionFreeFormation, CollisionFreeFormationParams, ConsensusFormation, ConsensusFormationParams,
    DelaySynchronization, ImprovedSmc, ImprovedSmcParams, Pbsmc, PbsmcParams,
};
use formation_core::model::KinematicLimits;
use formation_core::model::OnboardModel;
use formation_core::observer::Eso;
use formation_core::potential::BarrierPotential;
use formation_core::safety::FilteredTick;
use formation_core::saturation::AntiWindup;
use formation_core::{Actuation, Controller, Observation, OwnState, ParamError, SHARED_LEN, TickFlags, Vec3};

use crate::ConfigError;
use crate::scenario::quadrotor_control_config::{Airframe, CascadePidConfig, DelaySynchronizationConfig, key_of};
use crate::scenario::{ControllerConfig, OnboardModelChoice, PlantConfig, Scenario};

/// What one tick produced, in the simulator's reusable buffers.
#[derive(Clone, Debug, Default)]
pub struct TickRecord {
    /// the input to apply
    pub actuation: Option<Actuation<f64>>,
    /// limits hit and inputs refused
    pub flags: TickFlags,
    /// control effort (controller-defined, see `Controller::effort`)
    pub effort: f64,
    /// names of the breakdown terms
    pub names: Vec<&'static str>,
    /// the breakdown, in the order of `names`
    pub terms: Vec<[f64; 3]>,
}

/// A drone's controller as the simulator sees it.
pub trait AgentController: Send {
    /// One tick; fills `out` (its `names` and `terms` buffers are reused).
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord);
    /// The controller-specific part of the next broadcast.
    fn shared(&self, own: &OwnState<f64>) -> [f64; SHARED_LEN];
    /// The disturbance estimate [N], where there is an observer.
    fn disturbance_estimate(&self) -> Option<Vec3<f64>>;
    /// An outside command through this controller's own input limits, and whether they bound it.
    fn bound_external(&mut self, own: &OwnState<f64>, actuation: Actuation<f64>) -> (Actuation<f64>, bool);
    /// What the safety filter did, where the controller is wrapped by one (`[safety]`).
    fn safety(&self) -> Option<&crate::safety::SafetyStats> {
        None
    }
}

impl<C: Controller<f64> + Send> AgentController for C {
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord) {
        let output = Controller::tick(self, observation, dt);
        fill_record::<C>(&output, out);
    }

    fn shared(&self, own: &OwnState<f64>) -> [f64; SHARED_LEN] {
        Controller::shared(self, own)
    }

    fn disturbance_estimate(&self) -> Option<Vec3<f64>> {
        Controller::disturbance_estimate(self)
    }

    fn bound_external(&mut self, own: &OwnState<f64>, actuation: Actuation<f64>) -> (Actuation<f64>, bool) {
        Controller::bound_external(self, own, actuation)
    }
}

/// `out` filled from one output of a core controller (its buffers reused).
pub(crate) fn fill_record<C: Controller<f64>>(output: &C::Output, out: &mut TickRecord) {
    out.actuation = Some(C::actuation(output));
    out.flags = C::flags(output);
    out.effort = C::effort(output);
    out.terms.clear();
    out.names.clear();
    C::terms(output, &mut |name, v| {
        out.names.push(name);
        out.terms.push([v.x, v.y, v.z]);
    });
}

/// Builds drone `i`'s controller from the scenario; parameter errors name their key.
pub fn build_controller(s: &Scenario, i: usize) -> Result<Box<dyn AgentController>, ConfigError> {
    let agent = &s.agents[i];
    match &s.controller {
        ControllerConfig::CollisionFreeFormation(_) if matches!(s.plant, PlantConfig::Quadrotor(_)) => {
            Err(ConfigError::new(
                "plant",
                "`collision_free_formation` commands forces, which `[plant.quadrotor]` cannot realise",
            ))
        }
        ControllerConfig::CollisionFreeFormation(c) => {
            let model = match (c.onboard_model, &s.plant) {
                (OnboardModelChoice::Plant, PlantConfig::FixedWingPointMass(p)) => {
                    OnboardModel::FixedWing(p.airframe(agent.mass))
                }
                _ => OnboardModel::DoubleIntegrator { mass: agent.mass },
            };
            let params = CollisionFreeFormationParams {
                model,
                eso: c.eso,
                max_force: c.max_force,
                saturation_scope: c.saturation_scope,
                anti_windup: c.anti_windup,
                formation_gain: c.formation_gain,
                barrier: c.barrier,
                disturbance_sign: c.disturbance_sign,
            };
            let key = s.controller.key();
            Eso::new(c.eso, agent.mass).map_err(|e| param_error(s, i, &format!("{key}.eso"), e))?;
            AntiWindup::new(c.anti_windup).map_err(|e| param_error(s, i, &format!("{key}.anti_windup"), e))?;
            BarrierPotential::new(c.barrier).map_err(|e| param_error(s, i, &format!("{key}.barrier"), e))?;
            let mut ctrl = CollisionFreeFormation::new(params).map_err(|e| match e.parameter() {
                "mass" => param_error(s, i, &format!("agents[{i}]"), e),
                "max_force" | "formation_gain" => param_error(s, i, &key, e),
                _ => param_error(s, i, "plant.fixed_wing_point_mass", e),
            })?;
            if c.warm_start_observer {
                ctrl.warm_start(&OwnState::new(agent.initial_position(), agent.initial_velocity()));
            }
            Ok(Box::new(ctrl))
        }
        ControllerConfig::CascadePid(c) => build_p4_controller(s, i, c, as_built),
        ControllerConfig::DelaySynchronization(c) => build_p4_controller(s, i, c, as_built),
        ControllerConfig::Pbsmc(_)
        | ControllerConfig::ConsensusFormation(_)
        | ControllerConfig::ImprovedSmc(_)
        | ControllerConfig::Dmpc(_) => build_kinematic_controller(s, i, AsBuilt),
        ControllerConfig::SlungLoadTransport(c) => c.build(s, i),
        ControllerConfig::TargetFencing(c) => Ok(Box::new(crate::scenario::p3_config::build_target_fencing(s, i, c)?)),
    }
}

/// A P4 controller's scenario section (`[controller.cascade_pid]`, `[controller.delay_synchronization]`):
/// drone `i`'s core controller from it.
pub(crate) trait P4Config {
    /// The core controller it configures.
    type Controller: FilteredTick<f64> + Send + 'static;
    /// Drone `i` of `n`'s controller on airframe `air`.
    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError>;
}

impl P4Config for CascadePidConfig {
    type Controller = CascadePid<f64, DELAY_CAPACITY>;

    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError> {
        self.params(i, n, air).and_then(CascadePid::new)
    }
}

impl P4Config for DelaySynchronizationConfig {
    type Controller = DelaySynchronization<f64, DELAY_CAPACITY>;

    fn controller(&self, i: usize, n: usize, air: Airframe) -> Result<Self::Controller, ParamError> {
        self.params(i, n, air).and_then(DelaySynchronization::new)
    }
}

/// Drone `i`'s P4 controller (cascade PID or delay synchronisation) from section `c`, handed to
/// `wrap` with its airframe (boxed as it is, or behind the safety filter: `safety::FilteredQuadrotor`).
// P4's controllers hold delay rings of `DELAY_CAPACITY` samples (hundreds of kB, built by value):
// built out of line, so that their temporaries occupy the stack only while one is built, not in
// the frame of every `build_controller` / `build_agent_controller` call (a 2 MB test thread
// overflowed when these paths were inlined there).
#[inline(never)]
pub(crate) fn build_p4_controller<P: P4Config>(
    s: &Scenario,
    i: usize,
    c: &P,
    wrap: impl FnOnce(P::Controller, Airframe) -> Result<Box<dyn AgentController>, ConfigError>,
) -> Result<Box<dyn AgentController>, ConfigError> {
    let air = quadrotor_airframe(s, i)?;
    let ctrl = c.controller(i, s.agents.len(), air).map_err(|e| p4_param_error(s, i, e))?;
    wrap(ctrl, air)
}

/// A built controller, boxed as it is.
fn as_built<C: AgentController + 'static>(controller: C, _: Airframe) -> Result<Box<dyn AgentController>, ConfigError> {
    Ok(Box::new(controller))
}

/// What becomes of a built P1 controller: boxed as it is, or wrapped (the safety filter,
/// `safety::FilteredKinematic`).
pub(crate) trait KinematicWrap {
    /// The simulator's object for `controller`.
    fn wrap<C: FilteredTick<f64> + Send + 'static>(
        self,
        controller: C,
    ) -> Result<Box<dyn AgentController>, ConfigError>;
}

/// P1's controllers as they are.
struct AsBuilt;

impl KinematicWrap for AsBuilt {
    fn wrap<C: FilteredTick<f64> + Send + 'static>(
        self,
        controller: C,
    ) -> Result<Box<dyn AgentController>, ConfigError> {
        Ok(Box::new(controller))
    }
}

/// Drone `i`'s P1 controller (PBSMC, consensus, ISMC or DMPC, all on the kinematic plant's
/// lag inversion), handed to `wrap`.
#[inline(never)]
pub(crate) fn build_kinematic_controller<W: KinematicWrap>(
    s: &Scenario,
    i: usize,
    wrap: W,
) -> Result<Box<dyn AgentController>, ConfigError> {
    let agent = &s.agents[i];
    match &s.controller {
        ControllerConfig::Pbsmc(c) => {
            let limits = kinematic_limits(s)?;
            let params = PbsmcParams {
                limits,
                estimator: c.estimator,
                offset: agent.offset(),
                k: c.k,
                kp: c.kp,
                kd: c.kd,
                ks: c.ks,
                boundary_layer: c.boundary_layer,
            };
            wrap.wrap(Pbsmc::new(params).map_err(|e| p1_error(s, i, e))?)
        }
        ControllerConfig::ConsensusFormation(c) => {
            let params = ConsensusFormationParams {
                limits: kinematic_limits(s)?,
                estimator: c.estimator,
                offset: agent.offset(),
                position_gain: c.position_gain,
                velocity_gain: c.velocity_gain,
                leader_weight: c.leader_weight,
            };
            wrap.wrap(ConsensusFormation::new(params).map_err(|e| p1_error(s, i, e))?)
        }
        ControllerConfig::ImprovedSmc(c) => {
            let params = ImprovedSmcParams {
                limits: kinematic_limits(s)?,
                estimator: c.estimator,
                offset: agent.offset(),
                lambda: c.lambda,
                reaching_gain: c.reaching_gain,
                switching_gain: c.switching_gain,
                boundary_layer: c.boundary_layer,
            };
            wrap.wrap(ImprovedSmc::new(params).map_err(|e| p1_error(s, i, e))?)
        }
        ControllerConfig::Dmpc(c) => {
            let d = crate::dmpc::Dmpc::new(c, kinematic_limits(s)?, agent.offset(), s.simulation.control_period)
                .map_err(|e| p1_error(s, i, e))?;
            wrap.wrap(d)
        }
        other => Err(ConfigError::new("controller", format!("`{}` is not one of P1's controllers", other.name()))),
    }
}

/// Capacity of every loop-delay ring of the P4 controllers [control periods].
pub const DELAY_CAPACITY: usize = 1024;

/// Mass, gravity, thrust limit and period for a thrust-and-torque controller: needs `[plant.quadrotor]`.
pub(crate) fn quadrotor_airframe(s: &Scenario, i: usize) -> Result<Airframe, ConfigError> {
    match &s.plant {
        PlantConfig::Quadrotor(q) => Ok(Airframe {
            mass: s.agents[i].mass,
            gravity: q.gravity,
            max_thrust: q.max_thrust(s.agents[i].mass),
            period: s.simulation.control_period,
        }),
        other => Err(ConfigError::new(
            "plant",
            format!(
                "`{}` commands thrust and torques, which only `[plant.quadrotor]` realises (got `{}`)",
                s.controller.name(),
                other.name()
            ),
        )),
    }
}

/// The lags and limits of the kinematic plant, which P1's controllers respect.
fn kinematic_limits(s: &Scenario) -> Result<KinematicLimits<f64>, ConfigError> {
    match &s.plant {
        PlantConfig::KinematicFixedWing(l) => Ok(*l),
        other => Err(ConfigError::new(
            "plant",
            format!(
                "`{}` commands speed, heading and path angle: it needs `[plant.kinematic_fixed_wing]`, not `{}`",
                s.controller.name(),
                other.name()
            ),
        )),
    }
}

/// A P4 controller's parameter error at its scenario key.
pub(crate) fn p4_param_error(s: &Scenario, i: usize, e: ParamError) -> ConfigError {
    let key = match e.parameter() {
        "mass" => format!("agents[{i}].mass"),
        "gravity" | "max_thrust" => "plant.quadrotor".to_string(),
        name => format!("{}.{}", s.controller.key(), key_of(name)),
    };
    let hint = match e {
        ParamError::OutOfRange { name: "position_delay" | "attitude_delay", .. } => format!(
            ": longer than the {DELAY_CAPACITY} control periods of history the controller keeps (period {} s)",
            s.simulation.control_period
        ),
        _ => String::new(),
    };
    ConfigError::new(key, format!("{e}{hint} (agent {i})"))
}

/// A P1 controller's parameter error at its key (estimator keys under `.estimator`, limits under the plant).
fn p1_error(s: &Scenario, i: usize, e: ParamError) -> ConfigError {
    let key = s.controller.key();
    let name = e.parameter();
    let path = match name {
        "kappa" | "gain" => format!("{key}.estimator.{name}"),
        "width" => format!("{key}.boundary_layer.width"),
        "offset" => format!("agents[{i}].formation_offset"),
        n if n.starts_with("k_") || n.contains("speed") || n.contains("path_angle") || n.starts_with("max_") => {
            format!("plant.kinematic_fixed_wing.{n}")
        }
        n => format!("{key}.{n}"),
    };
    ConfigError::new(path, format!("{e} (agent {i})"))
}

/// A core parameter error as a scenario error at `section.<parameter>`.
fn param_error(s: &Scenario, i: usize, section: &str, e: ParamError) -> ConfigError {
    let parameter = match e {
        ParamError::EsoNotHurwitz { .. } | ParamError::NotPositive { name: "l1" | "l2" | "l3" } => "l",
        _ => e.parameter(),
    };
    ConfigError::new(format!("{section}.{parameter}"), format!("{e} (agent {i}, m = {} kg)", s.agents[i].mass))
}
