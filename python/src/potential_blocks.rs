//! The distance-based interaction terms of `formation_core` one by one, in `f64`: P3's
//! collision-avoidance and connectivity potential (eqs. 16-17), obstacle potential
//! (eqs. 19-21) and range-dependent link weight (eq. 7). Same parameters, same code, same
//! results as in Rust.

use formation_core::ObstacleReading;
use formation_core::potential::{CollisionConnectivityParams, ObstaclePotentialParams, PairPotentialForm};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{array, rows, vec3};
use crate::errors::{argument_error, param_error};

/// P3 eqs. (16)-(17): the collision-avoidance and connectivity potential of a pair.
///
/// `CollisionConnectivity(*, body_radius, avoidance_radius, sensing_range, attraction=True)`.
/// Raises `ParameterError` unless `body_radius > 0`, `avoidance_radius > body_radius` and
/// `sensing_range > body_radius + avoidance_radius`.
#[pyclass(module = "formation", frozen)]
pub struct CollisionConnectivity {
    inner: formation_core::potential::CollisionConnectivity<f64>,
}

#[pymethods]
impl CollisionConnectivity {
    #[new]
    #[pyo3(signature = (*, body_radius, avoidance_radius, sensing_range, attraction = true))]
    fn new(body_radius: f64, avoidance_radius: f64, sensing_range: f64, attraction: bool) -> PyResult<Self> {
        let form = PairPotentialForm::RatioOfExponential;
        let params = CollisionConnectivityParams { body_radius, avoidance_radius, sensing_range, attraction, form };
        let inner = formation_core::potential::CollisionConnectivity::new(params).map_err(param_error)?;
        Ok(Self { inner })
    }

    /// `r_in + D_s`, where `phi_c = 0` [m].
    #[getter]
    fn rest_distance(&self) -> f64 {
        self.inner.rest_distance()
    }

    /// `phi_c(d)` of eq. (17).
    fn phi(&self, d: f64) -> f64 {
        self.inner.phi(d)
    }

    /// `Psi_c(d)` of eq. (16) (Simpson quadrature).
    fn value(&self, d: f64) -> f64 {
        self.inner.value(d)
    }

    /// `(grad_{p_i} Psi_c(p_ij), breached)`; zero beyond the sensing range, `breached` at or
    /// inside `2 r_in` or on a non-finite input.
    fn gradient<'py>(&self, py: Python<'py>, p_ij: &Bound<'_, PyAny>) -> PyResult<(Bound<'py, PyArray1<f64>>, bool)> {
        let g = self.inner.gradient(&vec3(p_ij, "p_ij")?);
        Ok((array(py, &g.gradient), g.breached))
    }
}

/// `(acceleration, breached, non_finite)` of [`ObstaclePotential::term`].
type ObstacleTermTuple<'py> = (Bound<'py, PyArray1<f64>>, bool, bool);

/// P3 eqs. (19)-(21): the obstacle potential and its acceleration term.
///
/// `ObstaclePotential(*, body_radius, margin, sensing_range, gain, varpi)`. Raises
/// `ParameterError` unless `body_radius > 0`, `margin >= 1`, the gains are positive and
/// `margin * body_radius < sensing_range`.
#[pyclass(module = "formation", frozen)]
pub struct ObstaclePotential {
    inner: formation_core::potential::ObstaclePotential<f64>,
}

#[pymethods]
impl ObstaclePotential {
    #[new]
    #[pyo3(signature = (*, body_radius, margin, sensing_range, gain, varpi))]
    fn new(body_radius: f64, margin: f64, sensing_range: f64, gain: f64, varpi: f64) -> PyResult<Self> {
        let params = ObstaclePotentialParams { body_radius, margin, sensing_range, gain, varpi };
        let inner = formation_core::potential::ObstaclePotential::new(params).map_err(param_error)?;
        Ok(Self { inner })
    }

    /// The barrier clearance `b = margin * body_radius` [m].
    #[getter]
    fn barrier(&self) -> f64 {
        self.inner.barrier()
    }

    /// `phi_co(s)` of eq. (20) at surface distance `s` [m].
    fn phi(&self, s: f64) -> f64 {
        self.inner.phi(s)
    }

    /// `Psi_co(s)` of eq. (19) (Simpson quadrature).
    fn value(&self, s: f64) -> f64 {
        self.inner.value(s)
    }

    /// `(u_co, breached, non_finite)` of eq. (21) from the surface distances (K,) and the unit
    /// normals from each obstacle towards the drone (K, 3).
    fn term<'py>(
        &self,
        py: Python<'py>,
        distances: Vec<f64>,
        normals: &Bound<'_, PyAny>,
    ) -> PyResult<ObstacleTermTuple<'py>> {
        let normals = rows(normals, "normals")?;
        if normals.len() != distances.len() {
            return Err(argument_error(
                "normals",
                format!("`normals`: {} normals for {} distances", normals.len(), distances.len()),
                false,
            ));
        }
        let readings: Vec<ObstacleReading<f64>> =
            distances.iter().zip(&normals).map(|(&distance, &normal)| ObstacleReading { distance, normal }).collect();
        let t = self.inner.term(&readings);
        Ok((array(py, &t.acceleration), t.breached, t.non_finite))
    }
}

/// P3 eq. (7): the range-dependent link weight `a_ij(|p_ij|)`.
///
/// `RangeWeight(*, sensing_range, decay_rate)`. Raises `ParameterError` unless
/// `sensing_range > 0` and `0 < decay_rate < 1`.
#[pyclass(module = "formation", frozen)]
pub struct RangeWeight {
    inner: formation_core::graph::RangeWeight<f64>,
}

#[pymethods]
impl RangeWeight {
    #[new]
    #[pyo3(signature = (*, sensing_range, decay_rate))]
    fn new(sensing_range: f64, decay_rate: f64) -> PyResult<Self> {
        let params = formation_core::graph::RangeWeightParams { sensing_range, decay_rate };
        let inner = formation_core::graph::RangeWeight::new(params).map_err(param_error)?;
        Ok(Self { inner })
    }

    /// The sensing range `mu` [m].
    #[getter]
    fn range(&self) -> f64 {
        self.inner.range()
    }

    /// `a_ij` at `distance` [m]; 0 for a non-finite or negative distance.
    fn weight(&self, distance: f64) -> f64 {
        self.inner.weight(distance)
    }
}
