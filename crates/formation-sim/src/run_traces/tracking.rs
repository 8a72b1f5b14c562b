//! P4's tracking figures from a recorded run: position MSE, synchronisation MSE, the
//! speed/yaw/pitch spread between drones, and the Table 4 row of a controller
//! (definitions M1 to M6 in docs/papers.md (P4)).

use formation_core::Vec3;
use serde::Serialize;

use crate::metrics::step_response::{StepResponse, step_response};
use crate::scenario::Scenario;
use crate::{RunOptions, SimError, Simulation};

/// One run sampled every control period: true states and each drone's on-board reference.
#[derive(Clone, Debug, Default)]
pub struct TrackingTrace {
    /// sample times [s]
    pub time: Vec<f64>,
    /// `p_i(t)` per agent [m]
    pub position: Vec<Vec<Vec3<f64>>>,
    /// `v_i(t)` per agent [m/s]
    pub velocity: Vec<Vec<Vec3<f64>>>,
    /// `p_hat_i(t)` per agent, as the controller's `reference_position` term [m]
    pub reference: Vec<Vec<Vec3<f64>>>,
    /// why the run stopped early, if it did
    pub diverged: Option<String>,
}

/// P4 Table 4, one column.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table4Row {
    /// M1: mean over time and agents of `|e_i|^2` [m^2]
    pub position_mse: f64,
    /// M2: mean over time of `2/(n(n-1)) sum_{i<j} |e_i - e_j|^2` [m^2]
    pub sync_mse: f64,
    /// M3: mean rise time over the agents' axes with a step [s] (`None` if one never rises)
    pub rise_time: Option<f64>,
    /// M4: mean 2 % settling time over those axes [s] (`None` if one never settles)
    pub settling_time: Option<f64>,
    /// M5: mean overshoot over those axes [%]
    pub overshoot_percent: f64,
}

/// Runs `scenario` and samples it; a divergence ends the trace and is reported in it.
pub fn record_tracking(scenario: Scenario) -> Result<TrackingTrace, SimError> {
    let n = scenario.agents.len();
    let mut sim = Simulation::new(scenario, "<tracking>", RunOptions::default())?;
    let mut tr = TrackingTrace {
        position: vec![Vec::new(); n],
        velocity: vec![Vec::new(); n],
        reference: vec![Vec::new(); n],
        ..Default::default()
    };
    while !sim.is_finished() {
        let t = sim.time();
        let states: Vec<_> = (0..n).map(|i| sim.own_state(i)).collect();
        if let Err(e) = sim.step() {
            match e {
                SimError::Diverged { .. } | SimError::Integration { .. } => {
                    tr.diverged = Some(e.to_string());
                    break;
                }
                other => return Err(other),
            }
        }
        // the states at `t`, and the reference each controller used at `t` (its term)
        tr.time.push(t);
        for (i, s) in states.iter().enumerate() {
            let rec = sim.tick_record(i);
            let r = rec.names.iter().position(|n| *n == "reference_position").map(|k| rec.terms[k]);
            tr.reference[i].push(r.map_or(Vec3::repeat(f64::NAN), Vec3::from));
            tr.position[i].push(s.position);
            tr.velocity[i].push(s.velocity);
        }
    }
    Ok(tr)
}

impl TrackingTrace {
    fn window(&self, after: f64) -> impl Iterator<Item = usize> + '_ {
        self.time.iter().enumerate().filter(move |(_, t)| **t >= after).map(|(k, _)| k)
    }

    fn error(&self, i: usize, k: usize) -> Vec3<f64> {
        self.reference[i][k] - self.position[i][k]
    }

    /// M1 from `after` on [m^2].
    pub fn position_mse(&self, after: f64) -> f64 {
        let n = self.position.len();
        let (mut sum, mut count) = (0.0, 0usize);
        for k in self.window(after) {
            for i in 0..n {
                sum += self.error(i, k).norm_squared();
                count += 1;
            }
        }
        sum / count.max(1) as f64
    }

    /// M2 from `after` on [m^2].
    pub fn sync_mse(&self, after: f64) -> f64 {
        let n = self.position.len();
        if n < 2 {
            return 0.0;
        }
        let (mut sum, mut count) = (0.0, 0usize);
        for k in self.window(after) {
            let mut s = 0.0;
            for i in 0..n {
                for j in i + 1..n {
                    s += (self.error(i, k) - self.error(j, k)).norm_squared();
                }
            }
            sum += 2.0 * s / (n * (n - 1)) as f64;
            count += 1;
        }
        sum / count.max(1) as f64
    }

    /// The step response of agent `i`'s `axis` (0 x, 1 y, 2 z) towards its final reference.
    pub fn step(&self, i: usize, axis: usize, band: f64) -> StepResponse {
        let values: Vec<f64> = self.position[i].iter().map(|p| p[axis]).collect();
        let target = self.reference[i].last().map_or(f64::NAN, |r| r[axis]);
        let initial = values.first().copied().unwrap_or(f64::NAN);
        // the response is read after the step: the first sample is the state before any command
        step_response(&self.time, &values, initial, target, band)
    }

    /// M6: largest spread over time `t >= after` of speed [m/s], course (yaw of the velocity)
    /// [rad] and flight-path angle (pitch of the velocity) [rad] between any two drones.
    pub fn max_spread(&self, after: f64) -> [f64; 3] {
        let mut worst = [0.0_f64; 3];
        for k in self.window(after) {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            let first_course = self.velocity[0][k].y.atan2(self.velocity[0][k].x);
            for v in self.velocity.iter().map(|v| v[k]) {
                let speed = v.norm();
                let mut course = v.y.atan2(v.x) - first_course;
                course = (course + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
                let path = if speed > 0.0 { (v.z / speed).asin() } else { 0.0 };
                for (m, x) in [speed, course, path].into_iter().enumerate() {
                    lo[m] = lo[m].min(x);
                    hi[m] = hi[m].max(x);
                }
            }
            for m in 0..3 {
                worst[m] = worst[m].max(hi[m] - lo[m]);
            }
        }
        worst
    }

    /// The Table 4 column of this run: M1, M2 over the whole run; M3 to M5 averaged over
    /// every agent axis whose step is at least `min_step` [m].
    pub fn table4(&self, min_step: f64) -> Table4Row {
        let (mut rise, mut settle, mut over, mut count) = (Some(0.0), Some(0.0), 0.0, 0usize);
        for i in 0..self.position.len() {
            for axis in 0..3 {
                let step = self.reference[i].last().map_or(0.0, |r| r[axis]) - self.position[i][0][axis];
                if step.is_nan() || step.abs() < min_step {
                    continue;
                }
                let r = self.step(i, axis, 0.02);
                rise = rise.zip(r.rise_time).map(|(a, b)| a + b);
                settle = settle.zip(r.settling_time).map(|(a, b)| a + b);
                over += r.overshoot_percent;
                count += 1;
            }
        }
        let c = count.max(1) as f64;
        Table4Row {
            position_mse: self.position_mse(0.0),
            sync_mse: self.sync_mse(0.0),
            rise_time: rise.map(|r| r / c),
            settling_time: settle.map(|s| s / c),
            overshoot_percent: over / c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_drones() -> TrackingTrace {
        // drone 0 is 1 m short along x throughout, drone 1 on its reference
        let time = vec![0.0, 1.0, 2.0];
        let reference = vec![vec![Vec3::new(1.0, 0.0, 0.0); 3], vec![Vec3::zeros(); 3]];
        let position = vec![vec![Vec3::zeros(); 3], vec![Vec3::zeros(); 3]];
        let velocity = vec![vec![Vec3::new(10.0, 0.0, 0.0); 3], vec![Vec3::new(0.0, 10.0, 0.0); 3]];
        TrackingTrace { time, position, velocity, reference, diverged: None }
    }

    #[test]
    fn position_and_sync_mse_follow_their_definitions() {
        let t = two_drones();
        assert_eq!(t.position_mse(0.0), 0.5); // (1 + 0) / 2
        assert_eq!(t.sync_mse(0.0), 1.0); // |e_0 - e_1|^2, one pair
        assert_eq!(t.sync_mse(5.0), 0.0); // an empty window measures nothing
    }

    #[test]
    fn spread_compares_speed_course_and_path_angle() {
        let [speed, course, path] = two_drones().max_spread(0.0);
        assert_eq!(speed, 0.0);
        assert!((course - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(path, 0.0);
    }
}
