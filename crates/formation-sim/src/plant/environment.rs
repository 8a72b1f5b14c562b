//! What the world does to each drone: external forces and the wind at its position.

use formation_core::Vec3;

/// The disturbances acting on drone `agent` at time `t`.
pub trait Environment: Sync {
    /// explicit external force [N] (inertial frame)
    fn force(&self, agent: usize, t: f64) -> Vec3<f64>;
    /// wind velocity at the drone [m/s]
    fn wind(&self, agent: usize, t: f64) -> Vec3<f64>;
    /// `force(agent, t)`, bit for bit, where it is the same for every agent at `t`: a
    /// swarm then evaluates it (its sines) once per instant instead of once per agent.
    fn uniform_force(&self, _t: f64) -> Option<Vec3<f64>> {
        None
    }
    /// `wind(agent, t)`, bit for bit, where it is the same for every agent at `t`.
    fn uniform_wind(&self, _t: f64) -> Option<Vec3<f64>> {
        None
    }
}

/// No force, no wind.
#[derive(Clone, Copy, Debug, Default)]
pub struct CalmAir;

impl Environment for CalmAir {
    fn force(&self, _agent: usize, _t: f64) -> Vec3<f64> {
        Vec3::zeros()
    }

    fn wind(&self, _agent: usize, _t: f64) -> Vec3<f64> {
        Vec3::zeros()
    }
}
