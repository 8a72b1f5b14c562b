//! State and disturbance observers.

pub mod eso;

pub use eso::{Eso, EsoGainForm, EsoParams};
