//! Range-limited sensing: the neighbours a drone's own sensors see, through the cell grid
//! or by visiting every other drone, with identical results.

use formation_core::{SensedNeighbour, Vec3};

use super::CellGrid;

/// Fills `out` with the drones within `range` [m] of drone `i` (`|p_i - p_j|^2 <= range^2`),
/// in increasing index `j`, with their relative position and velocity. With `grid` (built
/// on `positions` with an edge of at least `range`) only the 27 cells around `p_i` are
/// visited; without it every drone. `near` is scratch space.
pub fn sense_within(
    grid: Option<&CellGrid>,
    positions: &[Vec3<f64>],
    velocities: &[Vec3<f64>],
    i: usize,
    range: f64,
    out: &mut Vec<SensedNeighbour<f64>>,
    near: &mut Vec<u32>,
) {
    out.clear();
    let range2 = range * range;
    let (p_i, v_i) = (positions[i], velocities[i]);
    let push = |out: &mut Vec<SensedNeighbour<f64>>, j: usize, rel: Vec3<f64>| {
        out.push(SensedNeighbour { id: j as u16, relative_position: rel, relative_velocity: v_i - velocities[j] });
    };
    match grid {
        Some(grid) if grid.cell() >= range => {
            near.clear();
            grid.for_each_near(&p_i, |j, p_j| {
                if j != i && (p_i - p_j).norm_squared() <= range2 {
                    near.push(j as u32);
                }
            });
            near.sort_unstable();
            out.extend(near.iter().map(|&j| {
                let j = j as usize;
                SensedNeighbour {
                    id: j as u16,
                    relative_position: p_i - positions[j],
                    relative_velocity: v_i - velocities[j],
                }
            }));
        }
        _ => {
            for (j, p_j) in positions.iter().enumerate() {
                if j == i {
                    continue;
                }
                let rel = p_i - p_j;
                if rel.norm_squared() <= range2 {
                    push(out, j, rel);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    #[test]
    fn the_grid_senses_exactly_what_all_pairs_sense() {
        let mut rng = Rng::new(11, 0);
        // a jittered lattice (many ties near the range) and a random cloud
        let mut p: Vec<Vec3<f64>> = (0..400)
            .map(|k| Vec3::new((k % 20) as f64 * 15.0, (k / 20) as f64 * 15.0, 1000.0 + rng.uniform_in(-0.5, 0.5)))
            .collect();
        p.extend((0..300).map(|_| Vec3::new(rng.uniform_in(0.0, 300.0), rng.uniform_in(0.0, 300.0), 1000.0)));
        p.push(Vec3::new(f64::NAN, 0.0, 0.0));
        let v: Vec<Vec3<f64>> = (0..p.len()).map(|k| Vec3::new(60.0 + k as f64 * 0.01, 0.0, 0.0)).collect();
        for range in [15.0, 21.3, 40.0] {
            let mut grid = CellGrid::new();
            grid.rebuild(&p, range);
            let (mut a, mut b, mut scratch) = (Vec::new(), Vec::new(), Vec::new());
            let mut total = 0;
            for i in 0..p.len() {
                sense_within(Some(&grid), &p, &v, i, range, &mut a, &mut scratch);
                sense_within(None, &p, &v, i, range, &mut b, &mut scratch);
                assert_eq!(a, b, "agent {i}, range {range}");
                total += a.len();
            }
            assert!(total > p.len(), "the test must see neighbours");
        }
    }
}
