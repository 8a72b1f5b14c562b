//! P4, "time delays severely impact stability": the same scenario run over a range of
//! loop delays `tau_p`, to find where each controller stops settling (M7, docs/papers.md (P4)).

use serde::Serialize;

use super::tracking::record_tracking;
use crate::scenario::{Scenario, key_path};
use crate::{ConfigError, SimError};

/// One delay of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// position-loop delay `tau_p` [s]
    pub delay: f64,
    /// M1 over the run [m^2]
    pub position_mse: f64,
    /// largest `|e_i|` over the last quarter of the run [m]
    pub late_error: f64,
    /// the run left the model's envelope (tilt, speed) before its end
    pub diverged: bool,
    /// settled: not diverged and `late_error` below `tolerance`
    pub stable: bool,
}

/// Runs `base` once per delay in `delays` [s], each with the controller's `position_delay`
/// set to it; `tolerance` [m] is the late error a stable run stays below.
pub fn delay_sweep(base: &Scenario, delays: &[f64], tolerance: f64) -> Result<Vec<SweepPoint>, SimError> {
    delays
        .iter()
        .map(|&delay| {
            let s = with_loop_delay(base, delay)?;
            let duration = s.simulation.duration;
            let trace = record_tracking(s)?;
            let late_error = trace
                .time
                .iter()
                .enumerate()
                .filter(|(_, t)| **t >= 0.75 * duration)
                .flat_map(|(k, _)| (0..trace.position.len()).map(move |i| (i, k)))
                .map(|(i, k)| (trace.reference[i][k] - trace.position[i][k]).norm())
                .fold(0.0, f64::max);
            let diverged = trace.diverged.is_some();
            Ok(SweepPoint {
                delay,
                position_mse: trace.position_mse(0.0),
                late_error: if diverged { f64::INFINITY } else { late_error },
                diverged,
                stable: !diverged && late_error < tolerance,
            })
        })
        .collect()
}

/// `base` with its controller's `position_delay` set to `delay` [s] through the key path
/// `controller.<name>.position_delay`, so any kind whose section has the key (shipped or
/// registered) is swept; validated like a scenario file.
fn with_loop_delay(base: &Scenario, delay: f64) -> Result<Scenario, SimError> {
    let name = base.controller.name();
    let text_error = |e: String| SimError::Config(ConfigError::new("controller", e));
    let mut doc: toml::Value = toml::from_str(&base.to_toml()).map_err(|e| text_error(e.to_string()))?;
    let has_delay = doc.get("controller").and_then(|c| c.get(name)).and_then(|t| t.get(LOOP_DELAY_KEY)).is_some();
    if !has_delay {
        return Err(text_error(format!("`{name}` has no loop delay to sweep")));
    }
    let path = format!("controller.{name}.{LOOP_DELAY_KEY}");
    key_path::set(&mut doc, &path, &toml::Value::Float(delay)).map_err(text_error)?;
    let text = toml::to_string(&doc).map_err(|e| text_error(e.to_string()))?;
    Ok(Scenario::from_toml(&text, "<sweep>")?)
}

/// The key of a section's position-loop delay `tau_p`.
const LOOP_DELAY_KEY: &str = "position_delay";

/// The smallest swept delay at which the run is not stable, if any.
pub fn first_unstable(points: &[SweepPoint]) -> Option<f64> {
    points.iter().find(|p| !p.stable).map(|p| p.delay)
}
