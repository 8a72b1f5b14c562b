//! The bottom of the simulator: a drone's controller as the simulator drives it, what one
//! tick produced, and the safety statistics every layer above reads.

pub mod agent_controller;
pub mod safety_stats;
pub mod tick_record;

pub use agent_controller::AgentController;
pub use safety_stats::{InfeasibleEvent, SafetyStats};
pub use tick_record::{TickRecord, fill_record};
