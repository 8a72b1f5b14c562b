//! The per-drone parts of a step outside the ticks, one loop body each for the sequential
//! and the parallel step: reading every drone's state into its broadcast, and the true
//! disturbance the metrics compare the estimates with. Each drone's slot is written from
//! the step's shared state only, so the result does not depend on the number of threads.

use formation_core::{Message, OwnState, Vec3};
use rayon::prelude::*;

use super::Simulation;
use super::agent_ticks::AgentView;
use crate::agent::AgentController;
use crate::metrics::ClosestPair;
use crate::plant::Plant;
use crate::plant::swarm::AtInstant;

/// Drones per rayon task.
const AGENTS_PER_TASK: usize = 128;

/// No neighbour with a larger index within the sensing range.
pub(super) const NO_NEAREST: (f64, u32) = (f64::INFINITY, u32::MAX);

/// One drone's slots of the broadcast: its controller, own state, position, velocity, message.
type ReadSlots<'a> = (
    (((&'a mut Box<dyn AgentController>, &'a mut OwnState<f64>), &'a mut Vec3<f64>), &'a mut Vec3<f64>),
    &'a mut Message<f64>,
);

impl Simulation {
    /// The per-drone part of `broadcast`: own state, position, velocity and the message of
    /// every drone at `t`, in order or across all cores.
    pub(super) fn read_states(&mut self, t: f64) {
        let (plant, x) = (&self.plant, &self.x);
        let read = |(i, ((((controller, own), position), velocity), message)): (usize, ReadSlots<'_>)| {
            *own = plant.own_state(x, i);
            *position = own.position;
            *velocity = own.velocity;
            let mut m = Message::new(i as u16, t, own.position, own.velocity);
            m.shared = controller.shared(own);
            *message = m;
        };
        if self.parallel {
            let c = self.controllers.par_iter_mut().zip(self.own.par_iter_mut()).zip(self.positions.par_iter_mut());
            let c = c.zip(self.velocities.par_iter_mut()).zip(self.messages.par_iter_mut());
            c.enumerate().with_min_len(AGENTS_PER_TASK).for_each(read);
        } else {
            let c = self.controllers.iter_mut().zip(self.own.iter_mut()).zip(self.positions.iter_mut());
            let c = c.zip(self.velocities.iter_mut()).zip(self.messages.iter_mut());
            c.enumerate().for_each(read);
        }
    }

    /// The per-drone part of `sample_metrics` when the ticks did not sample (outside
    /// commands): the true unknown force on every drone and its sample, in order or across
    /// all cores.
    pub(super) fn sample_agents(&mut self, t: f64) {
        let (plant, x, world) = (&self.plant, &self.x, AtInstant::new(&self.world, t));
        let view = AgentView { t, plant, x, world, positions: &self.positions, velocities: &self.velocities };
        let (inputs, ticks, estimates) = (&self.inputs, &self.ticks, &self.estimates);
        let sample = |(i, truth): (usize, &mut Vec3<f64>)| view.sample(i, &inputs[i], &ticks[i], estimates[i], truth);
        self.samples.clear();
        if self.parallel {
            self.samples.par_extend(self.truths.par_iter_mut().enumerate().with_min_len(AGENTS_PER_TASK).map(sample));
        } else {
            self.samples.extend(self.truths.iter_mut().enumerate().map(sample));
        }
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
