//! What a scenario adds to the world beyond the plant and its disturbances (a target and
//! obstacles, a slung load), as the simulation calls it: the readings each drone senses
//! before the ticks, the metrics sampled after them, the log frame and the summary part.
//! The simulation holds the extensions a scenario asks for and knows none of them by name.

use std::any::Any;

use formation_core::{Actuation, ObstacleReading, TargetReading, Vec3};

use super::Disturbances;
use crate::agent::TickRecord;
use crate::plant::AnyPlant;
use crate::record::{RecordError, Recorder, SceneObject};
use crate::scenario::Scenario;
use crate::summary::Summary;

/// What one drone senses of the extensions at the start of a control period, handed to
/// its controller in the observation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentReadings {
    /// the target's measured position (P3), set by at most one extension
    pub target: Option<TargetReading<f64>>,
    /// the obstacles within sensing range, in the order the extensions add them
    pub obstacles: Vec<ObstacleReading<f64>>,
}

/// The state of one control step as the extensions sample it: at `time`, after every
/// drone's tick, before the plant is integrated with `inputs` held.
pub struct StepState<'a> {
    /// start of the control period [s]
    pub time: f64,
    /// the plant
    pub plant: &'a AnyPlant,
    /// the plant's state vector
    pub x: &'a [f64],
    /// the inputs held over the period, one per drone
    pub inputs: &'a [Actuation<f64>],
    /// the disturbances acting on the plant
    pub world: &'a Disturbances,
    /// true positions [m], one per drone
    pub positions: &'a [Vec3<f64>],
    /// true velocities [m/s], one per drone
    pub velocities: &'a [Vec3<f64>],
    /// what each drone's controller produced at this step
    pub ticks: &'a [TickRecord],
}

/// One part of the world the simulation steps with, through these hooks only. Every hook
/// but [`WorldExtension::as_any`] does nothing by default.
pub trait WorldExtension: Send {
    /// Whether [`WorldExtension::sense`] gives the drones readings (the simulation keeps
    /// no per-drone readings when no extension does).
    fn senses(&self) -> bool {
        false
    }

    /// Adds what every drone at `positions` senses at `t` to its `readings` (one per drone,
    /// cleared by the simulation). Called once per step, before any tick, so the ticks can
    /// run in any order or in parallel.
    fn sense(&mut self, t: f64, positions: &[Vec3<f64>], readings: &mut [AgentReadings]) {
        let _ = (t, positions, readings);
    }

    /// Samples the extension's metrics on the step's true state.
    fn sample(&mut self, step: &StepState<'_>) {
        let _ = step;
    }

    /// Adds what the log's `/scene` draws of the extension at `t` to `objects`.
    fn scene_objects(&self, t: f64, objects: &mut Vec<SceneObject>) {
        let _ = (t, objects);
    }

    /// Adds the objects that never move (obstacles) to `objects`, for the log's
    /// `/scene/static`, written once.
    fn static_objects(&self, objects: &mut Vec<SceneObject>) {
        let _ = objects;
    }

    /// Writes the extension's frame of the step at `t` to the log, if it has one.
    fn record(&self, t: f64, recorder: &mut Recorder) -> Result<(), RecordError> {
        let _ = (t, recorder);
        Ok(())
    }

    /// The summary with the extension's part added (and the claims it measures checked).
    fn summarise(&self, scenario: &Scenario, summary: Summary) -> Summary {
        let _ = scenario;
        summary
    }

    /// The extension itself, for callers that know its type (see `Simulation::extension`).
    fn as_any(&self) -> &dyn Any;
}
