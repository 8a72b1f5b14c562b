//! P1's controllers (PBSMC, consensus, ISMC, DMPC) behind the CBF safety filter: the filter
//! runs inside the controller's tick, on the law's desired inertial acceleration, before the
//! lag inversion to `[V^c, chi^c, gamma^c]` (`FilteredTick`), inside the box of what the lags
//! and Table 1 limits realise this period (docs/safety.md, "P1's kinematic fixed-wing").

use std::time::Instant;

use formation_core::model::KinematicLimits;
use formation_core::safety::{AccelerationFilter, CbfFilter, FilteredTick, SafetyCommand, speed_heading_path_polytope};
use formation_core::{Actuation, Controller, Observation, OwnState, SHARED_LEN, Vec3};

use super::filtered_controller::{SafetyStats, clarabel_in, record_tick};
use super::safety_config::{FILTER_CAPACITY, ResolvedSafety, SolverKind};
use crate::ConfigError;
use crate::controllers::{AgentController, KinematicWrap, TickRecord, fill_record};

/// One tick's filter call, as the controller's hook sees it.
struct KinematicHook<'a> {
    filter: &'a mut CbfFilter<f64, FILTER_CAPACITY>,
    limits: &'a KinematicLimits<f64>,
    solver: SolverKind,
    /// the filter's command and its wall-clock time [us]
    last: Option<(SafetyCommand<f64>, f64)>,
    /// the box could not be built (path angle beyond its limits): the law's command, flagged
    unbounded: bool,
}

impl AccelerationFilter<f64> for KinematicHook<'_> {
    fn filter(&mut self, obs: &Observation<'_, f64>, desired: Vec3<f64>) -> Vec3<f64> {
        let started = Instant::now();
        let Some(bound) = speed_heading_path_polytope(self.limits, &obs.own) else {
            self.unbounded = true;
            return desired;
        };
        let mut cmd = self.filter.filter_in(obs, desired, &bound);
        if self.solver == SolverKind::Clarabel {
            clarabel_in(self.filter, &mut cmd, &bound);
        }
        self.last = Some((cmd, started.elapsed().as_secs_f64() * 1e6));
        cmd.acceleration
    }
}

/// A P1 controller whose desired acceleration is filtered.
pub struct FilteredKinematic<C> {
    inner: C,
    filter: CbfFilter<f64, FILTER_CAPACITY>,
    limits: KinematicLimits<f64>,
    agent: usize,
    mass: f64,
    solver: SolverKind,
    stats: SafetyStats,
}

impl<C: FilteredTick<f64> + Send> AgentController for FilteredKinematic<C> {
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord) {
        let mut hook = KinematicHook {
            filter: &mut self.filter,
            limits: &self.limits,
            solver: self.solver,
            last: None,
            unbounded: false,
        };
        let output = self.inner.tick_filtered(observation, dt, &mut hook);
        let (last, unbounded) = (hook.last, hook.unbounded);
        fill_record::<C>(&output, out);
        out.flags.non_finite_input |= unbounded;
        // no call when the controller refused a non-finite state (its fallback command, flagged)
        if let Some((cmd, time_us)) = last {
            self.stats.filter_time_us.push(time_us);
            // logged as forces `m a` (the agent's nominal mass), nominal and filtered, before the lags
            let (nominal, filtered) = (cmd.nominal * self.mass, cmd.acceleration * self.mass);
            record_tick(&mut self.stats, self.agent, observation, &cmd, nominal, filtered, out);
        }
    }

    fn shared(&self, own: &OwnState<f64>) -> [f64; SHARED_LEN] {
        Controller::shared(&self.inner, own)
    }

    fn disturbance_estimate(&self) -> Option<Vec3<f64>> {
        Controller::disturbance_estimate(&self.inner)
    }

    /// Outside speed, heading and path-angle commands are not filtered (no desired acceleration).
    fn bound_external(&mut self, own: &OwnState<f64>, actuation: Actuation<f64>) -> (Actuation<f64>, bool) {
        Controller::bound_external(&mut self.inner, own, actuation)
    }

    fn safety(&self) -> Option<&SafetyStats> {
        Some(&self.stats)
    }
}

/// Wraps drone `agent`'s P1 controller in the filter; `settings.kinematic` holds the limits
/// (set by `resolve` on `[plant.kinematic_fixed_wing]`).
pub(crate) struct WithKinematicFilter {
    /// the drone
    pub agent: usize,
    /// its mass, for logging forces [kg]
    pub mass: f64,
    /// the resolved `[safety]`
    pub settings: ResolvedSafety,
}

impl KinematicWrap for WithKinematicFilter {
    fn wrap<C: FilteredTick<f64> + Send + 'static>(
        self,
        controller: C,
    ) -> Result<Box<dyn AgentController>, ConfigError> {
        let filter = CbfFilter::new(self.settings.params)
            .map_err(|e| ConfigError::new(format!("safety.{}", e.parameter()), e.to_string()))?;
        let Some(limits) = self.settings.kinematic else {
            return Err(ConfigError::new("safety.filter", "no kinematic limits resolved for the P1 filter"));
        };
        Ok(Box::new(FilteredKinematic {
            inner: controller,
            filter,
            limits,
            agent: self.agent,
            mass: self.mass,
            solver: self.settings.solver,
            stats: SafetyStats::default(),
        }))
    }
}
