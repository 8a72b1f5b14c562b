//! The faults of one run: what the control step applies (readings, commands) and the
//! events the summary lists (each window's start and end with what it dropped or
//! corrupted, each non-finite reading).

use super::commands::ControllerDropouts;
use super::readings::ReadingFaults;
use crate::fault_window::Window;
use crate::network::Network;
use crate::run_event::RunEvent;
use crate::scenario::Scenario;
use crate::scenario::fault_config::{DropoutMode, FaultConfig};

/// The window of one fault as the run passes it.
#[derive(Clone, Debug)]
struct WindowWatch {
    index: usize,
    kind: &'static str,
    window: Window,
    agent: Option<usize>,
    link: Option<[usize; 2]>,
    /// a lost controller (no message or reading to count)
    controller: bool,
    started: bool,
    ended: bool,
}

/// Every fault of a run.
#[derive(Debug)]
pub struct FaultRun {
    readings: ReadingFaults,
    dropouts: ControllerDropouts,
    windows: Vec<WindowWatch>,
    agents: usize,
}

impl FaultRun {
    /// The faults of `scenario`; `None` when it has none.
    pub fn new(scenario: &Scenario) -> Option<Self> {
        if scenario.faults.is_empty() {
            return None;
        }
        let (seed, dt) = (scenario.simulation.seed, scenario.simulation.control_period);
        let windows = scenario.faults.iter().enumerate().filter_map(|(index, f)| watch(index, f)).collect();
        Some(Self {
            readings: ReadingFaults::new(&scenario.faults, seed, dt),
            dropouts: ControllerDropouts::new(&scenario.faults),
            windows,
            agents: scenario.agents.len(),
        })
    }

    /// The reading faults.
    pub fn readings(&self) -> &ReadingFaults {
        &self.readings
    }

    /// The controller dropouts.
    pub fn dropouts(&self) -> &ControllerDropouts {
        &self.dropouts
    }

    /// The events of control step `step` at `t`, before its broadcast: windows opening or
    /// closing, non-finite readings injected.
    pub fn advance(&mut self, t: f64, step: u64, network: &Network, events: &mut Vec<RunEvent>) {
        for k in 0..self.windows.len() {
            let w = &self.windows[k];
            if !w.started && w.window.contains(t) {
                events.push(self.window_event(k, t, "fault_starts", None));
                self.windows[k].started = true;
            }
            let w = &self.windows[k];
            if w.started && !w.ended && w.window.is_over(t) {
                let count = self.count(w.index, network);
                events.push(self.window_event(k, t, "fault_ends", count));
                self.windows[k].ended = true;
            }
        }
        for (index, agents) in self.readings.non_finite_at(step) {
            for agent in (0..self.agents).filter(|i| agents.contains(*i)) {
                let mut e = RunEvent::at(t, "non_finite_reading");
                (e.fault, e.kind, e.agent) = (Some(index), Some("non_finite"), Some(agent));
                events.push(e);
            }
        }
    }

    /// The events at the run's end `t`: every window still open ends with the run.
    pub fn close(&mut self, t: f64, network: &Network, events: &mut Vec<RunEvent>) {
        for k in 0..self.windows.len() {
            let w = &self.windows[k];
            if w.started && !w.ended {
                let count = self.count(w.index, network);
                events.push(self.window_event(k, t, "fault_ends", count));
                self.windows[k].ended = true;
            }
        }
    }

    /// Messages fault `index` dropped or readings it corrupted (`None` for a lost controller).
    fn count(&self, index: usize, network: &Network) -> Option<u64> {
        if self.windows.iter().any(|w| w.index == index && w.controller) {
            return None;
        }
        self.readings.count(index).or(Some(network.faults().dropped(index)))
    }

    fn window_event(&self, k: usize, t: f64, event: &'static str, count: Option<u64>) -> RunEvent {
        let w = &self.windows[k];
        let mut e = RunEvent::at(t, event);
        (e.fault, e.kind, e.agent, e.link, e.count) = (Some(w.index), Some(w.kind), w.agent, w.link, count);
        e
    }
}

/// The watch of fault `index`'s window, if it has one.
fn watch(index: usize, f: &FaultConfig) -> Option<WindowWatch> {
    let window = Window::new(f.window()?);
    let (agent, link) = match f {
        FaultConfig::Dropout { agent, .. } => (Some(*agent), None),
        FaultConfig::LinkCut { link, .. } => (None, Some(*link)),
        _ => (None, None),
    };
    let controller = matches!(f, FaultConfig::Dropout { mode: DropoutMode::Controller, .. });
    Some(WindowWatch { index, kind: f.kind(), window, agent, link, controller, started: false, ended: false })
}
