//! Whole runs recorded for the papers' tables and figures: P1's tracking traces (Table 4),
//! P2's slung-load traces, P4's loop-delay sweep. Each builds and steps its own `Simulation`.

pub mod delay_sweep;
pub mod slung_load_trace;
pub mod tracking;

pub use delay_sweep::{SweepPoint, delay_sweep, first_unstable};
pub use slung_load_trace::{SlungLoadTrace, record_slung_load, record_slung_load_with};
pub use tracking::{Table4Row, TrackingTrace, record_tracking};
