//! P1 Table 3 baseline (iii): distributed model predictive control (DMPC).
//!
//! Each drone solves its own quadratic programme every control period with clarabel, from
//! what it knows only: its state, its consensus estimate of the leader (the same estimator as
//! PBSMC) and its offset. It lives in the simulator crate, not in `formation-core`, because
//! clarabel allocates; no trajectories are exchanged between drones (P1 does not say what its
//! DMPC exchanges).
//!
//! The QP (condensed, decision `u_0 .. u_{N-1}`, the inertial acceleration held over each
//! prediction step `h`): the error `e = [e_q; e_v]` against the leader plus offset follows
//! `e_v' = u`, `e_q' = e_v` (leader at constant velocity);
//! `min sum_k q_p |e_q,k|^2 + q_v |e_v,k|^2 + r |u_k|^2` (stage `N` weighted by `terminal_weight`)
//! subject to Table 1, linearised in the drone's path frame at the solve:
//! `|t . u| <= a_max`, `|n . u| <= omega_max V cos(gamma)`, `|b . u| <= omega_max V` (rate limits),
//! `V_min <= t . v_k <= V_max` (speed), `|z . v_k| <= V sin(gamma_max)` (path angle).
//! The first input is applied through the same lag inversion and clamps as PBSMC.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use formation_core::control::{KinematicFormationBase, KinematicFormationCommand};
use formation_core::model::{KinematicLimits, path_frame};
use formation_core::safety::{AccelerationFilter, FilteredTick, Unfiltered};
use formation_core::{Actuation, Controller, Observation, OwnState, ParamError, SHARED_LEN, TermSink, TickFlags, Vec3};

pub use crate::scenario::dmpc_config::DmpcConfig;

/// The DMPC controller of one drone.
pub struct Dmpc {
    config: DmpcConfig,
    base: KinematicFormationBase<f64>,
    /// solves that did not reach `Solved` (the command then falls back to zero acceleration)
    pub failed_solves: u64,
}

impl Dmpc {
    /// Checks the horizon and weights; `control_period` is the simulator's [s].
    pub fn new(
        config: &DmpcConfig,
        limits: KinematicLimits<f64>,
        offset: Vec3<f64>,
        control_period: f64,
    ) -> Result<Self, ParamError> {
        if config.horizon == 0 {
            return Err(ParamError::NotPositive { name: "horizon" });
        }
        if config.horizon > 200 {
            return Err(ParamError::OutOfRange { name: "horizon", min: 1.0, max: 200.0 });
        }
        formation_core::error::positive("step", config.step)?;
        let _ = control_period;
        formation_core::error::positive("position_weight", config.position_weight)?;
        formation_core::error::non_negative("velocity_weight", config.velocity_weight)?;
        formation_core::error::positive("input_weight", config.input_weight)?;
        formation_core::error::positive("terminal_weight", config.terminal_weight)?;
        Ok(Self {
            config: config.clone(),
            base: KinematicFormationBase::new(limits, config.estimator, offset)?,
            failed_solves: 0,
        })
    }

    /// Solves the QP from errors `(e_q, e_v)` at own state `own`; `None` if clarabel fails.
    fn solve(&self, own: &OwnState<f64>, e_q: &Vec3<f64>, e_v: &Vec3<f64>) -> Option<Vec3<f64>> {
        let c = &self.config;
        let l = &self.base.limits;
        let n = c.horizon;
        let h = c.step;
        let nv = 3 * n;
        // prediction: vel_k = e_v + h sum_{j<k} u_j ; pos_k = e_q + k h e_v + h^2 sum_{j<k} (k-j-1/2) u_j
        let sv = |k: usize, j: usize| if j < k { h } else { 0.0 };
        let sp = |k: usize, j: usize| if j < k { h * h * ((k - j) as f64 - 0.5) } else { 0.0 };
        let weight = |k: usize| if k == n { c.terminal_weight } else { 1.0 };
        let mut p = vec![0.0; nv * nv];
        let mut q = vec![0.0; nv];
        for k in 1..=n {
            let (wp, wv) = (c.position_weight * weight(k), c.velocity_weight * weight(k));
            for a in 0..3 {
                let pos0 = e_q[a] + k as f64 * h * e_v[a];
                let vel0 = e_v[a];
                for j in 0..k {
                    let (pj, vj) = (sp(k, j), sv(k, j));
                    q[3 * j + a] += 2.0 * (wp * pj * pos0 + wv * vj * vel0);
                    for m in 0..k {
                        p[(3 * j + a) * nv + 3 * m + a] += 2.0 * (wp * pj * sp(k, m) + wv * vj * sv(k, m));
                    }
                }
            }
        }
        for i in 0..nv {
            p[i * nv + i] += 2.0 * c.input_weight;
        }
        // inequalities G u <= g
        let speed = own.velocity.norm().clamp(l.min_speed, l.max_speed);
        let [t, nn, b] = path_frame(own.attitude.z, own.attitude.y);
        let leader_v = own.velocity - e_v; // v_L as estimated
        let mut rows: Vec<(Vec<f64>, f64)> = Vec::with_capacity(10 * n);
        let cos_g = own.attitude.y.cos().max(0.1);
        for j in 0..n {
            for (dir, bound) in [(t, l.max_acceleration), (nn, l.max_rate * speed * cos_g), (b, l.max_rate * speed)] {
                for s in [1.0, -1.0] {
                    let mut r = vec![0.0; nv];
                    for a in 0..3 {
                        r[3 * j + a] = s * dir[a];
                    }
                    rows.push((r, bound));
                }
            }
        }
        let z_max = speed * l.max_path_angle.sin();
        let z_min = speed * l.min_path_angle.sin();
        for k in 1..=n {
            // t . (v_L + vel_k) in [V_min, V_max]; z . (v_L + vel_k) in [V sin(g_min), V sin(g_max)]
            let mut rt = vec![0.0; nv];
            let mut rz = vec![0.0; nv];
            for j in 0..k {
                for a in 0..3 {
                    rt[3 * j + a] = t[a] * sv(k, j);
                }
                rz[3 * j + 2] = sv(k, j);
            }
            let vt0 = t.dot(&(leader_v + e_v));
            let vz0 = leader_v.z + e_v.z;
            rows.push((rt.clone(), l.max_speed - vt0));
            rows.push((rt.iter().map(|x| -x).collect(), vt0 - l.min_speed));
            rows.push((rz.clone(), z_max - vz0));
            rows.push((rz.iter().map(|x| -x).collect(), vz0 - z_min));
        }
        // a start slightly outside a linearised bound must not make the QP infeasible
        let g: Vec<f64> = rows.iter().map(|(_, g)| g.max(0.0)).collect();
        let a_dense: Vec<Vec<f64>> = rows.into_iter().map(|(r, _)| r).collect();
        let p_csc = upper_csc(&p, nv);
        let a_csc = dense_csc(&a_dense, nv);
        let cones = [SupportedConeT::NonnegativeConeT(g.len())];
        let settings = DefaultSettings::<f64> { verbose: false, ..DefaultSettings::default() };
        let mut solver = DefaultSolver::new(&p_csc, &q, &a_csc, &g, &cones, settings).ok()?;
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let x = &solver.solution.x;
                Some(Vec3::new(x[0], x[1], x[2]))
            }
            _ => None,
        }
    }
}

/// The upper triangle of the dense symmetric `n x n` matrix `m` (row-major) in CSC form.
fn upper_csc(m: &[f64], n: usize) -> CscMatrix<f64> {
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for col in 0..n {
        for row in 0..=col {
            let v = m[row * n + col];
            if v != 0.0 {
                rowval.push(row);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::<f64>::new(n, n, colptr, rowval, nzval)
}

/// Dense rows (each of length `n`) in CSC form.
fn dense_csc(rows: &[Vec<f64>], n: usize) -> CscMatrix<f64> {
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for col in 0..n {
        for (i, r) in rows.iter().enumerate() {
            if r[col] != 0.0 {
                rowval.push(i);
                nzval.push(r[col]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::<f64>::new(rows.len(), n, colptr, rowval, nzval)
}

impl Controller<f64> for Dmpc {
    type Output = KinematicFormationCommand<f64>;

    fn tick(&mut self, obs: &Observation<'_, f64>, dt: f64) -> Self::Output {
        self.tick_filtered(obs, dt, &mut Unfiltered)
    }

    fn actuation(output: &Self::Output) -> Actuation<f64> {
        output.actuation
    }

    fn flags(output: &Self::Output) -> TickFlags {
        output.flags
    }

    fn effort(output: &Self::Output) -> f64 {
        output.effort()
    }

    fn terms(output: &Self::Output, sink: &mut TermSink<'_, f64>) {
        output.each_term(sink);
    }

    fn shared(&self, _own: &OwnState<f64>) -> [f64; SHARED_LEN] {
        self.base.shared()
    }
}

/// The safety filter's hook: the first planned acceleration goes through `filter` before
/// the lag inversion, as for PBSMC (docs/safety.md, "P1's kinematic fixed-wing").
impl FilteredTick<f64> for Dmpc {
    fn tick_filtered<F: AccelerationFilter<f64>>(
        &mut self,
        obs: &Observation<'_, f64>,
        dt: f64,
        filter: &mut F,
    ) -> KinematicFormationCommand<f64> {
        let Some(mut prep) = self.base.prepare(obs, dt) else { return self.base.fallback(obs) };
        let (e_q, e_v) = (prep.error.position, prep.error.velocity);
        let requested = match self.solve(&obs.own, &e_q, &e_v) {
            Some(u) => u,
            None => {
                self.failed_solves += 1;
                prep.flags.non_finite_input = true;
                Vec3::zeros()
            }
        };
        let z = Vec3::zeros();
        self.base.finish(obs, &prep, requested, z, z, z, None, None, filter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_core::LeaderReading;
    use formation_core::model::velocity_of;
    use formation_core::observer::LeaderEstimatorParams;

    fn config() -> DmpcConfig {
        DmpcConfig {
            estimator: LeaderEstimatorParams::default(),
            horizon: 20,
            step: 0.5,
            position_weight: 1.0,
            velocity_weight: 2.0,
            input_weight: 10.0,
            terminal_weight: 10.0,
        }
    }

    fn own(p: Vec3<f64>, v: f64, chi: f64) -> OwnState<f64> {
        let mut s = OwnState::new(p, velocity_of(v, chi, 0.0));
        s.attitude = Vec3::new(0.0, 0.0, chi);
        s
    }

    #[test]
    fn a_drone_behind_its_slot_accelerates_within_a_max() {
        let mut d = Dmpc::new(&config(), KinematicLimits::default(), Vec3::zeros(), 0.1).unwrap();
        let leader = LeaderReading {
            position: Vec3::new(0.0, 200.0, 0.0),
            speed: 27.0,
            heading: std::f64::consts::FRAC_PI_2,
            path_angle: 0.0,
        };
        let obs = Observation {
            leader: Some(leader),
            ..Observation::alone(0.0, own(Vec3::zeros(), 27.0, std::f64::consts::FRAC_PI_2))
        };
        let out = d.tick(&obs, 0.1);
        assert_eq!(d.failed_solves, 0);
        assert!(out.requested.y > 0.5, "{:?}", out.requested);
        assert!(out.requested.y <= 7.0 + 1e-6);
    }

    #[test]
    fn a_zero_horizon_is_refused() {
        let c = DmpcConfig { horizon: 0, ..config() };
        assert_eq!(
            Dmpc::new(&c, KinematicLimits::default(), Vec3::zeros(), 0.1).err(),
            Some(ParamError::NotPositive { name: "horizon" })
        );
    }
}
