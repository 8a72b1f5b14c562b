//! A uniform grid of cubic cells over the swarm's bounding box (a cell list), rebuilt each
//! step by a counting sort: every point within `cell` of a point lies in the 27 cells
//! around it.

use formation_core::Vec3;

/// Most cells per point before the cell edge is doubled (bounds memory for spread swarms).
const CELLS_PER_POINT: f64 = 8.0;

/// Points sorted by cell, x fastest, so the three cells of one (y, z) row are contiguous.
#[derive(Clone, Debug, Default)]
pub struct CellGrid {
    /// cell edge [m] (at least the edge asked for)
    cell: f64,
    /// lower corner of the bounding box of the finite points [m]
    origin: [f64; 3],
    /// cells along x, y, z
    dims: [usize; 3],
    /// points of cell `c` are `sorted[start[c]..start[c + 1]]`
    start: Vec<u32>,
    /// (position, index) of every finite point, by cell then index
    sorted: Vec<(Vec3<f64>, u32)>,
    /// cell of every input point (`usize::MAX` for a non-finite one)
    cell_of: Vec<usize>,
}

impl CellGrid {
    /// An empty grid.
    pub fn new() -> Self {
        Self::default()
    }

    /// Indexes `positions` in cells of edge at least `cell` [m] (finite, > 0). Non-finite
    /// points are left out: they are nobody's neighbour. No allocation once the buffers
    /// have grown to the swarm.
    pub fn rebuild(&mut self, positions: &[Vec3<f64>], cell: f64) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in positions.iter().filter(|p| is_finite(p)) {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if lo[0] > hi[0] {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        let limit = CELLS_PER_POINT * positions.len() as f64 + 64.0;
        let mut edge = cell;
        let cells_along = |edge: f64, k: usize| ((hi[k] - lo[k]) / edge).floor() + 1.0;
        // bounded: each doubling halves every ratio, and f64 has < 2100 binary exponents
        for _ in 0..2100 {
            let count = cells_along(edge, 0) * cells_along(edge, 1) * cells_along(edge, 2);
            if count <= limit {
                break;
            }
            edge *= 2.0;
        }
        self.cell = edge;
        self.origin = lo;
        self.dims = [0, 1, 2].map(|k| cells_along(edge, k) as usize);
        let total = self.dims[0] * self.dims[1] * self.dims[2];
        self.start.clear();
        self.start.resize(total + 1, 0);
        self.cell_of.clear();
        for p in positions {
            let c = if is_finite(p) { self.flat(self.coords(p)) } else { usize::MAX };
            self.cell_of.push(c);
            if c != usize::MAX {
                self.start[c + 1] += 1;
            }
        }
        for c in 0..total {
            self.start[c + 1] += self.start[c];
        }
        let finite = self.start[total] as usize;
        self.sorted.clear();
        self.sorted.resize(finite, (Vec3::zeros(), 0));
        // counting sort, stable: within a cell the points stay in index order
        let mut next: Vec<u32> = core::mem::take(&mut self.start);
        for (i, (&c, p)) in self.cell_of.iter().zip(positions).enumerate() {
            if c != usize::MAX {
                let slot = next[c] as usize;
                self.sorted[slot] = (*p, i as u32);
                next[c] += 1;
            }
        }
        // `next[c]` is now the end of cell c, i.e. the start of c + 1: shift back
        for c in (1..=total).rev() {
            next[c] = next[c - 1];
        }
        next[0] = 0;
        self.start = next;
    }

    /// The cell edge in use [m].
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// Calls `f(j, p_j)` for every indexed point in the 27 cells around `p` (in cell order,
    /// not index order); nothing for a non-finite `p`.
    #[inline]
    pub fn for_each_near(&self, p: &Vec3<f64>, mut f: impl FnMut(usize, &Vec3<f64>)) {
        if !is_finite(p) || self.start.is_empty() {
            return;
        }
        let c = self.coords(p);
        let [nx, ny, nz] = self.dims;
        let x0 = c[0].saturating_sub(1);
        let x1 = (c[0] + 1).min(nx - 1);
        for z in c[2].saturating_sub(1)..=(c[2] + 1).min(nz - 1) {
            for y in c[1].saturating_sub(1)..=(c[1] + 1).min(ny - 1) {
                let row = (z * ny + y) * nx;
                let (a, b) = (self.start[row + x0] as usize, self.start[row + x1 + 1] as usize);
                for (q, j) in &self.sorted[a..b] {
                    f(*j as usize, q);
                }
            }
        }
    }

    /// Cell coordinates of a finite point, clamped into the grid (clamping keeps cells of
    /// points within one edge of each other adjacent, so queries stay exact).
    #[inline]
    fn coords(&self, p: &Vec3<f64>) -> [usize; 3] {
        // `as` truncates, which is the floor for the positive values it sees (and a single
        // instruction, where `floor` is a call on x86-64 without SSE4.1); to `u32`, not
        // `usize`: the saturating `f64 -> u64` cast takes about three times the instructions
        // on x86-64, and a larger `c` saturates to `u32::MAX`, which is clamped to the last
        // cell (`rebuild` keeps every axis below `u32::MAX` cells)
        let along = |x: f64, origin: f64, cells: usize| {
            let c = (x - origin) / self.cell;
            if c <= 0.0 { 0 } else { (c as u32 as usize).min(cells - 1) }
        };
        let ([ox, oy, oz], [nx, ny, nz]) = (self.origin, self.dims);
        [along(p.x, ox, nx), along(p.y, oy, ny), along(p.z, oz, nz)]
    }

    #[inline]
    fn flat(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }
}

fn is_finite(p: &Vec3<f64>) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.z.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    pub(crate) fn scattered(n: usize, extent: f64, seed: u64) -> Vec<Vec3<f64>> {
        let mut rng = Rng::new(seed, 0);
        (0..n)
            .map(|_| Vec3::new(rng.uniform() * extent, rng.uniform() * extent, rng.uniform() * extent * 0.1))
            .collect()
    }

    #[test]
    fn every_point_within_an_edge_is_in_the_neighbourhood() {
        let p = scattered(500, 300.0, 7);
        let mut grid = CellGrid::new();
        grid.rebuild(&p, 20.0);
        for (i, pi) in p.iter().enumerate() {
            let mut near = Vec::new();
            grid.for_each_near(pi, |j, _| near.push(j));
            for (j, pj) in p.iter().enumerate() {
                if (pi - pj).norm() <= 20.0 {
                    assert!(near.contains(&j), "{i} misses {j}");
                }
            }
        }
    }

    #[test]
    fn far_points_and_non_finite_points_do_not_break_it() {
        let mut p = scattered(50, 100.0, 3);
        p.push(Vec3::new(1e12, -1e12, 0.0));
        p.push(Vec3::new(f64::NAN, 0.0, 0.0));
        let mut grid = CellGrid::new();
        grid.rebuild(&p, 5.0);
        assert!(grid.cell() >= 5.0);
        let mut seen = 0;
        grid.for_each_near(&p[0], |j, _| {
            assert_ne!(j, 51);
            seen += 1;
        });
        assert!(seen >= 1);
        grid.for_each_near(&p[51], |_, _| panic!("a non-finite point has no neighbours"));
    }
}
