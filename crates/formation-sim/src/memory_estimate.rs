//! What a run will allocate, estimated from counts before anything is built, so that `check`
//! refuses a scenario that would abort on a failed allocation instead of running it.
//!
//! The estimate adds the large terms: every sender's broadcast history (`agents x slots x
//! one cache line`), every link with its delivery bits (`links x (link + slots / 8)`), a
//! fixed share per drone (plant state, controller, per-step buffers, cell grid, per-drone
//! metrics) and the claims' time series (one point per control period). Counts come from
//! the configuration, never from materialising the graph.

use crate::ConfigError;
use crate::network::channel::{MAX_HISTORY_SLOTS, history_capacity, history_slots};
use crate::scenario::Scenario;

/// Largest estimated allocation of a run that `check` accepts [bytes] (4 GiB).
pub const MEMORY_BUDGET: u64 = 4 << 30;

/// Bytes of one history slot (a broadcast's time, position and velocity on one cache line).
const SLOT_BYTES: u64 = 64;

/// Bytes of one link beyond its delivery bits (ends, weight, delay, loss stream, counters).
const LINK_BYTES: u64 = 256;

/// Bytes per drone beyond its history and links: plant state, controller, tick record,
/// message and sample buffers, its cell-grid entries and per-drone metric sums.
const PER_AGENT_BYTES: u64 = 4096;

/// Bytes per control period of the claims' time series (32-byte points; a growing `Vec`
/// may hold up to twice what it uses).
const SERIES_BYTES_PER_STEP: u64 = 64;

/// The parts of the estimate, in bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// every sender's broadcast history
    pub histories: u64,
    /// every link with its delivery bits
    pub links: u64,
    /// the per-drone share
    pub agents: u64,
    /// the claims' time series
    pub series: u64,
}

impl MemoryEstimate {
    /// The estimate for `s` (saturating: a count beyond `u64` reads as `u64::MAX`).
    pub fn of(s: &Scenario) -> Self {
        let n = s.agents.len() as u64;
        let slots = history_slots(&s.network);
        // a history beyond the network's own bound is refused by its check, with its key
        let capacity = if slots.is_finite() && slots <= MAX_HISTORY_SLOTS { history_capacity(slots) as u64 } else { 0 };
        let links = s.network.topology.link_count(s.agents.len()) as u64;
        let steps = s.simulation.duration / s.simulation.control_period;
        let steps = if steps.is_finite() && steps >= 0.0 { steps.min(1e18) as u64 } else { 0 };
        Self {
            histories: n.saturating_mul(capacity).saturating_mul(SLOT_BYTES),
            links: links.saturating_mul(LINK_BYTES.saturating_add(capacity / 8)),
            agents: n.saturating_mul(PER_AGENT_BYTES),
            series: steps.saturating_mul(SERIES_BYTES_PER_STEP),
        }
    }

    /// All parts.
    pub fn total(&self) -> u64 {
        self.histories.saturating_add(self.links).saturating_add(self.agents).saturating_add(self.series)
    }

    /// The key that moves the largest part, and how.
    fn remedy(&self) -> (&'static str, &'static str) {
        let largest = self.histories.max(self.links).max(self.agents).max(self.series);
        if largest == self.histories {
            (
                "network.history",
                "shorten `network.history`, lengthen `network.message_period` or use fewer `[[agents]]`",
            )
        } else if largest == self.links {
            ("network.topology", "use a sparser `network.topology` (a ring, or fewer edges) or fewer `[[agents]]`")
        } else if largest == self.agents {
            ("agents", "use fewer `[[agents]]`")
        } else {
            ("simulation.duration", "shorten `simulation.duration` or lengthen `simulation.control_period`")
        }
    }
}

/// Refuses a scenario whose run would need more than [`MEMORY_BUDGET`], naming the figure
/// and the key to change.
pub fn check_memory(s: &Scenario) -> Result<(), ConfigError> {
    let e = MemoryEstimate::of(s);
    if e.total() <= MEMORY_BUDGET {
        return Ok(());
    }
    let (key, how) = e.remedy();
    Err(ConfigError::new(
        key,
        format!(
            "the run would need about {} of memory ({} histories, {} links, {} per-drone state, {} time series), more than the {} budget: {how}",
            gib(e.total()),
            gib(e.histories),
            gib(e.links),
            gib(e.agents),
            gib(e.series),
            gib(MEMORY_BUDGET)
        ),
    ))
}

/// `bytes` as "17.2 GiB".
fn gib(bytes: u64) -> String {
    format!("{:.1} GiB", bytes as f64 / f64::from(1u32 << 30))
}
