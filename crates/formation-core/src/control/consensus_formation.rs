//! P1 Table 3 baseline (i), consensus control (CC): second-order leader-following consensus
//! on the offset positions `p_j - delta_j` of the neighbours (delayed, from their messages) and
//! on the leader for the pinned drones,
//! `a_i = -k_q [sum_j a_ij (r_i - r_j) + kappa b_i (r_i - p_L)] - k_v [sum_j a_ij (v_i - v_j) + kappa b_i (v_i - v_L)]`,
//! `r_i = p_i - delta_i`, then the same lag inversion and Table 1 limits as PBSMC.
//! P1 gives no CC gains: ours are in docs/papers.md (P1).

use crate::error::{ParamError, positive};
use crate::math::{Vec3, is_finite3};
use crate::model::{KinematicLimits, velocity_of};
use crate::observation::Observation;
use crate::observer::{FORMATION_OFFSET_SLOTS, LeaderEstimatorParams};
use crate::real::Real;
use crate::safety::{AccelerationFilter, FilteredTick};

use super::kinematic_formation::{KinematicFormationBase, KinematicFormationCommand};

/// CC parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConsensusFormationParams<T: Real> {
    /// lags and Table 1 limits
    pub limits: KinematicLimits<T>,
    /// leader estimator (broadcast and logged errors only; the law uses the neighbours)
    pub estimator: LeaderEstimatorParams<T>,
    /// formation offset `delta_i` [m]
    pub offset: Vec3<T>,
    /// position consensus gain `k_q` [1/s^2]
    pub position_gain: T,
    /// velocity consensus gain `k_v` [1/s]
    pub velocity_gain: T,
    /// weight `kappa` of the leader link of a pinned drone [-]
    pub leader_weight: T,
}

/// The CC controller of one drone.
#[derive(Clone, Copy, Debug)]
pub struct ConsensusFormation<T: Real> {
    params: ConsensusFormationParams<T>,
    base: KinematicFormationBase<T>,
}

impl<T: Real> ConsensusFormation<T> {
    /// Checks the gains and the limits.
    pub fn new(params: ConsensusFormationParams<T>) -> Result<Self, ParamError> {
        positive("position_gain", params.position_gain)?;
        positive("velocity_gain", params.velocity_gain)?;
        positive("leader_weight", params.leader_weight)?;
        Ok(Self { base: KinematicFormationBase::new(params.limits, params.estimator, params.offset)?, params })
    }
}

super::kinematic_formation::kinematic_controller!(ConsensusFormation);

/// The safety filter's hook: the law's acceleration goes through `filter` before the lag
/// inversion (docs/safety.md, "P1's kinematic fixed-wing").
impl<T: Real> FilteredTick<T> for ConsensusFormation<T> {
    fn tick_filtered<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        dt: T,
        filter: &mut F,
    ) -> KinematicFormationCommand<T> {
        let Some(mut prep) = self.base.prepare(obs, dt) else { return self.base.fallback(obs) };
        let p = &self.params;
        let r_i = obs.own.position - p.offset;
        let v_i = obs.own.velocity;
        let (mut dq, mut dv) = (Vec3::zeros(), Vec3::zeros());
        for rx in obs.received {
            let m = &rx.message;
            let off = Vec3::new(
                m.shared[FORMATION_OFFSET_SLOTS.start],
                m.shared[FORMATION_OFFSET_SLOTS.start + 1],
                m.shared[FORMATION_OFFSET_SLOTS.start + 2],
            );
            if !(is_finite3(&off) && is_finite3(&m.position) && is_finite3(&m.velocity) && rx.weight.is_finite()) {
                prep.flags.non_finite_input = true;
                continue;
            }
            dq += (r_i - (m.position - off)) * rx.weight;
            dv += (v_i - m.velocity) * rx.weight;
        }
        if let Some(l) = obs.leader.filter(|l| is_finite3(&l.position)) {
            dq += (r_i - l.position) * p.leader_weight;
            dv += (v_i - velocity_of(l.speed, l.heading, l.path_angle)) * p.leader_weight;
        }
        let proportional = -dq * p.position_gain;
        let derivative = -dv * p.velocity_gain;
        let requested = proportional + derivative;
        self.base.finish(obs, &prep, requested, proportional, derivative, Vec3::zeros(), None, None, filter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Controller;
    use crate::message::{Message, Received};
    use crate::observation::LeaderReading;
    use crate::state::OwnState;

    fn params() -> ConsensusFormationParams<f64> {
        ConsensusFormationParams {
            limits: KinematicLimits::default(),
            estimator: LeaderEstimatorParams::default(),
            offset: Vec3::new(50.0, 50.0, 0.0),
            position_gain: 0.1,
            velocity_gain: 0.5,
            leader_weight: 1.0,
        }
    }

    fn own(p: Vec3<f64>) -> OwnState<f64> {
        let mut s = OwnState::new(p, Vec3::new(0.0, 27.0, 0.0));
        s.attitude = Vec3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2);
        s
    }

    #[test]
    fn in_formation_with_neighbour_and_leader_nothing_is_asked() {
        let mut c = ConsensusFormation::new(params()).unwrap();
        let mut m = Message::new(1, 0.0, Vec3::new(100.0, 100.0, 0.0), Vec3::new(0.0, 27.0, 0.0));
        m.shared[6..9].copy_from_slice(&[100.0, 100.0, 0.0]);
        let rx = [Received { weight: 1.0, message: m }];
        let leader = LeaderReading {
            position: Vec3::zeros(),
            speed: 27.0,
            heading: core::f64::consts::FRAC_PI_2,
            path_angle: 0.0,
        };
        let out = c.tick(
            &Observation {
                received: &rx,
                leader: Some(leader),
                ..Observation::alone(0.0, own(Vec3::new(50.0, 50.0, 0.0)))
            },
            0.1,
        );
        assert!(out.requested.norm() < 1e-9, "{:?}", out.requested);
    }

    #[test]
    fn a_drone_behind_its_slot_is_pulled_forward() {
        let mut c = ConsensusFormation::new(params()).unwrap();
        let leader = LeaderReading {
            position: Vec3::zeros(),
            speed: 27.0,
            heading: core::f64::consts::FRAC_PI_2,
            path_angle: 0.0,
        };
        let out = c.tick(
            &Observation { leader: Some(leader), ..Observation::alone(0.0, own(Vec3::new(50.0, 0.0, 0.0))) },
            0.1,
        );
        assert!(out.requested.y > 0.0 && out.requested.x.abs() < 1e-12);
    }
}
