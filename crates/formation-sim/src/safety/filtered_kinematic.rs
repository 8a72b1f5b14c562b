//! P1's controllers (PBSMC, consensus, ISMC, DMPC) behind the CBF safety filter: the filter
//! runs inside the controller's tick, on the law's desired inertial acceleration, before the
//! lag inversion to `[V^c, chi^c, gamma^c]` (`FilteredTick`), inside the box of what the lags
//! and Table 1 limits realise this period (docs/safety.md, "P1's kinematic fixed-wing").

use std::time::Instant;

use formation_core::model::KinematicLimits;
use formation_core::safety::{AccelerationFilter, CbfFilter, FilteredTick, SafetyCommand, speed_heading_path_polytope};
use formation_core::{Observation, TickFlags, Vec3};

use super::filter_in_tick::{FilterInTick, TickFilter};
use super::filtered_controller::clarabel_in;
use super::safety_config::{FILTER_CAPACITY, ResolvedSafety, SafetyBound, SolverKind};
use crate::ConfigError;
use crate::agent::AgentController;

/// One tick's filter call, as the controller's hook sees it.
pub struct KinematicHook<'a> {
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

/// P1's filter: the QP inside the box the lags and limits realise.
pub struct KinematicFilter {
    filter: CbfFilter<f64, FILTER_CAPACITY>,
    limits: KinematicLimits<f64>,
    solver: SolverKind,
}

impl TickFilter for KinematicFilter {
    type Hook<'a> = KinematicHook<'a>;

    fn hook(&mut self) -> KinematicHook<'_> {
        KinematicHook {
            filter: &mut self.filter,
            limits: &self.limits,
            solver: self.solver,
            last: None,
            unbounded: false,
        }
    }

    fn finish(hook: KinematicHook<'_>, flags: &mut TickFlags) -> Option<(SafetyCommand<f64>, f64)> {
        flags.non_finite_input |= hook.unbounded;
        hook.last
    }
}

/// A P1 controller whose desired acceleration is filtered.
pub type FilteredKinematic<C> = FilterInTick<C, KinematicFilter>;

/// Drone `agent`'s P1 controller (`mass` [kg], for logging forces) behind the filter;
/// `settings.bound` holds the limits (set by `resolve_safety` on `[plant.kinematic_fixed_wing]`).
pub fn filtered_kinematic<C: FilteredTick<f64> + Send + 'static>(
    controller: C,
    agent: usize,
    mass: f64,
    settings: ResolvedSafety,
) -> Result<Box<dyn AgentController>, ConfigError> {
    let filter = CbfFilter::new(settings.params).map_err(super::safety_param_error)?;
    let SafetyBound::Kinematic(limits) = settings.bound else {
        return Err(ConfigError::new("safety.filter", "no kinematic limits resolved for the P1 filter"));
    };
    let filter = KinematicFilter { filter, limits, solver: settings.solver };
    Ok(Box::new(FilteredKinematic::wrap(controller, filter, agent, mass)))
}
