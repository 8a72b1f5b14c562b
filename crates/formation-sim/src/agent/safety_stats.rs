//! What a drone's safety filter did over a run: the statistics the summary, the report and
//! the Python API read, whatever filter produced them.

use serde::Serialize;

/// One tick at which the filter's constraints could not all hold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct InfeasibleEvent {
    /// time [s]
    pub time: f64,
    /// the drone
    pub agent: usize,
    /// the fallback applied (`slack` or `brake`)
    pub fallback: &'static str,
    /// slack of the barriers [m/s^2]
    pub slack: f64,
    /// smallest barrier value with margins [m]
    pub min_barrier: f64,
}

/// What one drone's filter did over a run.
#[derive(Clone, Debug, Default)]
pub struct SafetyStats {
    /// ticks filtered
    pub ticks: u64,
    /// ticks whose command the filter changed
    pub modified: u64,
    /// ticks with infeasible constraints
    pub infeasible: Vec<InfeasibleEvent>,
    /// sum over ticks of `|F - F_nom|` [N]
    pub deviation_sum: f64,
    /// barriers left out for lack of room, over the run
    pub dropped: u64,
    /// wall-clock time of each filter call [us] (machine-dependent, never in the summary)
    pub filter_time_us: Vec<f64>,
}
