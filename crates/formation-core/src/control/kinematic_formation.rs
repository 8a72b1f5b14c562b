//! What P1's controllers (PBSMC and the CC and ISMC baselines) share: the leader estimate,
//! the drone's formation offset, the lag inversion of the kinematic fixed-wing, the broadcast
//! layout `[leader estimate (6), offset (3)]`, and one output type with every term.

use crate::actuation::Actuation;
use crate::controller::TermSink;
use crate::error::ParamError;
use crate::flags::TickFlags;
use crate::graph::{FormationError, formation_error};
use crate::math::{Vec3, is_finite3};
use crate::message::SHARED_LEN;
use crate::model::KinematicLimits;
use crate::observation::Observation;
use crate::observer::{FORMATION_OFFSET_SLOTS, LeaderEstimator, LeaderEstimatorParams, LeaderState};
use crate::real::Real;
use crate::safety::AccelerationFilter;

/// One tick of a P1 controller, with its breakdown (inertial accelerations in m/s^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicFormationCommand<T: Real> {
    /// the input to apply, `[V^c, chi^c, gamma^c]`
    pub actuation: Actuation<T>,
    /// the acceleration the law asks for [m/s^2]
    pub requested: Vec3<T>,
    /// what the Table 1 limits leave of it [m/s^2]
    pub realised: Vec3<T>,
    /// proportional term (PBSMC: `-K_p` rows; CC: position consensus) [m/s^2]
    pub proportional: Vec3<T>,
    /// derivative term (PBSMC: `-K_d` rows; CC: velocity consensus) [m/s^2]
    pub derivative: Vec3<T>,
    /// switching term `-K_s sign(sigma)` (or its boundary layer) [m/s^2]
    pub switching: Vec3<T>,
    /// sliding variable `sigma` (`None` for laws without one: CC, DMPC) [m]
    pub sliding_variable: Option<Vec3<T>>,
    /// `[H_smc, 1/2 p^T p, U(sigma)]` of the drone's own errors (`None` without `sigma`)
    pub hamiltonian: Option<Vec3<T>>,
    /// position error `p_i - p_L^est - delta_i` [m]
    pub position_error: Vec3<T>,
    /// velocity error `v_i - v_L^est` [m/s]
    pub velocity_error: Vec3<T>,
    /// limits hit, inputs refused
    pub flags: TickFlags,
}

impl<T: Real> KinematicFormationCommand<T> {
    /// Every term by name, for the recorder.
    pub fn each_term(&self, sink: &mut TermSink<'_, T>) {
        sink("command", self.actuation.as_vec3());
        sink("requested", self.requested);
        sink("realised", self.realised);
        sink("proportional", self.proportional);
        sink("derivative", self.derivative);
        sink("switching", self.switching);
        if let Some(s) = self.sliding_variable {
            sink("sliding_variable", s);
        }
        if let Some(h) = self.hamiltonian {
            sink("hamiltonian", h);
        }
        sink("position_error", self.position_error);
        sink("velocity_error", self.velocity_error);
    }

    /// Control effort: the realised acceleration `|a|` [m/s^2].
    pub fn effort(&self) -> T {
        self.realised.norm()
    }
}

/// The parts every P1 controller has.
#[derive(Clone, Copy, Debug)]
pub struct KinematicFormationBase<T: Real> {
    /// Table 1 limits and the lags
    pub limits: KinematicLimits<T>,
    /// formation offset `delta_i` (position part of `xi_id`) [m]
    pub offset: Vec3<T>,
    estimator: LeaderEstimator<T>,
    last: Option<KinematicFormationCommand<T>>,
}

/// The state of one tick once the estimate is updated.
#[derive(Clone, Copy, Debug)]
pub struct Prepared<T: Real> {
    /// the updated leader estimate
    pub leader: LeaderState<T>,
    /// the formation error against it
    pub error: FormationError<T>,
    /// flags so far
    pub flags: TickFlags,
}

impl<T: Real> KinematicFormationBase<T> {
    /// Checks the limits and the estimator.
    pub fn new(
        limits: KinematicLimits<T>,
        estimator: LeaderEstimatorParams<T>,
        offset: Vec3<T>,
    ) -> Result<Self, ParamError> {
        limits.validate()?;
        if !is_finite3(&offset) {
            return Err(ParamError::NotFinite { name: "offset" });
        }
        Ok(Self { limits, offset, estimator: LeaderEstimator::new(estimator)?, last: None })
    }

    /// The leader estimate.
    pub fn estimate(&self) -> Option<LeaderState<T>> {
        self.estimator.estimate()
    }

    /// Updates the estimate and the error; `None` when the own state is not finite.
    pub fn prepare(&mut self, obs: &Observation<'_, T>, dt: T) -> Option<Prepared<T>> {
        let own = &obs.own;
        if !own.is_finite() {
            return None;
        }
        let fallback = LeaderState {
            position: own.position - self.offset,
            speed: own.velocity.norm(),
            heading: own.attitude.z,
            path_angle: own.attitude.y,
        };
        let u = self.estimator.update(obs.time, obs.leader.as_ref(), obs.received, fallback, dt);
        let mut flags = TickFlags::default();
        flags.non_finite_input |= u.skipped > 0 && obs.time > T::zero();
        let leader = self.estimator.estimate().unwrap_or(fallback);
        Some(Prepared { leader, error: formation_error(own, &leader, &self.offset), flags })
    }

    /// The command that realises `requested`, after `filter` (the safety filter's hook,
    /// [`Unfiltered`](crate::safety::Unfiltered) without one), within the limits, with the
    /// breakdown filled in (`requested` stays the law's own, `realised` is of the filtered one).
    #[allow(clippy::too_many_arguments)]
    pub fn finish<F: AccelerationFilter<T>>(
        &mut self,
        obs: &Observation<'_, T>,
        prepared: &Prepared<T>,
        requested: Vec3<T>,
        proportional: Vec3<T>,
        derivative: Vec3<T>,
        switching: Vec3<T>,
        sliding_variable: Option<Vec3<T>>,
        hamiltonian: Option<Vec3<T>>,
        filter: &mut F,
    ) -> KinematicFormationCommand<T> {
        let mut flags = prepared.flags;
        let requested = if is_finite3(&requested) {
            requested
        } else {
            flags.non_finite_input = true;
            Vec3::zeros()
        };
        let own = &obs.own;
        let filtered = filter.filter(obs, requested);
        let c = self.limits.command_for(own.velocity.norm(), own.attitude.z, own.attitude.y, &filtered);
        flags.saturated = c.saturated;
        let cmd = KinematicFormationCommand {
            actuation: Actuation::SpeedHeadingPath(c.command),
            requested,
            realised: c.realised,
            proportional,
            derivative,
            switching,
            sliding_variable,
            hamiltonian,
            position_error: prepared.error.position,
            velocity_error: prepared.error.velocity,
            flags,
        };
        self.last = Some(cmd);
        cmd
    }

    /// The command when the own state is unusable: the last one, or hold speed and heading.
    pub fn fallback(&self, obs: &Observation<'_, T>) -> KinematicFormationCommand<T> {
        let mut cmd = self.last.unwrap_or(KinematicFormationCommand {
            actuation: Actuation::SpeedHeadingPath(Vec3::new(self.limits.min_speed, T::zero(), T::zero())),
            requested: Vec3::zeros(),
            realised: Vec3::zeros(),
            proportional: Vec3::zeros(),
            derivative: Vec3::zeros(),
            switching: Vec3::zeros(),
            sliding_variable: None,
            hamiltonian: None,
            position_error: Vec3::zeros(),
            velocity_error: Vec3::zeros(),
            flags: TickFlags::default(),
        });
        let _ = obs;
        cmd.flags.non_finite_input = true;
        cmd
    }

    /// `[leader estimate (6), offset (3)]`.
    pub fn shared(&self) -> [T; SHARED_LEN] {
        let mut s = [T::zero(); SHARED_LEN];
        self.estimator.write_shared(&mut s);
        s[FORMATION_OFFSET_SLOTS].copy_from_slice(self.offset.as_slice());
        s
    }
}

/// `Controller` for a P1 kinematic controller `$name<T>`: its tick is its `FilteredTick` law
/// without a filter ([`Unfiltered`](crate::safety::Unfiltered)), its output a
/// [`KinematicFormationCommand`] and its broadcast the leader estimate of its `base`.
macro_rules! kinematic_controller {
    ($name:ident) => {
        impl<T: $crate::real::Real> $crate::controller::Controller<T> for $name<T> {
            type Output = $crate::control::KinematicFormationCommand<T>;

            fn tick(&mut self, obs: &$crate::observation::Observation<'_, T>, dt: T) -> Self::Output {
                $crate::safety::FilteredTick::tick_filtered(self, obs, dt, &mut $crate::safety::Unfiltered)
            }

            fn actuation(output: &Self::Output) -> $crate::actuation::Actuation<T> {
                output.actuation
            }

            fn flags(output: &Self::Output) -> $crate::flags::TickFlags {
                output.flags
            }

            fn effort(output: &Self::Output) -> T {
                output.effort()
            }

            fn terms(output: &Self::Output, sink: &mut $crate::controller::TermSink<'_, T>) {
                output.each_term(sink);
            }

            fn shared(&self, _own: &$crate::state::OwnState<T>) -> [T; $crate::message::SHARED_LEN] {
                self.base.shared()
            }
        }
    };
}
pub(crate) use kinematic_controller;
