//! P3 eq. (22): cooperative target fencing,
//! `u_i = u_hat_T - c1 (p_i - p_T) - c2 (q_i - V_hat_T) - c3 sum_j a_ij (q_i - q_j)
//!        - sum_j a_ij k_c grad Psi_c(p_ij) - varpi sum_k k_o grad Psi_co(p_i, o_k)`,
//! with `V_hat_T`, `u_hat_T` from the fixed-time differentiator of eq. (8), `a_ij` of eq. (7)
//! over the neighbours the drone senses, then eq. (2) to thrust, load factor and bank on the
//! fixed-wing (or `m u` on the double integrator of the proofs).

use crate::actuation::Actuation;
use crate::controller::{Controller, TermSink};
use crate::error::{ParamError, positive};
use crate::flags::TickFlags;
use crate::graph::{RangeWeight, RangeWeightParams};
use crate::math::{Vec3, is_finite3};
use crate::model::ThrustLoadBankModel;
use crate::observation::Observation;
use crate::observer::{FixedTimeDifferentiator, FixedTimeDifferentiatorParams, TargetEstimate};
use crate::potential::{
    CollisionConnectivity, CollisionConnectivityParams, ObstaclePotential, ObstaclePotentialParams,
};
use crate::real::Real;

/// What the virtual acceleration is turned into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FencingActuator<T: Real> {
    /// `F = m u` on the double integrator of the proofs (no bound)
    DoubleIntegrator {
        /// mass [kg]
        mass: T,
    },
    /// eq. (2) to `[T, n, phi]` with the bounds of section 4
    FixedWing(ThrustLoadBankModel<T>),
}

/// Parameters of eq. (22).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetFencingParams<T: Real> {
    /// target-position gain `c1` [1/s^2]
    pub c1: T,
    /// target-velocity gain `c2` [1/s]
    pub c2: T,
    /// velocity-consensus gain `c3` [1/s]
    pub c3: T,
    /// potential gain `k_c` [m/s^2 per unit of phi_c]
    pub kc: T,
    /// link weights of eq. (7)
    pub weight: RangeWeightParams<T>,
    /// collision/connectivity potential of eqs. (16)-(17)
    pub pair: CollisionConnectivityParams<T>,
    /// obstacle potential of eqs. (19)-(21)
    pub obstacle: ObstaclePotentialParams<T>,
    /// the target observer of eq. (8)
    pub observer: FixedTimeDifferentiatorParams<T>,
    /// what the virtual acceleration drives
    pub actuator: FencingActuator<T>,
}

/// One tick's command with its breakdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FencingCommand<T: Real> {
    /// `u_i` [m/s^2]
    pub acceleration: Vec3<T>,
    /// `u_hat_T - c1 (p_i - p_T) - c2 (q_i - V_hat_T)` [m/s^2]
    pub navigation: Vec3<T>,
    /// `-c3 sum_j a_ij (q_i - q_j)` [m/s^2]
    pub consensus: Vec3<T>,
    /// `-sum_j a_ij k_c grad Psi_c` [m/s^2]
    pub pair: Vec3<T>,
    /// `u_co` [m/s^2]
    pub obstacle: Vec3<T>,
    /// observer estimates of the target
    pub estimate: TargetEstimate<T>,
    /// the physical input
    pub actuation: Actuation<T>,
    /// limits hit, bad inputs, breaches
    pub flags: TickFlags,
    /// which of `T`, `n`, `phi` hit a bound (fixed-wing only)
    pub input_saturated: [bool; 3],
}

/// The P3 controller of one drone.
#[derive(Clone, Copy, Debug)]
pub struct TargetFencing<T: Real> {
    params: TargetFencingParams<T>,
    weight: RangeWeight<T>,
    pair: CollisionConnectivity<T>,
    obstacle: ObstaclePotential<T>,
    observer: FixedTimeDifferentiator<T>,
}

impl<T: Real> TargetFencing<T> {
    /// Checks every block's parameters.
    pub fn new(params: TargetFencingParams<T>) -> Result<Self, ParamError> {
        positive("c1", params.c1)?;
        positive("c2", params.c2)?;
        positive("c3", params.c3)?;
        positive("kc", params.kc)?;
        match &params.actuator {
            FencingActuator::DoubleIntegrator { mass } => {
                positive("mass", *mass)?;
            }
            FencingActuator::FixedWing(m) => m.validate()?,
        }
        Ok(Self {
            weight: RangeWeight::new(params.weight)?,
            pair: CollisionConnectivity::new(params.pair)?,
            obstacle: ObstaclePotential::new(params.obstacle)?,
            observer: FixedTimeDifferentiator::new(params.observer)?,
            params,
        })
    }

    /// Starts the observer at a known target state.
    pub fn warm_start(&mut self, estimate: TargetEstimate<T>) {
        self.observer.reset(estimate);
    }

    /// The observer's current estimates.
    pub fn estimate(&self) -> TargetEstimate<T> {
        self.observer.estimate()
    }
}

impl<T: Real> Controller<T> for TargetFencing<T> {
    type Output = FencingCommand<T>;

    fn tick(&mut self, obs: &Observation<'_, T>, dt: T) -> FencingCommand<T> {
        let p = &self.params;
        let mut flags = TickFlags::default();
        let (p_i, q_i) = (obs.own.position, obs.own.velocity);
        let own_ok = is_finite3(&p_i) && is_finite3(&q_i);
        flags.non_finite_input |= !own_ok;
        let measured = obs.target.map(|t| t.position);
        if let Some(m) = measured {
            flags.non_finite_input |= !self.observer.update(&m, dt);
        }
        let est = self.observer.estimate();
        let p_t = measured.filter(is_finite3).unwrap_or(est.position);
        let zero = Vec3::zeros();
        let navigation =
            if own_ok { est.acceleration - (p_i - p_t) * p.c1 - (q_i - est.velocity) * p.c2 } else { zero };
        let (mut consensus, mut pair) = (zero, zero);
        for n in obs.sensed {
            if !(is_finite3(&n.relative_position) && is_finite3(&n.relative_velocity)) {
                flags.non_finite_input = true;
                continue;
            }
            let a = self.weight.weight(n.relative_position.norm());
            consensus -= n.relative_velocity * (p.c3 * a);
            let g = self.pair.gradient(&n.relative_position);
            flags.barrier_breached |= g.breached;
            pair -= g.gradient * (p.kc * a);
        }
        let o = self.obstacle.term(obs.obstacles);
        flags.barrier_breached |= o.breached;
        flags.non_finite_input |= o.non_finite;
        let acceleration = navigation + consensus + pair + o.acceleration;
        let (actuation, input_saturated) = match &p.actuator {
            FencingActuator::DoubleIntegrator { mass } => (Actuation::Force(acceleration * *mass), [false; 3]),
            FencingActuator::FixedWing(m) => {
                let c = m.inputs(&acceleration, &q_i);
                (Actuation::ThrustLoadBank(c.input), c.saturated)
            }
        };
        flags.saturated = input_saturated.iter().any(|s| *s);
        FencingCommand {
            acceleration,
            navigation,
            consensus,
            pair,
            obstacle: o.acceleration,
            estimate: est,
            actuation,
            flags,
            input_saturated,
        }
    }

    fn actuation(output: &FencingCommand<T>) -> Actuation<T> {
        output.actuation
    }

    fn flags(output: &FencingCommand<T>) -> TickFlags {
        output.flags
    }

    fn effort(output: &FencingCommand<T>) -> T {
        output.acceleration.norm()
    }

    fn terms(output: &FencingCommand<T>, sink: &mut TermSink<'_, T>) {
        sink("acceleration", output.acceleration);
        sink("navigation", output.navigation);
        sink("consensus", output.consensus);
        sink("pair_potential", output.pair);
        sink("obstacle_potential", output.obstacle);
        sink("target_velocity_estimate", output.estimate.velocity);
        sink("target_acceleration_estimate", output.estimate.acceleration);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::cst;
    use crate::observation::{ObstacleReading, SensedNeighbour, TargetReading};
    use crate::potential::PairPotentialForm;
    use crate::state::OwnState;

    fn params<T: Real>(actuator: FencingActuator<T>) -> TargetFencingParams<T> {
        TargetFencingParams {
            c1: cst(0.7),
            c2: cst(2.5),
            c3: T::one(),
            kc: cst(0.001),
            weight: RangeWeightParams { sensing_range: cst(100.0), decay_rate: cst(0.5) },
            pair: CollisionConnectivityParams {
                body_radius: cst(10.0),
                avoidance_radius: cst(20.0),
                sensing_range: cst(100.0),
                attraction: true,
                form: PairPotentialForm::default(),
            },
            obstacle: ObstaclePotentialParams {
                body_radius: cst(10.0),
                margin: cst(2.0),
                sensing_range: cst(100.0),
                gain: T::one(),
                varpi: cst(1.5),
            },
            observer: FixedTimeDifferentiatorParams::default(),
            actuator,
        }
    }

    #[test]
    fn terms_add_up_and_point_the_right_way() {
        let mut c = TargetFencing::new(params(FencingActuator::DoubleIntegrator { mass: 20.0_f64 })).unwrap();
        let v = Vec3::new(65.0, 0.0, 0.0);
        c.warm_start(TargetEstimate { position: Vec3::zeros(), velocity: v, acceleration: Vec3::zeros() });
        let sensed =
            [SensedNeighbour { id: 1, relative_position: Vec3::new(0.0, 25.0, 0.0), relative_velocity: Vec3::zeros() }];
        let obstacles = [ObstacleReading { distance: 30.0, normal: Vec3::new(0.0, 0.0, 1.0) }];
        let obs = Observation {
            sensed: &sensed,
            obstacles: &obstacles,
            target: Some(TargetReading { position: Vec3::zeros() }),
            ..Observation::alone(0.0, OwnState::new(Vec3::new(-40.0, 0.0, 0.0), v))
        };
        let out = c.tick(&obs, 0.01);
        assert!(out.navigation.x > 0.0, "pulled towards the target");
        assert!(out.pair.y > 0.0, "pushed away from the close neighbour (p_ij along +y)");
        assert!(out.obstacle.z > 0.0, "pushed away from the obstacle below");
        let sum = out.navigation + out.consensus + out.pair + out.obstacle;
        assert!((sum - out.acceleration).norm() < 1e-12);
        assert_eq!(out.actuation, Actuation::Force(out.acceleration * 20.0));
        assert!(!out.flags.any());
    }

    #[test]
    fn fixed_wing_inputs_stay_inside_their_bounds_f32() {
        let mut c = TargetFencing::new(params(FencingActuator::FixedWing(ThrustLoadBankModel::<f32>::p3()))).unwrap();
        let obs = Observation {
            target: Some(TargetReading { position: Vec3::new(0.0, 5000.0, 0.0) }),
            ..Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::new(65.0, 0.0, 0.0)))
        };
        let out = c.tick(&obs, 0.01);
        let Actuation::ThrustLoadBank(u) = out.actuation else { panic!("fixed-wing inputs") };
        assert!((10.0..=125.0).contains(&u.x) && (-1.5..=2.0).contains(&u.y) && u.z.abs() <= 1.3963);
        assert!(out.flags.saturated);
    }

    #[test]
    fn non_finite_readings_give_a_finite_command_and_a_flag() {
        let mut c = TargetFencing::new(params(FencingActuator::DoubleIntegrator { mass: 20.0_f64 })).unwrap();
        let sensed = [SensedNeighbour {
            id: 1,
            relative_position: Vec3::new(f64::NAN, 0.0, 0.0),
            relative_velocity: Vec3::zeros(),
        }];
        let obs = Observation {
            sensed: &sensed,
            target: Some(TargetReading { position: Vec3::new(f64::INFINITY, 0.0, 0.0) }),
            ..Observation::alone(0.0, OwnState::new(Vec3::zeros(), Vec3::new(65.0, 0.0, 0.0)))
        };
        let out = c.tick(&obs, 0.01);
        assert!(out.flags.non_finite_input);
        assert!(out.acceleration.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn bad_gains_are_refused_by_name() {
        let mut p = params(FencingActuator::DoubleIntegrator { mass: 20.0_f64 });
        p.c2 = 0.0;
        assert_eq!(TargetFencing::new(p).unwrap_err().parameter(), "c2");
        let mut p = params(FencingActuator::DoubleIntegrator { mass: 20.0_f64 });
        p.weight.decay_rate = 1.5;
        assert_eq!(TargetFencing::new(p).unwrap_err().parameter(), "decay_rate");
    }
}
