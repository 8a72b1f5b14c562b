//! The estimators of `formation_core` one by one, in `f64`: P3's fixed-time differentiator
//! of a target's motion (eq. 8) and P2's extended disturbance observer. Same parameters,
//! same code, same results as in Rust.

use formation_core::observer::{EdoParams, FixedTimeDifferentiatorParams, TargetEstimate};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{array, triple, vec3};
use crate::errors::{argument_error, param_error};

/// The differentiator's default gains `kappa` and `kappa_bar` (as documented on the class).
const DEFAULT_KAPPA: [f64; 3] = [15.0, 75.0, 125.0];
/// The differentiator's default substeps per control period.
const DEFAULT_SUBSTEPS: u8 = 10;

/// P3 eq. (8): the fixed-time differentiator of a target's position, estimating its velocity
/// and acceleration.
///
/// `FixedTimeDifferentiator(*, alpha=0.9, beta=1.1, kappa=(15.0, 75.0, 125.0),
/// kappa_bar=(15.0, 75.0, 125.0), substeps=10)`. Raises `ParameterError` unless
/// `2/3 < alpha < 1`, `1 < beta < 4/3`, both gain polynomials are Hurwitz and
/// `1 <= substeps <= 64`.
#[pyclass(module = "formation")]
pub struct FixedTimeDifferentiator {
    inner: formation_core::observer::FixedTimeDifferentiator<f64>,
}

#[pymethods]
impl FixedTimeDifferentiator {
    #[new]
    #[pyo3(
        signature = (*, alpha = 0.9, beta = 1.1, kappa = None, kappa_bar = None, substeps = None),
        text_signature = "(*, alpha=0.9, beta=1.1, kappa=(15.0, 75.0, 125.0), kappa_bar=(15.0, 75.0, 125.0), substeps=10)"
    )]
    fn new(
        alpha: f64,
        beta: f64,
        kappa: Option<&Bound<'_, PyAny>>,
        kappa_bar: Option<&Bound<'_, PyAny>>,
        substeps: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let substeps = match substeps {
            None => DEFAULT_SUBSTEPS,
            // an integer out of u8: 0, which the Rust check rejects with its own message
            Some(s) if s.call_method0("__index__").is_ok() => s.extract::<u8>().unwrap_or(0),
            Some(s) => {
                return Err(argument_error(
                    "substeps",
                    format!("`substeps` must be an integer, not {}", s.get_type()),
                    false,
                ));
            }
        };
        let params = FixedTimeDifferentiatorParams {
            alpha,
            beta,
            kappa: triple(kappa, "kappa", DEFAULT_KAPPA)?,
            kappa_bar: triple(kappa_bar, "kappa_bar", DEFAULT_KAPPA)?,
            substeps,
        };
        let inner = formation_core::observer::FixedTimeDifferentiator::new(params).map_err(param_error)?;
        Ok(Self { inner })
    }

    /// One control period `dt` [s] with the measured target position [m] held. Returns False
    /// (estimates kept) when the input is not finite or `dt <= 0`.
    fn update(&mut self, measured: &Bound<'_, PyAny>, dt: f64) -> PyResult<bool> {
        Ok(self.inner.update(&vec3(measured, "measured")?, dt))
    }

    /// Sets the estimates (otherwise the first measurement starts the position estimate).
    #[pyo3(signature = (position, velocity = None, acceleration = None))]
    fn reset(
        &mut self,
        position: &Bound<'_, PyAny>,
        velocity: Option<&Bound<'_, PyAny>>,
        acceleration: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let opt =
            |o: Option<&Bound<'_, PyAny>>, name| o.map(|x| vec3(x, name)).transpose().map(Option::unwrap_or_default);
        let estimate = TargetEstimate {
            position: vec3(position, "position")?,
            velocity: opt(velocity, "velocity")?,
            acceleration: opt(acceleration, "acceleration")?,
        };
        self.inner.reset(estimate);
        Ok(())
    }

    /// Position estimate `z1` [m].
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.estimate().position)
    }

    /// Velocity estimate `z2` [m/s].
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.estimate().velocity)
    }

    /// Acceleration estimate `z3` [m/s^2].
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.estimate().acceleration)
    }

    /// The exponents `((a1, a2, a3), (b1, b2, b3))`.
    #[getter]
    fn exponents(&self) -> ((f64, f64, f64), (f64, f64, f64)) {
        let ([a1, a2, a3], [b1, b2, b3]) = self.inner.exponents();
        ((a1, a2, a3), (b1, b2, b3))
    }
}

/// `(disturbance, rate, non_finite_input)` of [`DisturbanceObserver::update`].
type EdoTuple<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, bool);

/// P2's extended disturbance observer (EDO) of three second-order channels
/// `y'' = f + g u + d`.
///
/// `DisturbanceObserver(l, *, phi_gain=0.0)` with `l = (l0, l1, l2)`. Raises `ParameterError`
/// unless the gains are positive and `l0 * l1 > l2` (Hurwitz).
#[pyclass(module = "formation")]
pub struct DisturbanceObserver {
    inner: formation_core::observer::DisturbanceObserver<f64>,
}

#[pymethods]
impl DisturbanceObserver {
    #[new]
    #[pyo3(signature = (l, *, phi_gain = 0.0))]
    fn new(l: &Bound<'_, PyAny>, phi_gain: f64) -> PyResult<Self> {
        let l = triple(Some(l), "l", [0.0; 3])?;
        let inner =
            formation_core::observer::DisturbanceObserver::new(EdoParams { l, phi_gain }).map_err(param_error)?;
        Ok(Self { inner })
    }

    /// Starts the rate estimate `z0` at the measured rate.
    fn warm_start(&mut self, rate: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner.warm_start(vec3(rate, "rate")?);
        Ok(())
    }

    /// One step of `dt` [s] with the measured rate `y'` and the model `f + g u`:
    /// `(disturbance, rate, non_finite_input)`, the state held on a non-finite input.
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        rate: &Bound<'_, PyAny>,
        model: &Bound<'_, PyAny>,
        dt: f64,
    ) -> PyResult<EdoTuple<'py>> {
        let e = self.inner.update(vec3(rate, "rate")?, vec3(model, "model")?, dt);
        Ok((array(py, &e.disturbance), array(py, &e.rate), e.non_finite_input))
    }

    /// Disturbance estimate `d_hat`.
    #[getter]
    fn disturbance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.estimate().disturbance)
    }

    /// Disturbance-rate estimate `d_dot_hat`.
    #[getter]
    fn rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.estimate().rate)
    }
}
