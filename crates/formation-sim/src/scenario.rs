//! Scenarios: the TOML files a user writes, deserialised, defaulted and validated before
//! a run starts. Unknown keys are refused; every error names the file, key, line and column.
//!
//! Every section's types live here, as data with the checks that look only at themselves;
//! the runtime modules (`network`, `world`, `safety`, `claims`, `compare`, `dmpc`,
//! `integrate`) re-export them and add what a run does with them.

pub mod agent_selector;
pub mod agents;
pub mod claim_config;
pub mod compare_config;
pub mod controller_config;
pub mod controller_section;
pub mod delay_profile;
pub mod disturbance_config;
pub mod dmpc_config;
pub mod document;
pub mod dryden_config;
pub mod fault_config;
pub mod fixed_wing_load_factor_config;
/// The grid swarm of the throughput tests and benches, for the simulation's own tests.
#[cfg(test)]
#[path = "../../../tests/common/grid_swarm.rs"]
pub(crate) mod grid_swarm;
pub mod integrator_kind;
pub mod key_path;
pub mod leader;
pub mod load;
pub mod locate;
pub mod network_config;
pub mod obstacle_config;
pub mod plant_config;
pub mod quadrotor_config;
pub mod quadrotor_control_config;
pub mod safety_config;
pub mod sensing;
pub mod shipped;
pub mod simulation_settings;
pub mod slung_load_config;
pub mod slung_load_control_config;
pub mod target_config;
pub mod target_fencing_config;
pub mod topology_config;
pub mod transform;
pub mod vector_profile;

pub use agents::AgentConfig;
pub use controller_config::{CollisionFreeFormationConfig, ControllerConfig, OnboardModelChoice, RegisteredSection};
pub use document::Scenario;
pub use fixed_wing_load_factor_config::FixedWingLoadFactorConfig;
pub use leader::LeaderConfig;
pub use load::ScenarioError;
pub use plant_config::{DoubleIntegratorConfig, FixedWingConfig, PlantConfig};
pub use quadrotor_config::QuadrotorConfig;
pub use quadrotor_control_config::{CascadePidConfig, DelaySynchronizationConfig, ReferenceConfig};
pub use sensing::SensingConfig;
pub use simulation_settings::SimulationSettings;
pub use target_fencing_config::{MarginOn, TargetFencingConfig};
