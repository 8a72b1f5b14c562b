//! The world extensions a scenario asks for, built from what its kinds say: P3's fencing scene
//! for a `[target]` (the controller's sensing range and body radius, the plant's input bounds
//! and envelope), P2's load watch for a plant that carries a load.

use super::controller_kind::ControllerKind;
use super::plants::plant_kind;
use crate::ConfigError;
use crate::metrics::FencingBounds;
use crate::scenario::Scenario;
use crate::world::payload_watch::PayloadWatch;
use crate::world::{FencingScene, WorldExtension};

/// The extensions of a validated scenario flown by `kind`, in the order the simulation calls
/// them: the target-fencing scene, then the load watch.
pub fn extensions_of(s: &Scenario, kind: &dyn ControllerKind) -> Result<Vec<Box<dyn WorldExtension>>, ConfigError> {
    let plant = plant_kind(&s.plant);
    let mut extensions: Vec<Box<dyn WorldExtension>> = Vec::new();
    if let Some(target) = &s.target {
        let body = kind.body_radius();
        let bounds = FencingBounds {
            collision_distance: 2.0 * body,
            sensing_range: kind.sensing_range().unwrap_or(s.sensing.range()),
            body_radius: body,
            inputs: plant.input_bounds(),
            envelope: plant.speed_envelope(),
        };
        let scene = FencingScene::new(target.clone(), &s.obstacles, s.agents.len(), bounds)?;
        extensions.push(Box::new(scene.sensing_inflated(&s.obstacles, kind.obstacle_inflation())?));
    }
    if let Some(cable_length) = plant.cable_length() {
        let offsets = s.agents.iter().map(|a| a.offset()).collect();
        extensions.push(Box::new(PayloadWatch::new(kind.load_reference(), offsets, cable_length)));
    }
    Ok(extensions)
}
