//! A controller with the CBF filter inside its tick (`FilteredTick`), as the simulator drives
//! it: what P1's kinematic filter and the quadrotor filter share. The plant's part (`TickFilter`)
//! gives the hook of each tick; this part logs the filter's nominal and filtered force and its
//! state beside the controller's terms (`record_tick`), keeps the statistics, and hands the
//! rest to the wrapped controller.

use formation_core::safety::{AccelerationFilter, FilteredTick, SafetyCommand};
use formation_core::{Actuation, Controller, Observation, OwnState, SHARED_LEN, TickFlags, Vec3};

use super::filtered_controller::record_tick;
use crate::agent::{AgentController, SafetyStats, TickRecord, fill_record};

/// A plant's filter as the hook of a `FilteredTick` controller.
pub trait TickFilter {
    /// The hook of one tick.
    type Hook<'a>: AccelerationFilter<f64>
    where
        Self: 'a;

    /// The hook for the coming tick.
    fn hook(&mut self) -> Self::Hook<'_>;

    /// What the tick's filter call did, once the tick is over: its command and wall-clock time
    /// [us] (`None` when the controller made no call); the plant's own flags go to `flags`.
    fn finish(hook: Self::Hook<'_>, flags: &mut TickFlags) -> Option<(SafetyCommand<f64>, f64)>;
}

/// Controller `C` of drone `agent` whose desired acceleration goes through filter `F`.
pub struct FilterInTick<C, F> {
    inner: C,
    filter: F,
    agent: usize,
    /// the drone's nominal mass, for logging forces [kg]
    mass: f64,
    stats: SafetyStats,
}

impl<C, F> FilterInTick<C, F> {
    /// Drone `agent`'s (`mass` [kg]) controller `inner` behind `filter`.
    pub(super) fn wrap(inner: C, filter: F, agent: usize, mass: f64) -> Self {
        Self { inner, filter, agent, mass, stats: SafetyStats::default() }
    }
}

impl<C: FilteredTick<f64> + Send, F: TickFilter + Send> AgentController for FilterInTick<C, F> {
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord) {
        let mut hook = self.filter.hook();
        let output = self.inner.tick_filtered(observation, dt, &mut hook);
        fill_record::<C>(&output, out);
        // no call when the controller refused a non-finite state (its fallback command, flagged)
        if let Some((cmd, time_us)) = F::finish(hook, &mut out.flags) {
            self.stats.filter_time_us.push(time_us);
            // logged as forces `m a` (the agent's nominal mass), nominal and filtered, before the
            // lags or the attitude loop; on P2's plant the realised accelerations (the EDO's
            // estimate included)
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

    /// Outside commands (speed, heading and path angle; thrust and torques) are not filtered:
    /// they carry no desired acceleration.
    fn bound_external(&mut self, own: &OwnState<f64>, actuation: Actuation<f64>) -> (Actuation<f64>, bool) {
        Controller::bound_external(&mut self.inner, own, actuation)
    }

    fn safety(&self) -> Option<&SafetyStats> {
        Some(&self.stats)
    }
}
