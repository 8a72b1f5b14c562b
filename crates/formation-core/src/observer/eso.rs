//! P0, section 2: the extended state observer of `p_i`, `v_i` and the force disturbance `d_i`.
//!
//! Per axis, with `e_p = p - p_hat`:
//! `p_hat' = v_hat + k1 e_p`, `v_hat' = f + d_hat/m + k2 e_p`, `d_hat' = k3 e_p`,
//! where `(k1, k2, k3) = (l1/delta, l2/delta^2, l3/delta^3)` in the high-gain form that
//! P0's scaled error analysis uses, or `(l1 delta, l2 delta^2, l3 delta^3)` as P0 prints
//! the observer. Both share the Hurwitz condition `l1*l2 - l3/m > 0` (P0 Lemma 2).
//! The observer is discretised exactly for a zero-order hold of `f` and `p` over `dt`.

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::error::{ParamError, positive};
use crate::math::{Vec3, cst, is_finite3};
use crate::real::Real;

/// How the bandwidth `delta` scales the gains `l1, l2, l3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum EsoGainForm {
    /// gains `l_k / delta^k`: the observer P0's error analysis (Theorem 1) is about
    #[default]
    HighGain,
    /// gains `l_k * delta^k`: the observer as P0 prints it
    Bandwidth,
}

/// Parameters of the ESO (P0 Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct EsoParams<T: Real> {
    /// observer bandwidth parameter `delta` [-]
    pub delta: T,
    /// gains `[l1, l2, l3]` [-]
    pub l: [T; 3],
    /// how `delta` scales the gains
    #[cfg_attr(feature = "serde", serde(default))]
    pub gain_form: EsoGainForm,
}

impl<T: Real> Default for EsoParams<T> {
    /// P0 Table 1: `delta = 0.2`, `l = (2, 0.1, 0.1)`.
    fn default() -> Self {
        Self { delta: cst(0.2), l: [cst(2.0), cst(0.1), cst(0.1)], gain_form: EsoGainForm::HighGain }
    }
}

impl<T: Real> EsoParams<T> {
    /// The effective per-axis gains `(k1, k2, k3)`.
    pub fn gains(&self) -> [T; 3] {
        let d = self.delta;
        let [l1, l2, l3] = self.l;
        match self.gain_form {
            EsoGainForm::HighGain => [l1 / d, l2 / (d * d), l3 / (d * d * d)],
            EsoGainForm::Bandwidth => [l1 * d, l2 * d * d, l3 * d * d * d],
        }
    }

    /// P0 Lemma 2: `l1*l2 - l3/m`, positive when `M_i` is Hurwitz.
    pub fn hurwitz_margin(&self, mass: T) -> T {
        self.l[0] * self.l[1] - self.l[2] / mass
    }

    /// Checks every gain and the Hurwitz condition for a drone of `mass` [kg].
    pub fn validate(&self, mass: T) -> Result<(), ParamError> {
        positive("delta", self.delta)?;
        positive("l1", self.l[0])?;
        positive("l2", self.l[1])?;
        positive("l3", self.l[2])?;
        positive("mass", mass)?;
        let margin = self.hurwitz_margin(mass);
        if margin > T::zero() {
            Ok(())
        } else {
            Err(ParamError::EsoNotHurwitz { margin: nalgebra::try_convert(margin).unwrap_or(f64::NAN) })
        }
    }
}

/// The ESO of one drone.
#[derive(Clone, Copy, Debug)]
pub struct Eso<T: Real> {
    gains: [T; 3],
    mass: T,
    /// per-axis state `[p_hat, v_hat, d_hat]`, one column per axis
    z: Matrix3<T>,
    /// discretisation cached for `dt`
    dt: T,
    phi: Matrix3<T>,
    gamma: SMatrix<T, 3, 2>,
}

/// Largest number of halvings in the matrix exponential (bounds the loop).
const MAX_SQUARINGS: usize = 40;
/// Taylor terms of the matrix exponential after scaling.
const TAYLOR_TERMS: usize = 12;

impl<T: Real> Eso<T> {
    /// An ESO for a drone of `mass` [kg] with zero initial estimates (P0 Table 1).
    pub fn new(params: EsoParams<T>, mass: T) -> Result<Self, ParamError> {
        params.validate(mass)?;
        let mut eso = Self {
            gains: params.gains(),
            mass,
            z: Matrix3::zeros(),
            dt: T::zero(),
            phi: Matrix3::identity(),
            gamma: SMatrix::zeros(),
        };
        eso.discretise(cst(0.01));
        Ok(eso)
    }

    /// Position estimate `p_hat` [m].
    pub fn position(&self) -> Vec3<T> {
        self.z.row(0).transpose()
    }

    /// Velocity estimate `v_hat` [m/s].
    pub fn velocity(&self) -> Vec3<T> {
        self.z.row(1).transpose()
    }

    /// Disturbance estimate `d_hat` [N].
    pub fn disturbance(&self) -> Vec3<T> {
        self.z.row(2).transpose()
    }

    /// Sets the estimates (for a warm start).
    pub fn reset(&mut self, position: Vec3<T>, velocity: Vec3<T>, disturbance: Vec3<T>) {
        for axis in 0..3 {
            self.z[(0, axis)] = position[axis];
            self.z[(1, axis)] = velocity[axis];
            self.z[(2, axis)] = disturbance[axis];
        }
    }

    /// Advances the estimates by `dt` [s] from the measured position `p` [m] and the
    /// modelled acceleration `f = (alpha + m eps + R F)/m` [m/s^2], both held over `dt`.
    /// Returns false (and keeps the estimates) when an input is not finite or `dt <= 0`.
    pub fn update(&mut self, measured_position: &Vec3<T>, model_acceleration: &Vec3<T>, dt: T) -> bool {
        // a finite sum of the six inputs proves each finite (a non-finite one makes the sum
        // infinite or NaN); the exact test runs only when the sum is not. `0 < dt < inf` is
        // false for a NaN `dt`.
        let (p, f) = (measured_position, model_acceleration);
        let infinity = cst::<T>(f64::INFINITY);
        let sum = p.x + p.y + p.z + f.x + f.y + f.z;
        let inputs_finite = sum.abs() < infinity || (is_finite3(p) && is_finite3(f));
        if !(inputs_finite && dt > T::zero() && dt < infinity) {
            return false;
        }
        if dt != self.dt {
            self.discretise(dt);
        }
        for axis in 0..3 {
            let state = Vector3::new(self.z[(0, axis)], self.z[(1, axis)], self.z[(2, axis)]);
            let input = nalgebra::Vector2::new(model_acceleration[axis], measured_position[axis]);
            let next = self.phi * state + self.gamma * input;
            self.z[(0, axis)] = next[0];
            self.z[(1, axis)] = next[1];
            self.z[(2, axis)] = next[2];
        }
        true
    }

    /// Exact zero-order-hold discretisation: the exponential of `[[A, B], [0, 0]] dt`.
    fn discretise(&mut self, dt: T) {
        let [k1, k2, k3] = self.gains;
        let mut m = SMatrix::<T, 5, 5>::zeros();
        // A (state [p_hat, v_hat, d_hat]) and B (inputs [f, p])
        m[(0, 0)] = -k1;
        m[(0, 1)] = T::one();
        m[(1, 0)] = -k2;
        m[(1, 2)] = T::one() / self.mass;
        m[(2, 0)] = -k3;
        m[(1, 3)] = T::one();
        m[(0, 4)] = k1;
        m[(1, 4)] = k2;
        m[(2, 4)] = k3;
        m *= dt;
        let e = expm5(m);
        self.phi = e.fixed_view::<3, 3>(0, 0).into_owned();
        self.gamma = e.fixed_view::<3, 2>(0, 3).into_owned();
        self.dt = dt;
    }
}

/// Matrix exponential by scaling and squaring with a truncated Taylor series (bounded loops).
fn expm5<T: Real>(m: SMatrix<T, 5, 5>) -> SMatrix<T, 5, 5> {
    let norm = m.abs().row_sum().max();
    let mut squarings = 0;
    let mut scale = T::one();
    let half = cst::<T>(0.5);
    while norm * scale > half && squarings < MAX_SQUARINGS {
        scale *= half;
        squarings += 1;
    }
    let a = m * scale;
    let mut term = SMatrix::<T, 5, 5>::identity();
    let mut sum = term;
    for k in 1..=TAYLOR_TERMS {
        term = term * a / cst::<T>(k as f64);
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p0_params() -> EsoParams<f64> {
        EsoParams::default()
    }

    #[test]
    fn hurwitz_condition_is_checked_at_construction() {
        let bad = EsoParams { delta: 0.2, l: [0.1, 0.1, 10.0], gain_form: EsoGainForm::HighGain };
        match Eso::new(bad, 200.0) {
            Err(ParamError::EsoNotHurwitz { margin }) => assert!(margin < 0.0),
            other => panic!("expected a Hurwitz error, got {other:?}"),
        }
        assert!(Eso::new(p0_params(), 205.0).is_ok());
        assert!(matches!(Eso::new(p0_params(), -1.0), Err(ParamError::NotPositive { name: "mass" })));
        assert!(matches!(
            Eso::new(EsoParams { delta: f64::NAN, ..p0_params() }, 200.0),
            Err(ParamError::NotFinite { name: "delta" })
        ));
    }

    /// Simulates the true double-integrator `m p'' = m f + d` and the observer side by side.
    fn track_constant_disturbance<T: Real>(params: EsoParams<T>, seconds: f64, speed: f64) -> (Vec3<T>, Vec3<T>) {
        let mass = cst::<T>(205.0);
        let d = Vec3::new(cst::<T>(30.0), cst::<T>(-12.0), cst::<T>(5.0));
        let f = Vec3::new(cst::<T>(0.1), cst::<T>(0.0), cst::<T>(-0.05));
        let dt = cst::<T>(0.01);
        let mut eso = Eso::new(params, mass).unwrap();
        let mut p = Vec3::new(cst::<T>(1.0), cst::<T>(2.0), cst::<T>(3.0));
        let mut v = Vec3::new(cst::<T>(speed), cst::<T>(0.0), cst::<T>(0.0));
        let steps = (seconds / 0.01) as usize;
        for _ in 0..steps {
            eso.update(&p, &f, dt);
            let a = f + d / mass;
            p += v * dt + a * (dt * dt * cst::<T>(0.5));
            v += a * dt;
        }
        (eso.disturbance(), d)
    }

    #[test]
    fn high_gain_form_converges_on_a_constant_disturbance() {
        let (d_hat, d) = track_constant_disturbance(p0_params(), 400.0, 50.0);
        assert!((d_hat - d).norm() < 1e-3 * d.norm(), "d_hat = {d_hat:?}");
        // f32 resolves positions to about 1e-7 of their size: firmware runs the ESO in a
        // local frame; here the drone stays within 2 km of the origin
        let (d_hat32, d32) = track_constant_disturbance(EsoParams::<f32>::default(), 400.0, 5.0);
        assert!((d_hat32 - d32).norm() < 1e-2 * d32.norm(), "f32 d_hat = {d_hat32:?}");
    }

    #[test]
    fn printed_bandwidth_form_is_far_slower_with_p0_gains() {
        let printed = EsoParams { gain_form: EsoGainForm::Bandwidth, ..p0_params() };
        let (d_hat, d) = track_constant_disturbance(printed, 100.0, 50.0);
        // slowest pole about -1.1e-3 1/s: after 100 s most of the disturbance is still unknown
        assert!((d_hat - d).norm() > 0.5 * d.norm(), "d_hat = {d_hat:?}");
    }

    #[test]
    fn discretisation_matches_fine_euler_integration() {
        let mut exact = Eso::new(p0_params(), 205.0).unwrap();
        let mut fine = exact;
        let p = Vec3::new(5.0, -3.0, 2.0);
        let f = Vec3::new(0.2, 0.1, -0.3);
        exact.update(&p, &f, 0.05);
        // reference: explicit Euler with 50 000 substeps on the continuous equations
        let [k1, k2, k3] = p0_params().gains();
        let h = 0.05 / 50_000.0;
        let (mut ph, mut vh, mut dh) = (fine.position(), fine.velocity(), fine.disturbance());
        for _ in 0..50_000 {
            let e = p - ph;
            let (dp, dv, dd) = (vh + e * k1, f + dh / 205.0 + e * k2, e * k3);
            ph += dp * h;
            vh += dv * h;
            dh += dd * h;
        }
        fine.reset(ph, vh, dh);
        assert!((exact.position() - fine.position()).norm() < 1e-5);
        assert!((exact.velocity() - fine.velocity()).norm() < 1e-5);
        assert!((exact.disturbance() - fine.disturbance()).norm() < 1e-4);
    }

    #[test]
    fn non_finite_measurement_keeps_estimates() {
        let mut eso = Eso::new(p0_params(), 205.0).unwrap();
        eso.reset(Vec3::new(1.0, 2.0, 3.0), Vec3::zeros(), Vec3::new(4.0, 5.0, 6.0));
        assert!(!eso.update(&Vec3::new(f64::NAN, 0.0, 0.0), &Vec3::zeros(), 0.01));
        assert!(!eso.update(&Vec3::zeros(), &Vec3::new(0.0, f64::INFINITY, 0.0), 0.01));
        assert_eq!(eso.disturbance(), Vec3::new(4.0, 5.0, 6.0));
    }

    #[test]
    fn finite_inputs_whose_sum_overflows_are_not_refused() {
        // the six inputs sum to infinity in f32 although each is finite: the fast test
        // fails, the exact one accepts them
        let mut eso = Eso::new(EsoParams::<f32>::default(), 205.0).unwrap();
        let big = Vec3::new(3.0e38_f32, 3.0e38, 3.0e38);
        assert!(eso.update(&big, &Vec3::zeros(), 0.01));
        assert!(!eso.update(&Vec3::zeros(), &Vec3::new(f32::NAN, 0.0, 0.0), 0.01));
        assert!(!eso.update(&Vec3::zeros(), &Vec3::zeros(), f32::INFINITY));
    }
}
