//! Any drone's controller behind the CBF safety filter: the controller ticks as before, its
//! force becomes the nominal acceleration, and the filter's acceleration is applied.
//! The breakdown gains the nominal and the filtered force and the filter's state, so
//! the recorder logs them beside the controller's own terms.

use std::time::Instant;

use formation_core::safety::{
    CbfFilter, InputPolytope, SafetyCommand, SafetyStatus, acceleration_to_wind_axis, thrust_load_bank_polytope,
    wind_axis_input_polytope, wind_axis_to_acceleration, wind_axis_trim,
};
use formation_core::{Actuation, Observation, OwnState, SHARED_LEN, Vec3};

use super::clarabel_projection::{ProjectionStatus, project_with_clarabel};
use super::safety_config::{FILTER_CAPACITY, ResolvedSafety, SafetyBound, SolverKind};
use crate::agent::{AgentController, InfeasibleEvent, SafetyStats, TickRecord};

/// A controller wrapped by the filter.
pub struct FilteredController {
    inner: Box<dyn AgentController>,
    filter: CbfFilter<f64, FILTER_CAPACITY>,
    agent: usize,
    mass: f64,
    settings: ResolvedSafety,
    stats: SafetyStats,
    /// lift of the last applied wind-axis command (fixed-wing: the trim's induced drag) [N]
    last_lift: f64,
}

impl FilteredController {
    /// Wraps drone `agent`'s controller (the filter parameters were checked by `resolve`).
    pub fn new(
        inner: Box<dyn AgentController>,
        agent: usize,
        mass: f64,
        settings: ResolvedSafety,
    ) -> Result<Self, formation_core::ParamError> {
        Ok(Self {
            inner,
            filter: CbfFilter::new(settings.params)?,
            agent,
            mass,
            settings,
            stats: SafetyStats::default(),
            last_lift: match settings.bound {
                SafetyBound::WindAxis { plant, .. } => mass * plant.airframe.gravity,
                _ => 0.0,
            },
        })
    }

    /// The filter's record so far.
    pub fn stats(&self) -> &SafetyStats {
        &self.stats
    }

    /// P0's fixed-wing point mass: the wind-axis command mapped to the inertial acceleration
    /// it produces, filtered inside the controller's bound mapped likewise, and mapped back
    /// (docs/safety.md, "Fixed-wing point mass").
    fn tick_wind_axis(&mut self, observation: &Observation<'_, f64>, nominal_force: Vec3<f64>, out: &mut TickRecord) {
        let SafetyBound::WindAxis { plant, max_force: b } = self.settings.bound else { return };
        let started = Instant::now();
        let airframe = formation_core::model::FixedWingParams { mass: self.mass, ..plant.airframe };
        let v = observation.own.velocity;
        let center = if plant.around_trim {
            wind_axis_trim(&airframe, &v, self.last_lift).unwrap_or_else(Vec3::zeros)
        } else {
            Vec3::zeros()
        };
        let (Some((bound, inner)), Some(nominal)) = (
            wind_axis_input_polytope(&airframe, &v, &center, b),
            wind_axis_to_acceleration(&airframe, &v, &nominal_force),
        ) else {
            // no wind axes (speed ~ 0) or a non-finite command: the controller's own command, flagged
            out.flags.non_finite_input = true;
            return;
        };
        let mut cmd = self.filter.filter_in(observation, nominal, &bound);
        if self.settings.solver == SolverKind::Clarabel {
            clarabel_in(&self.filter, &mut cmd, &bound);
        }
        let mapped = acceleration_to_wind_axis(&airframe, &v, &cmd.acceleration).unwrap_or(center);
        // the hard bound (solver rounding; or the thrust rows when they could not be inner)
        let force = center + (mapped - center).map(|x| x.clamp(-b, b));
        self.stats.filter_time_us.push(started.elapsed().as_secs_f64() * 1e6);
        self.last_lift = (force.y * force.y + force.z * force.z).sqrt();
        out.flags.saturated |= !inner;
        record_tick(&mut self.stats, self.agent, observation, &cmd, nominal_force, force, out);
        out.actuation = Some(Actuation::WindAxisForce(force));
        // P0's effort: the manoeuvring part beyond the trim
        out.effort = (force - center).norm();
    }

    /// P3's fixed-wing: the `T, n, phi` command mapped to the inertial acceleration it
    /// produces, filtered inside the inner polytope of what the bounds reach at the current
    /// velocity, and mapped back by P3's eq. (2) (docs/safety.md, "P3's fixed-wing").
    fn tick_thrust_load_bank(
        &mut self,
        observation: &Observation<'_, f64>,
        nominal_input: Vec3<f64>,
        out: &mut TickRecord,
    ) {
        let SafetyBound::ThrustLoadBank(model) = self.settings.bound else { return };
        let started = Instant::now();
        let model = formation_core::model::ThrustLoadBankModel {
            airframe: formation_core::model::FixedWingParams { mass: self.mass, ..model.airframe },
            ..model
        };
        let v = observation.own.velocity;
        let Some((bound, inner)) = thrust_load_bank_polytope(&model, &v) else {
            out.flags.non_finite_input = true;
            return;
        };
        let nominal = model.acceleration(&nominal_input, &v);
        let mut cmd = self.filter.filter_in(observation, nominal, &bound);
        if self.settings.solver == SolverKind::Clarabel {
            clarabel_in(&self.filter, &mut cmd, &bound);
        }
        let inputs = model.inputs(&cmd.acceleration, &v);
        self.stats.filter_time_us.push(started.elapsed().as_secs_f64() * 1e6);
        out.flags.saturated |= !inner || inputs.saturated.iter().any(|s| *s);
        // logged as inertial forces `m a`, nominal and applied, like the other plants
        let applied = model.acceleration(&inputs.input, &v);
        record_tick(&mut self.stats, self.agent, observation, &cmd, nominal * self.mass, applied * self.mass, out);
        out.names.push("safety_nominal_thrust_load_bank");
        out.terms.push([nominal_input.x, nominal_input.y, nominal_input.z]);
        out.actuation = Some(Actuation::ThrustLoadBank(inputs.input));
    }

    /// Re-solves the QP of the last filter call with clarabel (the same barriers and box).
    fn clarabel(&self, cmd: &mut SafetyCommand<f64>, bound: f64) {
        let mut rows: Vec<(Vec<f64>, f64)> =
            self.filter.barriers().iter().map(|b| (b.normal.as_slice().to_vec(), b.bound)).collect();
        for k in 0..3 {
            let mut a = vec![0.0; 3];
            a[k] = 1.0;
            rows.push((a.clone(), bound));
            a[k] = -1.0;
            rows.push((a, bound));
        }
        let (x, status) = project_with_clarabel(cmd.nominal.as_slice(), &rows);
        if status == ProjectionStatus::Solved && !cmd.infeasible {
            cmd.acceleration = Vec3::new(x[0], x[1], x[2]).map(|v| v.clamp(-bound, bound));
        }
    }
}

/// Re-solves the QP of `filter`'s last call with clarabel (the same barriers and polytope).
pub(super) fn clarabel_in(
    filter: &CbfFilter<f64, FILTER_CAPACITY>,
    cmd: &mut SafetyCommand<f64>,
    bound: &InputPolytope<f64>,
) {
    let mut rows: Vec<(Vec<f64>, f64)> =
        filter.barriers().iter().map(|b| (b.normal.as_slice().to_vec(), b.bound)).collect();
    rows.extend(bound.rows().map(|(g, c)| (g.as_slice().to_vec(), *c)));
    let (x, status) = project_with_clarabel(cmd.nominal.as_slice(), &rows);
    if status == ProjectionStatus::Solved && !cmd.infeasible {
        cmd.acceleration = Vec3::new(x[0], x[1], x[2]);
    }
}

/// The statistics and the log terms of one filtered tick of drone `agent`.
pub(super) fn record_tick(
    stats: &mut SafetyStats,
    agent: usize,
    observation: &Observation<'_, f64>,
    cmd: &SafetyCommand<f64>,
    nominal_force: Vec3<f64>,
    force: Vec3<f64>,
    out: &mut TickRecord,
) {
    stats.ticks += 1;
    stats.dropped += u64::from(cmd.dropped);
    stats.deviation_sum += (force - nominal_force).norm();
    if cmd.status != SafetyStatus::Nominal {
        stats.modified += 1;
    }
    if cmd.infeasible || (cmd.status == SafetyStatus::Brake) {
        stats.infeasible.push(InfeasibleEvent {
            time: observation.time,
            agent,
            fallback: if cmd.status == SafetyStatus::Slack { "slack" } else { "brake" },
            slack: cmd.slack,
            min_barrier: cmd.min_barrier,
        });
    }
    out.flags.non_finite_input |= cmd.non_finite_input;
    out.flags.saturated |= cmd.status == SafetyStatus::Brake;
    out.names.push("safety_nominal_force");
    out.terms.push([nominal_force.x, nominal_force.y, nominal_force.z]);
    out.names.push("safety_filtered_force");
    out.terms.push([force.x, force.y, force.z]);
    // [active constraints (bounds included), barriers built, active barrier mask]
    out.names.push("safety_constraints");
    out.terms.push([f64::from(cmd.active), f64::from(cmd.barriers), cmd.active_mask as f64]);
    // [status: 0 nominal, 1 filtered, 2 slack, 3 brake; slack [m/s^2]; smallest barrier [m]]
    out.names.push("safety_status");
    out.terms.push([status_code(cmd.status), cmd.slack, cmd.min_barrier.min(1e9)]);
}

fn status_code(s: SafetyStatus) -> f64 {
    match s {
        SafetyStatus::Nominal => 0.0,
        SafetyStatus::Filtered => 1.0,
        SafetyStatus::Slack => 2.0,
        SafetyStatus::Brake => 3.0,
    }
}

impl AgentController for FilteredController {
    fn tick(&mut self, observation: &Observation<'_, f64>, dt: f64, out: &mut TickRecord) {
        self.inner.tick(observation, dt, out);
        if let Some(Actuation::WindAxisForce(nominal_force)) = out.actuation {
            self.tick_wind_axis(observation, nominal_force, out);
            return;
        }
        if let Some(Actuation::ThrustLoadBank(nominal_input)) = out.actuation {
            self.tick_thrust_load_bank(observation, nominal_input, out);
            return;
        }
        let (Some(Actuation::Force(nominal_force)), SafetyBound::ForceBox { max_force }) =
            (out.actuation, self.settings.bound)
        else {
            // only force-commanding controllers on the double integrator reach here (`resolve_safety`)
            return;
        };
        let started = Instant::now();
        let bound = max_force / self.mass;
        let nominal = nominal_force / self.mass;
        let mut cmd = self.filter.filter(observation, nominal, Vec3::repeat(-bound), Vec3::repeat(bound));
        if self.settings.solver == SolverKind::Clarabel {
            self.clarabel(&mut cmd, bound);
        }
        self.stats.filter_time_us.push(started.elapsed().as_secs_f64() * 1e6);
        let force = cmd.acceleration * self.mass;
        record_tick(&mut self.stats, self.agent, observation, &cmd, nominal_force, force, out);
        out.actuation = Some(Actuation::Force(force));
        // the effort of what is applied, in the wrapped controller's own units (the double
        // integrator has no trim, so the effort scales with the force's norm)
        let nominal_norm = nominal_force.norm();
        if nominal_norm > 0.0 {
            out.effort *= force.norm() / nominal_norm;
        }
    }

    fn shared(&self, own: &OwnState<f64>) -> [f64; SHARED_LEN] {
        self.inner.shared(own)
    }

    fn disturbance_estimate(&self) -> Option<Vec3<f64>> {
        self.inner.disturbance_estimate()
    }

    /// Outside commands get the wrapped controller's limits; the filter needs an observation,
    /// which `step_with` does not hand over, so they are not filtered (docs/safety.md).
    fn bound_external(&mut self, own: &OwnState<f64>, actuation: Actuation<f64>) -> (Actuation<f64>, bool) {
        self.inner.bound_external(own, actuation)
    }

    fn safety(&self) -> Option<&SafetyStats> {
        Some(&self.stats)
    }
}
