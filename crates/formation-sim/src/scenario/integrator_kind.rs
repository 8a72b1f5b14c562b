//! `[simulation] integrator`: which integrator advances the plant.

use serde::{Deserialize, Serialize};

/// Which integrator advances the plant (the scenario's `[simulation] integrator`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// classic fixed-step Runge-Kutta 4 with `physics_substeps` steps per control period
    #[default]
    Rk4,
    /// adaptive Dormand-Prince 5(4) with `rtol`/`atol`: for stiff barrier encounters
    Dopri5,
}
