//! What the claims and the summary read of the run's scalar time series, folded as each
//! point arrives: its first and last points, the smallest closest-pair distance, the largest
//! `mu(t)`, and the largest `mu(t)` and disturbance error after each claim's `after`. A run
//! that does not keep the series (the command line) then holds constant memory however long
//! it runs, and measures every claim to the same bits as one folding the kept series.

use super::run_metrics::SeriesPoint;

/// The largest values from `after` on (NaN before any point there), as `fold(NaN, f64::max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Window {
    after: f64,
    sync_error_max: f64,
    disturbance_error_max: f64,
}

/// The folds of one series.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesFolds {
    first: Option<SeriesPoint>,
    last: Option<SeriesPoint>,
    /// `fold(INFINITY, f64::min)` of the closest-pair distances
    min_distance: f64,
    /// `fold(0, f64::max)` of `mu(t)`
    sync_error_max: f64,
    windows: Vec<Window>,
}

impl Default for SeriesFolds {
    fn default() -> Self {
        Self { first: None, last: None, min_distance: f64::INFINITY, sync_error_max: 0.0, windows: Vec::new() }
    }
}

impl SeriesFolds {
    /// Also folds the maxima from `after` on (a claim's window start) [s].
    pub fn watch_after(&mut self, after: f64) {
        if !self.windows.iter().any(|w| w.after.to_bits() == after.to_bits()) {
            let nan = f64::NAN;
            self.windows.push(Window { after, sync_error_max: nan, disturbance_error_max: nan });
        }
    }

    /// Folds in the next point.
    pub fn push(&mut self, p: SeriesPoint) {
        self.first.get_or_insert(p);
        self.last = Some(p);
        self.min_distance = self.min_distance.min(p.min_distance);
        self.sync_error_max = self.sync_error_max.max(p.sync_error);
        for w in self.windows.iter_mut().filter(|w| p.time >= w.after) {
            w.sync_error_max = w.sync_error_max.max(p.sync_error);
            w.disturbance_error_max = w.disturbance_error_max.max(p.disturbance_error);
        }
    }

    /// The first point.
    pub fn first(&self) -> Option<SeriesPoint> {
        self.first
    }

    /// The last point.
    pub fn last(&self) -> Option<SeriesPoint> {
        self.last
    }

    /// The smallest closest-pair distance (infinite before any point) [m].
    pub fn min_distance(&self) -> f64 {
        self.min_distance
    }

    /// The largest `mu(t)` (0 before any point).
    pub fn sync_error_max(&self) -> f64 {
        self.sync_error_max
    }

    /// The largest `mu(t)` and disturbance error from `after` on, when that window is watched.
    pub fn maxima_after(&self, after: f64) -> Option<(f64, f64)> {
        self.windows
            .iter()
            .find(|w| w.after.to_bits() == after.to_bits())
            .map(|w| (w.sync_error_max, w.disturbance_error_max))
    }
}
