//! Quadrotor controllers behind the CBF safety filter: the filter runs inside the
//! controller's tick, on the position loop's desired acceleration, before the attitude loop
//! (`FilteredTick`), inside the inner polytope of what the tilt and thrust limits reach:
//! P4's (`thrust_vector`, docs/safety.md, "Quadrotors") and P2's transport controller (its
//! polytope per tick from the attitude, shifted by the EDO's estimate; "P2's slung load").

use std::time::Instant;

use formation_core::control::tilt_cosine;
use formation_core::safety::{
    AccelerationFilter, CbfFilter, InputPolytope, OwnMotionMargin, RightHandRule, SafetyCommand, SafetyStatus,
    attitude_lag_margin, slung_load_polytope,
};
use formation_core::{Observation, TickFlags, Vec3};

use super::filter_in_tick::{FilterInTick, TickFilter};
use super::filtered_controller::clarabel_in;
use super::safety_config::{FILTER_CAPACITY, ResolvedSafety, SafetyBound, SlungLoadBound, SolverKind};

/// What bounds a drone's commanded acceleration.
// one per drone, built once and never moved in a tick: the size difference does not matter
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
enum AccelerationBound {
    /// P4: the tilt and thrust polytope, the same at every tick
    Fixed(InputPolytope<f64>),
    /// P2: `U1 <= limit` through the gain `c / m` of the drone's attitude, and the tilt limit
    SlungLoad { limits: SlungLoadBound, mass: f64 },
}

impl AccelerationBound {
    /// The polytope of commanded accelerations at this observation.
    fn at(&self, obs: &Observation<'_, f64>) -> InputPolytope<f64> {
        match self {
            Self::Fixed(p) => *p,
            Self::SlungLoad { limits: b, mass } => {
                let c = tilt_cosine(&obs.own.attitude);
                // `resolve` checked the polytope exists down to c = 0.2; a non-finite attitude gives none
                slung_load_polytope(b.gravity, b.max_tilt, b.thrust_limit / mass, c)
                    .unwrap_or_else(InputPolytope::empty)
            }
        }
    }
}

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
pub struct CbfHook<'a> {
    filter: &'a mut CbfFilter<f64, FILTER_CAPACITY>,
    bound: &'a AccelerationBound,
    solver: SolverKind,
    extras: QuadrotorExtras,
    /// the last tick's, updated by `finish`
    previous: &'a mut LastApplied,
    last: Option<(SafetyCommand<f64>, f64)>,
}

impl CbfHook<'_> {
    /// The safe realised acceleration closest to `desired` inside `bound`, timed and kept for the record.
    fn solve(&mut self, obs: &Observation<'_, f64>, desired: Vec3<f64>, bound: &InputPolytope<f64>) -> Vec3<f64> {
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
        let mut cmd = self.filter.filter_in_with_margin(obs, nominal, bound, margin);
        // logged against the controller's own desired acceleration (the bias counts as deviation)
        if nominal != desired && cmd.status == SafetyStatus::Nominal {
            cmd.status = SafetyStatus::Filtered;
        }
        cmd.nominal = desired;
        if self.solver == SolverKind::Clarabel {
            clarabel_in(self.filter, &mut cmd, bound);
        }
        self.last = Some((cmd, started.elapsed().as_secs_f64() * 1e6));
        cmd.acceleration
    }
}

impl AccelerationFilter<f64> for CbfHook<'_> {
    fn filter(&mut self, obs: &Observation<'_, f64>, desired: Vec3<f64>) -> Vec3<f64> {
        let bound = self.bound.at(obs);
        self.solve(obs, desired, &bound)
    }

    /// The barriers act on the realised `commanded + disturbance`; the bound, which concerns the
    /// command, moves with the disturbance.
    fn filter_disturbed(
        &mut self,
        obs: &Observation<'_, f64>,
        commanded: Vec3<f64>,
        disturbance: Vec3<f64>,
    ) -> Option<Vec3<f64>> {
        let bound = self.bound.at(obs).translated(&disturbance);
        // P2's controller hands in its command within its own limits (`within_limits`)
        Some(self.solve(obs, commanded + disturbance, &bound) - disturbance)
    }
}

/// The quadrotor filter: the QP inside the tilt and thrust polytope (P4) or P2's per tick,
/// with the attitude-lag margin and the right-hand rule where `[safety]` asks for them.
pub struct QuadrotorFilter {
    filter: CbfFilter<f64, FILTER_CAPACITY>,
    bound: AccelerationBound,
    solver: SolverKind,
    extras: QuadrotorExtras,
    previous: LastApplied,
}

impl TickFilter for QuadrotorFilter {
    type Hook<'a> = CbfHook<'a>;

    fn hook(&mut self) -> CbfHook<'_> {
        CbfHook {
            filter: &mut self.filter,
            bound: &self.bound,
            solver: self.solver,
            extras: self.extras,
            previous: &mut self.previous,
            last: None,
        }
    }

    fn finish(hook: CbfHook<'_>, _flags: &mut TickFlags) -> Option<(SafetyCommand<f64>, f64)> {
        *hook.previous = match hook.last {
            Some((cmd, _)) => {
                LastApplied { acceleration: Some(cmd.acceleration), filtered: cmd.status != SafetyStatus::Nominal }
            }
            None => LastApplied::default(),
        };
        hook.last
    }
}

/// A P4 or P2 controller whose desired acceleration is filtered.
pub type FilteredQuadrotor<C> = FilterInTick<C, QuadrotorFilter>;

impl<C> FilteredQuadrotor<C> {
    /// Wraps drone `agent`'s controller (`mass` [kg], `gravity` [m/s^2]); `settings.bound` holds
    /// P4's polytope or P2's limits (checked by `resolve_safety`).
    pub fn new(
        inner: C,
        agent: usize,
        mass: f64,
        gravity: f64,
        settings: ResolvedSafety,
    ) -> Result<Self, formation_core::ParamError> {
        let filter = QuadrotorFilter {
            filter: CbfFilter::new(settings.params)?,
            bound: match settings.bound {
                SafetyBound::SlungLoad(limits) => AccelerationBound::SlungLoad { limits, mass },
                SafetyBound::Quadrotor(p) => AccelerationBound::Fixed(p),
                // `resolve_safety` gives quadrotor controllers one of the two
                _ => AccelerationBound::Fixed(InputPolytope::empty()),
            },
            solver: settings.solver,
            extras: QuadrotorExtras {
                gravity,
                lag_time_constant: settings.attitude_lag_time_constant,
                deadlock: settings.deadlock,
            },
            previous: LastApplied::default(),
        };
        Ok(Self::wrap(inner, filter, agent, mass))
    }
}
