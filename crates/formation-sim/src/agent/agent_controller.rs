//! A drone's controller as the simulator sees it: one object-safe interface over
//! `formation_core::Controller`, which every kind builds and the safety filter wraps.

use formation_core::{Actuation, Controller, Observation, OwnState, SHARED_LEN, Vec3};

use super::safety_stats::SafetyStats;
use super::tick_record::{TickRecord, fill_record};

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
    fn safety(&self) -> Option<&SafetyStats> {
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
