//! The `safety` section of the run summary: what the filters did, deterministically
//! (no wall-clock time), and the infeasible events with time and drone.

use serde::Serialize;

use crate::agent::{InfeasibleEvent, SafetyStats};

/// Infeasible events listed in the summary (all are counted).
pub const EVENTS_LISTED: usize = 100;

/// What the safety filters of every drone did over a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SafetySummary {
    /// filter calls, all drones
    pub ticks: u64,
    /// fraction of the calls that changed the command [-]
    pub modified_fraction: f64,
    /// calls whose constraints could not all hold
    pub infeasible_events: usize,
    /// mean over calls of `|F - F_nom|` [N]
    pub mean_deviation: f64,
    /// barriers left out for lack of room, all calls
    pub dropped_barriers: u64,
    /// the first infeasible events, in time order
    pub events: Vec<InfeasibleEvent>,
}

impl SafetySummary {
    /// The summary of the drones' records (`None` when no drone is filtered).
    pub fn of<'a>(stats: impl Iterator<Item = &'a SafetyStats>) -> Option<Self> {
        let mut any = false;
        let (mut ticks, mut modified, mut deviation, mut dropped) = (0u64, 0u64, 0.0, 0u64);
        let mut events: Vec<InfeasibleEvent> = Vec::new();
        for s in stats {
            any = true;
            ticks += s.ticks;
            modified += s.modified;
            deviation += s.deviation_sum;
            dropped += s.dropped;
            events.extend_from_slice(&s.infeasible);
        }
        if !any {
            return None;
        }
        events.sort_by(|a, b| a.time.total_cmp(&b.time).then(a.agent.cmp(&b.agent)));
        let count = events.len();
        events.truncate(EVENTS_LISTED);
        Some(Self {
            ticks,
            modified_fraction: modified as f64 / ticks.max(1) as f64,
            infeasible_events: count,
            mean_deviation: deviation / ticks.max(1) as f64,
            dropped_barriers: dropped,
            events,
        })
    }
}

/// Median and 99th percentile of the filter's wall-clock time per call [us] (NaN without calls).
pub fn filter_time_percentiles<'a>(stats: impl Iterator<Item = &'a SafetyStats>) -> (f64, f64) {
    let mut t: Vec<f64> = stats.flat_map(|s| s.filter_time_us.iter().copied()).collect();
    if t.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    t.sort_by(f64::total_cmp);
    let at = |q: f64| t[((t.len() - 1) as f64 * q).round() as usize];
    (at(0.5), at(0.99))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_are_merged_in_time_order_and_counted() {
        let ev = |time, agent| InfeasibleEvent { time, agent, fallback: "slack", slack: 1.0, min_barrier: 0.0 };
        let a = SafetyStats {
            ticks: 10,
            modified: 5,
            infeasible: vec![ev(0.2, 0)],
            deviation_sum: 10.0,
            ..Default::default()
        };
        let b = SafetyStats {
            ticks: 10,
            modified: 1,
            infeasible: vec![ev(0.1, 1)],
            deviation_sum: 0.0,
            ..Default::default()
        };
        let s = SafetySummary::of([a, b].iter()).unwrap();
        assert_eq!(s.infeasible_events, 2);
        assert_eq!(s.events[0].agent, 1);
        assert!((s.modified_fraction - 0.3).abs() < 1e-12 && (s.mean_deviation - 0.5).abs() < 1e-12);
        assert!(SafetySummary::of(std::iter::empty()).is_none());
    }

    #[test]
    fn percentiles_of_filter_times() {
        let s = SafetyStats { filter_time_us: (1..=100).map(f64::from).collect(), ..Default::default() };
        let (median, p99) = filter_time_percentiles(std::iter::once(&s));
        assert!((50.0..=51.0).contains(&median) && (98.0..=100.0).contains(&p99));
    }
}
