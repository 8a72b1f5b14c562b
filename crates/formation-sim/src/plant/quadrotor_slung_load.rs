//! P2, section 1: `n` quadrotors (the Euler-angle model of section 1.1) carrying a point-mass
//! load on rigid massless cables, coupled by the Udwadia-Kalaba equation (section 1.2):
//! `q'' = a + M^-1 V^T (V M^-1 V^T)^+ (W - V a)` (the same as P2's `M^-1/2 (V M^-1/2)^+` form),
//! with the Baumgarte-stabilised constraints `g_ci'' + zeta_1 g_ci' + zeta_2 g_ci = 0`,
//! `g_ci = |zeta_i - zeta_l|^2 - L_i^2`. Inputs `[U1..U4]` pass through `lim tanh(U/lim)`,
//! then the fault `eta U + b`. The cables are bilateral in the model: a negative tension
//! (a cable that would go slack) is computed and reported by [`QuadrotorSlungLoad::cables`].
//!
//! State: per drone `[p, v, (phi, theta, psi), (phi', theta', psi')]` (12), then the load `[p_l, v_l]` (6).

use std::sync::Mutex;

use formation_core::{Actuation, OwnState, Vec3};

use super::environment::total_force;
use super::quadrotor::body_z;
use super::{Environment, Plant, PlantFault};
use crate::gust::one_minus_cosine;
use crate::scenario::slung_load_config::SlungLoadPlantConfig;

/// At most this many drones (the constraint solve uses fixed-size buffers).
pub const MAX_SLUNG_DRONES: usize = 16;

/// One drone of the system.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlungDrone {
    /// mass [kg]
    pub mass: f64,
    /// initial position [m]
    pub position: Vec3<f64>,
    /// initial velocity [m/s]
    pub velocity: Vec3<f64>,
}

/// One cable now.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableReading {
    /// tension [N]; negative: the cable would be slack (pushing)
    pub tension: f64,
    /// `|zeta_i - zeta_l|` [m]
    pub length: f64,
}

/// The coupled system.
#[derive(Debug)]
pub struct QuadrotorSlungLoad {
    /// the table of the scenario
    pub config: SlungLoadPlantConfig,
    /// the drones
    pub drones: Vec<SlungDrone>,
    /// the inputs of the last derivative evaluation (for the truth of `unknown_force`)
    held: Mutex<[Actuation<f64>; MAX_SLUNG_DRONES]>,
}

impl Clone for QuadrotorSlungLoad {
    fn clone(&self) -> Self {
        Self::new(self.config.clone(), self.drones.clone())
    }
}

/// Accelerations and multipliers of one constraint solve.
struct Solved {
    /// constrained accelerations of the drones, then the load
    acc: [Vec3<f64>; MAX_SLUNG_DRONES + 1],
    /// cable force on each drone [N]
    cable: [Vec3<f64>; MAX_SLUNG_DRONES],
    /// tension of each cable [N]
    tension: [f64; MAX_SLUNG_DRONES],
}

const D: usize = 12;

impl QuadrotorSlungLoad {
    /// The system of `config` with `drones` (at most [`MAX_SLUNG_DRONES`]).
    pub fn new(config: SlungLoadPlantConfig, drones: Vec<SlungDrone>) -> Self {
        Self { config, drones, held: Mutex::new([Actuation::Force(Vec3::zeros()); MAX_SLUNG_DRONES]) }
    }

    fn n(&self) -> usize {
        self.drones.len().min(MAX_SLUNG_DRONES)
    }

    /// `[U1, U2, U3, U4]` as the rotors deliver them at `t`: tanh saturation, then the fault.
    pub fn realised(&self, t: f64, input: &Actuation<f64>) -> [f64; 4] {
        let c = &self.config;
        let raw = match input {
            Actuation::ThrustTorque { thrust, torque } => {
                [*thrust, torque.x / c.arm_length, torque.y / c.arm_length, torque.z]
            }
            _ => [0.0; 4],
        };
        let mut u: [f64; 4] = std::array::from_fn(|k| {
            let v = if raw[k].is_finite() { raw[k] } else { 0.0 };
            c.input_limits[k] * (v / c.input_limits[k]).tanh()
        });
        u[0] = u[0].max(0.0);
        if let Some(f) = c.fault.filter(|f| t >= f.time) {
            for (u, b) in u.iter_mut().zip(f.bias) {
                *u = f.effectiveness * *u + b;
            }
        }
        u
    }

    /// The wind force on a drone at `t` [N].
    pub fn wind(&self, t: f64) -> Vec3<f64> {
        match &self.config.wind {
            Some(w) => Vec3::from_fn(|k, _| {
                w.amplitude[k] * (2.0 * std::f64::consts::PI * t / w.period[k]).sin()
                    + one_minus_cosine(t, w.gust_start, w.gust_duration, w.gust[k])
            }),
            None => Vec3::zeros(),
        }
    }

    /// The downwash force on the load [N] for the state `x`.
    pub fn downwash(&self, x: &[f64]) -> Vec3<f64> {
        let Some(d) = &self.config.downwash else { return Vec3::zeros() };
        let l = self.n() * D;
        let mut f = 0.0;
        for i in 0..self.n() {
            let (dx, dy) = (x[i * D] - x[l], x[i * D + 1] - x[l + 1]);
            f += (-(dx * dx + dy * dy) / (d.radius * d.radius)).exp();
        }
        Vec3::new(0.0, 0.0, -d.gain * f)
    }

    /// The Udwadia-Kalaba solve at `(t, x)` for the inputs `inputs`.
    fn solve<E: Environment>(&self, t: f64, x: &[f64], inputs: &[Actuation<f64>], env: &E) -> Solved {
        let c = &self.config;
        let n = self.n();
        let l = n * D;
        let g = Vec3::new(0.0, 0.0, c.gravity);
        let m_l = c.load_mass(t);
        let p_l = Vec3::new(x[l], x[l + 1], x[l + 2]);
        let v_l = Vec3::new(x[l + 3], x[l + 4], x[l + 5]);
        let wind = self.wind(t);
        let mut acc = [Vec3::zeros(); MAX_SLUNG_DRONES + 1];
        let frac = c.wind.map_or(0.0, |w| w.load_fraction);
        acc[n] = -g + (wind * frac + self.downwash(x)) / m_l;
        let mut le = [Vec3::zeros(); MAX_SLUNG_DRONES];
        let mut w = [0.0; MAX_SLUNG_DRONES];
        for i in 0..n {
            let xi = &x[i * D..(i + 1) * D];
            let u = self.realised(t, &inputs[i]);
            let m = self.drones[i].mass;
            let force = total_force(env, i, t, || Vec3::new(xi[3], xi[4], xi[5]));
            acc[i] = body_z(xi[6], xi[7], xi[8]) * (u[0] / m) - g + (force + wind) / m;
            let p = Vec3::new(xi[0], xi[1], xi[2]);
            let v = Vec3::new(xi[3], xi[4], xi[5]);
            le[i] = p - p_l;
            let ld = v - v_l;
            let gc = le[i].norm_squared() - c.cable_length * c.cable_length;
            let gd = 2.0 * le[i].dot(&ld);
            // V_i q'' = W_i with V_i = 2 [L_e (drone i), -L_e (load)]
            w[i] = -2.0 * ld.norm_squared() - c.baumgarte[0] * gd - c.baumgarte[1] * gc;
        }
        // A = V M^-1 V^T, b = W - V a
        let mut a = [[0.0; MAX_SLUNG_DRONES]; MAX_SLUNG_DRONES];
        let mut b = [0.0; MAX_SLUNG_DRONES];
        for i in 0..n {
            for j in 0..n {
                a[i][j] = 4.0 * le[i].dot(&le[j]) / m_l;
            }
            a[i][i] += 4.0 * le[i].norm_squared() / self.drones[i].mass;
            b[i] = w[i] - 2.0 * le[i].dot(&(acc[i] - acc[n]));
        }
        let lambda = solve_spd(&mut a, &mut b, n);
        let mut cable = [Vec3::zeros(); MAX_SLUNG_DRONES];
        let mut tension = [0.0; MAX_SLUNG_DRONES];
        let mut load_force = Vec3::zeros();
        for i in 0..n {
            cable[i] = le[i] * (2.0 * lambda[i]);
            tension[i] = -2.0 * lambda[i] * le[i].norm();
            load_force -= cable[i];
        }
        for i in 0..n {
            acc[i] += cable[i] / self.drones[i].mass;
        }
        acc[n] += load_force / m_l;
        Solved { acc, cable, tension }
    }

    /// Tension and length of every cable at `(t, x)` for the inputs `inputs`.
    pub fn cables<E: Environment>(&self, t: f64, x: &[f64], inputs: &[Actuation<f64>], env: &E) -> Vec<CableReading> {
        self.cables_and_forces(t, x, inputs, env).0
    }

    /// [`Self::cables`] and the cable force on every drone [N], from one constraint solve.
    pub fn cables_and_forces<E: Environment>(
        &self,
        t: f64,
        x: &[f64],
        inputs: &[Actuation<f64>],
        env: &E,
    ) -> (Vec<CableReading>, Vec<Vec3<f64>>) {
        let s = self.solve(t, x, inputs, env);
        let l = self.n() * D;
        let readings = (0..self.n())
            .map(|i| CableReading {
                tension: s.tension[i],
                length: (Vec3::new(x[i * D], x[i * D + 1], x[i * D + 2]) - Vec3::new(x[l], x[l + 1], x[l + 2])).norm(),
            })
            .collect();
        (readings, s.cable[..self.n()].to_vec())
    }

    /// The load's position and velocity in `x`.
    pub fn load_state(&self, x: &[f64]) -> (Vec3<f64>, Vec3<f64>) {
        let l = self.n() * D;
        (Vec3::new(x[l], x[l + 1], x[l + 2]), Vec3::new(x[l + 3], x[l + 4], x[l + 5]))
    }

    /// The force on drone `i` beyond its on-board model `m a = lim tanh(U1/lim) b_z - m g e_z` [N]:
    /// cable force, wind, `[disturbance]` forces and the fault, for all drones' `inputs`.
    pub fn true_disturbance<E: Environment>(
        &self,
        t: f64,
        x: &[f64],
        inputs: &[Actuation<f64>],
        env: &E,
        i: usize,
    ) -> Vec3<f64> {
        let s = self.solve(t, x, inputs, env);
        let c = &self.config;
        let xi = &x[i * D..(i + 1) * D];
        let nominal = match inputs[i] {
            Actuation::ThrustTorque { thrust, .. } => c.input_limits[0] * (thrust / c.input_limits[0]).tanh(),
            _ => 0.0,
        };
        (s.acc[i] + Vec3::new(0.0, 0.0, c.gravity)) * self.drones[i].mass - body_z(xi[6], xi[7], xi[8]) * nominal
    }

    /// The cable force on drone `i` [N].
    pub fn cable_force<E: Environment>(
        &self,
        t: f64,
        x: &[f64],
        inputs: &[Actuation<f64>],
        env: &E,
        i: usize,
    ) -> Vec3<f64> {
        self.solve(t, x, inputs, env).cable[i]
    }
}

/// Solves `A y = b` for the symmetric positive semi-definite `A` (`n x n`) by Cholesky; a
/// pivot below `1e-12` of the diagonal scale drops that direction (the pseudo-inverse's choice
/// for a redundant constraint). No allocation.
#[allow(clippy::needless_range_loop)] // the triangular index pattern reads best with indices
fn solve_spd(
    a: &mut [[f64; MAX_SLUNG_DRONES]; MAX_SLUNG_DRONES],
    b: &mut [f64; MAX_SLUNG_DRONES],
    n: usize,
) -> [f64; MAX_SLUNG_DRONES] {
    let scale = (0..n).map(|i| a[i][i].abs()).fold(0.0, f64::max).max(1e-300);
    let mut dropped = [false; MAX_SLUNG_DRONES];
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d <= 1e-12 * scale {
            dropped[j] = true;
            a[j][j] = 1.0;
            for i in j + 1..n {
                a[i][j] = 0.0;
            }
            continue;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    let mut y = [0.0; MAX_SLUNG_DRONES];
    for i in 0..n {
        let mut s = if dropped[i] { 0.0 } else { b[i] };
        for k in 0..i {
            s -= a[i][k] * y[k];
        }
        y[i] = if dropped[i] { 0.0 } else { s / a[i][i] };
    }
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= a[k][i] * y[k];
        }
        y[i] = if dropped[i] { 0.0 } else { s / a[i][i] };
    }
    y
}

impl Plant for QuadrotorSlungLoad {
    fn agent_count(&self) -> usize {
        self.n()
    }

    fn state_len(&self) -> usize {
        self.n() * D + 6
    }

    fn initial_state(&self) -> Vec<f64> {
        let mut x = Vec::with_capacity(self.state_len());
        for d in &self.drones[..self.n()] {
            x.extend_from_slice(&[d.position.x, d.position.y, d.position.z, d.velocity.x, d.velocity.y, d.velocity.z]);
            x.extend_from_slice(&[0.0; 6]);
        }
        x.extend_from_slice(&self.config.load.position);
        x.extend_from_slice(&self.config.load.velocity);
        x
    }

    fn derivative<E: Environment>(&self, t: f64, x: &[f64], inputs: &[Actuation<f64>], env: &E, dx: &mut [f64]) {
        let n = self.n();
        if let Ok(mut held) = self.held.lock() {
            held[..n].copy_from_slice(&inputs[..n]);
        }
        let s = self.solve(t, x, inputs, env);
        let c = &self.config;
        let j = c.inertia;
        for i in 0..n {
            let xi = &x[i * D..(i + 1) * D];
            let dxi = &mut dx[i * D..(i + 1) * D];
            dxi[..3].copy_from_slice(&xi[3..6]);
            dxi[3] = s.acc[i].x;
            dxi[4] = s.acc[i].y;
            dxi[5] = s.acc[i].z;
            dxi[6..9].copy_from_slice(&xi[9..12]);
            let u = self.realised(t, &inputs[i]);
            let (p, q, r) = (xi[9], xi[10], xi[11]);
            // P2 section 1.1
            dxi[9] = (j[1] - j[2]) / j[0] * q * r + c.arm_length / j[0] * u[1];
            dxi[10] = (j[2] - j[0]) / j[1] * p * r + c.arm_length / j[1] * u[2];
            dxi[11] = (j[0] - j[1]) / j[2] * p * q + u[3] / j[2];
        }
        let l = n * D;
        dx[l..l + 3].copy_from_slice(&x[l + 3..l + 6]);
        dx[l + 3] = s.acc[n].x;
        dx[l + 4] = s.acc[n].y;
        dx[l + 5] = s.acc[n].z;
    }

    fn own_state(&self, x: &[f64], i: usize) -> OwnState<f64> {
        let xi = &x[i * D..(i + 1) * D];
        let (ph, th) = (xi[6], xi[7]);
        let (dph, dth, dps) = (xi[9], xi[10], xi[11]);
        // body rates from Euler-angle rates (ZYX)
        let w = Vec3::new(
            dph - th.sin() * dps,
            ph.cos() * dth + ph.sin() * th.cos() * dps,
            -ph.sin() * dth + ph.cos() * th.cos() * dps,
        );
        OwnState {
            position: Vec3::new(xi[0], xi[1], xi[2]),
            velocity: Vec3::new(xi[3], xi[4], xi[5]),
            attitude: Vec3::new(xi[6], xi[7], xi[8]),
            angular_rate: w,
        }
    }

    /// Everything beyond the on-board model `m a = tanh-saturated U1 b_z - m g e_z` (see
    /// [`QuadrotorSlungLoad::true_disturbance`]); the other drones' inputs are those of the last
    /// derivative evaluation, one control period old at sampling time.
    fn unknown_force<E: Environment>(&self, t: f64, x: &[f64], i: usize, input: &Actuation<f64>, env: &E) -> Vec3<f64> {
        let mut inputs = [Actuation::Force(Vec3::zeros()); MAX_SLUNG_DRONES];
        if let Ok(held) = self.held.lock() {
            inputs = *held;
        }
        inputs[i] = *input;
        self.true_disturbance(t, x, &inputs[..self.n()], env, i)
    }

    fn check(&self, x: &[f64]) -> Result<(), PlantFault> {
        let n = self.n();
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(PlantFault { agent: (k / D).min(n), reason: format!("state component {k} is not finite") });
        }
        let max_tilt = self.config.max_tilt_deg.to_radians();
        for i in 0..n {
            let xi = &x[i * D..(i + 1) * D];
            let speed = Vec3::new(xi[3], xi[4], xi[5]).norm();
            if speed > self.config.max_speed {
                return Err(PlantFault {
                    agent: i,
                    reason: format!("speed {speed:.1} m/s exceeds {} m/s: the run diverged", self.config.max_speed),
                });
            }
            if xi[6].abs() > max_tilt || xi[7].abs() > max_tilt {
                return Err(PlantFault {
                    agent: i,
                    reason: format!(
                        "roll {:.1} deg or pitch {:.1} deg beyond the tilt limit",
                        xi[6].to_degrees(),
                        xi[7].to_degrees()
                    ),
                });
            }
        }
        Ok(())
    }

    fn name(&self) -> &'static str {
        "quadrotor_slung_load"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Rk4;
    use crate::plant::CalmAir;
    use crate::scenario::slung_load_config::{LoadConfig, MassStep};

    fn config() -> SlungLoadPlantConfig {
        SlungLoadPlantConfig {
            inertia: [0.03, 0.03, 0.04],
            arm_length: 0.2,
            cable_length: 3.0,
            baumgarte: [20.0, 100.0],
            input_limits: [1e6, 1e6, 1e6, 1e6],
            gravity: 9.81,
            load: LoadConfig {
                mass_schedule: vec![MassStep { from: 0.0, mass: 0.6 }],
                position: [0.0; 3],
                velocity: [0.0; 3],
            },
            fault: None,
            wind: None,
            downwash: None,
            max_speed: 50.0,
            max_tilt_deg: 80.0,
        }
    }

    fn square(h: f64) -> Vec<SlungDrone> {
        let r = (9.0 - h * h).sqrt();
        [(r, 0.0), (0.0, r), (-r, 0.0), (0.0, -r)]
            .iter()
            .map(|&(x, y)| SlungDrone { mass: 1.8, position: Vec3::new(x, y, h), velocity: Vec3::zeros() })
            .collect()
    }

    #[test]
    fn a_drone_right_above_the_load_carries_its_weight_statically() {
        let drone = vec![SlungDrone { mass: 1.8, position: Vec3::new(0.0, 0.0, 3.0), velocity: Vec3::zeros() }];
        let plant = QuadrotorSlungLoad::new(config(), drone);
        let x = plant.initial_state();
        let inputs = [Actuation::ThrustTorque { thrust: 2.4 * 9.81, torque: Vec3::zeros() }];
        let cables = plant.cables(0.0, &x, &inputs, &CalmAir);
        assert!((cables[0].tension - 0.6 * 9.81).abs() < 1e-6, "{:?}", cables[0]);
        let mut dx = vec![0.0; x.len()];
        plant.derivative(0.0, &x, &inputs, &CalmAir, &mut dx);
        assert!(dx.iter().all(|a| a.abs() < 1e-6), "{dx:?}");
    }

    #[test]
    fn four_symmetric_drones_pull_equally_and_the_load_moves_only_vertically() {
        let plant = QuadrotorSlungLoad::new(config(), square(6.75_f64.sqrt()));
        let x = plant.initial_state();
        let hover = 1.8 * 9.81 + 0.6 * 9.81 / 4.0;
        let inputs = vec![Actuation::ThrustTorque { thrust: hover, torque: Vec3::zeros() }; 4];
        let cables = plant.cables(0.0, &x, &inputs, &CalmAir);
        assert!(cables.iter().all(|c| (c.tension - cables[0].tension).abs() < 1e-9 && c.tension > 0.0));
        let mut dx = vec![0.0; x.len()];
        plant.derivative(0.0, &x, &inputs, &CalmAir, &mut dx);
        assert!(dx[51].abs() < 1e-9 && dx[52].abs() < 1e-9, "{:?}", &dx[51..54]);
        // the constraint acceleration is consistent: L_e . (a_i - a_l) = 0 at rest on the sphere
        for i in 0..4 {
            let le = Vec3::new(x[i * 12], x[i * 12 + 1], x[i * 12 + 2]) - Vec3::new(x[48], x[49], x[50]);
            let rel = Vec3::new(dx[i * 12 + 3], dx[i * 12 + 4], dx[i * 12 + 5]) - Vec3::new(dx[51], dx[52], dx[53]);
            assert!(le.dot(&rel).abs() < 1e-6);
        }
    }

    #[test]
    fn the_cable_length_drift_stays_under_a_millimetre_while_the_system_swings() {
        let plant = QuadrotorSlungLoad::new(config(), square(2.598));
        let mut x = plant.initial_state();
        let mut rk = Rk4::new(x.len(), 4);
        // unequal thrusts and torques: the system moves and swings
        let inputs: Vec<_> = (0..4)
            .map(|i| Actuation::ThrustTorque {
                thrust: 19.0 + i as f64,
                torque: Vec3::new(0.002 * i as f64, -0.001, 0.0),
            })
            .collect();
        let mut worst: f64 = 0.0;
        for k in 0..300 {
            rk.advance(&plant, k as f64 * 0.01, &mut x, &inputs, &CalmAir, 0.01);
            for c in plant.cables(0.0, &x, &inputs, &CalmAir) {
                worst = worst.max((c.length - 3.0).abs());
            }
        }
        assert!(worst < 1e-3, "cable-length drift {worst} m");
    }

    #[test]
    fn a_drone_diving_at_the_load_shows_a_negative_tension() {
        let plant = QuadrotorSlungLoad::new(config(), square(2.598));
        let x = plant.initial_state();
        let mut inputs = vec![Actuation::ThrustTorque { thrust: 19.1, torque: Vec3::zeros() }; 4];
        inputs[0] = Actuation::ThrustTorque { thrust: 0.0, torque: Vec3::zeros() };
        let cables = plant.cables(0.0, &x, &inputs, &CalmAir);
        assert!(cables[0].tension < 0.0, "{:?}", cables[0]);
    }
}
