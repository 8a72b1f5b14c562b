//! Signal blocks with fixed memory: delays and schedules a no-alloc controller can hold.

pub mod delay_line;
pub mod schedule;

pub use delay_line::{DelayLine, delay_samples};
pub use schedule::{SCHEDULE_CAPACITY, Schedule};
