//! What the world does to each drone: external forces and the wind at its position.

use formation_core::Vec3;

/// The disturbances acting on drone `agent` at time `t`.
pub trait Environment: Sync {
    /// explicit external force [N] (inertial frame)
    fn force(&self, agent: usize, t: f64) -> Vec3<f64>;
    /// wind velocity at the drone [m/s]
    fn wind(&self, agent: usize, t: f64) -> Vec3<f64>;
    /// The part of the force that is the same for every agent at `t`, where the environment
    /// splits its force so (then `force_beside(agent, t, &common)` is `force(agent, t)` bit
    /// for bit): a swarm evaluates it once per instant instead of once per agent.
    fn common_force(&self, _t: f64) -> Option<Vec3<f64>> {
        None
    }
    /// `force(agent, t)` from the common part `common_force(t)`.
    fn force_beside(&self, agent: usize, t: f64, _common: &Vec3<f64>) -> Vec3<f64> {
        self.force(agent, t)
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

impl Environment for crate::world::Disturbances {
    fn force(&self, agent: usize, t: f64) -> Vec3<f64> {
        crate::world::Disturbances::force(self, agent, t)
    }

    fn wind(&self, agent: usize, t: f64) -> Vec3<f64> {
        crate::world::Disturbances::wind(self, agent, t)
    }

    fn common_force(&self, t: f64) -> Option<Vec3<f64>> {
        Some(crate::world::Disturbances::common_force(self, t))
    }

    fn force_beside(&self, agent: usize, t: f64, common: &Vec3<f64>) -> Vec3<f64> {
        crate::world::Disturbances::force_beside(self, agent, t, *common)
    }
}
