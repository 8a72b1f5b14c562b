//! Fixed-step classic Runge-Kutta 4.

use formation_core::Actuation;
use rayon::prelude::*;

use super::IntegrationStats;
use crate::plant::{Environment, Plant};

/// RK4 with `substeps` equal steps per call and preallocated stage buffers.
#[derive(Clone, Debug)]
pub struct Rk4 {
    substeps: usize,
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    /// work counters
    pub stats: IntegrationStats,
}

impl Rk4 {
    /// Buffers for a state of `len` values; `substeps >= 1`.
    pub fn new(len: usize, substeps: usize) -> Self {
        Self {
            substeps: substeps.max(1),
            k: [vec![0.0; len], vec![0.0; len], vec![0.0; len], vec![0.0; len]],
            tmp: vec![0.0; len],
            stats: IntegrationStats { min_step: f64::INFINITY, ..Default::default() },
        }
    }

    /// Advances `x` from `t` by `dt`.
    pub fn advance<P: Plant, E: Environment>(
        &mut self,
        plant: &P,
        t: f64,
        x: &mut [f64],
        inputs: &[Actuation<f64>],
        env: &E,
        dt: f64,
    ) {
        let h = dt / self.substeps as f64;
        let [k1, k2, k3, k4] = &mut self.k;
        for s in 0..self.substeps {
            let ts = t + s as f64 * h;
            // agents that do not couple: all four stages of one agent in one pass
            if plant.rk4_step_per_agent(ts, x, inputs, env, h) {
                continue;
            }
            plant.derivative(ts, x, inputs, env, k1);
            axpy(&mut self.tmp, x, 0.5 * h, k1);
            plant.derivative(ts + 0.5 * h, &self.tmp, inputs, env, k2);
            axpy(&mut self.tmp, x, 0.5 * h, k2);
            plant.derivative(ts + 0.5 * h, &self.tmp, inputs, env, k3);
            axpy(&mut self.tmp, x, h, k3);
            plant.derivative(ts + h, &self.tmp, inputs, env, k4);
            combine(x, h, k1, k2, k3, k4);
        }
        self.stats.steps += self.substeps as u64;
        self.stats.evaluations += 4 * self.substeps as u64;
        self.stats.min_step = self.stats.min_step.min(h);
    }
}

/// From this many state values the vector updates run across all cores (each value is
/// its own update, so the numbers do not depend on the threads).
const PARALLEL_MIN_LEN: usize = 1536;

/// State values per rayon task of the vector updates.
const VALUES_PER_TASK: usize = 3072;

/// `out = x + a * k`.
pub(crate) fn axpy(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    let update = |((o, xi), ki): ((&mut f64, &f64), &f64)| *o = xi + a * ki;
    if out.len() >= PARALLEL_MIN_LEN {
        out.par_iter_mut().zip(x).zip(k).with_min_len(VALUES_PER_TASK).for_each(update);
    } else {
        out.iter_mut().zip(x).zip(k).for_each(update);
    }
}

/// The RK4 step `x += h/6 (k1 + 2 k2 + 2 k3 + k4)`.
fn combine(x: &mut [f64], h: f64, k1: &[f64], k2: &[f64], k3: &[f64], k4: &[f64]) {
    // the values `start..` of `x`
    let update = |start: usize, xs: &mut [f64]| {
        for (i, xi) in (start..).zip(xs.iter_mut()) {
            *xi += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    };
    if x.len() >= PARALLEL_MIN_LEN {
        x.par_chunks_mut(VALUES_PER_TASK).enumerate().for_each(|(c, xs)| update(c * VALUES_PER_TASK, xs));
    } else {
        update(0, x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{CalmAir, DoubleIntegrator, Swarm};
    use formation_core::Vec3;

    #[test]
    fn constant_force_is_integrated_exactly() {
        let plant = Swarm::new(vec![DoubleIntegrator {
            mass: 2.0,
            position: Vec3::zeros(),
            velocity: Vec3::x(),
            max_speed: 1e3,
        }]);
        let mut x = plant.initial_state();
        let mut rk = Rk4::new(6, 3);
        let u = [Actuation::Force(Vec3::new(0.0, 4.0, 0.0))];
        for k in 0..10 {
            rk.advance(&plant, k as f64 * 0.1, &mut x, &u, &CalmAir, 0.1);
        }
        // p = v0 t + a t^2 / 2 with a = 2 m/s^2 along y
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12 && (x[4] - 2.0).abs() < 1e-12);
        assert_eq!(rk.stats.evaluations, 120);
    }
}
