//! # formation-sim
//!
//! The simulator around `formation-core`: plants, the world (wind, gusts, obstacles),
//! the communication network (delays, loss, topology), integration, metrics, claims,
//! and MCAP recording. Every drone runs its own `formation-core` controller and sees
//! only what that drone would: its state, the messages that reached it, its sensors.

pub mod config_error;
pub mod record;
pub mod rng;

pub use config_error::ConfigError;
