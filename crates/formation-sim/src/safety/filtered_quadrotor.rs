//! P4's quadrotor controllers behind the CBF safety filter: the filter runs inside the
//! controller's tick, on the position loop's desired acceleration, before `thrust_vector`
//! and the attitude loop (`FilteredTick`), inside the inner polytope of what the tilt and
//! thrust limits reach (docs/safety.md, "Quadrotors").

use std::time::Instant;

use formation_core::safety::{AccelerationFilter, CbfFilter, FilteredTick, InputPolytope, SafetyCommand};
use formation_core::{Actuation, Controller, Observation, OwnState, SHARED_LEN, Vec3};

use super::filtered_controller::{SafetyStats, clarabel_in, record_tick};
use super::safety_config::{FILTER_CAPACITY, ResolvedSafety, SolverKind};
use crate::controllers::{AgentController, TickRecord, fill_record};

/// One tick's filter call, as the controller's hook sees it.
struct CbfHook<'a> {
    filter: &'a mut CbfFilter<f64, FILTER_CAPACITY>,
    bound: &'a InputPolytope<f64>,
    solver: SolverKind,
    last: Option<(SafetyCommand<f64>, f64)>,
}

impl AccelerationFilter<f64> for CbfHook<'_> {
    fn filter(&mut self, obs: &Observation<'_, f64>, desired: Vec3<f64>) -> Vec3<f64> {
        let started = Instant::now();
        let mut cmd = self.filter.filter_in(obs, desired, self.bound);
        if self.solver == SolverKind::Clarabel {
            clarabel_in(self.filter, &mut cmd, self.bound);
        }
        self.last = Some((cmd, started.elapsed().as_secs_f64() * 1e6));
        cmd.acceleration
    }
}

/// A P4 controller whose desired acceleration is filtered.
pub struct FilteredQuadrotor<C> {
    inner: C,
    filter: CbfFilter<f64, FILTER_CAPACITY>,
    bound: InputPolytope<f64>,
    agent: usize,
    mass: f64,
    solver: SolverKind,
    stats: SafetyStats,
}

impl<C> FilteredQuadrotor<C> {
    /// Wraps drone `agent`'s controller; `settings.quadrotor` holds the polytope (checked by `resolve`).
    pub fn new(
        inner: C,
        agent: usize,
        mass: f64,
        settings: ResolvedSafety,
    ) -> Result<Self, formation_core::ParamError> {
        Ok(Self {
            inner,
            filter: CbfFilter::new(settings.params)?,
            bound: settings.quadrotor.unwrap_or_else(InputPolytope::empty),
            agent,
            mass,
            solver: settings.solver,
            stats: SafetyStats::default(),
        })
    }
}

impl<C: FilteredTick<f64> + Send> AgentController for FilteredQuadrotor<C> {
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord) {
        let mut hook = CbfHook { filter: &mut self.filter, bound: &self.bound, solver: self.solver, last: None };
        let output = self.inner.tick_filtered(observation, dt, &mut hook);
        let last = hook.last;
        fill_record::<C>(&output, out);
        // no call when the controller refused a non-finite state (its hover command, flagged)
        if let Some((cmd, time_us)) = last {
            self.stats.filter_time_us.push(time_us);
            // logged as forces `m a`, nominal and filtered (before the attitude loop), like the other plants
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

    /// Outside thrust-and-torque commands are not filtered (no desired acceleration).
    fn bound_external(&mut self, own: &OwnState<f64>, actuation: Actuation<f64>) -> (Actuation<f64>, bool) {
        Controller::bound_external(&mut self.inner, own, actuation)
    }

    fn safety(&self) -> Option<&SafetyStats> {
        Some(&self.stats)
    }
}
