//! How a run ended (`summary.json`'s `status`): completed, diverged or interrupted, when, and why.

use serde::Serialize;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// it reached the scenario's duration
    Completed,
    /// a drone's state left the model's envelope, or the integrator gave up
    Diverged,
    /// a caller stopped it before the end
    Interrupted,
}

impl RunState {
    /// The state in words (`completed`, `diverged`, `interrupted`).
    pub fn name(self) -> &'static str {
        match self {
            RunState::Completed => "completed",
            RunState::Diverged => "diverged",
            RunState::Interrupted => "interrupted",
        }
    }
}

/// The run's status in the summary: how it ended, when, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunStatus {
    /// completed, diverged or interrupted
    pub state: RunState,
    /// simulated time when the run stopped [s]
    pub time: f64,
    /// why it stopped early (null when it completed)
    pub reason: Option<String>,
}

impl RunStatus {
    /// A run that reached its end at `time`.
    pub fn completed(time: f64) -> Self {
        Self { state: RunState::Completed, time, reason: None }
    }

    /// A run that diverged at `time`.
    pub fn diverged(time: f64, reason: impl Into<String>) -> Self {
        Self { state: RunState::Diverged, time, reason: Some(reason.into()) }
    }

    /// A run stopped by its caller at `time`.
    pub fn interrupted(time: f64, reason: impl Into<String>) -> Self {
        Self { state: RunState::Interrupted, time, reason: Some(reason.into()) }
    }

    /// One line: `completed at t = 200.000 s`, `diverged at t = 107.490 s: <reason>`.
    pub fn line(&self) -> String {
        match &self.reason {
            Some(r) => format!("{} at t = {:.3} s: {r}", self.state.name(), self.time),
            None => format!("{} at t = {:.3} s", self.state.name(), self.time),
        }
    }
}
