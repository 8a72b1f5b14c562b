//! The plant a scenario asks for, as one concrete type the simulator can hold.

use formation_core::{Actuation, OwnState, Vec3};

use super::{
    DoubleIntegrator, Environment, FixedWingPointMass, KinematicFixedWing, LimitActivity, Plant, PlantFault, Quadrotor,
    Swarm,
};
use crate::scenario::{PlantConfig, Scenario};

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

impl AnyPlant {
    /// The plant of a validated scenario.
    pub fn from_scenario(s: &Scenario) -> Self {
        match &s.plant {
            PlantConfig::FixedWingPointMass(c) => AnyPlant::FixedWing(Swarm::new(
                s.agents
                    .iter()
                    .map(|a| FixedWingPointMass {
                        airframe: c.airframe(a.mass),
                        position: a.initial_position(),
                        velocity: a.initial_velocity(),
                        min_speed: c.min_speed,
                        max_speed: c.max_speed,
                    })
                    .collect(),
            )),
            PlantConfig::DoubleIntegrator(c) => AnyPlant::DoubleIntegrator(Swarm::new(
                s.agents
                    .iter()
                    .map(|a| DoubleIntegrator {
                        mass: a.mass,
                        position: a.initial_position(),
                        velocity: a.initial_velocity(),
                        max_speed: c.max_speed,
                    })
                    .collect(),
            )),
            PlantConfig::Quadrotor(c) => {
                AnyPlant::Quadrotor(Swarm::new(s.agents.iter().map(|a| c.quadrotor(a)).collect()))
            }
            PlantConfig::KinematicFixedWing(limits) => AnyPlant::Kinematic(Swarm::new(
                s.agents
                    .iter()
                    .map(|a| KinematicFixedWing {
                        limits: *limits,
                        position: a.initial_position(),
                        kinematics: a.initial_kinematics(),
                    })
                    .collect(),
            )),
            PlantConfig::QuadrotorSlungLoad(c) => AnyPlant::SlungLoad(Box::new(super::QuadrotorSlungLoad::new(
                (**c).clone(),
                s.agents
                    .iter()
                    .map(|a| super::quadrotor_slung_load::SlungDrone {
                        mass: a.mass,
                        position: a.initial_position(),
                        velocity: a.initial_velocity(),
                    })
                    .collect(),
            ))),
            PlantConfig::FixedWingLoadFactor(c) => AnyPlant::LoadFactor(Swarm::new(
                s.agents
                    .iter()
                    .map(|a| super::FixedWingLoadFactor {
                        model: c.model(a.mass),
                        position: a.initial_position(),
                        velocity: a.initial_velocity(),
                        stall_speed: c.stall_speed,
                        max_speed: c.max_speed,
                    })
                    .collect(),
            )),
        }
    }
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
