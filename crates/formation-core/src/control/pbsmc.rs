//! P1, section 4: passivity-based sliding-mode formation control (PBSMC),
//! `sigma_i = q_i + K p_i`, `H_smc = 1/2 p^T p + 1/2 sigma^T sigma`,
//! `u_i = -K_p eps_i - K_d eps_i' - K_s sign(sigma_i)`.
//!
//! Readings (docs/papers.md (P1), R1, R4, R5): with `e = [e_q; e_v]` (position and inertial
//! velocity errors against the leader estimate plus the offset) the 6-row law gives an
//! inertial acceleration
//! `a = -K_p,q e_q - K_d,q e_v - K_p,v e_v - K_d,v e_v' - K_s sign(sigma)`, `sigma = e_q + K e_v`;
//! the velocity rows of `K_d` act on `e_v' = a` (the leader flies straight), solved
//! implicitly: `a (1 + K_d,v) = ...`. The 3 commands then follow by inverting the lags
//! (the left pseudo-inverse of `g_2`, P1's `g^perp` reading), clamped to Table 1.

use crate::error::{ParamError, positive};
use crate::math::{Vec3, cst};
use crate::model::KinematicLimits;
use crate::observation::Observation;
use crate::observer::{LeaderEstimatorParams, LeaderState};
use crate::real::Real;
use crate::safety::{AccelerationFilter, FilteredTick};
use crate::saturation::BoundaryLayer;

use super::kinematic_formation::{KinematicFormationBase, KinematicFormationCommand};
use super::port_hamiltonian::modified_hamiltonian;

/// PBSMC parameters (P1 section 5.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PbsmcParams<T: Real> {
    /// lags and Table 1 limits the commands respect
    pub limits: KinematicLimits<T>,
    /// leader consensus estimator (`kappa`)
    pub estimator: LeaderEstimatorParams<T>,
    /// formation offset `delta_i` [m]
    pub offset: Vec3<T>,
    /// sliding-surface gain `K` (diagonal) [s]
    pub k: [T; 3],
    /// `K_p` (diagonal; position rows [1/s^2], velocity rows [1/s])
    pub kp: [T; 6],
    /// `K_d` (diagonal; position rows [1/s], velocity rows [-])
    pub kd: [T; 6],
    /// `K_s` (diagonal) [m/s^2]
    pub ks: [T; 3],
    /// `sign` or a boundary layer of width `phi` [m]
    pub boundary_layer: BoundaryLayer<T>,
}

impl<T: Real> PbsmcParams<T> {
    /// P1 section 5.1: `K = diag(0.4, 0.4, 1.5)`, `K_p = diag(10,10,10,5,5,5)`,
    /// `K_d = diag(2,2,2,1,1,1)`, `K_s = diag(0.5,0.5,0.5)`, `sign`.
    pub fn p1(offset: Vec3<T>) -> Self {
        let c = |x: f64| cst::<T>(x);
        Self {
            limits: KinematicLimits::default(),
            estimator: LeaderEstimatorParams::default(),
            offset,
            k: [c(0.4), c(0.4), c(1.5)],
            kp: [c(10.0), c(10.0), c(10.0), c(5.0), c(5.0), c(5.0)],
            kd: [c(2.0), c(2.0), c(2.0), c(1.0), c(1.0), c(1.0)],
            ks: [c(0.5), c(0.5), c(0.5)],
            boundary_layer: BoundaryLayer::Sign,
        }
    }
}

/// The PBSMC controller of one drone.
#[derive(Clone, Copy, Debug)]
pub struct Pbsmc<T: Real> {
    params: PbsmcParams<T>,
    base: KinematicFormationBase<T>,
}

impl<T: Real> Pbsmc<T> {
    /// Checks every gain (`K`, `K_s` positive, `K_p`, `K_d` not negative) and the limits.
    pub fn new(params: PbsmcParams<T>) -> Result<Self, ParamError> {
        for &k in &params.k {
            positive("k", k)?;
        }
        for &k in &params.ks {
            positive("ks", k)?;
        }
        for &k in &params.kp {
            crate::error::non_negative("kp", k)?;
        }
        for &k in &params.kd {
            crate::error::non_negative("kd", k)?;
        }
        params.boundary_layer.validate()?;
        Ok(Self { base: KinematicFormationBase::new(params.limits, params.estimator, params.offset)?, params })
    }

    /// The current leader estimate.
    pub fn leader_estimate(&self) -> Option<LeaderState<T>> {
        self.base.estimate()
    }
}

fn diag3<T: Real>(d: &[T], v: &Vec3<T>) -> Vec3<T> {
    Vec3::new(d[0] * v.x, d[1] * v.y, d[2] * v.z)
}

super::kinematic_formation::kinematic_controller!(Pbsmc);

/// The safety filter's hook: the law's acceleration goes through `filter` before the lag
/// inversion (docs/safety.md, "P1's kinematic fixed-wing").
impl<T: Real> FilteredTick<T> for Pbsmc<T> {
    fn tick_filtered<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        dt: T,
        filter: &mut F,
    ) -> KinematicFormationCommand<T> {
        let Some(prep) = self.base.prepare(obs, dt) else { return self.base.fallback(obs) };
        let p = &self.params;
        let (e_q, e_v) = (prep.error.position, prep.error.velocity);
        let sigma = e_q + diag3(&p.k, &e_v);
        let proportional = -(diag3(&p.kp[..3], &e_q) + diag3(&p.kp[3..], &e_v));
        let switching = -diag3(&p.ks, &p.boundary_layer.apply3(&sigma));
        let damping = -diag3(&p.kd[..3], &e_v);
        let unscaled = proportional + damping + switching;
        let scale = Vec3::new(p.kd[3], p.kd[4], p.kd[5]).map(|k| T::one() / (T::one() + k));
        let requested = unscaled.component_mul(&scale);
        // the K_d velocity rows' share: -K_d,v a
        let derivative = damping + (requested - unscaled);
        let h = modified_hamiltonian(&e_v, &sigma);
        let hamiltonian = Vec3::new(h.total, h.kinetic, h.sliding);
        self.base.finish(
            obs,
            &prep,
            requested,
            proportional,
            derivative,
            switching,
            Some(sigma),
            Some(hamiltonian),
            filter,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::Actuation;
    use crate::controller::Controller;
    use crate::model::velocity_of;
    use crate::observation::LeaderReading;
    use crate::state::OwnState;
    use std::vec::Vec;

    fn leader(t: f64) -> LeaderReading<f64> {
        LeaderReading {
            position: Vec3::new(800.0, 800.0 + 27.0 * t, 800.0),
            speed: 27.0,
            heading: core::f64::consts::FRAC_PI_2,
            path_angle: 0.0,
        }
    }

    fn own(p: Vec3<f64>, v: f64, chi: f64, g: f64) -> OwnState<f64> {
        let mut s = OwnState::new(p, velocity_of(v, chi, g));
        s.attitude = Vec3::new(0.0, g, chi);
        s
    }

    /// A closed loop on P1's lagged kinematics, Euler-integrated, pinned drone.
    fn closed_loop(layer: BoundaryLayer<f64>) -> (Vec<f64>, Vec<f64>, f64) {
        let mut params = PbsmcParams::p1(Vec3::new(50.0, 50.0, 0.0));
        params.boundary_layer = layer;
        let lim = params.limits;
        let mut c = Pbsmc::new(params).unwrap();
        let (mut p, mut v, mut chi, mut g) = (Vec3::new(700.0, 650.0, 760.0), 30.0, 0.8, 0.0);
        let dt = 0.1;
        let (mut hs, mut errs, mut tv) = (Vec::new(), Vec::new(), 0.0);
        let mut last: Option<Vec3<f64>> = None;
        for k in 0..1500 {
            let t = k as f64 * dt;
            let obs = Observation { leader: Some(leader(t)), ..Observation::alone(t, own(p, v, chi, g)) };
            let out = c.tick(&obs, dt);
            hs.push(out.hamiltonian.unwrap().x);
            errs.push(out.position_error.norm());
            let Actuation::SpeedHeadingPath(u) = out.actuation else { panic!() };
            if let Some(l) = last {
                tv += (u - l).abs().sum();
            }
            last = Some(u);
            for _ in 0..10 {
                let h = dt / 10.0;
                p += velocity_of(v, chi, g) * h;
                v += (lim.k_speed * (u.x - v)).clamp(-7.0, 7.0) * h;
                chi += (lim.k_heading * crate::model::wrap_angle(u.y - chi)).clamp(-0.2, 0.2) * h;
                g += (lim.k_path * (u.z - g)).clamp(-0.2, 0.2) * h;
            }
        }
        (hs, errs, tv)
    }

    #[test]
    fn formation_error_and_modified_hamiltonian_fall_on_the_lagged_kinematics() {
        let (hs, errs, _) = closed_loop(BoundaryLayer::Sign);
        assert!(errs.last().unwrap() < &1.0, "final error {}", errs.last().unwrap());
        assert!(hs.last().unwrap() < &(hs[0] * 1e-3), "H {} -> {}", hs[0], hs.last().unwrap());
    }

    #[test]
    fn a_boundary_layer_reduces_the_command_variation() {
        let (_, _, tv_sign) = closed_loop(BoundaryLayer::Sign);
        let (_, errs, tv_sat) = closed_loop(BoundaryLayer::Saturation { width: 1.0 });
        assert!(tv_sat < tv_sign, "TV sat {tv_sat} vs sign {tv_sign}");
        assert!(errs.last().unwrap() < &1.0);
    }

    #[test]
    fn commands_stay_inside_table_1() {
        let mut c = Pbsmc::new(PbsmcParams::<f32>::p1(Vec3::zeros())).unwrap();
        let l =
            LeaderReading { position: Vec3::new(5000.0, -3000.0, 2000.0), speed: 27.0, heading: 0.0, path_angle: 0.0 };
        let mut s = OwnState::new(Vec3::zeros(), Vec3::new(30.0, 0.0, 0.0));
        s.attitude = Vec3::zeros();
        let out = c.tick(&Observation { leader: Some(l), ..Observation::alone(0.0, s) }, 0.1);
        let Actuation::SpeedHeadingPath(u) = out.actuation else { panic!() };
        assert!(out.flags.saturated);
        assert!((20.0..=50.0).contains(&u.x) && u.z.abs() <= core::f32::consts::FRAC_PI_4 + 1e-6);
        assert!(u.y.abs() * 0.6 <= 0.2 + 1e-5);
    }

    #[test]
    fn non_finite_own_state_gives_a_finite_command_and_a_flag() {
        let mut c = Pbsmc::new(PbsmcParams::<f64>::p1(Vec3::zeros())).unwrap();
        let mut s = own(Vec3::zeros(), 30.0, 0.0, 0.0);
        s.position.x = f64::NAN;
        let out = c.tick(&Observation::alone(0.0, s), 0.1);
        assert!(out.flags.non_finite_input && out.actuation.as_vec3().iter().all(|x| x.is_finite()));
    }

    #[test]
    fn a_non_positive_sliding_gain_is_refused() {
        let mut p = PbsmcParams::<f64>::p1(Vec3::zeros());
        p.k[2] = 0.0;
        assert_eq!(Pbsmc::new(p).unwrap_err(), ParamError::NotPositive { name: "k" });
        p = PbsmcParams::p1(Vec3::zeros());
        p.limits.k_speed = -1.0;
        assert_eq!(Pbsmc::new(p).unwrap_err(), ParamError::NotPositive { name: "k_speed" });
    }
}
