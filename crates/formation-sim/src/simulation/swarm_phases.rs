//! The per-drone parts of a large swarm's step outside the ticks, across all cores: reading
//! every drone's state into its broadcast, and the true disturbance the metrics compare the
//! estimates with. Each drone's slot is written by one task from the step's shared state,
//! so the result does not depend on the number of threads.

use formation_core::Message;
use rayon::prelude::*;

use super::Simulation;
use crate::metrics::ClosestPair;
use crate::metrics::run_metrics::AgentSample;
use crate::plant::Plant;
use crate::plant::swarm::AtInstant;

/// Drones per rayon task.
const AGENTS_PER_TASK: usize = 128;

/// No neighbour with a larger index within the sensing range.
pub(super) const NO_NEAREST: (f64, u32) = (f64::INFINITY, u32::MAX);

impl Simulation {
    /// The per-drone loop of `broadcast` in parallel: own state, position, velocity and the
    /// message of every drone at `t`.
    pub(super) fn read_states_parallel(&mut self, t: f64) {
        let (plant, x) = (&self.plant, &self.x);
        self.controllers
            .par_iter_mut()
            .zip(self.own.par_iter_mut())
            .zip(self.positions.par_iter_mut())
            .zip(self.velocities.par_iter_mut())
            .zip(self.messages.par_iter_mut())
            .enumerate()
            .with_min_len(AGENTS_PER_TASK)
            .for_each(|(i, ((((controller, own), position), velocity), message))| {
                *own = plant.own_state(x, i);
                *position = own.position;
                *velocity = own.velocity;
                let mut m = Message::new(i as u16, t, own.position, own.velocity);
                m.shared = controller.shared(own);
                *message = m;
            });
    }

    /// The per-drone part of `sample_metrics` in parallel: the true unknown force on every
    /// drone and its sample.
    pub(super) fn sample_agents_parallel(&mut self, t: f64) {
        let (plant, x) = (&self.plant, &self.x);
        let world = &AtInstant::new(&self.world, t);
        let (inputs, ticks, estimates) = (&self.inputs, &self.ticks, &self.estimates);
        let (positions, velocities) = (&self.positions, &self.velocities);
        self.samples.clear();
        self.samples.par_extend(self.truths.par_iter_mut().enumerate().with_min_len(AGENTS_PER_TASK).map(
            |(i, truth)| {
                *truth = plant.unknown_force(t, x, i, &inputs[i], world);
                AgentSample::of(positions[i], velocities[i], &ticks[i], estimates[i], *truth)
            },
        ));
    }

    /// The closest pair from what the drones sensed at this step, when that decides it:
    /// every drone `i` kept its nearest sensed drone `j > i` (the first in `j` on ties), so
    /// the first minimum over `i` is the lexicographic minimum of `(|p_i - p_j|^2, i, j)`,
    /// which is the all-pairs answer whenever any pair lies within the sensing range (the
    /// closest pair then does too, and sensing tests the same `|p_i - p_j|^2`). `None` when
    /// no pair was sensed or a position is not finite: the metrics then search themselves.
    pub(super) fn closest_sensed_pair(&self) -> Option<ClosestPair> {
        let mut best = NO_NEAREST;
        let mut at = 0;
        for (i, (near, p)) in self.nearest.iter().zip(&self.positions).enumerate() {
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return None;
            }
            if near.0 < best.0 {
                best = *near;
                at = i;
            }
        }
        (best.1 != u32::MAX).then(|| ClosestPair { distance: best.0.sqrt(), pair: [at, best.1 as usize] })
    }
}
