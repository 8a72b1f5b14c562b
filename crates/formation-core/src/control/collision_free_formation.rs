//! P0, section 3.3: collision-free formation control with an ESO, norm saturation with
//! anti-windup, barrier potentials and delayed velocity consensus:
//!
//! `u_i = R_i^T [ -alpha_i - m_i eps_i - sum_j c_ij (v_i - v_j(t - T_ij))
//!               - k_i2 sum_j grad W_ij + k_i1 xi_i - d_hat_i ]`, `F_i = sat(u_i)`.
//!
//! Readings (docs/papers.md, P0): the estimate `d_hat_i` is subtracted in the inertial
//! frame (P0 prints `+ d_hat_i` outside `R_i^-1`, which would double the disturbance),
//! and by default `F_max` bounds the manoeuvring part of the command, not the trim
//! `R^T(-alpha - m eps)` that holds a 2 kN aircraft in the air. The anti-windup state
//! follows the printed law by default (reading R7, which keeps the direction of `xi(0)`, a
//! fixed axis of the world); [`AntiWindupLaw::Auxiliary`] is the heading-free auxiliary
//! system driven by the deficiency (reading R9).

use crate::actuation::Actuation;
use crate::controller::{Controller, TermSink};
use crate::error::{ParamError, positive};
use crate::flags::TickFlags;
use crate::graph::velocity_consensus;
use crate::math::{Vec3, is_finite3};
use crate::model::OnboardModel;
use crate::observation::Observation;
use crate::observer::{Eso, EsoParams};
use crate::potential::{BarrierParams, BarrierPotential};
use crate::real::Real;
use crate::saturation::{AntiWindup, AntiWindupParams, AuxiliaryAntiWindup, saturate_norm};
use crate::state::OwnState;

/// What `F_max` bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum SaturationScope {
    /// `|u - u_trim| <= F_max`: the manoeuvring force beyond trim (the physical reading)
    #[default]
    Manoeuvre,
    /// `|u| <= F_max`: the whole input, as P0 prints it (cannot hold a 2 kN aircraft with 50 N)
    Total,
}

/// How the disturbance estimate enters the law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum DisturbanceSign {
    /// `-d_hat` inside `R^T[...]`: cancels `d` in `m v' = ... + R F + d`
    #[default]
    Oppose,
    /// `+d_hat` outside `R^-1[...]`, as P0 prints it
    AsPrinted,
}

/// Which law drives the anti-windup state `xi_i` (P0 section 3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(rename_all = "snake_case"))]
pub enum AntiWindupLaw {
    /// the auxiliary system driven by `R dF`, `xi(0) = 0` (reading R9): turns with the world
    Auxiliary,
    /// `xi' = xi/|xi|^2 v^T(-k1 xi + R dF)` as printed (reading R7): `xi` keeps the direction
    /// of `xi(0)`, a fixed axis of the world
    #[default]
    PrintedDirection,
}

/// Default radius `mu` [N] of the ball inside which the auxiliary law drops its correction.
pub const DEFAULT_AUXILIARY_THRESHOLD: f64 = 0.1;

/// The anti-windup state under either law.
#[derive(Clone, Copy, Debug)]
enum Compensator<T: Real> {
    Printed(AntiWindup<T>),
    Auxiliary(AuxiliaryAntiWindup<T>),
}

impl<T: Real> Compensator<T> {
    fn new(law: AntiWindupLaw, params: AntiWindupParams<T>, threshold: T) -> Result<Self, ParamError> {
        Ok(match law {
            AntiWindupLaw::PrintedDirection => Self::Printed(AntiWindup::new(params)?),
            AntiWindupLaw::Auxiliary => {
                Self::Auxiliary(AuxiliaryAntiWindup::new(params.gain, threshold, params.initial)?)
            }
        })
    }

    fn state(&self) -> Vec3<T> {
        match self {
            Self::Printed(a) => a.state(),
            Self::Auxiliary(a) => a.state(),
        }
    }

    fn compensation(&self) -> Vec3<T> {
        match self {
            Self::Printed(a) => a.compensation(),
            Self::Auxiliary(a) => a.compensation(),
        }
    }

    fn update(&mut self, velocity: &Vec3<T>, deficiency: &Vec3<T>, dt: T) -> bool {
        match self {
            Self::Printed(a) => a.update(velocity, deficiency, dt),
            Self::Auxiliary(a) => a.update(velocity, deficiency, dt),
        }
    }
}

/// Parameters of the P0 controller (P0 Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionFreeFormationParams<T: Real> {
    /// the model the feedback linearisation compensates
    pub model: OnboardModel<T>,
    /// extended state observer
    pub eso: EsoParams<T>,
    /// saturation limit `F_max` [N]
    pub max_force: T,
    /// what `F_max` bounds
    pub saturation_scope: SaturationScope,
    /// anti-windup compensator (`k_i1`, `xi_i(0)`; the floor of the printed law)
    pub anti_windup: AntiWindupParams<T>,
    /// the law that drives `xi_i`
    pub anti_windup_law: AntiWindupLaw,
    /// radius `mu` [N] of the auxiliary law's ball
    pub anti_windup_threshold: T,
    /// formation (potential) gain `k_i2` [-]
    pub formation_gain: T,
    /// barrier potential (`K_a`, `d_ij`)
    pub barrier: BarrierParams<T>,
    /// sign of the disturbance compensation
    pub disturbance_sign: DisturbanceSign,
}

impl<T: Real> CollisionFreeFormationParams<T> {
    /// P0 Table 1 on the given model, with the default readings.
    pub fn p0(model: OnboardModel<T>) -> Self {
        Self {
            model,
            eso: EsoParams::default(),
            max_force: crate::math::cst(50.0),
            saturation_scope: SaturationScope::default(),
            anti_windup: AntiWindupParams::default(),
            anti_windup_law: AntiWindupLaw::default(),
            anti_windup_threshold: crate::math::cst(DEFAULT_AUXILIARY_THRESHOLD),
            formation_gain: crate::math::cst(100.0),
            barrier: BarrierParams::default(),
            disturbance_sign: DisturbanceSign::default(),
        }
    }
}

/// One tick of the P0 controller, with every term that made it (inertial frame unless noted).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FormationCommand<T: Real> {
    /// the input to apply
    pub actuation: Actuation<T>,
    /// `F_i` in the input frame [N]
    pub applied: Vec3<T>,
    /// `-(alpha_i + m_i eps_i)`: trim against drag and weight [N]
    pub feedback_linearisation: Vec3<T>,
    /// the trim in the input frame, `R^T(-alpha_i - m_i eps_i)` [N]
    pub trim: Vec3<T>,
    /// `-sum_j c_ij (v_i - v_j(t - T_ij))` [N]
    pub consensus: Vec3<T>,
    /// `-k_i2 sum_j grad W_ij` [N]
    pub repulsion: Vec3<T>,
    /// `k_i1 xi_i` [N]
    pub anti_windup: Vec3<T>,
    /// `-d_hat_i` (or `+R d_hat_i` as printed) [N]
    pub disturbance_compensation: Vec3<T>,
    /// `dF = u - F` in the input frame [N]
    pub deficiency: Vec3<T>,
    /// limits hit, inputs refused
    pub flags: TickFlags,
}

/// The P0 controller of one drone.
#[derive(Clone, Copy, Debug)]
pub struct CollisionFreeFormation<T: Real> {
    params: CollisionFreeFormationParams<T>,
    eso: Eso<T>,
    anti_windup: Compensator<T>,
    barrier: BarrierPotential<T>,
    /// lift of the last applied command, for the induced drag [N]
    last_lift: T,
    last: Option<FormationCommand<T>>,
}

impl<T: Real> CollisionFreeFormation<T> {
    /// Checks every parameter (the ESO's Hurwitz condition included) and builds the controller.
    pub fn new(params: CollisionFreeFormationParams<T>) -> Result<Self, ParamError> {
        params.model.validate()?;
        positive("max_force", params.max_force)?;
        positive("formation_gain", params.formation_gain)?;
        let mass = params.model.mass();
        Ok(Self {
            params,
            eso: Eso::new(params.eso, mass)?,
            anti_windup: Compensator::new(params.anti_windup_law, params.anti_windup, params.anti_windup_threshold)?,
            barrier: BarrierPotential::new(params.barrier)?,
            last_lift: mass
                * match params.model {
                    OnboardModel::FixedWing(p) => p.gravity,
                    OnboardModel::DoubleIntegrator { .. } => T::zero(),
                },
            last: None,
        })
    }

    /// The parameters this controller was built with.
    pub fn params(&self) -> &CollisionFreeFormationParams<T> {
        &self.params
    }

    /// The observer.
    pub fn eso(&self) -> &Eso<T> {
        &self.eso
    }

    /// The anti-windup state `xi_i` [N].
    pub fn anti_windup_state(&self) -> Vec3<T> {
        self.anti_windup.state()
    }

    /// Starts the ESO at the drone's own state (P0 Table 1 starts it at zero).
    pub fn warm_start(&mut self, own: &OwnState<T>) {
        self.eso.reset(own.position, own.velocity, Vec3::zeros());
    }

    /// The command when the own state cannot be used: the last good one, or nothing.
    fn fallback(&self) -> FormationCommand<T> {
        let mut cmd = self.last.unwrap_or(FormationCommand {
            actuation: self.actuation_of(Vec3::zeros()),
            applied: Vec3::zeros(),
            feedback_linearisation: Vec3::zeros(),
            trim: Vec3::zeros(),
            consensus: Vec3::zeros(),
            repulsion: Vec3::zeros(),
            anti_windup: Vec3::zeros(),
            disturbance_compensation: Vec3::zeros(),
            deficiency: Vec3::zeros(),
            flags: TickFlags::default(),
        });
        cmd.flags.non_finite_input = true;
        cmd
    }

    fn actuation_of(&self, applied: Vec3<T>) -> Actuation<T> {
        match self.params.model {
            OnboardModel::DoubleIntegrator { .. } => Actuation::Force(applied),
            OnboardModel::FixedWing(_) => Actuation::WindAxisForce(applied),
        }
    }
}

impl<T: Real> Controller<T> for CollisionFreeFormation<T> {
    type Output = FormationCommand<T>;

    fn tick(&mut self, obs: &Observation<'_, T>, dt: T) -> FormationCommand<T> {
        let own = &obs.own;
        if !(is_finite3(&own.position) && is_finite3(&own.velocity)) {
            return self.fallback();
        }
        let Some(model) = self.params.model.terms(&own.velocity, self.last_lift) else {
            return self.fallback();
        };
        let mut flags = TickFlags::default();
        let rotation = model.rotation;

        let consensus = velocity_consensus(&own.velocity, obs.received);
        flags.non_finite_input |= consensus.skipped > 0;

        let mut gradient_sum = Vec3::zeros();
        let infinity = crate::math::cst::<T>(f64::INFINITY);
        for neighbour in obs.sensed {
            // a finite `|p_ij|^2` proves every component finite; the exact test runs only
            // when it is not (the same neighbours refused as testing each component first)
            let surely_finite = neighbour.relative_position.norm_squared() < infinity;
            if !surely_finite && !is_finite3(&neighbour.relative_position) {
                flags.non_finite_input = true;
                continue;
            }
            let g = self.barrier.gradient_of_finite(&neighbour.relative_position);
            flags.barrier_breached |= g.breached;
            gradient_sum += g.gradient;
        }
        let repulsion = -gradient_sum * self.params.formation_gain;
        let anti_windup = self.anti_windup.compensation();
        let d_hat = self.eso.disturbance();
        let feedback_linearisation = -model.known_force;

        let (disturbance_compensation, manoeuvre) = match self.params.disturbance_sign {
            DisturbanceSign::Oppose => {
                let c = -d_hat;
                (c, rotation.transpose() * (consensus.force + repulsion + anti_windup + c))
            }
            DisturbanceSign::AsPrinted => {
                // `+ d_hat` added to u in the input frame acts as `R d_hat` in the inertial frame
                (rotation * d_hat, rotation.transpose() * (consensus.force + repulsion + anti_windup) + d_hat)
            }
        };
        let trim = rotation.transpose() * feedback_linearisation;
        let (applied, deficiency) = match self.params.saturation_scope {
            SaturationScope::Manoeuvre => {
                let s = saturate_norm(manoeuvre, self.params.max_force);
                flags.saturated = s.saturated;
                (trim + s.output, s.deficiency)
            }
            SaturationScope::Total => {
                let s = saturate_norm(trim + manoeuvre, self.params.max_force);
                flags.saturated = s.saturated;
                (s.output, s.deficiency)
            }
        };

        flags.non_finite_input |= !self.anti_windup.update(&own.velocity, &(rotation * deficiency), dt);
        let mass = self.params.model.mass();
        self.last_lift = (applied.y * applied.y + applied.z * applied.z).sqrt();
        // the ESO's model acceleration uses the drag of the lift just commanded
        let known_force = self.params.model.known_force_with_lift(&model, self.last_lift);
        let model_acceleration = (known_force + rotation * applied) / mass;
        flags.non_finite_input |= !self.eso.update(&own.position, &model_acceleration, dt);

        let cmd = FormationCommand {
            actuation: self.actuation_of(applied),
            applied,
            feedback_linearisation,
            trim,
            consensus: consensus.force,
            repulsion,
            anti_windup,
            disturbance_compensation,
            deficiency,
            flags,
        };
        self.last = Some(cmd);
        cmd
    }

    fn actuation(output: &FormationCommand<T>) -> Actuation<T> {
        output.actuation
    }

    fn flags(output: &FormationCommand<T>) -> TickFlags {
        output.flags
    }

    /// The manoeuvring force `|F - R^T(-alpha - m eps)|` [N]: what `F_max` bounds.
    fn effort(output: &FormationCommand<T>) -> T {
        (output.applied - output.trim).norm()
    }

    fn terms(output: &FormationCommand<T>, sink: &mut TermSink<'_, T>) {
        sink("applied", output.applied);
        sink("feedback_linearisation", output.feedback_linearisation);
        sink("consensus", output.consensus);
        sink("repulsion", output.repulsion);
        sink("anti_windup", output.anti_windup);
        sink("disturbance_compensation", output.disturbance_compensation);
        sink("deficiency", output.deficiency);
    }

    fn disturbance_estimate(&self) -> Option<Vec3<T>> {
        Some(self.eso.disturbance())
    }

    /// P0 eq. (14): `F_max` on an outside command as on the controller's own, by the same
    /// [`SaturationScope`] (the manoeuvring part `F - R^T(-alpha - m eps)` at the drone's
    /// velocity and last lift, or the whole input); the lift applied is remembered, as by a
    /// tick. A non-finite command or state gives the trim (no manoeuvre), flagged as saturated.
    fn bound_external(&mut self, own: &OwnState<T>, actuation: Actuation<T>) -> (Actuation<T>, bool) {
        let command = match actuation {
            Actuation::Force(f) | Actuation::WindAxisForce(f) => f,
            other => return (other, false),
        };
        let trim = match self.params.saturation_scope {
            SaturationScope::Total => Vec3::zeros(),
            SaturationScope::Manoeuvre => match self.params.model.terms(&own.velocity, self.last_lift) {
                Some(model) => model.rotation.transpose() * -model.known_force,
                None => Vec3::zeros(),
            },
        };
        if !(is_finite3(&command) && is_finite3(&trim)) {
            let safe = if is_finite3(&trim) { trim } else { Vec3::zeros() };
            return (self.actuation_of(safe), true);
        }
        // within the limit (up to the rounding of `command - trim`, so that a command this
        // controller made at its bound is not cut again) the command goes through bit for bit
        let tolerance = (trim.norm() + self.params.max_force) * T::default_epsilon() * crate::math::cst(64.0);
        let s = saturate_norm(command - trim, self.params.max_force + tolerance);
        let applied = if s.saturated { trim + s.output } else { command };
        // as after a tick: the drag of the next trim is that of the lift just applied
        self.last_lift = (applied.y * applied.y + applied.z * applied.z).sqrt();
        (self.actuation_of(applied), s.saturated)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::{Message, Received};
    use crate::model::FixedWingParams;
    use crate::observation::SensedNeighbour;

    fn controller<T: Real>(model: OnboardModel<T>) -> CollisionFreeFormation<T> {
        CollisionFreeFormation::new(CollisionFreeFormationParams::p0(model)).unwrap()
    }

    fn level_flight<T: Real>(speed: f64) -> OwnState<T> {
        OwnState::new(Vec3::zeros(), Vec3::new(crate::math::cst(speed), T::zero(), T::zero()))
    }

    #[test]
    fn in_agreement_and_far_apart_the_command_is_trim() {
        let mut c = controller(OnboardModel::FixedWing(FixedWingParams::<f64>::default()));
        c.anti_windup = Compensator::Printed(
            AntiWindup::new(AntiWindupParams { initial: [0.0; 3], ..Default::default() }).unwrap(),
        );
        let own = level_flight(60.0);
        let rx = [Received { weight: 5.0, message: Message::new(1, 0.0, Vec3::new(500.0, 0.0, 0.0), own.velocity) }];
        let cmd = c.tick(&Observation { received: &rx, ..Observation::alone(0.0, own) }, 0.01);
        let p = FixedWingParams::<f64>::default();
        // level flight: thrust = drag, L cos(phi) = m g, no bank
        assert!((cmd.applied.x - p.drag(60.0, p.mass * p.gravity)).abs() < 1e-9);
        assert!(cmd.applied.y.abs() < 1e-9);
        assert!((cmd.applied.z - p.mass * p.gravity).abs() < 1e-9);
        assert!(!cmd.flags.saturated);
    }

    #[test]
    fn an_outside_command_is_bounded_by_f_max_like_the_controllers_own() {
        let mut c = controller(OnboardModel::DoubleIntegrator { mass: 1.0 });
        let f_max = c.params().max_force;
        let own = level_flight::<f64>(30.0);
        let (a, saturated) = c.bound_external(&own, Actuation::Force(Vec3::new(3.0 * f_max, 4.0 * f_max, 0.0)));
        assert!(saturated);
        assert!((a.as_vec3() - Vec3::new(0.6 * f_max, 0.8 * f_max, 0.0)).norm() < 1e-9, "{a:?}");
        let small = Vec3::new(0.3 * f_max, 0.4 * f_max, 0.0);
        assert_eq!(c.bound_external(&own, Actuation::Force(small)), (Actuation::Force(small), false));
        let (nan, saturated) = c.bound_external(&own, Actuation::Force(Vec3::new(f64::NAN, 0.0, 0.0)));
        assert!(saturated && nan.as_vec3().iter().all(|x| x.is_finite()));
    }

    #[test]
    fn on_the_fixed_wing_an_outside_command_keeps_its_trim_and_bounds_the_manoeuvre() {
        let mut c = controller(OnboardModel::FixedWing(FixedWingParams::<f64>::default()));
        let f_max = c.params().max_force;
        let own = level_flight::<f64>(60.0);
        let model = c.params().model.terms(&own.velocity, c.last_lift).unwrap();
        let trim = model.rotation.transpose() * -model.known_force;
        let asked = trim + Vec3::new(0.0, 10.0 * f_max, 0.0);
        let (a, saturated) = c.bound_external(&own, Actuation::WindAxisForce(asked));
        assert!(saturated);
        assert!((a.as_vec3() - (trim + Vec3::new(0.0, f_max, 0.0))).norm() < 1e-9, "{a:?} against trim {trim:?}");
        let near = trim + Vec3::new(0.1 * f_max, 0.0, 0.0);
        assert!(!c.bound_external(&own, Actuation::WindAxisForce(near)).1);
    }

    #[test]
    fn manoeuvring_force_never_exceeds_f_max() {
        let mut c = controller(OnboardModel::FixedWing(FixedWingParams::<f32>::default()));
        let own = level_flight::<f32>(60.0);
        let rx = [Received { weight: 5.0, message: Message::new(1, 0.0, Vec3::zeros(), Vec3::new(20.0, 30.0, 5.0)) }];
        let sensed =
            [SensedNeighbour { id: 1, relative_position: Vec3::new(10.2, 0.0, 0.0), relative_velocity: Vec3::zeros() }];
        for k in 0..200 {
            let obs = Observation { received: &rx, sensed: &sensed, ..Observation::alone(k as f32 * 0.01, own) };
            let cmd = c.tick(&obs, 0.01);
            let manoeuvre = CollisionFreeFormation::effort(&cmd);
            assert!(manoeuvre <= 50.0 * 1.0001, "tick {k}: |F - trim| = {manoeuvre}");
            assert!(cmd.flags.saturated);
        }
    }

    #[test]
    fn repulsion_pushes_apart_along_p_ij() {
        let mut c = controller(OnboardModel::DoubleIntegrator { mass: 200.0_f64 });
        let sensed =
            [SensedNeighbour { id: 1, relative_position: Vec3::new(0.0, 10.5, 0.0), relative_velocity: Vec3::zeros() }];
        let cmd = c.tick(&Observation { sensed: &sensed, ..Observation::alone(0.0, level_flight(10.0)) }, 0.01);
        assert!(cmd.repulsion.y > 0.0 && cmd.repulsion.x.abs() < 1e-12);
        assert!(matches!(cmd.actuation, Actuation::Force(_)));
    }

    #[test]
    fn non_finite_inputs_give_a_finite_bounded_command_and_a_flag() {
        let mut c = controller(OnboardModel::FixedWing(FixedWingParams::<f64>::default()));
        let good = c.tick(&Observation::alone(0.0, level_flight(60.0)), 0.01);
        let mut bad_state = level_flight::<f64>(60.0);
        bad_state.velocity.y = f64::NAN;
        let cmd = c.tick(&Observation::alone(0.01, bad_state), 0.01);
        assert!(cmd.flags.non_finite_input);
        assert_eq!(cmd.applied, good.applied);
        let rx = [Received {
            weight: 1.0,
            message: Message::new(1, 0.0, Vec3::zeros(), Vec3::new(f64::INFINITY, 0.0, 0.0)),
        }];
        let sensed = [SensedNeighbour {
            id: 2,
            relative_position: Vec3::new(f64::NAN, 0.0, 0.0),
            relative_velocity: Vec3::zeros(),
        }];
        let cmd = c.tick(
            &Observation { received: &rx, sensed: &sensed, ..Observation::alone(0.02, level_flight(60.0)) },
            0.01,
        );
        assert!(cmd.flags.non_finite_input);
        assert!(cmd.applied.iter().all(|x| x.is_finite()));
        let first = controller(OnboardModel::FixedWing(FixedWingParams::<f64>::default())).fallback();
        assert!(first.applied.iter().all(|x| x.is_finite()) && first.flags.non_finite_input);
    }

    #[test]
    fn hurwitz_violation_is_an_error_not_a_panic() {
        let mut p = CollisionFreeFormationParams::p0(OnboardModel::DoubleIntegrator { mass: 200.0_f64 });
        p.eso.l = [0.01, 0.01, 5.0];
        assert!(matches!(CollisionFreeFormation::new(p), Err(ParamError::EsoNotHurwitz { .. })));
    }

    #[test]
    fn a_far_neighbour_whose_squared_distance_overflows_is_not_refused() {
        // `|p_ij|^2` overflows to infinity in f32 from finite components: the fast test
        // fails, the exact one accepts the neighbour (its barrier gradient is zero)
        let mut c = controller(OnboardModel::FixedWing(FixedWingParams::<f32>::default()));
        let far = [SensedNeighbour {
            id: 1,
            relative_position: Vec3::new(2.0e19, 0.0, 0.0),
            relative_velocity: Vec3::zeros(),
        }];
        let own = level_flight::<f32>(60.0);
        let cmd = c.tick(&Observation { sensed: &far, ..Observation::alone(0.0, own) }, 0.01);
        assert!(!cmd.flags.non_finite_input);
        assert_eq!(cmd.repulsion, Vec3::zeros());
        let nan = [SensedNeighbour { relative_position: Vec3::new(f32::NAN, 0.0, 0.0), ..far[0] }];
        let cmd = c.tick(&Observation { sensed: &nan, ..Observation::alone(0.01, own) }, 0.01);
        assert!(cmd.flags.non_finite_input);
    }
}
