//! The world around the drones: explicit force disturbances `d_i` (P0, P1) and the wind at
//! each drone (mean, gusts, Dryden turbulence), and the extensions a scenario adds (P3's
//! target and obstacles, P2's load watch) behind one interface ([`WorldExtension`]).
//!
//! Frames and units: inertial frame with x east, y north, z up; forces in N, wind in m/s,
//! time in s. Everything is deterministic for a given seed.

pub mod agent_selector;
pub mod disturbance;
pub mod dryden;
pub mod extension;
pub mod fencing_scene;
pub mod load_scene;
pub mod obstacles;
pub mod payload_watch;
pub mod profile;
pub mod target;

pub use crate::gust::one_minus_cosine;
pub use agent_selector::AgentSelector;
pub use disturbance::{DisturbanceConfig, Disturbances, ForceDisturbance, ForceFrame, WindConfig};
pub use dryden::{DrydenConfig, DrydenFilter, DrydenParameters, DrydenStream, DrydenTurbulence, TurbulenceIntensity};
pub use extension::{AgentReadings, StepState, WorldExtension};
pub use fencing_scene::FencingScene;
pub use obstacles::{ObstacleConfig, Obstacles, ShapeConfig};
pub use profile::VectorProfile;
pub use target::{TargetConfig, TargetState};
