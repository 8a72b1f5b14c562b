//! P1, section 3.2 and 4.2: the port-Hamiltonian pieces of one drone,
//! `xi' = [J_i - R_i] grad H_i + G_i u_i` with `H_i = 1/2 xi^T M xi`, `M = diag(0,0,0,1,1,1)`,
//! `J_i = [[0, J_12], [-J_12^T, 0]]`, `R_i = diag(0, R_22)`, `R_22 = diag(k_V, k_chi, k_gamma)`,
//! `G_i = [0; g_2]`, and the modified Hamiltonian `H_smc = 1/2 p^T p + 1/2 sigma^T sigma`.
//!
//! These are the structural facts the stability argument of P1 section 4.4 uses; the
//! controller logs `H_smc` of its own errors so its decrease can be seen.

use nalgebra::{Matrix6, Matrix6x3};

use crate::math::{Mat3, Vec3};
use crate::model::KinematicLimits;
use crate::real::Real;

/// `J_12` as printed in P1 section 3.2.
pub fn j12<T: Real>(speed: T, heading: T, path: T, lags: &KinematicLimits<T>) -> Mat3<T> {
    let (cg, sg, cc, sc) = (path.cos(), path.sin(), heading.cos(), heading.sin());
    Mat3::new(
        -speed * cg * cc,
        -speed * cg * sc,
        -speed * sg,
        lags.k_heading,
        T::zero(),
        T::zero(),
        T::zero(),
        lags.k_path,
        T::zero(),
    )
}

/// The interconnection matrix `J_i` (skew-symmetric by construction).
pub fn interconnection<T: Real>(speed: T, heading: T, path: T, lags: &KinematicLimits<T>) -> Matrix6<T> {
    let j = j12(speed, heading, path, lags);
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&j);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-j.transpose()));
    m
}

/// The dissipation matrix `R_i = diag(0, 0, 0, k_V, k_chi, k_gamma)` (positive semi-definite).
pub fn dissipation<T: Real>(lags: &KinematicLimits<T>) -> Matrix6<T> {
    let mut m = Matrix6::zeros();
    m[(3, 3)] = lags.k_speed;
    m[(4, 4)] = lags.k_heading;
    m[(5, 5)] = lags.k_path;
    m
}

/// The input matrix `G_i = [0; g_2]` with `g_2 = diag(k_V, k_chi, k_gamma)`.
pub fn input_matrix<T: Real>(lags: &KinematicLimits<T>) -> Matrix6x3<T> {
    let mut m = Matrix6x3::zeros();
    m[(3, 0)] = lags.k_speed;
    m[(4, 1)] = lags.k_heading;
    m[(5, 2)] = lags.k_path;
    m
}

/// The pieces of the modified Hamiltonian `H_smc = 1/2 p^T p + U(sigma)`, `U = 1/2 sigma^T sigma`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModifiedHamiltonian<T: Real> {
    /// `H_smc` [unit of p^2]
    pub total: T,
    /// `1/2 p^T p`
    pub kinetic: T,
    /// `U(sigma)`
    pub sliding: T,
}

/// P1 section 4.2 at `(p, sigma)`.
pub fn modified_hamiltonian<T: Real>(p: &Vec3<T>, sigma: &Vec3<T>) -> ModifiedHamiltonian<T> {
    let half: T = crate::math::cst(0.5);
    let kinetic = p.norm_squared() * half;
    let sliding = sigma.norm_squared() * half;
    ModifiedHamiltonian { total: kinetic + sliding, kinetic, sliding }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lags() -> KinematicLimits<f64> {
        KinematicLimits::default()
    }

    #[test]
    fn interconnection_is_skew_symmetric_at_any_state() {
        for (v, chi, gamma) in [(27.0, 1.57, 0.0), (50.0, -2.0, 0.7), (20.0, 3.1, -0.7)] {
            let j = interconnection(v, chi, gamma, &lags());
            assert!((j + j.transpose()).norm() < 1e-12);
            // so it does no work: x^T J x = 0
            let x = nalgebra::Vector6::new(1.0, -2.0, 3.0, 0.5, 0.1, -0.4);
            assert!(x.dot(&(j * x)).abs() < 1e-9);
        }
    }

    #[test]
    fn dissipation_is_positive_semi_definite() {
        let r = dissipation(&lags());
        assert_eq!(r, r.transpose());
        let eig = r.symmetric_eigenvalues();
        assert!(eig.iter().all(|&l| l >= 0.0), "{eig:?}");
        assert_eq!(eig.iter().filter(|&&l| l == 0.0).count(), 3);
    }

    #[test]
    fn lag_dynamics_are_the_dissipative_part_with_the_input() {
        // p-rows of -R grad H + G u with grad H = M xi: k (u - p), P1 section 2.1
        let l = lags();
        let xi = nalgebra::Vector6::new(0.0, 0.0, 0.0, 30.0, 0.2, 0.1);
        let mut grad = xi;
        grad.fixed_rows_mut::<3>(0).fill(0.0);
        let u = Vec3::new(35.0, 0.5, 0.0);
        let rhs = -dissipation(&l) * grad + input_matrix(&l) * u;
        assert!((rhs[3] - 1.0 * (35.0 - 30.0)).abs() < 1e-12);
        assert!((rhs[4] - 0.6 * (0.5 - 0.2)).abs() < 1e-12);
        assert!((rhs[5] - 0.8 * (0.0 - 0.1)).abs() < 1e-12);
    }

    #[test]
    fn modified_hamiltonian_is_zero_only_at_the_origin() {
        let h = modified_hamiltonian(&Vec3::new(1.0_f32, 0.0, 0.0), &Vec3::new(0.0, 2.0, 0.0));
        assert_eq!((h.kinetic, h.sliding, h.total), (0.5, 2.0, 2.5));
        assert_eq!(modified_hamiltonian::<f64>(&Vec3::zeros(), &Vec3::zeros()).total, 0.0);
    }
}
