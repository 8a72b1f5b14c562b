//! The model a controller's feedback linearisation assumes.

use crate::error::{ParamError, positive};
use crate::math::{Mat3, Vec3};
use crate::model::fixed_wing_point_mass::{FixedWingParams, WindAxes, wind_axes};
use crate::real::Real;

/// Which vehicle model the on-board controller compensates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OnboardModel<T: Real> {
    /// `m v' = F + d`: the double integrator of the papers' proofs (input: inertial force)
    DoubleIntegrator {
        /// mass [kg]
        mass: T,
    },
    /// P0's fixed-wing point mass (input: wind-axis force `[T, L sin phi, L cos phi]`)
    FixedWing(FixedWingParams<T>),
}

/// The known part of the dynamics at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelTerms<T: Real> {
    /// `R_i`: input frame to inertial frame
    pub rotation: Mat3<T>,
    /// `alpha_i + m_i eps_i` [N]
    pub known_force: Vec3<T>,
    /// airspeed `V = |v|` the terms were computed at [m/s] (zero for the double integrator)
    pub speed: T,
}

impl<T: Real> OnboardModel<T> {
    /// Mass [kg].
    pub fn mass(&self) -> T {
        match self {
            OnboardModel::DoubleIntegrator { mass } => *mass,
            OnboardModel::FixedWing(p) => p.mass,
        }
    }

    /// Checks the model parameters.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            OnboardModel::DoubleIntegrator { mass } => positive("mass", *mass).map(|_| ()),
            OnboardModel::FixedWing(p) => p.validate(),
        }
    }

    /// `R_i` and `alpha_i + m_i eps_i` at `velocity` with last lift `lift` [N];
    /// `None` when the fixed-wing frame is undefined (speed below 1e-6 m/s).
    #[inline]
    pub fn terms(&self, velocity: &Vec3<T>, lift: T) -> Option<ModelTerms<T>> {
        match self {
            OnboardModel::DoubleIntegrator { .. } => {
                Some(ModelTerms { rotation: Mat3::identity(), known_force: Vec3::zeros(), speed: T::zero() })
            }
            OnboardModel::FixedWing(p) => {
                let axes = wind_axes(velocity)?;
                Some(ModelTerms { rotation: axes.rotation, known_force: p.known_force(&axes, lift), speed: axes.speed })
            }
        }
    }

    /// The known force at the velocity of `terms` with another `lift` [N]: the same value
    /// as `terms(velocity, lift).known_force`, without recomputing the wind axes (the
    /// first column of `R` is `e_V`).
    #[inline]
    pub fn known_force_with_lift(&self, terms: &ModelTerms<T>, lift: T) -> Vec3<T> {
        match self {
            OnboardModel::DoubleIntegrator { .. } => Vec3::zeros(),
            OnboardModel::FixedWing(p) => {
                let axes = WindAxes {
                    speed: terms.speed,
                    e_v: terms.rotation.column(0).into_owned(),
                    rotation: terms.rotation,
                };
                p.known_force(&axes, lift)
            }
        }
    }
}
