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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_match_the_folds_of_the_kept_series_bit_for_bit() {
        let points: Vec<SeriesPoint> = (0..50)
            .map(|k| {
                let t = k as f64 * 0.1;
                let d = if k % 7 == 0 { f64::NAN } else { (t * 1.3).sin() + 2.0 };
                SeriesPoint {
                    time: t,
                    min_distance: (t - 2.0).abs() + 1.0,
                    sync_error: (t * 0.7).cos().abs(),
                    disturbance_error: d,
                }
            })
            .collect();
        let mut f = SeriesFolds::default();
        f.watch_after(2.0);
        points.iter().for_each(|p| f.push(*p));
        let min = points.iter().map(|p| p.min_distance).fold(f64::INFINITY, f64::min);
        let max = points.iter().map(|p| p.sync_error).fold(0.0, f64::max);
        let late = || points.iter().filter(|p| p.time >= 2.0);
        let sync_late = late().map(|p| p.sync_error).fold(f64::NAN, f64::max);
        let dist_late = late().map(|p| p.disturbance_error).fold(f64::NAN, f64::max);
        assert_eq!(f.min_distance().to_bits(), min.to_bits());
        assert_eq!(f.sync_error_max().to_bits(), max.to_bits());
        assert_eq!(
            f.maxima_after(2.0).map(|(s, d)| (s.to_bits(), d.to_bits())),
            Some((sync_late.to_bits(), dist_late.to_bits()))
        );
        // by time: the first point's disturbance error is NaN, which `==` never equals
        assert_eq!(f.first().map(|p| p.time), points.first().map(|p| p.time));
        assert_eq!(f.last().map(|p| p.time), points.last().map(|p| p.time));
        assert_eq!(f.maxima_after(1.0), None);
    }
}
