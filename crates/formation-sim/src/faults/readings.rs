//! The reading faults: Gaussian noise, outliers and non-finite numbers on a drone's own
//! state and on the messages it receives, applied between the network's delivery and the
//! controller's tick. Each draws from its own stream per (fault, drone, step)
//! ([`crate::fault_streams::reading_rng`]), so the ticks may run in any order or in parallel.

use core::sync::atomic::{AtomicU64, Ordering};

use formation_core::{OwnState, Received, Vec3};

use crate::fault_streams::reading_rng;
use crate::fault_window::{Window, step_at_or_after};
use crate::rng::Rng;
use crate::scenario::agent_selector::AgentSelector;
use crate::scenario::fault_config::{FaultConfig, Reading};

/// What a reading fault does to a position and a velocity.
#[derive(Clone, Debug, PartialEq)]
enum Corruption {
    /// `+ sigma N(0, 1)` on every component
    Noise { position_sigma: f64, velocity_sigma: f64 },
    /// with `probability`, `+ magnitude u` along a uniformly random unit vector `u`
    Outlier { probability: f64, position_magnitude: f64, velocity_magnitude: f64 },
    /// every component replaced by `value` at the listed control steps
    NonFinite { steps: Vec<u64>, value: f64 },
}

/// One reading fault of the scenario.
#[derive(Debug)]
struct ReadingFault {
    /// index in `[[faults]]`
    index: usize,
    agents: AgentSelector,
    on: Reading,
    window: Window,
    corruption: Corruption,
    /// readings corrupted so far (every noisy one; each outlier; each non-finite one)
    count: AtomicU64,
}

/// Every reading fault of a run.
#[derive(Debug, Default)]
pub struct ReadingFaults {
    seed: u64,
    faults: Vec<ReadingFault>,
}

impl ReadingFaults {
    /// The reading faults among `faults`, for the run seeded by `seed` with control period `dt`.
    pub fn new(faults: &[FaultConfig], seed: u64, dt: f64) -> Self {
        let faults = faults.iter().enumerate().filter_map(|(index, f)| reading_fault(index, f, dt)).collect();
        Self { seed, faults }
    }

    /// True when the scenario has no reading fault.
    pub fn is_empty(&self) -> bool {
        self.faults.is_empty()
    }

    /// Drone `i`'s readings at control step `step` (time `t`) as its faults leave them.
    pub fn corrupt(&self, i: usize, t: f64, step: u64, own: &mut OwnState<f64>, received: &mut [Received<f64>]) {
        for f in self.faults.iter().filter(|f| f.agents.contains(i)) {
            if !f.acts_at(t, step) {
                continue;
            }
            let mut rng = reading_rng(self.seed, f.index, i, step);
            let mut corrupted = 0;
            if f.on.own() {
                corrupted += f.corruption.apply(&mut rng, &mut own.position, &mut own.velocity);
            }
            if f.on.received() {
                for r in received.iter_mut() {
                    corrupted += f.corruption.apply(&mut rng, &mut r.message.position, &mut r.message.velocity);
                }
            }
            if corrupted > 0 {
                f.count.fetch_add(corrupted, Ordering::Relaxed);
            }
        }
    }

    /// Readings fault `index` corrupted so far (`None`: not a reading fault).
    pub fn count(&self, index: usize) -> Option<u64> {
        self.faults.iter().find(|f| f.index == index).map(|f| f.count.load(Ordering::Relaxed))
    }

    /// The non-finite faults acting at control step `step`: `(index, agents)`.
    pub fn non_finite_at(&self, step: u64) -> impl Iterator<Item = (usize, &AgentSelector)> {
        self.faults.iter().filter_map(move |f| match &f.corruption {
            Corruption::NonFinite { steps, .. } if steps.contains(&step) => Some((f.index, &f.agents)),
            _ => None,
        })
    }
}

/// The reading fault of entry `index`, if it is one.
fn reading_fault(index: usize, f: &FaultConfig, dt: f64) -> Option<ReadingFault> {
    let (agents, on, corruption) = match f {
        FaultConfig::SensorNoise { agents, on, position_sigma, velocity_sigma, .. } => {
            (agents, on, Corruption::Noise { position_sigma: *position_sigma, velocity_sigma: *velocity_sigma })
        }
        FaultConfig::Outliers { agents, on, probability, position_magnitude, velocity_magnitude, .. } => (
            agents,
            on,
            Corruption::Outlier {
                probability: *probability,
                position_magnitude: *position_magnitude,
                velocity_magnitude: *velocity_magnitude,
            },
        ),
        FaultConfig::NonFinite { agents, on, times, value } => {
            let steps = times.iter().map(|t| step_at_or_after(*t, dt)).collect();
            (agents, on, Corruption::NonFinite { steps, value: value.value() })
        }
        _ => return None,
    };
    let window = Window::new(f.window().unwrap_or((0.0, f64::INFINITY)));
    Some(ReadingFault { index, agents: agents.clone(), on: *on, window, corruption, count: AtomicU64::new(0) })
}

impl ReadingFault {
    /// Whether the fault acts at control step `step` (time `t`).
    fn acts_at(&self, t: f64, step: u64) -> bool {
        match &self.corruption {
            Corruption::NonFinite { steps, .. } => steps.contains(&step),
            _ => self.window.contains(t),
        }
    }
}

impl Corruption {
    /// Corrupts one reading; returns 1 when it changed it, else 0.
    fn apply(&self, rng: &mut Rng, position: &mut Vec3<f64>, velocity: &mut Vec3<f64>) -> u64 {
        match self {
            Self::Noise { position_sigma, velocity_sigma } => {
                *position += gaussian(rng) * *position_sigma;
                *velocity += gaussian(rng) * *velocity_sigma;
                1
            }
            Self::Outlier { probability, position_magnitude, velocity_magnitude } => {
                if !rng.bernoulli(*probability) {
                    return 0;
                }
                *position += unit(rng) * *position_magnitude;
                *velocity += unit(rng) * *velocity_magnitude;
                1
            }
            Self::NonFinite { value, .. } => {
                *position = Vec3::new(*value, *value, *value);
                *velocity = Vec3::new(*value, *value, *value);
                1
            }
        }
    }
}

/// Three independent standard normal numbers.
fn gaussian(rng: &mut Rng) -> Vec3<f64> {
    Vec3::new(rng.normal(), rng.normal(), rng.normal())
}

/// A uniformly random unit vector (a normalised Gaussian vector).
fn unit(rng: &mut Rng) -> Vec3<f64> {
    let g = gaussian(rng);
    let n = g.norm();
    if n > 0.0 { g / n } else { Vec3::new(1.0, 0.0, 0.0) }
}
