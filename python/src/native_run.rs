//! One native simulation as the wheel holds it: its log claimed for this run alone, stepped
//! with signal checks, never past its end, and its log closed however the run ends.

use std::path::PathBuf;

use formation_core::Actuation;
use formation_sim::{RunOptions, Summary};
use pyo3::prelude::*;

use crate::checkout::SignalCheck;
use crate::errors::{SimulationError, sim_error};
use crate::open_logs::LogClaim;

/// A `formation_sim::Simulation` that closes its log when dropped unfinished: after an
/// error, a `KeyboardInterrupt`, or a Python `Simulation` never summarised. The MCAP then
/// ends with its summary section and reads back like a finished one.
pub struct NativeRun {
    /// present until [`NativeRun::finish`] or the drop takes it
    sim: Option<formation_sim::Simulation>,
    /// dropped after `sim`'s log is closed (fields drop after `Drop::drop`)
    _claim: Option<LogClaim>,
}

impl NativeRun {
    /// Builds the run; a `log` that another run of this process is writing is refused.
    pub fn new(scenario: formation_sim::Scenario, source: &str, log: Option<PathBuf>) -> PyResult<Self> {
        let claim = log.as_deref().map(LogClaim::new).transpose()?;
        let sim = formation_sim::Simulation::new(scenario, source, RunOptions { log }).map_err(|e| sim_error(&e))?;
        Ok(Self { sim: Some(sim), _claim: claim })
    }

    /// The simulation.
    #[allow(clippy::expect_used)]
    pub fn sim(&self) -> &formation_sim::Simulation {
        self.sim.as_ref().expect("present until `finish` consumes the run")
    }

    /// The simulation, mutably.
    #[allow(clippy::expect_used)]
    pub fn sim_mut(&mut self) -> &mut formation_sim::Simulation {
        self.sim.as_mut().expect("present until `finish` consumes the run")
    }

    /// Advances up to `n` control periods (with `commands` in place of the controllers'),
    /// stopping at the scenario's end, and returns the simulated time [s]. A run already at
    /// its end raises `SimulationError`: stepping further would read messages older than the
    /// history the checks sized. Signals are checked every [`crate::checkout::SIGNAL_PERIOD`];
    /// an interrupt stops between two periods, the run intact.
    pub fn advance(&mut self, n: u64, commands: Option<&[Actuation<f64>]>) -> PyResult<f64> {
        let sim = self.sim_mut();
        let (done, total) = sim.progress();
        if n > 0 && done >= total {
            return Err(over(sim));
        }
        let mut signals = SignalCheck::default();
        for _ in 0..n.min(total.saturating_sub(done)) {
            signals.poll()?;
            sim.step_with(commands).map_err(|e| sim_error(&e))?;
        }
        Ok(sim.time())
    }

    /// Advances one control period with the controllers ticked and `residuals` added to their
    /// commands (`formation_sim::Simulation::step_with_residuals`); returns the simulated time [s].
    pub fn advance_residual(&mut self, residuals: &[Actuation<f64>]) -> PyResult<f64> {
        let sim = self.sim_mut();
        if sim.is_finished() {
            return Err(over(sim));
        }
        sim.step_with_residuals(residuals).map_err(|e| sim_error(&e))?;
        Ok(sim.time())
    }

    /// Closes the log and returns the summary of the run so far.
    pub fn finish(mut self) -> PyResult<Summary> {
        match self.sim.take() {
            Some(sim) => sim.finish().map_err(|e| sim_error(&e)),
            None => Err(SimulationError::new_err("the run is already finished")),
        }
    }
}

/// The error of a step asked of a run at its end.
fn over(sim: &formation_sim::Simulation) -> PyErr {
    let (done, total) = sim.progress();
    SimulationError::new_err(format!(
        "the run is over: {done} of {total} control periods done (t = {} s); call `summary()`, \
         or make a new `Simulation` with a longer `duration`",
        sim.time()
    ))
}

impl Drop for NativeRun {
    fn drop(&mut self) {
        if let Some(sim) = self.sim.take() {
            // closing the log is all that is left to do; a failure to close has no one to tell
            let _ = sim.finish();
        }
    }
}
