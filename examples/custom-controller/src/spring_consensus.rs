//! A textbook law that is not in the papers: velocity consensus with linear springs to the
//! formation slots, and repulsion from close neighbours, on the double integrator.
//!
//! `u_i = m (-k_p sum_j w_ij ((p_i - d_i) - (p_j - d_j)) - k_v sum_j w_ij (v_i - v_j) + a_rep)`,
//! with `a_rep = k_r sum_{|p_ij| < r} (1/|p_ij| - 1/r) p_ij / |p_ij|^3`, its norm saturated at `F_max`.

use formation_core::{Actuation, Controller, Observation, OwnState, SHARED_LEN, TermSink, TickFlags, Vec3};
use serde::Deserialize;

/// `[controller.spring_consensus]`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringConsensusParams {
    /// spring gain `k_p` [1/s^2]
    pub position_gain: f64,
    /// velocity consensus gain `k_v` [1/s]
    pub velocity_gain: f64,
    /// repulsion gain `k_r` [m^3/s^2]
    pub repulsion_gain: f64,
    /// repulsion radius `r` [m]
    pub repulsion_radius: f64,
    /// norm bound of the force `F_max` [N]
    pub max_force: f64,
    /// separation the law is meant to keep, for the safety filter and the metrics [m]
    pub safety_distance: f64,
}

impl SpringConsensusParams {
    /// The first parameter that is not finite and positive, by name.
    pub fn invalid(&self) -> Option<&'static str> {
        [
            ("position_gain", self.position_gain),
            ("velocity_gain", self.velocity_gain),
            ("repulsion_gain", self.repulsion_gain),
            ("repulsion_radius", self.repulsion_radius),
            ("max_force", self.max_force),
            ("safety_distance", self.safety_distance),
        ]
        .into_iter()
        .find(|(_, v)| !(v.is_finite() && *v > 0.0))
        .map(|(name, _)| name)
    }
}

/// One drone's law: its parameters, mass and formation slot.
pub struct SpringConsensus {
    params: SpringConsensusParams,
    mass: f64,
    offset: Vec3<f64>,
}

/// One tick's force and its terms.
#[derive(Clone, Copy, Debug)]
pub struct SpringConsensusOutput {
    force: Vec3<f64>,
    spring: Vec3<f64>,
    damping: Vec3<f64>,
    repulsion: Vec3<f64>,
    saturated: bool,
}

impl SpringConsensus {
    /// Drone of `mass` [kg] holding formation slot `offset` [m].
    pub fn new(params: SpringConsensusParams, mass: f64, offset: Vec3<f64>) -> Self {
        Self { params, mass, offset }
    }
}

impl Controller<f64> for SpringConsensus {
    type Output = SpringConsensusOutput;

    fn tick(&mut self, obs: &Observation<'_, f64>, _dt: f64) -> SpringConsensusOutput {
        let p = &self.params;
        let (own, mut spring, mut damping, mut repulsion) = (obs.own, Vec3::zeros(), Vec3::zeros(), Vec3::zeros());
        for r in obs.received {
            let m = &r.message;
            let slot = Vec3::new(m.shared[0], m.shared[1], m.shared[2]);
            spring -= (own.position - self.offset - (m.position - slot)) * (p.position_gain * r.weight);
            damping -= (own.velocity - m.velocity) * (p.velocity_gain * r.weight);
            let away = own.position - m.position;
            let d = away.norm();
            if d > 1e-9 && d < p.repulsion_radius {
                repulsion += away * (p.repulsion_gain * (1.0 / d - 1.0 / p.repulsion_radius) / (d * d * d));
            }
        }
        let wanted = (spring + damping + repulsion) * self.mass;
        let finite = wanted.iter().all(|x| x.is_finite());
        let norm = if finite { wanted.norm() } else { 0.0 };
        let saturated = norm > p.max_force;
        let force = match (finite, saturated) {
            (false, _) => Vec3::zeros(),
            (true, true) => wanted * (p.max_force / norm),
            (true, false) => wanted,
        };
        SpringConsensusOutput { force, spring, damping, repulsion, saturated }
    }

    fn actuation(output: &SpringConsensusOutput) -> Actuation<f64> {
        Actuation::Force(output.force)
    }

    fn flags(output: &SpringConsensusOutput) -> TickFlags {
        TickFlags { saturated: output.saturated, ..TickFlags::default() }
    }

    fn terms(output: &SpringConsensusOutput, sink: &mut TermSink<'_, f64>) {
        sink("spring", output.spring);
        sink("damping", output.damping);
        sink("repulsion", output.repulsion);
    }

    fn shared(&self, _own: &OwnState<f64>) -> [f64; SHARED_LEN] {
        let mut shared = [0.0; SHARED_LEN];
        shared[..3].copy_from_slice(self.offset.as_slice());
        shared
    }
}
