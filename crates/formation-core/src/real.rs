//! The one scalar bound of the crate.

use nalgebra::RealField;

/// A real scalar the controllers run on: `f32` in firmware, `f64` in the simulator.
pub trait Real: RealField + Copy {}

impl<T: RealField + Copy> Real for T {}
