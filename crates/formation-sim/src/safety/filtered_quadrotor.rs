//! P4's quadrotor controllers behind the CBF safety filter: the filter runs inside the
//! controller's tick, on the position loop's desired acceleration, before `thrust_vector`
//! and the attitude loop (`FilteredTick`), inside the inner polytope of what the tilt and
//! thrust limits reach (docs/safety.md, "Quadrotors").

use std::time::Instant;

use formation_core::safety::{
    AccelerationFilter, CbfFilter, FilteredTick, InputPolytope, OwnMotionMargin, RightHandRule, SafetyCommand,
    SafetyStatus, attitude_lag_margin,
};
use formation_core::{Actuation, Controller, Observation, OwnState, SHARED_LEN, Vec3};

use super::filtered_controller::{SafetyStats, clarabel_in, record_tick};
use super::safety_config::{FILTER_CAPACITY, ResolvedSafety, SolverKind};
use crate::controllers::{AgentController, TickRecord, fill_record};

/// What the hook remembers between ticks: the acceleration it applied and whether the
/// filter changed it (for the attitude-lag margin and the deadlock rule).
#[derive(Clone, Copy, Debug, Default)]
struct LastApplied {
    acceleration: Option<Vec3<f64>>,
    filtered: bool,
}

/// The quadrotor-only additions: the attitude-lag margin and the right-hand rule.
#[derive(Clone, Copy, Debug)]
struct QuadrotorExtras {
    gravity: f64,
    lag_time_constant: Option<f64>,
    deadlock: Option<RightHandRule<f64>>,
}

/// One tick's filter call, as the controller's hook sees it.
struct CbfHook<'a> {
    filter: &'a mut CbfFilter<f64, FILTER_CAPACITY>,
    bound: &'a InputPolytope<f64>,
    solver: SolverKind,
    extras: QuadrotorExtras,
    previous: LastApplied,
    last: Option<(SafetyCommand<f64>, f64)>,
}

impl AccelerationFilter<f64> for CbfHook<'_> {
    fn filter(&mut self, obs: &Observation<'_, f64>, desired: Vec3<f64>) -> Vec3<f64> {
        let started = Instant::now();
        let x = self.extras;
        let margin = match (x.lag_time_constant, self.previous.acceleration) {
            (Some(tau), Some(applied)) => attitude_lag_margin(&applied, &obs.own.attitude, x.gravity, tau).1,
            _ => OwnMotionMargin::zero(),
        };
        let nominal = match x.deadlock {
            Some(rule) => rule.perturb(desired, &obs.own.velocity, self.previous.filtered),
            None => desired,
        };
        let mut cmd = self.filter.filter_in_with_margin(obs, nominal, self.bound, margin);
        // logged against the controller's own desired acceleration (the bias counts as deviation)
        if nominal != desired && cmd.status == SafetyStatus::Nominal {
            cmd.status = SafetyStatus::Filtered;
        }
        cmd.nominal = desired;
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
    extras: QuadrotorExtras,
    previous: LastApplied,
    stats: SafetyStats,
}

impl<C> FilteredQuadrotor<C> {
    /// Wraps drone `agent`'s controller (`mass` [kg], `gravity` [m/s^2]); `settings.quadrotor`
    /// holds the polytope (checked by `resolve`).
    pub fn new(
        inner: C,
        agent: usize,
        mass: f64,
        gravity: f64,
        settings: ResolvedSafety,
    ) -> Result<Self, formation_core::ParamError> {
        Ok(Self {
            inner,
            filter: CbfFilter::new(settings.params)?,
            bound: settings.quadrotor.unwrap_or_else(InputPolytope::empty),
            agent,
            mass,
            solver: settings.solver,
            extras: QuadrotorExtras {
                gravity,
                lag_time_constant: settings.attitude_lag_time_constant,
                deadlock: settings.deadlock,
            },
            previous: LastApplied::default(),
            stats: SafetyStats::default(),
        })
    }
}

impl<C: FilteredTick<f64> + Send> AgentController for FilteredQuadrotor<C> {
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord) {
        let mut hook = CbfHook {
            filter: &mut self.filter,
            bound: &self.bound,
            solver: self.solver,
            extras: self.extras,
            previous: self.previous,
            last: None,
        };
        let output = self.inner.tick_filtered(observation, dt, &mut hook);
        let last = hook.last;
        self.previous = match last {
            Some((cmd, _)) => {
                LastApplied { acceleration: Some(cmd.acceleration), filtered: cmd.status != SafetyStatus::Nominal }
            }
            None => LastApplied::default(),
        };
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
