//! Scenarios: the TOML files a user writes, deserialised, defaulted and validated before
//! a run starts. Unknown keys are refused; every error names the file, key, line and column.

pub mod agents;
pub mod controller_config;
pub mod document;
/// The grid swarm of the throughput tests and benches, for the simulation's own tests.
#[cfg(test)]
#[path = "../../../tests/common/grid_swarm.rs"]
pub(crate) mod grid_swarm;
pub mod leader;
pub mod load;
pub mod locate;
pub mod p3_config;
pub mod plant_config;
pub mod quadrotor_config;
pub mod quadrotor_control_config;
pub mod sensing;
pub mod simulation_settings;
pub mod slung_load_config;
pub mod slung_load_control_config;
pub mod validate;

pub use agents::AgentConfig;
pub use controller_config::{CollisionFreeFormationConfig, ControllerConfig, OnboardModelChoice};
pub use document::Scenario;
pub use leader::LeaderConfig;
pub use load::ScenarioError;
pub use p3_config::{FixedWingLoadFactorConfig, TargetFencingConfig};
pub use plant_config::{DoubleIntegratorConfig, FixedWingConfig, PlantConfig};
pub use quadrotor_config::QuadrotorConfig;
pub use quadrotor_control_config::{CascadePidConfig, DelaySynchronizationConfig, ReferenceConfig};
pub use sensing::SensingConfig;
pub use simulation_settings::SimulationSettings;
