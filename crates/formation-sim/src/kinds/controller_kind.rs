//! A controller kind: everything the simulator needs of one `[controller.<name>]` section,
//! so that adding a controller (ours or a user's) touches one file and one registry line.

use formation_core::formation::load_trajectory::LoadTrajectoryParams;

use super::figure_set::FigureSet;
use crate::ConfigError;
use crate::agent::AgentController;
use crate::safety::FilteredController;
use crate::safety::safety_config::ResolvedSafety;
use crate::scenario::target_config::TargetConfig;
use crate::scenario::{AgentConfig, LeaderConfig, PlantConfig, Scenario};

/// What one drone's controller is built from: its own data and the few shared facts a
/// law needs (never the whole scenario).
#[derive(Clone, Copy, Debug)]
pub struct AgentContext<'a> {
    /// the drone's index
    pub index: usize,
    /// every drone of the scenario (a law may need the team's size or offsets)
    pub agents: &'a [AgentConfig],
    /// the simulated vehicle
    pub plant: &'a PlantConfig,
    /// control period [s]
    pub period: f64,
    /// the virtual leader, where the scenario has one (P1)
    pub leader: Option<&'a LeaderConfig>,
    /// the target, where the scenario has one (P3)
    pub target: Option<&'a TargetConfig>,
    /// this controller's table key (`controller.<name>`), for errors
    pub key: &'a str,
}

impl AgentContext<'_> {
    /// This drone's configuration.
    pub fn agent(&self) -> &AgentConfig {
        &self.agents[self.index]
    }
}

/// One controller kind. Shipped kinds are the `ControllerConfig` sections; a user's kind is
/// registered with [`super::register_controller`] and read from its own TOML table.
pub trait ControllerKind: Send + Sync {
    /// The section's name (`[controller.<name>]`), also used in logs.
    fn name(&self) -> &str;

    /// Drone `ctx.index`'s controller; parameter errors name their key from the document root.
    fn build(&self, ctx: &AgentContext<'_>) -> Result<Box<dyn AgentController>, ConfigError>;

    /// Drone `ctx.index`'s controller behind the CBF filter of `[safety]` (resolved for this
    /// kind on this plant). The default filters the command the controller outputs; a kind
    /// whose law can take the filter inside its tick overrides this.
    fn build_filtered(
        &self,
        ctx: &AgentContext<'_>,
        settings: ResolvedSafety,
    ) -> Result<Box<dyn AgentController>, ConfigError> {
        let inner = self.build(ctx)?;
        let filtered = FilteredController::new(inner, ctx.index, ctx.agent().mass, settings)
            .map_err(crate::safety::safety_param_error)?;
        Ok(Box::new(filtered))
    }

    /// The unit of the controller's effort (`Controller::effort`).
    fn effort_unit(&self) -> &'static str {
        "m/s^2"
    }

    /// The separation the controller itself keeps between drones, if it has one [m].
    fn safety_distance(&self) -> Option<f64> {
        None
    }

    /// The bound on the controller's effort, if it has one.
    fn command_limit(&self) -> Option<f64> {
        None
    }

    /// Whether the controller's guarantees need a strongly connected graph.
    fn needs_strong_connectivity(&self) -> bool {
        false
    }

    /// Whether the controller follows P1's virtual leader (needs `[leader]`).
    fn follows_leader(&self) -> bool {
        false
    }

    /// Where the safety filter acts on this kind's command.
    fn filter_point(&self) -> FilterPoint {
        FilterPoint::Output
    }

    /// The distance below which two drones may not start [m]: closer, the controller's
    /// separation claims mean nothing. The default is [`Self::safety_distance`].
    fn start_separation(&self) -> Option<f64> {
        self.safety_distance()
    }

    /// The radius of each drone's body that must start clear of every obstacle [m].
    fn body_radius(&self) -> f64 {
        0.0
    }

    /// The range within which the controller senses neighbours and obstacles, where the
    /// controller sets it [m] (otherwise `[sensing]`'s).
    fn sensing_range(&self) -> Option<f64> {
        None
    }

    /// The factor about its centre by which every obstacle is enlarged in the readings the
    /// controller senses (1: the obstacles as given; the true shapes always judge the run).
    fn obstacle_inflation(&self) -> f64 {
        1.0
    }

    /// The load trajectory the controller carries a slung load along, if it carries one.
    fn load_reference(&self) -> Option<LoadTrajectoryParams<f64>> {
        None
    }

    /// The paper figures `formation report` draws for this kind's runs.
    fn figures(&self) -> FigureSet {
        FigureSet::None
    }

    /// The kind's checks against the other sections of `s` (what it needs of them), errors
    /// keyed from the document root.
    fn check(&self, _s: &Scenario) -> Result<(), ConfigError> {
        Ok(())
    }
}

/// Where the CBF filter acts on a kind's command (docs/safety.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FilterPoint {
    /// the force or acceleration the controller outputs, filtered after its tick
    Output,
    /// P0's wind-axis force on the fixed-wing point mass; `around_trim`: the force bound
    /// applies to the manoeuvre beyond trim, not to the total force
    WindAxisForce {
        /// `saturation_scope = "manoeuvre"`
        around_trim: bool,
    },
    /// the desired acceleration of P1's laws, before their lag inversion
    KinematicAcceleration,
    /// the desired acceleration of P4's position loop
    QuadrotorAcceleration {
        /// the law's largest tilt reference [deg]
        max_tilt_deg: f64,
        /// the attitude loop's rate: the smaller roll/pitch angle gain [1/s]
        attitude_rate: f64,
    },
    /// the desired acceleration of P2's transport law
    SlungLoadAcceleration {
        /// the law's largest tilt reference [deg]
        max_tilt_deg: f64,
    },
}
