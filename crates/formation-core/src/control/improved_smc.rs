//! P1 Table 3 baseline (ii), an improved sliding-mode control (ISMC): the classic surface
//! `s = e_v + lambda e_q` with the exponential reaching law and a boundary layer,
//! `a = -lambda e_v - k_1 s - k_2 sat(s / phi)`, on the same leader estimate, lag inversion
//! and Table 1 limits as PBSMC. P1 cites it "from literature" without a law or gains:
//! this form and its gains are ours (docs/papers.md (P1)).

use crate::error::{ParamError, positive};
use crate::math::Vec3;
use crate::model::KinematicLimits;
use crate::observation::Observation;
use crate::observer::LeaderEstimatorParams;
use crate::real::Real;
use crate::safety::{AccelerationFilter, FilteredTick};
use crate::saturation::BoundaryLayer;

use super::kinematic_formation::{KinematicFormationBase, KinematicFormationCommand};
use super::port_hamiltonian::modified_hamiltonian;

/// ISMC parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImprovedSmcParams<T: Real> {
    /// lags and Table 1 limits
    pub limits: KinematicLimits<T>,
    /// leader estimator
    pub estimator: LeaderEstimatorParams<T>,
    /// formation offset `delta_i` [m]
    pub offset: Vec3<T>,
    /// surface slope `lambda` [1/s]
    pub lambda: T,
    /// exponential reaching gain `k_1` [1/s]
    pub reaching_gain: T,
    /// switching gain `k_2` [m/s^2]
    pub switching_gain: T,
    /// switching function (a boundary layer by default) [m/s]
    pub boundary_layer: BoundaryLayer<T>,
}

/// The ISMC controller of one drone.
#[derive(Clone, Copy, Debug)]
pub struct ImprovedSmc<T: Real> {
    params: ImprovedSmcParams<T>,
    base: KinematicFormationBase<T>,
}

impl<T: Real> ImprovedSmc<T> {
    /// Checks the gains and the limits.
    pub fn new(params: ImprovedSmcParams<T>) -> Result<Self, ParamError> {
        positive("lambda", params.lambda)?;
        positive("reaching_gain", params.reaching_gain)?;
        positive("switching_gain", params.switching_gain)?;
        params.boundary_layer.validate()?;
        Ok(Self { base: KinematicFormationBase::new(params.limits, params.estimator, params.offset)?, params })
    }
}

super::kinematic_formation::kinematic_controller!(ImprovedSmc);

/// The safety filter's hook: the law's acceleration goes through `filter` before the lag
/// inversion (docs/safety.md, "P1's kinematic fixed-wing").
impl<T: Real> FilteredTick<T> for ImprovedSmc<T> {
    fn tick_filtered<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        dt: T,
        filter: &mut F,
    ) -> KinematicFormationCommand<T> {
        let Some(prep) = self.base.prepare(obs, dt) else { return self.base.fallback(obs) };
        let p = &self.params;
        let (e_q, e_v) = (prep.error.position, prep.error.velocity);
        let s = e_v + e_q * p.lambda;
        let derivative = -e_v * p.lambda;
        let proportional = -s * p.reaching_gain;
        let switching = -p.boundary_layer.apply3(&s) * p.switching_gain;
        let requested = proportional + derivative + switching;
        let h = modified_hamiltonian(&e_v, &s);
        let hamiltonian = Vec3::new(h.total, h.kinetic, h.sliding);
        self.base.finish(obs, &prep, requested, proportional, derivative, switching, Some(s), Some(hamiltonian), filter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Controller;
    use crate::observation::LeaderReading;
    use crate::state::OwnState;

    #[test]
    fn the_surface_combines_velocity_and_position_errors() {
        let p = ImprovedSmcParams {
            limits: KinematicLimits::<f64>::default(),
            estimator: LeaderEstimatorParams::default(),
            offset: Vec3::zeros(),
            lambda: 0.5,
            reaching_gain: 1.0,
            switching_gain: 0.5,
            boundary_layer: BoundaryLayer::Saturation { width: 1.0 },
        };
        let mut c = ImprovedSmc::new(p).unwrap();
        let mut own = OwnState::new(Vec3::new(0.0, -10.0, 0.0), Vec3::new(0.0, 27.0, 0.0));
        own.attitude.z = core::f64::consts::FRAC_PI_2;
        let leader = LeaderReading {
            position: Vec3::zeros(),
            speed: 27.0,
            heading: core::f64::consts::FRAC_PI_2,
            path_angle: 0.0,
        };
        let out = c.tick(&Observation { leader: Some(leader), ..Observation::alone(0.0, own) }, 0.1);
        assert!((out.sliding_variable.unwrap().y + 5.0).abs() < 1e-9);
        assert!(out.requested.y > 0.0);
        assert!(ImprovedSmc::new(ImprovedSmcParams { lambda: 0.0, ..p }).is_err());
    }
}
