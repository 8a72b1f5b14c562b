//! P0 metric 2: inter-agent distances `E_ij(t) = |p_i - p_j|`.

use formation_core::Vec3;

pub use super::closest_pair::ClosestPair;

/// The closest pair of `positions`, and every `E_ij` (row-major `i < j`) into `pairs`
/// when it is given. `None` with fewer than two agents.
pub fn closest_pair(positions: &[Vec3<f64>], mut pairs: Option<&mut Vec<f64>>) -> Option<ClosestPair> {
    if let Some(p) = pairs.as_deref_mut() {
        p.clear();
    }
    let mut best: Option<ClosestPair> = None;
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            let d2 = (positions[i] - positions[j]).norm_squared();
            if let Some(p) = pairs.as_deref_mut() {
                p.push(d2.sqrt());
            }
            if best.is_none_or(|b| d2 < b.distance) {
                best = Some(ClosestPair { distance: d2, pair: [i, j] });
            }
        }
    }
    best.map(|b| ClosestPair { distance: b.distance.sqrt(), ..b })
}

/// Index of the pair `(i, j)`, `i < j`, in the row-major upper triangle of `n` agents.
pub fn pair_index(n: usize, i: usize, j: usize) -> usize {
    i * n - i * (i + 1) / 2 + (j - i - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_closest_pair_and_lists_all_distances() {
        let p = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(10.0, 0.0, 0.0), Vec3::new(0.0, 3.0, 4.0)];
        let mut all = Vec::new();
        let c = closest_pair(&p, Some(&mut all)).unwrap();
        assert_eq!(c.pair, [0, 2]);
        assert!((c.distance - 5.0).abs() < 1e-12);
        assert_eq!(all.len(), 3);
        assert!((all[pair_index(3, 1, 2)] - (125.0_f64).sqrt()).abs() < 1e-12);
        assert!(closest_pair(&p[..1], None).is_none());
    }
}
