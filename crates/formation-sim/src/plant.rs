//! Vehicle dynamics: one state vector for the whole swarm (and its payload, where there is one).

pub(crate) mod agent_rk4;
pub mod any_plant;
pub mod attitude_angles;
pub mod double_integrator;
pub mod environment;
pub mod fixed_wing_load_factor;
pub mod fixed_wing_point_mass;
pub mod kinematic_fixed_wing;
pub mod quadrotor;
pub mod quadrotor_slung_load;
pub mod slung_load_reading;
pub mod swarm;

use formation_core::{Actuation, OwnState, Vec3};

pub use any_plant::AnyPlant;
pub use attitude_angles::AttitudeAngles;
pub use double_integrator::DoubleIntegrator;
pub use environment::{CalmAir, Environment};
pub use fixed_wing_load_factor::FixedWingLoadFactor;
pub use fixed_wing_point_mass::FixedWingPointMass;
pub use kinematic_fixed_wing::{KinematicFixedWing, LIMIT_NAMES, LimitActivity};
pub use quadrotor::Quadrotor;
pub use quadrotor_slung_load::QuadrotorSlungLoad;
pub use swarm::{AgentModel, Swarm};

/// Why a plant state cannot be integrated further.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantFault {
    /// the agent concerned
    pub agent: usize,
    /// what went wrong, for the user
    pub reason: String,
}

/// The dynamics the simulator integrates.
///
/// `derivative` is evaluated at every Runge-Kutta stage with the inputs held (zero-order
/// hold over the control period); it must not allocate.
pub trait Plant: Send + Sync {
    /// Number of drones.
    fn agent_count(&self) -> usize;
    /// Length of the state vector.
    fn state_len(&self) -> usize;
    /// The initial state.
    fn initial_state(&self) -> Vec<f64>;
    /// `dx/dt` at `(t, x)` for the held inputs, in the environment `env`.
    fn derivative<E: Environment>(&self, t: f64, x: &[f64], inputs: &[Actuation<f64>], env: &E, dx: &mut [f64]);
    /// What drone `i`'s navigation system reports of itself.
    fn own_state(&self, x: &[f64], i: usize) -> OwnState<f64>;
    /// The force [N] acting on drone `i` that its on-board model does not know
    /// (explicit disturbances plus the aerodynamic effect of wind): the truth an observer estimates.
    fn unknown_force<E: Environment>(&self, t: f64, x: &[f64], i: usize, input: &Actuation<f64>, env: &E) -> Vec3<f64>;
    /// Checks that the state is inside the model's valid envelope.
    fn check(&self, x: &[f64]) -> Result<(), PlantFault>;
    /// One classic RK4 step of `h` from `t` for every agent on its own, in one pass,
    /// where no agent's derivative reads another's state (the agents do not couple): the
    /// numbers of [`crate::integrate::Rk4`]'s four swarm-wide stages, bit for bit. `false`,
    /// with `x` untouched, where the plant couples its agents (the slung load): the
    /// integrator then takes the swarm-wide stages.
    fn rk4_step_per_agent<E: Environment>(
        &self,
        _t: f64,
        _x: &mut [f64],
        _inputs: &[Actuation<f64>],
        _env: &E,
        _h: f64,
    ) -> bool {
        false
    }
    /// Short name for logs.
    fn name(&self) -> &'static str;
    /// What [`Plant::own_state`]'s attitude holds.
    fn attitude_angles(&self) -> AttitudeAngles {
        AttitudeAngles::Body
    }
    /// Which actuator limits act on drone `i` now (plants with Table-1-style limits only).
    fn limit_activity<E: Environment>(
        &self,
        _t: f64,
        _x: &[f64],
        _i: usize,
        _input: &Actuation<f64>,
        _env: &E,
    ) -> Option<LimitActivity> {
        None
    }
}
