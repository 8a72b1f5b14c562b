//! Prescribed performance in `formation_core` block by block, in `f64`: P2's envelope, its
//! error transformation, and the auxiliary system that keeps input saturation from pushing
//! the error out of the envelope. Same parameters, same code, same results as in Rust.

use formation_core::performance::{EnvelopeKind, EnvelopeParams, ErrorSide};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{array, vec3};
use crate::errors::{ParameterError, param_error};

/// P2's prescribed performance function: the improved error-adaptive envelope
/// (`kind="adaptive"`) or the traditional exponential boundary (`kind="fixed"`).
///
/// `PerformanceEnvelope(*, rho_0=0.5, rho_inf=0.3, alpha=0.5, gamma_1=5.0, gamma_2=2.0,
/// gamma_3=2.0, delta=0.8, kind="adaptive")` (defaults: P2 Table 2, row x, y). Raises
/// `ParameterError` unless `0 < rho_inf <= rho_0`, `alpha, gamma_k >= 0` and `0 < delta <= 1`.
#[pyclass(module = "formation", frozen)]
pub struct PerformanceEnvelope {
    inner: formation_core::performance::Envelope<f64>,
}

#[pymethods]
impl PerformanceEnvelope {
    #[new]
    #[pyo3(signature = (*, rho_0 = 0.5, rho_inf = 0.3, alpha = 0.5, gamma_1 = 5.0, gamma_2 = 2.0, gamma_3 = 2.0, delta = 0.8, kind = "adaptive"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        rho_0: f64,
        rho_inf: f64,
        alpha: f64,
        gamma_1: f64,
        gamma_2: f64,
        gamma_3: f64,
        delta: f64,
        kind: &str,
    ) -> PyResult<Self> {
        let kind = match kind {
            "adaptive" => EnvelopeKind::Adaptive,
            "fixed" => EnvelopeKind::Fixed,
            other => {
                return Err(ParameterError::new_err(format!(
                    "`kind` must be \"adaptive\" or \"fixed\", not {other:?}"
                )));
            }
        };
        let params = EnvelopeParams { rho_0, rho_inf, alpha, gamma_1, gamma_2, gamma_3, delta };
        let inner = formation_core::performance::Envelope::new(params, kind).map_err(param_error)?;
        Ok(Self { inner })
    }

    /// `(rho, rho_dot)`: the envelope's width at time `t` [s] for the error `e` moving at `e_dot`.
    fn at(&self, t: f64, e: f64, e_dot: f64) -> (f64, f64) {
        let v = self.inner.at(t, e, e_dot);
        (v.rho, v.rho_dot)
    }

    /// The widest the envelope can be at `t` [s].
    fn widest(&self, t: f64) -> f64 {
        self.inner.widest(t)
    }

    /// True when `e` lies strictly inside the envelope at `t` on the side of `positive_side`.
    fn contains(&self, t: f64, e: f64, positive_side: bool) -> bool {
        self.inner.contains(t, e, positive_side)
    }

    /// The asymmetry `delta`.
    #[getter]
    fn delta(&self) -> f64 {
        self.inner.delta()
    }
}

/// P2's error transformation: `(xi, e_term, xi_dot, breached)` of the error `e` (rate `e_dot`)
/// inside the envelope `rho` (rate `rho_dot`) with asymmetry `delta`; `side` is `"positive"`
/// (`-delta rho < e < rho`) or `"negative"` (`-rho < e < delta rho`). An error at or beyond
/// the envelope is held just inside and flagged `breached`.
#[pyfunction]
#[pyo3(signature = (e, e_dot, rho, rho_dot, delta, side = "positive"))]
pub fn transform_error(
    e: f64,
    e_dot: f64,
    rho: f64,
    rho_dot: f64,
    delta: f64,
    side: &str,
) -> PyResult<(f64, f64, f64, bool)> {
    let side = match side {
        "positive" => ErrorSide::Positive,
        "negative" => ErrorSide::Negative,
        other => {
            return Err(ParameterError::new_err(format!("`side` must be \"positive\" or \"negative\", not {other:?}")));
        }
    };
    let t = formation_core::performance::transform_error(e, e_dot, rho, rho_dot, delta, side);
    Ok((t.xi, t.e_term, t.xi_dot, t.breached))
}

/// P2's auxiliary system `h' = -K_h h - g dU` of three channels, driven by the undelivered
/// part `dU` of the command.
///
/// `AuxiliarySystem(k_h)`. Raises `ParameterError` unless `k_h > 0`.
#[pyclass(module = "formation")]
pub struct AuxiliarySystem {
    inner: formation_core::saturation::AuxiliarySystem<f64>,
}

#[pymethods]
impl AuxiliarySystem {
    #[new]
    fn new(k_h: f64) -> PyResult<Self> {
        Ok(Self { inner: formation_core::saturation::AuxiliarySystem::new(k_h).map_err(param_error)? })
    }

    /// Advances `h` by `dt` [s] with the input gains `g` and the undelivered command `delta_u`
    /// held over `dt`; returns `h` (unchanged on a non-finite input or `dt <= 0`).
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        g: &Bound<'_, PyAny>,
        delta_u: &Bound<'_, PyAny>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let h = self.inner.update(vec3(g, "g")?, vec3(delta_u, "delta_u")?, dt);
        Ok(array(py, &h))
    }

    /// The state `h`.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.state())
    }
}
