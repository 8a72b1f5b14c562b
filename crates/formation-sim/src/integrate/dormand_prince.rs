//! Adaptive Dormand-Prince 5(4) (Hairer, Norsett & Wanner, Solving ODEs I, II.5), for the
//! stiff moments of barrier encounters where a fixed step can catapult a drone.

use formation_core::Actuation;

use super::{IntegrationError, IntegrationStats};
use crate::plant::{Environment, Plant};

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    // the 5th-order weights: the last stage is evaluated at the new solution (first same as last)
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// 5th minus 4th-order weights: the local error estimate.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// The adaptive integrator with its tolerances and stage buffers.
#[derive(Clone, Debug)]
pub struct DormandPrince {
    rtol: f64,
    atol: f64,
    min_step: f64,
    max_steps_per_call: u64,
    h: f64,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    next: Vec<f64>,
    /// work counters
    pub stats: IntegrationStats,
}

impl DormandPrince {
    /// An integrator for a state of `len` values with relative and absolute tolerances.
    pub fn new(len: usize, rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            min_step: 1e-10,
            max_steps_per_call: 1_000_000,
            h: 0.0,
            k: std::array::from_fn(|_| vec![0.0; len]),
            stage: vec![0.0; len],
            next: vec![0.0; len],
            stats: IntegrationStats { min_step: f64::INFINITY, ..Default::default() },
        }
    }

    /// Advances `x` from `t` to exactly `t + dt`.
    pub fn advance<P: Plant, E2: Environment>(
        &mut self,
        plant: &P,
        t: f64,
        x: &mut [f64],
        inputs: &[Actuation<f64>],
        env: &E2,
        dt: f64,
    ) -> Result<(), IntegrationError> {
        let end = t + dt;
        let mut t = t;
        if self.h.is_nan() || self.h <= 0.0 || self.h > dt {
            self.h = dt;
        }
        let mut steps = 0u64;
        // inputs change at every call, so the first stage is evaluated afresh (no FSAL across calls)
        plant.derivative(t, x, inputs, env, &mut self.k[0]);
        self.stats.evaluations += 1;
        while t < end {
            let last = t + self.h >= end - 1e-12 * dt.abs();
            let h = if last { end - t } else { self.h };
            for s in 1..7 {
                self.stage.copy_from_slice(x);
                for (j, a) in A[s].iter().enumerate().take(s) {
                    if *a != 0.0 {
                        let kj = &self.k[j];
                        for (y, kv) in self.stage.iter_mut().zip(kj) {
                            *y += h * a * kv;
                        }
                    }
                }
                plant.derivative(t + C[s] * h, &self.stage, inputs, env, &mut self.k[s]);
            }
            self.stats.evaluations += 6;
            // 5th-order solution is the last stage's argument (FSAL)
            self.next.copy_from_slice(&self.stage);
            let mut err = 0.0_f64;
            for (i, (xi, ni)) in x.iter().zip(&self.next).enumerate() {
                let e: f64 = E.iter().zip(&self.k).map(|(e, k)| e * k[i]).sum::<f64>() * h;
                let scale = self.atol + self.rtol * xi.abs().max(ni.abs());
                err = err.max((e / scale).abs());
            }
            if !err.is_finite() {
                err = f64::INFINITY;
            }
            if err <= 1.0 {
                t = if last { end } else { t + h };
                x.copy_from_slice(&self.next);
                self.k.swap(0, 6); // FSAL: k7 of this step is k1 of the next
                self.stats.steps += 1;
                self.stats.min_step = self.stats.min_step.min(h);
                let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
                if !last {
                    self.h = (h * factor).min(dt);
                }
            } else {
                self.stats.rejected += 1;
                self.h = h * (0.9 * err.powf(-0.2)).clamp(0.1, 0.9);
                if self.h < self.min_step {
                    return Err(IntegrationError {
                        time: t,
                        reason: format!(
                            "adaptive step fell below {:e} s: the dynamics are too stiff here",
                            self.min_step
                        ),
                    });
                }
            }
            steps += 1;
            if steps > self.max_steps_per_call {
                return Err(IntegrationError {
                    time: t,
                    reason: "more than a million adaptive steps in one control period".into(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{CalmAir, DoubleIntegrator, Swarm};
    use formation_core::Vec3;

    #[test]
    fn matches_the_exact_solution_of_a_constant_force() {
        let plant = Swarm::new(vec![DoubleIntegrator {
            mass: 1.0,
            position: Vec3::zeros(),
            velocity: Vec3::zeros(),
            max_speed: 1e6,
        }]);
        let mut x = plant.initial_state();
        let mut dp = DormandPrince::new(6, 1e-9, 1e-12);
        dp.advance(&plant, 0.0, &mut x, &[Actuation::Force(Vec3::new(2.0, 0.0, 0.0))], &CalmAir, 3.0).unwrap();
        assert!((x[0] - 9.0).abs() < 1e-9 && (x[3] - 6.0).abs() < 1e-9);
    }
}
