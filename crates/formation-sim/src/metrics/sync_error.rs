//! P0 metrics 3 and 4: velocity errors `e_ij = |v_i - v_j|` and the global
//! synchronisation error `mu(t) = 2/(n(n-1)) sum_{i<j} |v_i - v_j|^2` (P0's 1/45 for n = 10).

use formation_core::Vec3;

/// `mu(t)`, in O(n) through `sum_{i<j} |v_i - v_j|^2 = n sum |v_i|^2 - |sum v_i|^2`.
pub fn sync_error(velocities: &[Vec3<f64>]) -> f64 {
    let n = velocities.len();
    if n < 2 {
        return 0.0;
    }
    let mean = velocities.iter().sum::<Vec3<f64>>() / n as f64;
    // centred form of the identity: better conditioned when the common velocity is large
    let spread: f64 = velocities.iter().map(|v| (v - mean).norm_squared()).sum();
    let pair_sum = n as f64 * spread;
    2.0 * pair_sum / (n * (n - 1)) as f64
}

/// `max_{i<j} e_ij(t)`.
pub fn max_velocity_error(velocities: &[Vec3<f64>]) -> f64 {
    let mut best = 0.0_f64;
    for i in 0..velocities.len() {
        for j in i + 1..velocities.len() {
            best = best.max((velocities[i] - velocities[j]).norm());
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mu_equals_the_pairwise_definition() {
        let v: Vec<Vec3<f64>> =
            (0..10).map(|i| Vec3::new(60.0 + i as f64, (i * i) as f64 * 0.1, -(i as f64))).collect();
        let mut direct = 0.0;
        for i in 0..10 {
            for j in i + 1..10 {
                direct += (v[i] - v[j]).norm_squared();
            }
        }
        assert!((sync_error(&v) - direct / 45.0).abs() < 1e-9 * direct);
        assert_eq!(sync_error(&[Vec3::new(5.0, 5.0, 5.0); 4]), 0.0);
        assert!((max_velocity_error(&[Vec3::zeros(), Vec3::new(3.0, 4.0, 0.0)]) - 5.0).abs() < 1e-12);
    }
}
