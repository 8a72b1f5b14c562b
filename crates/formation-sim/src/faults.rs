//! Faults as scenario features (`[[faults]]`, docs/faults.md): what a run does with each
//! kind. The network carries the link faults (`network::link_faults`); this module holds
//! what the control step applies (broken readings, a lost controller), the seeded streams
//! they draw from and the events they leave in the summary.

pub mod commands;
pub mod plan;
pub mod readings;
pub mod streams;
pub mod window;

pub use commands::ControllerDropouts;
pub use plan::FaultRun;
pub use readings::ReadingFaults;
