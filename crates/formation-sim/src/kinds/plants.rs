//! The shipped plant kinds, one `PlantKind` each: P0's fixed-wing point mass, the proofs'
//! double integrator, the quadrotor (P2, P4), P1's kinematic fixed-wing, P2's quadrotors with
//! a slung load and P3's fixed-wing with thrust, load factor and bank.

use formation_core::model::KinematicLimits;

use super::command_box::{self, CommandBounds};
use super::plant_checks;
use super::plant_kind::{CompareTable, PlantKind};
use crate::ConfigError;
use crate::plant::quadrotor_slung_load::SlungDrone;
use crate::plant::{
    AnyPlant, DoubleIntegrator, FixedWingLoadFactor, FixedWingPointMass, KinematicFixedWing, QuadrotorSlungLoad, Swarm,
};
use crate::scenario::slung_load_config::SlungLoadPlantConfig;
use crate::scenario::{
    AgentConfig, DoubleIntegratorConfig, FixedWingConfig, FixedWingLoadFactorConfig, PlantConfig, QuadrotorConfig,
    Scenario,
};

/// The kind of `plant` (the one place that lists the plant kinds).
pub fn plant_kind(plant: &PlantConfig) -> &dyn PlantKind {
    match plant {
        PlantConfig::FixedWingPointMass(c) => c,
        PlantConfig::DoubleIntegrator(c) => c,
        PlantConfig::Quadrotor(c) => c,
        PlantConfig::KinematicFixedWing(c) => c,
        PlantConfig::QuadrotorSlungLoad(c) => c.as_ref(),
        PlantConfig::FixedWingLoadFactor(c) => c,
    }
}

/// The plant of a validated scenario, through its kind.
pub fn build_plant(s: &Scenario) -> AnyPlant {
    plant_kind(&s.plant).build(&s.agents)
}

impl PlantKind for FixedWingConfig {
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant {
        AnyPlant::FixedWing(Swarm::new(
            agents
                .iter()
                .map(|a| FixedWingPointMass {
                    airframe: self.airframe(a.mass),
                    position: a.initial_position(),
                    velocity: a.initial_velocity(),
                    min_speed: self.min_speed,
                    max_speed: self.max_speed,
                })
                .collect(),
        ))
    }

    fn command_box(&self, agent: &AgentConfig, force_limit: Option<f64>) -> Option<CommandBounds> {
        Some(command_box::fixed_wing(self, agent, force_limit))
    }

    fn check(&self, s: &Scenario) -> Result<(), ConfigError> {
        plant_checks::fixed_wing(self, s)
    }
}

impl PlantKind for DoubleIntegratorConfig {
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant {
        AnyPlant::DoubleIntegrator(Swarm::new(
            agents
                .iter()
                .map(|a| DoubleIntegrator {
                    mass: a.mass,
                    position: a.initial_position(),
                    velocity: a.initial_velocity(),
                    max_speed: self.max_speed,
                })
                .collect(),
        ))
    }

    fn command_box(&self, agent: &AgentConfig, force_limit: Option<f64>) -> Option<CommandBounds> {
        Some(command_box::double_integrator(self, agent, force_limit))
    }

    fn check(&self, s: &Scenario) -> Result<(), ConfigError> {
        plant_checks::double_integrator(self, s)
    }
}

impl PlantKind for QuadrotorConfig {
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant {
        AnyPlant::Quadrotor(Swarm::new(agents.iter().map(|a| self.quadrotor(a)).collect()))
    }

    fn command_box(&self, agent: &AgentConfig, _force_limit: Option<f64>) -> Option<CommandBounds> {
        Some(command_box::quadrotor(self, agent))
    }

    fn check(&self, s: &Scenario) -> Result<(), ConfigError> {
        plant_checks::quadrotor(self, s)
    }
}

impl PlantKind for KinematicLimits<f64> {
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant {
        AnyPlant::Kinematic(Swarm::new(
            agents
                .iter()
                .map(|a| KinematicFixedWing {
                    limits: *self,
                    position: a.initial_position(),
                    kinematics: a.initial_kinematics(),
                })
                .collect(),
        ))
    }

    fn kinematic_limits(&self) -> Option<KinematicLimits<f64>> {
        Some(*self)
    }

    fn command_box(&self, _agent: &AgentConfig, _force_limit: Option<f64>) -> Option<CommandBounds> {
        Some(command_box::kinematic(self))
    }

    fn check(&self, s: &Scenario) -> Result<(), ConfigError> {
        plant_checks::kinematic(self, s)
    }
}

impl PlantKind for SlungLoadPlantConfig {
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant {
        let drones = agents
            .iter()
            .map(|a| SlungDrone { mass: a.mass, position: a.initial_position(), velocity: a.initial_velocity() })
            .collect();
        AnyPlant::SlungLoad(Box::new(QuadrotorSlungLoad::new(self.clone(), drones)))
    }

    fn compare_table(&self) -> CompareTable {
        CompareTable::SlungLoad
    }

    fn cable_length(&self) -> Option<f64> {
        Some(self.cable_length)
    }

    fn check(&self, s: &Scenario) -> Result<(), ConfigError> {
        plant_checks::slung_load(self, s)
    }
}

impl PlantKind for FixedWingLoadFactorConfig {
    fn build(&self, agents: &[AgentConfig]) -> AnyPlant {
        AnyPlant::LoadFactor(Swarm::new(
            agents
                .iter()
                .map(|a| FixedWingLoadFactor {
                    model: self.model(a.mass),
                    position: a.initial_position(),
                    velocity: a.initial_velocity(),
                    stall_speed: self.stall_speed,
                    max_speed: self.max_speed,
                })
                .collect(),
        ))
    }

    fn input_bounds(&self) -> Option<([f64; 2], [f64; 2], f64)> {
        Some((self.thrust, self.load_factor, self.bank_deg.to_radians()))
    }

    fn speed_envelope(&self) -> Option<([f64; 2], [f64; 2])> {
        Some((self.speed, [self.path_angle_deg[0].to_radians(), self.path_angle_deg[1].to_radians()]))
    }

    fn check(&self, s: &Scenario) -> Result<(), ConfigError> {
        plant_checks::load_factor(self, s)
    }
}
