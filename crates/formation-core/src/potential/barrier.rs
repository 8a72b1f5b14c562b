//! P0, section 3.2: the barrier potential `W_ij = Ka / (|p_ij|^2 - d_ij^2)^2` and its
//! gradient `grad_{p_i} W_ij = -4 Ka p_ij / (|p_ij|^2 - d_ij^2)^3`.
//!
//! Beyond the barrier (`|p_ij| <= d_ij`) the potential is undefined; the gradient then
//! takes the value it has at `|p_ij|^2 - d_ij^2 = breach_floor` along `p_ij` and the
//! breach is flagged, so a controller still pushes the pair apart with a finite force.

use crate::error::{ParamError, positive};
use crate::math::{Vec3, cst, is_finite3};
use crate::real::Real;

/// Parameters of the barrier (P0 Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct BarrierParams<T: Real> {
    /// gain `K_a` [N m^3 / k2 units]
    pub gain: T,
    /// safety distance `d_ij` [m]
    pub safety_distance: T,
}

impl<T: Real> Default for BarrierParams<T> {
    /// P0 Table 1: `Ka = 1`, `d = 10 m`.
    fn default() -> Self {
        Self { gain: T::one(), safety_distance: cst(10.0) }
    }
}

/// The gradient of one pair's barrier.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarrierGradient<T: Real> {
    /// `grad_{p_i} W_ij`
    pub gradient: Vec3<T>,
    /// true when `|p_ij| <= d_ij` (or the input was not finite)
    pub breached: bool,
}

/// The barrier potential of P0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarrierPotential<T: Real> {
    gain: T,
    d2: T,
    breach_floor: T,
}

impl<T: Real> BarrierPotential<T> {
    /// A barrier with the given gain and safety distance.
    pub fn new(params: BarrierParams<T>) -> Result<Self, ParamError> {
        positive("gain", params.gain)?;
        let d = positive("safety_distance", params.safety_distance)?;
        let d2 = d * d;
        Ok(Self { gain: params.gain, d2, breach_floor: d2 * cst(1e-4) })
    }

    /// `W_ij(p_ij)`; infinite at and beyond the barrier.
    pub fn value(&self, p_ij: &Vec3<T>) -> T {
        let s = p_ij.norm_squared() - self.d2;
        if s > T::zero() { self.gain / (s * s) } else { T::max_value().unwrap_or(T::one()) }
    }

    /// `grad_{p_i} W_ij(p_ij)`, finite everywhere (see the module doc for the breached case).
    pub fn gradient(&self, p_ij: &Vec3<T>) -> BarrierGradient<T> {
        if !is_finite3(p_ij) {
            return BarrierGradient { gradient: Vec3::zeros(), breached: true };
        }
        self.gradient_of_finite(p_ij)
    }

    /// [`Self::gradient`] of a `p_ij` the caller has already checked to be finite.
    #[inline]
    pub fn gradient_of_finite(&self, p_ij: &Vec3<T>) -> BarrierGradient<T> {
        let r2 = p_ij.norm_squared();
        let s = r2 - self.d2;
        let breached = s <= T::zero();
        let s = if s > self.breach_floor { s } else { self.breach_floor };
        // the common case (outside the barrier) first: one test on the hot path
        let direction = if !breached {
            *p_ij
        } else if r2 > T::zero() {
            // scale p_ij to the radius where the floor is evaluated, keep its direction
            *p_ij * ((self.d2 + s) / r2).sqrt()
        } else {
            *p_ij
        };
        let gradient = direction * (cst::<T>(-4.0) * self.gain / (s * s * s));
        BarrierGradient { gradient, breached }
    }

    /// The distance beyond which `|grad W| < tolerance`: a cut-off that loses less than
    /// `tolerance` of repulsion per pair.
    pub fn cutoff_distance(&self, tolerance: T) -> T {
        // |grad W| = 4 Ka r / (r^2 - d^2)^3 is decreasing for r > d; bisection on r
        let mut lo = self.d2.sqrt();
        let mut hi = lo * cst(2.0);
        let magnitude = |r: T| cst::<T>(4.0) * self.gain * r / (r * r - self.d2).powi(3);
        let mut guard = 0;
        while magnitude(hi) > tolerance && guard < 200 {
            hi *= cst(2.0);
            guard += 1;
        }
        for _ in 0..100 {
            let mid = (lo + hi) * cst(0.5);
            if magnitude(mid) > tolerance { lo = mid } else { hi = mid }
        }
        hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p0() -> BarrierPotential<f64> {
        BarrierPotential::new(BarrierParams::default()).unwrap()
    }

    #[test]
    fn gradient_matches_central_finite_differences() {
        let w = p0();
        for p in [Vec3::new(12.0, 3.0, -1.0), Vec3::new(-10.5, 0.2, 0.1), Vec3::new(30.0, -40.0, 5.0)] {
            let g = w.gradient(&p);
            assert!(!g.breached);
            for axis in 0..3 {
                let h = 1e-6 * p.norm();
                let mut plus = p;
                let mut minus = p;
                plus[axis] += h;
                minus[axis] -= h;
                let fd = (w.value(&plus) - w.value(&minus)) / (2.0 * h);
                let scale = g.gradient.norm().max(1e-300);
                assert!((fd - g.gradient[axis]).abs() < 1e-5 * scale, "axis {axis}: {fd} vs {}", g.gradient[axis]);
            }
        }
    }

    #[test]
    fn gradient_points_towards_the_neighbour_so_minus_gradient_repels() {
        let g = p0().gradient(&Vec3::new(11.0, 0.0, 0.0));
        assert!(g.gradient.x < 0.0, "-grad W pushes p_i away from p_j");
    }

    #[test]
    fn value_grows_without_bound_at_the_barrier() {
        let w = p0();
        assert!(w.value(&Vec3::new(10.0 + 1e-6, 0.0, 0.0)) > 1e9);
        assert!(w.value(&Vec3::new(9.0, 0.0, 0.0)) > 1e300);
    }

    #[test]
    fn breached_pairs_get_a_finite_repulsion_and_a_flag() {
        let w = BarrierPotential::new(BarrierParams { gain: 1.0_f32, safety_distance: 10.0 }).unwrap();
        let g = w.gradient(&Vec3::new(5.0, 0.0, 0.0));
        assert!(g.breached);
        assert!(g.gradient.iter().all(|x| x.is_finite()));
        assert!(g.gradient.x < 0.0);
        let coincident = w.gradient(&Vec3::zeros());
        assert!(coincident.breached && coincident.gradient == Vec3::zeros());
        assert!(w.gradient(&Vec3::new(f32::NAN, 0.0, 0.0)).breached);
    }

    #[test]
    fn cutoff_bounds_the_neglected_gradient() {
        let w = p0();
        let r = w.cutoff_distance(1e-6);
        assert!(w.gradient(&Vec3::new(r, 0.0, 0.0)).gradient.norm() <= 1.0001e-6);
        assert!(w.gradient(&Vec3::new(r * 0.99, 0.0, 0.0)).gradient.norm() > 1e-6);
    }
}
