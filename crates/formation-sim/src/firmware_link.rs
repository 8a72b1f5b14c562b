//! The firmware in the loop: every drone's P0 tick run by the `f32` firmware image
//! (`crates/formation-firmware-example`) on an emulated Cortex-M4F (QEMU `netduinoplus2`),
//! or by the same frame server in-process (`host-f32`: the host's `f32` reference). The
//! observation goes out and the command comes back in `formation_wire` frames
//! (docs/embedded.md, "Wire format"); plant, network, metrics, log and report are the
//! simulator's own.

pub mod controller;
pub mod link;

pub use controller::FirmwareController;
pub use link::{FirmwareError, Link};

use std::sync::{Arc, Mutex};

use crate::Simulation;
use crate::agent::AgentController;
use crate::kinds::agent_context;
use crate::kinds::collision_free_formation::controller;
use crate::scenario::{ControllerConfig, Scenario};
use crate::simulation::RunOptions;

/// Where the image is looked for when `FORMATION_FIRMWARE_IMAGE` is not set, under the target directory.
const DEFAULT_IMAGE: &str = "thumbv7em-none-eabihf/release/formation-firmware-example";

/// The image to boot: `FORMATION_FIRMWARE_IMAGE`, else the release build under
/// `CARGO_TARGET_DIR` (default `target`).
pub fn default_image() -> std::path::PathBuf {
    if let Some(p) = std::env::var_os("FORMATION_FIRMWARE_IMAGE") {
        return p.into();
    }
    let dir = std::env::var_os("CARGO_TARGET_DIR").unwrap_or_else(|| "target".into());
    std::path::Path::new(&dir).join(DEFAULT_IMAGE)
}

/// The run of `scenario` with its controllers served by `firmware` (`qemu` or `host-f32`),
/// or the ordinary run when `firmware` is `None`.
pub fn simulation(
    scenario: Scenario,
    source: &str,
    options: RunOptions,
    firmware: Option<&str>,
) -> Result<Simulation, FirmwareError> {
    let link = match firmware {
        None => return Ok(Simulation::new(scenario, source, options)?),
        Some("qemu") => Link::qemu(&default_image())?,
        Some("host-f32") => Link::in_process(),
        Some(other) => return Err(FirmwareError::Option(other.to_string())),
    };
    let controllers = firmware_controllers(&scenario, link)?;
    Ok(Simulation::with_controllers(scenario, source, options, controllers)?)
}

/// One [`FirmwareController`] per drone over one shared link, each configured on the image
/// with the `f32` rounding of the parameters its kind would build.
pub fn firmware_controllers(s: &Scenario, link: Link) -> Result<Vec<Box<dyn AgentController>>, FirmwareError> {
    let ControllerConfig::CollisionFreeFormation(c) = &s.controller else {
        return Err(FirmwareError::Unsupported(format!(
            "controller `{}` (the image serves P0's)",
            s.controller.name()
        )));
    };
    if s.safety.is_some() {
        return Err(FirmwareError::Unsupported("a `[safety]` filter (the image ticks P0's law alone)".into()));
    }
    let link = Arc::new(Mutex::new(link));
    let key = s.controller.key();
    (0..s.agents.len())
        .map(|i| {
            let ctx = agent_context(s, &key, i);
            let host = controller(c, &ctx)?;
            let params = crate::kinds::collision_free_formation::params(c, &ctx);
            let agent = ctx.agent();
            let start = c.warm_start_observer.then(|| (agent.initial_position(), agent.initial_velocity()));
            let fw = FirmwareController::configure(Arc::clone(&link), i, &params, start, host)?;
            Ok(Box::new(fw) as Box<dyn AgentController>)
        })
        .collect()
}
