//! P0 metric 2 for large swarms: the closest pair `min_{i<j} |p_i - p_j|` through the cell
//! grid, equal to the all-pairs answer (same pair on ties, same distance).

use formation_core::Vec3;

use super::CellGrid;
use super::pairwise::closest_pair;

/// The closest pair at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPair {
    /// `min_{i<j} E_ij` [m]
    pub distance: f64,
    /// the pair `(i, j)`, `i < j`
    pub pair: [usize; 2],
}

/// Reusable buffers of the grid search; remembers the last closest pair.
#[derive(Clone, Debug, Default)]
pub struct ClosestPairSearch {
    grid: CellGrid,
    last: Option<[usize; 2]>,
}

impl ClosestPairSearch {
    /// An empty search.
    pub fn new() -> Self {
        Self::default()
    }

    /// The closest pair of `positions` (`None` with fewer than two), the first in row-major
    /// `(i, j)` order among equal distances, exactly as [`closest_pair`] finds it.
    ///
    /// Any current pair distance bounds the minimum from above, so the grid is built with
    /// the smallest of `|p_i - p_{i+1}|` and the last closest pair's distance now: every pair
    /// at the minimum then lies in neighbouring cells. Non-finite positions (or a zero
    /// bound) fall back to the all-pairs loop.
    pub fn find(&mut self, positions: &[Vec3<f64>]) -> Option<ClosestPair> {
        let n = positions.len();
        if n < 2 {
            return None;
        }
        if positions.iter().any(|p| !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite())) {
            return self.remember(closest_pair(positions, None));
        }
        let mut bound2 = f64::INFINITY;
        for w in positions.windows(2) {
            bound2 = bound2.min((w[0] - w[1]).norm_squared());
        }
        if let Some([i, j]) = self.last.filter(|[i, j]| *i < n && *j < n) {
            bound2 = bound2.min((positions[i] - positions[j]).norm_squared());
        }
        let bound = bound2.sqrt();
        if !(bound > 0.0 && bound.is_finite()) {
            return self.remember(closest_pair(positions, None));
        }
        self.grid.rebuild(positions, bound);
        // lexicographic minimum of (d^2, i, j) over the pairs i < j found
        let mut best: Option<(f64, usize, usize)> = None;
        for (i, p_i) in positions.iter().enumerate() {
            self.grid.for_each_near(p_i, |j, _| {
                if j <= i {
                    return;
                }
                let d2 = (positions[i] - positions[j]).norm_squared();
                if d2 <= bound2 && best.is_none_or(|(b, bi, bj)| d2 < b || (d2 == b && (i, j) < (bi, bj))) {
                    best = Some((d2, i, j));
                }
            });
        }
        let found = best.map(|(d2, i, j)| ClosestPair { distance: d2.sqrt(), pair: [i, j] });
        self.remember(found.or_else(|| closest_pair(positions, None)))
    }

    /// Remembers `c` as the last closest pair (its distance then bounds the next search).
    pub fn remember(&mut self, c: Option<ClosestPair>) -> Option<ClosestPair> {
        self.last = c.map(|c| c.pair);
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    #[test]
    fn the_grid_finds_the_all_pairs_closest_pair() {
        let mut search = ClosestPairSearch::new();
        for seed in 0..20 {
            let mut rng = Rng::new(seed, 1);
            let n = 50 + 40 * seed as usize;
            let mut p: Vec<Vec3<f64>> = (0..n)
                .map(|_| Vec3::new(rng.uniform_in(0.0, 500.0), rng.uniform_in(0.0, 500.0), rng.uniform_in(0.0, 20.0)))
                .collect();
            assert_eq!(search.find(&p), closest_pair(&p, None), "seed {seed}");
            // moved a little: the remembered pair is only a bound, never the answer by itself
            for q in p.iter_mut() {
                *q += Vec3::new(rng.uniform_in(-3.0, 3.0), rng.uniform_in(-3.0, 3.0), 0.0);
            }
            assert_eq!(search.find(&p), closest_pair(&p, None), "seed {seed}, moved");
        }
    }

    #[test]
    fn ties_go_to_the_first_pair_as_in_all_pairs() {
        // a perfect lattice: every neighbouring pair is at the same distance
        let p: Vec<Vec3<f64>> =
            (0..100).map(|k| Vec3::new((k % 10) as f64 * 15.0, (k / 10) as f64 * 15.0, 0.0)).collect();
        let mut search = ClosestPairSearch::new();
        let mut reversed = p.clone();
        reversed.reverse();
        assert_eq!(search.find(&p), closest_pair(&p, None));
        assert_eq!(search.find(&reversed), closest_pair(&reversed, None));
        let mut coincident = p.clone();
        coincident[40] = coincident[7];
        assert_eq!(search.find(&coincident), closest_pair(&coincident, None));
        coincident[3].x = f64::NAN;
        assert_eq!(search.find(&coincident).map(|c| c.pair), closest_pair(&coincident, None).map(|c| c.pair));
        assert_eq!(search.find(&p[..1]), None);
    }
}
