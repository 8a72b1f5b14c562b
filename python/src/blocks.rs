//! The `formation_core` blocks one by one, in `f64`: the P0 ESO, the barrier potential,
//! norm saturation, the anti-windup compensator and the delayed velocity consensus.
//! Same parameters, same code, same results as in Rust.

use formation_core::observer::{EsoGainForm, EsoParams};
use formation_core::potential::BarrierParams;
use formation_core::saturation::AntiWindupParams;
use formation_core::{Message, Received, Vec3};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{array, triple, vec3};
use crate::errors::{ParameterError, argument_error, param_error};

/// The ESO's default gains `(l1, l2, l3)` (as documented on the class).
const DEFAULT_ESO_GAINS: [f64; 3] = [2.0, 0.1, 0.1];
/// The anti-windup compensator's default initial state `xi(0)` [N].
const DEFAULT_ANTI_WINDUP_STATE: [f64; 3] = [1.0, 1.0, 1.0];

/// P0's extended state observer of position, velocity and force disturbance of one drone.
///
/// `Eso(mass, *, delta=0.2, l=(2.0, 0.1, 0.1), gain_form="high_gain")`; `gain_form` is
/// `"high_gain"` (gains `l_k / delta^k`) or `"bandwidth"` (`l_k * delta^k`). Raises
/// `ParameterError` unless every value is positive and `l1*l2 - l3/m > 0` (P0 Lemma 2).
#[pyclass(module = "formation")]
pub struct Eso {
    inner: formation_core::observer::Eso<f64>,
    params: EsoParams<f64>,
}

#[pymethods]
impl Eso {
    #[new]
    #[pyo3(
        signature = (mass, *, delta = 0.2, l = None, gain_form = "high_gain"),
        text_signature = "(mass, *, delta=0.2, l=(2.0, 0.1, 0.1), gain_form=\"high_gain\")"
    )]
    fn new(mass: f64, delta: f64, l: Option<&Bound<'_, PyAny>>, gain_form: &str) -> PyResult<Self> {
        let l = triple(l, "l", DEFAULT_ESO_GAINS)?;
        let gain_form = match gain_form {
            "high_gain" => EsoGainForm::HighGain,
            "bandwidth" => EsoGainForm::Bandwidth,
            other => {
                return Err(ParameterError::new_err(format!(
                    "`gain_form` must be \"high_gain\" or \"bandwidth\", not {other:?}"
                )));
            }
        };
        let params = EsoParams { delta, l, gain_form };
        let inner = formation_core::observer::Eso::new(params, mass).map_err(param_error)?;
        Ok(Self { inner, params })
    }

    /// Advances the estimates by `dt` [s] from the measured position [m] and the modelled
    /// acceleration [m/s^2], both held over `dt`. Returns False (estimates kept) when an
    /// input is not finite or `dt <= 0`.
    fn update(&mut self, position: &Bound<'_, PyAny>, acceleration: &Bound<'_, PyAny>, dt: f64) -> PyResult<bool> {
        let p = vec3(position, "position")?;
        let a = vec3(acceleration, "acceleration")?;
        Ok(self.inner.update(&p, &a, dt))
    }

    /// Sets the estimates (a warm start).
    #[pyo3(signature = (position, velocity, disturbance = None))]
    fn reset(
        &mut self,
        position: &Bound<'_, PyAny>,
        velocity: &Bound<'_, PyAny>,
        disturbance: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let d = disturbance.map(|d| vec3(d, "disturbance")).transpose()?.unwrap_or_else(Vec3::zeros);
        self.inner.reset(vec3(position, "position")?, vec3(velocity, "velocity")?, d);
        Ok(())
    }

    /// Position estimate `p_hat` [m].
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.position())
    }

    /// Velocity estimate `v_hat` [m/s].
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.velocity())
    }

    /// Disturbance estimate `d_hat` [N].
    #[getter]
    fn disturbance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.disturbance())
    }

    /// The effective per-axis gains `(k1, k2, k3)`.
    #[getter]
    fn gains(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.params.gains();
        (a, b, c)
    }
}

/// P0's barrier potential `W = Ka / (|p_ij|^2 - d^2)^2` between two drones.
///
/// `BarrierPotential(*, gain=1.0, safety_distance=10.0)`.
#[pyclass(module = "formation", frozen)]
pub struct BarrierPotential {
    inner: formation_core::potential::BarrierPotential<f64>,
}

#[pymethods]
impl BarrierPotential {
    #[new]
    #[pyo3(signature = (*, gain = 1.0, safety_distance = 10.0))]
    fn new(gain: f64, safety_distance: f64) -> PyResult<Self> {
        let inner = formation_core::potential::BarrierPotential::new(BarrierParams { gain, safety_distance })
            .map_err(param_error)?;
        Ok(Self { inner })
    }

    /// `W(p_ij)`; the largest float at and beyond the barrier.
    fn value(&self, p_ij: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.inner.value(&vec3(p_ij, "p_ij")?))
    }

    /// `(grad_{p_i} W(p_ij), breached)`: finite everywhere; `breached` when `|p_ij| <= d`
    /// or the input is not finite.
    fn gradient<'py>(&self, py: Python<'py>, p_ij: &Bound<'_, PyAny>) -> PyResult<(Bound<'py, PyArray1<f64>>, bool)> {
        let g = self.inner.gradient(&vec3(p_ij, "p_ij")?);
        Ok((array(py, &g.gradient), g.breached))
    }

    /// The distance beyond which `|grad W| < tolerance` [m].
    fn cutoff_distance(&self, tolerance: f64) -> PyResult<f64> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(argument_error("tolerance", "`tolerance` must be positive and finite", false));
        }
        Ok(self.inner.cutoff_distance(tolerance))
    }
}

/// P0's anti-windup compensator `xi' = xi/|xi|^2 * v^T(-k1 xi + R dF)`.
///
/// `AntiWindup(*, gain=0.5, initial=(1.0, 1.0, 1.0), floor=1e-3)`.
#[pyclass(module = "formation")]
pub struct AntiWindup {
    inner: formation_core::saturation::AntiWindup<f64>,
}

#[pymethods]
impl AntiWindup {
    #[new]
    #[pyo3(
        signature = (*, gain = 0.5, initial = None, floor = 1e-3),
        text_signature = "(*, gain=0.5, initial=(1.0, 1.0, 1.0), floor=1e-3)"
    )]
    fn new(gain: f64, initial: Option<&Bound<'_, PyAny>>, floor: f64) -> PyResult<Self> {
        let initial = triple(initial, "initial", DEFAULT_ANTI_WINDUP_STATE)?;
        let params = AntiWindupParams { gain, initial, floor };
        let inner = formation_core::saturation::AntiWindup::new(params).map_err(param_error)?;
        Ok(Self { inner })
    }

    /// Advances `xi` by `dt` [s] from the velocity [m/s] and the inertial-frame deficiency
    /// `R dF` [N]. Returns False (state kept) on a non-finite input or `dt <= 0`.
    fn update(&mut self, velocity: &Bound<'_, PyAny>, deficiency: &Bound<'_, PyAny>, dt: f64) -> PyResult<bool> {
        Ok(self.inner.update(&vec3(velocity, "velocity")?, &vec3(deficiency, "deficiency")?, dt))
    }

    /// The state `xi` [N].
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.state())
    }

    /// The compensation `k1 xi` the control law adds [N].
    #[getter]
    fn compensation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.inner.compensation())
    }
}

/// `(output, deficiency, saturated)` of [`saturate_norm`].
type Saturated<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, bool);

/// Norm saturation of `u` at `max_norm`: `(output, deficiency, saturated)` with
/// `output + deficiency = u` and `|output| <= max_norm`.
#[pyfunction]
pub fn saturate_norm<'py>(py: Python<'py>, u: &Bound<'_, PyAny>, max_norm: f64) -> PyResult<Saturated<'py>> {
    let s = formation_core::saturation::saturate_norm(vec3(u, "u")?, max_norm);
    Ok((array(py, &s.output), array(py, &s.deficiency), s.saturated))
}

/// P0's delayed velocity consensus `-sum_j c_ij (v_i - v_j(t - T_ij))`: `(force, skipped)`,
/// from the own velocity, the received velocities (K, 3) and the link weights (K,);
/// messages with non-finite content are skipped and counted.
#[pyfunction]
pub fn velocity_consensus<'py>(
    py: Python<'py>,
    own_velocity: &Bound<'_, PyAny>,
    velocities: &Bound<'_, PyAny>,
    weights: Vec<f64>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, u16)> {
    let v_i = vec3(own_velocity, "own_velocity")?;
    let rows: Vec<Bound<'_, PyAny>> = velocities
        .try_iter()
        .map_err(|_| argument_error("velocities", "`velocities` must be a (K, 3) sequence", false))?
        .collect::<PyResult<_>>()?;
    if rows.len() != weights.len() {
        return Err(argument_error(
            "weights",
            format!("`weights`: {} velocities for {} weights", rows.len(), weights.len()),
            false,
        ));
    }
    let received = rows
        .iter()
        .zip(&weights)
        .enumerate()
        .map(|(j, (v, &weight))| {
            let v_j = vec3(v, &format!("velocities[{j}]"))?;
            Ok(Received { weight, message: Message::new(j as u16, 0.0, Vec3::zeros(), v_j) })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let c = formation_core::graph::velocity_consensus(&v_i, &received);
    Ok((array(py, &c.force), c.skipped))
}
