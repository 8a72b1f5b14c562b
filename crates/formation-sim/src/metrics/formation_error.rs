//! P1's formation metrics on the true states: the formation error `|p_i - p_L - delta_i|`
//! against the true virtual leader, the sliding variables the controllers report, the total
//! variation of the commands (chattering), and the time spent at each Table 1 limit.

use formation_core::Vec3;
use formation_core::model::wrap_angle;
use serde::Serialize;

use crate::plant::{LIMIT_NAMES, LimitActivity};

/// Per-agent inputs of one formation sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct FormationSample {
    /// `|p_i - p_L(t) - delta_i|` [m]
    pub position_error: f64,
    /// `|v_i - v_L(t)|` [m/s]
    pub velocity_error: f64,
    /// `|sigma_i|` as the controller reports it, where it has one [m]
    pub sliding: Option<f64>,
    /// `H_smc,i` as the controller reports it
    pub hamiltonian: Option<f64>,
    /// the kinematic command `[V^c, chi^c, gamma^c]`
    pub command: Option<Vec3<f64>>,
    /// the Table 1 limits active now
    pub limits: Option<LimitActivity>,
}

/// One point of the formation series.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FormationPoint {
    /// time [s]
    pub time: f64,
    /// `max_i |p_i - p_L - delta_i|` [m]
    pub max_position_error: f64,
    /// `max_i |v_i - v_L|` [m/s]
    pub max_velocity_error: f64,
    /// `max_i |sigma_i|` [m] (NaN without sliding variables)
    pub max_sliding: f64,
    /// `sum_i H_smc,i` (NaN without)
    pub hamiltonian: f64,
}

/// Streaming accumulator of the formation metrics.
#[derive(Clone, Debug, Default)]
pub struct FormationMetrics {
    series: Vec<FormationPoint>,
    last_command: Vec<Option<Vec3<f64>>>,
    variation: Vec<[f64; 3]>,
    command_min: [f64; 3],
    command_max: [f64; 3],
    limit_ticks: [u64; 7],
    agent_ticks: u64,
    dt: f64,
}

/// The formation section of the summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FormationSummary {
    /// `max_i |p_i - p_L - delta_i|` at the start and at the end [m]
    pub position_error_initial: f64,
    /// at the end [m]
    pub position_error_final: f64,
    /// `max_i |v_i - v_L|` at the end [m/s]
    pub velocity_error_final: f64,
    /// `max_i |sigma_i|` at the end [m]
    pub sliding_final: f64,
    /// `sum_i H_smc,i` at the start and at the end
    pub hamiltonian_initial: f64,
    /// at the end
    pub hamiltonian_final: f64,
    /// chattering: total variation of `[V^c, chi^c, gamma^c]` per second, mean over agents [m/s/s, rad/s, rad/s]
    pub command_variation_rate: [f64; 3],
    /// smallest command seen `[V^c, chi^c, gamma^c]`
    pub command_min: [f64; 3],
    /// largest command seen
    pub command_max: [f64; 3],
    /// fraction of agent-ticks at each Table 1 limit, by name
    pub limit_time_fraction: Vec<(String, f64)>,
}

impl FormationMetrics {
    /// For `n` agents sampled every `dt` seconds.
    pub fn new(n: usize, dt: f64) -> Self {
        Self {
            series: Vec::new(),
            last_command: vec![None; n],
            variation: vec![[0.0; 3]; n],
            command_min: [f64::INFINITY; 3],
            command_max: [f64::NEG_INFINITY; 3],
            limit_ticks: [0; 7],
            agent_ticks: 0,
            dt,
        }
    }

    /// Adds the samples of all agents at `time`.
    pub fn sample(&mut self, time: f64, agents: &[FormationSample]) {
        let mut p = FormationPoint {
            time,
            max_position_error: 0.0,
            max_velocity_error: 0.0,
            max_sliding: f64::NAN,
            hamiltonian: f64::NAN,
        };
        for (i, a) in agents.iter().enumerate() {
            p.max_position_error = p.max_position_error.max(a.position_error);
            p.max_velocity_error = p.max_velocity_error.max(a.velocity_error);
            if let Some(s) = a.sliding {
                p.max_sliding = if p.max_sliding.is_nan() { s } else { p.max_sliding.max(s) };
            }
            if let Some(h) = a.hamiltonian {
                p.hamiltonian = if p.hamiltonian.is_nan() { h } else { p.hamiltonian + h };
            }
            if let Some(u) = a.command {
                if let Some(last) = self.last_command[i] {
                    let d = [u.x - last.x, wrap_angle(u.y - last.y), u.z - last.z];
                    for (acc, dk) in self.variation[i].iter_mut().zip(d) {
                        *acc += dk.abs();
                    }
                }
                self.last_command[i] = Some(u);
                for k in 0..3 {
                    self.command_min[k] = self.command_min[k].min(u[k]);
                    self.command_max[k] = self.command_max[k].max(u[k]);
                }
            }
            if let Some(l) = a.limits {
                self.agent_ticks += 1;
                for (k, on) in l.as_array().iter().enumerate() {
                    self.limit_ticks[k] += *on as u64;
                }
            }
        }
        self.series.push(p);
    }

    /// The series.
    pub fn series(&self) -> &[FormationPoint] {
        &self.series
    }

    /// Whether anything was sampled with a leader.
    pub fn is_empty(&self) -> bool {
        self.series.is_empty()
    }

    /// The time after which `value` stays below `band` for the rest of the run: the time of
    /// the first sample after the last one at or above `band` (0 if never above, NaN if the
    /// last sample is still above).
    pub fn settling_time(&self, band: f64, value: impl Fn(&FormationPoint) -> f64) -> f64 {
        match self.series.iter().rposition(|p| value(p) >= band || value(p).is_nan()) {
            None => self.series.first().map_or(f64::NAN, |p| p.time),
            Some(k) if k + 1 < self.series.len() => self.series[k + 1].time,
            Some(_) => f64::NAN,
        }
    }

    /// `max_{t >= after} value` (NaN when the window is empty).
    pub fn max_after(&self, after: f64, value: impl Fn(&FormationPoint) -> f64) -> f64 {
        self.series.iter().filter(|p| p.time >= after).map(value).fold(f64::NAN, f64::max)
    }

    /// Mean over agents of the total variation per second of each command component.
    pub fn command_variation_rate(&self) -> [f64; 3] {
        let n = self.variation.len().max(1) as f64;
        let duration = (self.series.len().saturating_sub(1) as f64 * self.dt).max(self.dt);
        let mut out = [0.0; 3];
        for v in &self.variation {
            for k in 0..3 {
                out[k] += v[k] / n / duration;
            }
        }
        out
    }

    /// Fraction of agent-ticks at each limit.
    pub fn limit_time_fraction(&self) -> Vec<(String, f64)> {
        let total = self.agent_ticks.max(1) as f64;
        LIMIT_NAMES.iter().zip(self.limit_ticks).map(|(n, c)| (n.to_string(), c as f64 / total)).collect()
    }

    /// The summary section.
    pub fn summary(&self) -> FormationSummary {
        let first = self.series.first().copied();
        let last = self.series.last().copied();
        FormationSummary {
            position_error_initial: first.map_or(f64::NAN, |p| p.max_position_error),
            position_error_final: last.map_or(f64::NAN, |p| p.max_position_error),
            velocity_error_final: last.map_or(f64::NAN, |p| p.max_velocity_error),
            sliding_final: last.map_or(f64::NAN, |p| p.max_sliding),
            hamiltonian_initial: first.map_or(f64::NAN, |p| p.hamiltonian),
            hamiltonian_final: last.map_or(f64::NAN, |p| p.hamiltonian),
            command_variation_rate: self.command_variation_rate(),
            command_min: self.command_min,
            command_max: self.command_max,
            limit_time_fraction: self.limit_time_fraction(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(e: f64, u: f64) -> FormationSample {
        FormationSample { position_error: e, command: Some(Vec3::new(u, 0.0, 0.0)), ..Default::default() }
    }

    #[test]
    fn settling_time_is_the_start_of_the_last_stay_inside_the_band() {
        let mut m = FormationMetrics::new(1, 1.0);
        for (t, e) in [10.0, 3.0, 6.0, 2.0, 1.0].iter().enumerate() {
            m.sample(t as f64, &[sample(*e, 0.0)]);
        }
        assert_eq!(m.settling_time(5.0, |p| p.max_position_error), 3.0);
        assert_eq!(m.settling_time(20.0, |p| p.max_position_error), 0.0);
        assert!(m.settling_time(0.5, |p| p.max_position_error).is_nan());
    }

    #[test]
    fn total_variation_counts_every_change() {
        let mut m = FormationMetrics::new(1, 1.0);
        for (t, u) in [20.0, 22.0, 21.0].iter().enumerate() {
            m.sample(t as f64, &[sample(0.0, *u)]);
        }
        assert_eq!(m.command_variation_rate()[0], 1.5);
        assert_eq!(m.summary().command_max[0], 22.0);
    }
}
