//! What a run is judged by, computed on the true states every control period.

pub mod fencing;
pub mod formation_error;
pub mod payload_summary;
pub mod run_metrics;
pub mod series_folds;
pub mod step_response;
pub mod sync_error;
pub mod tracking_indices;

pub use crate::spatial::pairwise::{ClosestPair, closest_pair};
pub use fencing::{FencingBounds, FencingMetrics, FencingPoint, FencingStep, FencingSummary, LinkEvent, fencing_error};
pub use formation_error::{FormationMetrics, FormationPoint, FormationSample, FormationSummary};
pub use payload_summary::{PayloadSummary, SlackEvent};
pub use run_metrics::{RunMetrics, RunMetricsSummary, SeriesPoint};
pub use step_response::{StepResponse, step_response};
pub use sync_error::{max_velocity_error, sync_error};
pub use tracking_indices::{TrackingIndices, tracking_indices};
