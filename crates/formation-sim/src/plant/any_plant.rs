//! The plant a scenario asks for, as one concrete type the simulator can hold.

use formation_core::{Actuation, OwnState, Vec3};

use super::{
    DoubleIntegrator, Environment, FixedWingPointMass, KinematicFixedWing, LimitActivity, Plant, PlantFault, Quadrotor,
    Swarm,
};

/// Every plant the scenarios can name.
#[derive(Clone, Debug)]
pub enum AnyPlant {
    /// P0's fixed-wing point masses
    FixedWing(Swarm<FixedWingPointMass>),
    /// the double integrators of the proofs
    DoubleIntegrator(Swarm<DoubleIntegrator>),
    /// P2, P4: quadrotor rigid bodies
    Quadrotor(Swarm<Quadrotor>),
    /// P1's kinematic fixed-wing with lags and Table 1 limits
    Kinematic(Swarm<KinematicFixedWing>),
    /// P2: quadrotors carrying a slung load (coupled by the Udwadia-Kalaba equation)
    SlungLoad(Box<super::QuadrotorSlungLoad>),
    /// P3's fixed-wing with thrust, load factor and bank
    LoadFactor(Swarm<super::FixedWingLoadFactor>),
}

macro_rules! each {
    ($self:ident, $p:ident => $e:expr) => {
        match $self {
            AnyPlant::FixedWing($p) => $e,
            AnyPlant::DoubleIntegrator($p) => $e,
            AnyPlant::Quadrotor($p) => $e,
            AnyPlant::Kinematic($p) => $e,
            AnyPlant::SlungLoad($p) => $e,
            AnyPlant::LoadFactor($p) => $e,
        }
    };
}

impl Plant for AnyPlant {
    fn agent_count(&self) -> usize {
        each!(self, p => p.agent_count())
    }
    fn state_len(&self) -> usize {
        each!(self, p => p.state_len())
    }
    fn initial_state(&self) -> Vec<f64> {
        each!(self, p => p.initial_state())
    }
    fn derivative<E: Environment>(&self, t: f64, x: &[f64], inputs: &[Actuation<f64>], env: &E, dx: &mut [f64]) {
        each!(self, p => p.derivative(t, x, inputs, env, dx))
    }
    fn rk4_step_per_agent<E: Environment>(
        &self,
        t: f64,
        x: &mut [f64],
        inputs: &[Actuation<f64>],
        env: &E,
        h: f64,
    ) -> bool {
        each!(self, p => p.rk4_step_per_agent(t, x, inputs, env, h))
    }
    fn own_state(&self, x: &[f64], i: usize) -> OwnState<f64> {
        each!(self, p => p.own_state(x, i))
    }
    fn unknown_force<E: Environment>(&self, t: f64, x: &[f64], i: usize, input: &Actuation<f64>, env: &E) -> Vec3<f64> {
        each!(self, p => p.unknown_force(t, x, i, input, env))
    }
    fn check(&self, x: &[f64]) -> Result<(), PlantFault> {
        each!(self, p => p.check(x))
    }
    fn name(&self) -> &'static str {
        each!(self, p => p.name())
    }
    fn attitude_angles(&self) -> super::AttitudeAngles {
        each!(self, p => p.attitude_angles())
    }
    fn limit_activity<E: Environment>(
        &self,
        t: f64,
        x: &[f64],
        i: usize,
        input: &Actuation<f64>,
        env: &E,
    ) -> Option<LimitActivity> {
        each!(self, p => p.limit_activity(t, x, i, input, env))
    }
}
