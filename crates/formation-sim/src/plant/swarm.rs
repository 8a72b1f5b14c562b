//! A swarm of independent vehicles: the state is the concatenation of the agents' states.

use formation_core::{Actuation, OwnState, Vec3};
use rayon::prelude::*;

use super::agent_rk4::{MAX_AGENT_STATE, rk4_step_of_one_agent, stage_times};
use super::environment::total_force;
use super::kinematic_fixed_wing::LimitActivity;
use super::{AttitudeAngles, Environment, Plant, PlantFault};

/// The dynamics of one vehicle that does not interact physically with the others.
pub trait AgentModel: Send + Sync {
    /// Length of one agent's state.
    const STATE_LEN: usize;
    /// Short name for logs.
    const NAME: &'static str;
    /// What [`AgentModel::own_state`]'s attitude holds.
    const ATTITUDE: AttitudeAngles = AttitudeAngles::Body;
    /// The agent's initial state (`STATE_LEN` values).
    fn initial_state(&self) -> Vec<f64>;
    /// `dx/dt` of this agent for the held input, external force [N] and wind [m/s].
    fn derivative(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>, wind: Vec3<f64>, dx: &mut [f64]);
    /// The agent's navigation state.
    fn own_state(&self, x: &[f64]) -> OwnState<f64>;
    /// The agent's velocity [m/s], needed at every Runge-Kutta stage where a wind-axis force
    /// acts (override where `own_state` computes more than the velocity).
    fn velocity(&self, x: &[f64]) -> Vec3<f64> {
        self.own_state(x).velocity
    }
    /// Force [N] not in the on-board model: `force` plus the effect of `wind`.
    fn unknown_force(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>, wind: Vec3<f64>) -> Vec3<f64>;
    /// Why this state is outside the model's envelope, if it is.
    fn fault(&self, x: &[f64]) -> Option<String>;
    /// Which actuator limits act at this state and input, for plants that have them.
    fn limits(&self, _x: &[f64], _input: &Actuation<f64>, _force: Vec3<f64>) -> Option<LimitActivity> {
        None
    }
}

/// The inertial force on agent `i` at state `xi` and time `t` (wind-axis forces turned with its velocity).
fn force_on<M: AgentModel, E: Environment>(agent: &M, xi: &[f64], env: &E, i: usize, t: f64) -> Vec3<f64> {
    total_force(env, i, t, || agent.velocity(xi))
}

/// From this many agents the derivative is evaluated across all cores.
const PARALLEL_MIN_AGENTS: usize = 256;

/// Agents per rayon task.
const AGENTS_PER_TASK: usize = 128;

/// Independent agents of one model.
#[derive(Clone, Debug)]
pub struct Swarm<M: AgentModel> {
    agents: Vec<M>,
}

impl<M: AgentModel> Swarm<M> {
    /// A swarm of the given agents.
    pub fn new(agents: Vec<M>) -> Self {
        Self { agents }
    }

    /// The agents' models.
    pub fn agents(&self) -> &[M] {
        &self.agents
    }
}

impl<M: AgentModel> Plant for Swarm<M> {
    fn agent_count(&self) -> usize {
        self.agents.len()
    }

    fn state_len(&self) -> usize {
        self.agents.len() * M::STATE_LEN
    }

    fn initial_state(&self) -> Vec<f64> {
        self.agents.iter().flat_map(|a| a.initial_state()).collect()
    }

    fn derivative<E: Environment>(&self, t: f64, x: &[f64], inputs: &[Actuation<f64>], env: &E, dx: &mut [f64]) {
        let n = M::STATE_LEN;
        // a force or wind the same for all agents (its sines) once for the swarm
        let env = &AtInstant::new(env, t);
        if self.agents.len() >= PARALLEL_MIN_AGENTS {
            // each agent's derivative reads only its own state: the same numbers on any thread
            self.agents
                .par_iter()
                .zip(x.par_chunks_exact(n))
                .zip(dx.par_chunks_exact_mut(n))
                .enumerate()
                .with_min_len(AGENTS_PER_TASK)
                .for_each(|(i, ((agent, xi), dxi))| {
                    agent.derivative(xi, &inputs[i], force_on(agent, xi, env, i, t), env.wind(i, t), dxi)
                });
            return;
        }
        for (i, ((agent, xi), dxi)) in self.agents.iter().zip(x.chunks_exact(n)).zip(dx.chunks_exact_mut(n)).enumerate()
        {
            agent.derivative(xi, &inputs[i], force_on(agent, xi, env, i, t), env.wind(i, t), dxi);
        }
    }

    fn rk4_step_per_agent<E: Environment>(
        &self,
        t: f64,
        x: &mut [f64],
        inputs: &[Actuation<f64>],
        env: &E,
        h: f64,
    ) -> bool {
        let n = M::STATE_LEN;
        if n > MAX_AGENT_STATE || x.len() != self.agents.len() * n || inputs.len() < self.agents.len() {
            return false;
        }
        // the environment held at each stage time, as `derivative` holds it per stage
        let times = stage_times(t, h);
        let envs = times.map(|s| AtInstant::new(env, s));
        let step = |(i, (agent, xi)): (usize, (&M, &mut [f64]))| {
            rk4_step_of_one_agent(xi, h, |stage, xs, dx| {
                let (e, s) = (&envs[stage], times[stage]);
                agent.derivative(xs, &inputs[i], force_on(agent, xs, e, i, s), e.wind(i, s), dx)
            })
        };
        if self.agents.len() >= PARALLEL_MIN_AGENTS {
            // each agent's step reads only its own state: the same numbers on any thread
            self.agents
                .par_iter()
                .zip(x.par_chunks_exact_mut(n))
                .enumerate()
                .with_min_len(AGENTS_PER_TASK)
                .for_each(step);
        } else {
            self.agents.iter().zip(x.chunks_exact_mut(n)).enumerate().for_each(step);
        }
        true
    }

    fn own_state(&self, x: &[f64], i: usize) -> OwnState<f64> {
        let n = M::STATE_LEN;
        self.agents[i].own_state(&x[i * n..(i + 1) * n])
    }

    fn unknown_force<E: Environment>(&self, t: f64, x: &[f64], i: usize, input: &Actuation<f64>, env: &E) -> Vec3<f64> {
        let n = M::STATE_LEN;
        let xi = &x[i * n..(i + 1) * n];
        self.agents[i].unknown_force(xi, input, force_on(&self.agents[i], xi, env, i, t), env.wind(i, t))
    }

    fn check(&self, x: &[f64]) -> Result<(), PlantFault> {
        let n = M::STATE_LEN;
        // large swarms: the first faulty agent found across all cores, its fault told below
        let first = if self.agents.len() >= PARALLEL_MIN_AGENTS {
            let faulty = |(model, xi): (&M, &[f64])| xi.iter().any(|v| !v.is_finite()) || model.fault(xi).is_some();
            let chunk = |(models, xs): (&[M], &[f64])| models.iter().zip(xs.chunks_exact(n)).any(faulty);
            let chunks = self.agents.par_chunks(AGENTS_PER_TASK).zip(x.par_chunks(n * AGENTS_PER_TASK));
            match chunks.position_first(chunk) {
                Some(c) => c * AGENTS_PER_TASK,
                None => return Ok(()),
            }
        } else {
            0
        };
        for (agent, (model, xi)) in self.agents.iter().zip(x.chunks_exact(n)).enumerate().skip(first) {
            if let Some(i) = xi.iter().position(|v| !v.is_finite()) {
                return Err(PlantFault { agent, reason: format!("state component {i} is not finite ({})", xi[i]) });
            }
            if let Some(reason) = model.fault(xi) {
                return Err(PlantFault { agent, reason });
            }
        }
        Ok(())
    }

    fn name(&self) -> &'static str {
        M::NAME
    }
    fn attitude_angles(&self) -> AttitudeAngles {
        M::ATTITUDE
    }

    fn limit_activity<E: Environment>(
        &self,
        t: f64,
        x: &[f64],
        i: usize,
        input: &Actuation<f64>,
        env: &E,
    ) -> Option<LimitActivity> {
        let n = M::STATE_LEN;
        let xi = &x[i * n..(i + 1) * n];
        self.agents[i].limits(xi, input, force_on(&self.agents[i], xi, env, i, t))
    }
}

/// An environment held at `t`: where its force or wind is the same for every agent at `t`
/// (see [`Environment::uniform_force`]), it is evaluated once, and every agent of the swarm
/// gets the value `env` would give it, bit for bit.
pub(crate) struct AtInstant<'a, E: Environment> {
    env: &'a E,
    t: f64,
    force: Option<Vec3<f64>>,
    wind: Option<Vec3<f64>>,
}

impl<'a, E: Environment> AtInstant<'a, E> {
    /// `env` held at `t` [s].
    pub(crate) fn new(env: &'a E, t: f64) -> Self {
        Self { env, t, force: env.uniform_force(t), wind: env.uniform_wind(t) }
    }
}

impl<E: Environment> Environment for AtInstant<'_, E> {
    fn force(&self, agent: usize, t: f64) -> Vec3<f64> {
        match self.force {
            Some(f) if t.to_bits() == self.t.to_bits() => f,
            _ => self.env.force(agent, t),
        }
    }

    fn wind(&self, agent: usize, t: f64) -> Vec3<f64> {
        match self.wind {
            Some(w) if t.to_bits() == self.t.to_bits() => w,
            _ => self.env.wind(agent, t),
        }
    }

    fn wind_axis_force(&self, agent: usize, t: f64) -> Option<Vec3<f64>> {
        self.env.wind_axis_force(agent, t)
    }

    fn uniform_force(&self, t: f64) -> Option<Vec3<f64>> {
        if t.to_bits() == self.t.to_bits() { self.force } else { self.env.uniform_force(t) }
    }

    fn uniform_wind(&self, t: f64) -> Option<Vec3<f64>> {
        if t.to_bits() == self.t.to_bits() { self.wind } else { self.env.uniform_wind(t) }
    }
}

/// The state `[p, v]` of a point mass.
pub fn point_mass_state(position: &Vec3<f64>, velocity: &Vec3<f64>) -> Vec<f64> {
    vec![position.x, position.y, position.z, velocity.x, velocity.y, velocity.z]
}

/// What a fixed-wing point mass `x = [p, v]` reports of itself: attitude `(0, gamma, chi)`
/// with the path angle `gamma = asin(v_z/|v|)` and heading `chi = atan2(v_y, v_x)` (P0, P3).
pub fn fixed_wing_own_state(x: &[f64]) -> OwnState<f64> {
    let v = Vec3::new(x[3], x[4], x[5]);
    let speed = v.norm();
    let heading = v.y.atan2(v.x);
    let path = if speed > 0.0 { (v.z / speed).clamp(-1.0, 1.0).asin() } else { 0.0 };
    OwnState {
        position: Vec3::new(x[0], x[1], x[2]),
        velocity: v,
        attitude: Vec3::new(0.0, path, heading),
        angular_rate: Vec3::zeros(),
    }
}

/// `d[p, v]/dt = [v, a]` for the point-mass state `x = [p, v]`.
pub fn point_mass_derivative(x: &[f64], acceleration: &Vec3<f64>, dx: &mut [f64]) {
    dx[..3].copy_from_slice(&x[3..6]);
    dx[3] = acceleration.x;
    dx[4] = acceleration.y;
    dx[5] = acceleration.z;
}
