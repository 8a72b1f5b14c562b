//! # formation-sim
//!
//! The simulator around `formation-core`: plants, the world (wind, gusts, obstacles),
//! the communication network (delays, loss, topology), integration, metrics, claims,
//! and MCAP recording. Every drone runs its own `formation-core` controller and sees
//! only what that drone would: its state, the messages that reached it, its sensors.

// the tests' grid swarm (`scenario::grid_swarm`) names this crate as its users do
#[cfg(test)]
extern crate self as formation_sim;

pub mod agent;
pub mod campaign;
pub mod claims;
pub mod compare;
pub mod compare_slung_load;
pub mod comparison;
pub mod config_error;
pub mod dmpc;
pub mod error;
pub mod fault_streams;
pub mod fault_window;
pub mod faults;
pub mod firmware_link;
pub mod gust;
pub mod integrate;
pub mod kinds;
pub mod memory_estimate;
pub mod metrics;
pub mod network;
pub mod plant;
pub mod record;
pub mod report;
pub mod rng;
pub mod run_event;
pub mod run_id;
pub mod run_status;
pub mod run_traces;
pub mod safety;
pub mod scenario;
pub mod scenario_check;
pub mod simulation;
pub mod spatial;
pub mod summary;
pub mod world;

pub use config_error::ConfigError;
pub use error::SimError;
pub use run_status::{RunState, RunStatus};
pub use scenario::{Scenario, ScenarioError};
pub use simulation::{AgentObservation, RunOptions, Simulation};
pub use summary::Summary;
