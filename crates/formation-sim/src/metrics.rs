//! What a run is judged by, computed on the true states every control period.

pub mod formation_error;
pub mod pairwise;
pub mod run_metrics;
pub mod sync_error;

pub use formation_error::{FormationMetrics, FormationPoint, FormationSample, FormationSummary};
pub use pairwise::{ClosestPair, closest_pair};
pub use run_metrics::{RunMetrics, RunMetricsSummary, SeriesPoint};
pub use sync_error::{max_velocity_error, sync_error};
