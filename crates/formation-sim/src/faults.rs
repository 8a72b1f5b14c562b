//! Faults as scenario features (`[[faults]]`, docs/faults.md): what a run does with each
//! kind. The network carries the link faults (`network::link_faults`); this module holds
//! what the control step applies (broken readings, a lost controller), the seeded streams
//! they draw from (`fault_streams`, with `fault_window` at the bottom layer, where the
//! network reads them too) and the events they leave in the summary.

pub mod commands;
pub mod plan;
pub mod readings;

pub use commands::ControllerDropouts;
pub use plan::FaultRun;
pub use readings::ReadingFaults;

pub use crate::fault_streams as streams;
pub use crate::fault_window as window;
