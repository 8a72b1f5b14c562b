//! What happened during a run, at a time (`summary.json`'s `events`): a fault's window
//! opening and closing, a non-finite reading injected, a drone entering an obstacle. Runs
//! without any leave the list out, so their summaries keep their bytes.

use serde::Serialize;

/// One thing that happened during a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunEvent {
    /// simulated time [s]
    pub time: f64,
    /// `fault_starts`, `fault_ends`, `non_finite_reading` or `obstacle_entry`
    pub event: &'static str,
    /// index of the fault in `[[faults]]`
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fault: Option<usize>,
    /// the fault's kind (`dropout`, `link_cut`, ...)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<&'static str>,
    /// the drone concerned
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agent: Option<usize>,
    /// the link concerned, `[sender, receiver]`
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link: Option<[usize; 2]>,
    /// the obstacle entered (index in `[[obstacles]]`)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacle: Option<usize>,
    /// deepest penetration of the stay inside the obstacle [m]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
    /// at `fault_ends`: messages the fault dropped, or readings it corrupted
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<u64>,
}

impl RunEvent {
    /// An event at `time` with nothing else said.
    pub fn at(time: f64, event: &'static str) -> Self {
        Self { time, event, fault: None, kind: None, agent: None, link: None, obstacle: None, depth: None, count: None }
    }
}
