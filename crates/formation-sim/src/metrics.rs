//! What a run is judged by, computed on the true states every control period.

pub mod pairwise;
pub mod run_metrics;
pub mod sync_error;

pub use pairwise::{ClosestPair, closest_pair};
pub use run_metrics::{RunMetrics, RunMetricsSummary, SeriesPoint};
pub use sync_error::{max_velocity_error, sync_error};
