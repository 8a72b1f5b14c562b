//! The inputs of the measured ticks: every controller with the benches' gains, states and
//! warm starts, and the benches' observation with [`NEIGHBOURS`] neighbours, in any scalar.
//! The host benches (`benches/support/mod.rs`) build their controllers from these same
//! functions, so that the image's counts on the Cortex-M4F (`scripts/firmware-instructions`)
//! and the host's callgrind counts (`scripts/instructions`, the `/9` rows) are of the same
//! tick on the same inputs. `no_std`: the `f64` trigonometry is libm's and a refused
//! parameter set is `None`.

use formation_core::control::attitude_loop::AttitudeLoopParams;
use formation_core::control::cascade_pid::p4_table1;
use formation_core::control::integral_backstepping_smc::IbsmcGains;
use formation_core::control::{
    CascadePid, CollisionFreeFormation, CollisionFreeFormationParams, ConsensusFormation, ConsensusFormationParams,
    DelaySynchronization, DelaySynchronizationParams, ImprovedSmc, ImprovedSmcParams, Pbsmc, PbsmcParams, PidParams,
};
use formation_core::control::{
    FencingActuator, SlungLoadTransport, SlungLoadTransportParams, TargetFencing, TargetFencingParams,
};
use formation_core::formation::LoadTrajectoryParams;
use formation_core::formation::reference::FormationReferenceParams;
use formation_core::formation::super_ellipse::SuperEllipseParams;
use formation_core::graph::RangeWeightParams;
use formation_core::model::KinematicLimits;
use formation_core::model::OnboardModel;
use formation_core::model::ThrustLoadBankModel;
use formation_core::model::fixed_wing_point_mass::FixedWingParams;
use formation_core::observation::TargetReading;
use formation_core::observer::leader_estimator::LeaderEstimatorParams;
use formation_core::observer::{EdoParams, FixedTimeDifferentiatorParams, TargetEstimate};
use formation_core::performance::{EnvelopeKind, EnvelopeParams};
use formation_core::potential::{CollisionConnectivityParams, ObstaclePotentialParams, PairPotentialForm};
use formation_core::saturation::BoundaryLayer;
use formation_core::signal::Schedule;
use formation_core::{
    LeaderReading, Message, Observation, ObstacleReading, OwnState, Real, Received, SensedNeighbour, Vec3,
};

use crate::ticks::P4_DELAY_CAPACITY;

/// The benches' control period [s] (the `f64` value the constructors round, as there).
const DT: f64 = 0.01;

/// Neighbours of every measured tick: the benches' `/9` case.
pub const NEIGHBOURS: usize = 9;

/// Most obstacles a [`Case`] holds (P3 is measured at 0, 4 and 16, as in the benches).
pub const MAX_OBSTACLES: usize = 16;

/// The scalar constant `x`.
fn c<T: Real>(x: f64) -> T {
    formation_core::math::cst(x)
}

/// `sin x` in `f64` (libm, through the scalar trait: `core` has no `f64::sin`).
fn sin<T: Real>(x: T) -> T {
    x.sin()
}

/// `cos x` in `f64`, as [`sin`].
fn cos<T: Real>(x: T) -> T {
    x.cos()
}

/// P0's controller (Table 1 gains) on P0's fixed-wing model, warm-started at the bench
/// drone's own state.
pub fn p0_collision_free_formation<T: Real>() -> Option<CollisionFreeFormation<T>> {
    let params = CollisionFreeFormationParams::p0(OnboardModel::FixedWing(FixedWingParams::default()));
    let mut ctrl = CollisionFreeFormation::new(params).ok()?;
    ctrl.warm_start(&own_state());
    Some(ctrl)
}

/// P1's PBSMC (section 5.1 gains, Table 1 limits) in a slot 30 m behind the leader.
pub fn p1_pbsmc<T: Real>() -> Option<Pbsmc<T>> {
    Pbsmc::new(PbsmcParams::p1(slot())).ok()
}

/// P1's consensus (CC) baseline with the gains of scenarios/p1_pbsmc_formation.toml.
pub fn p1_consensus_formation<T: Real>() -> Option<ConsensusFormation<T>> {
    let params = ConsensusFormationParams {
        limits: KinematicLimits::default(),
        estimator: LeaderEstimatorParams::default(),
        offset: slot(),
        position_gain: c(0.05),
        velocity_gain: c(0.5),
        leader_weight: c(1.0),
    };
    ConsensusFormation::new(params).ok()
}

/// P1's improved SMC (ISMC) baseline with the gains of scenarios/p1_pbsmc_formation.toml.
pub fn p1_improved_smc<T: Real>() -> Option<ImprovedSmc<T>> {
    let params = ImprovedSmcParams {
        limits: KinematicLimits::default(),
        estimator: LeaderEstimatorParams::default(),
        offset: slot(),
        lambda: c(0.2),
        reaching_gain: c(0.5),
        switching_gain: c(0.5),
        boundary_layer: BoundaryLayer::Saturation { width: c(1.0) },
    };
    ImprovedSmc::new(params).ok()
}

/// P4's cascade PID as the benches build it.
pub type P4CascadePid<T> = CascadePid<T, P4_DELAY_CAPACITY>;

/// P4's delay-compensated synchronisation as the benches build it.
pub type P4DelaySynchronization<T> = DelaySynchronization<T, P4_DELAY_CAPACITY>;

/// P4's cascade PID (Table 1 gains), 1.5 kg quadrotor, 0.5 s position delay.
pub fn p4_cascade_pid<T: Real>() -> Option<P4CascadePid<T>> {
    let mut params = p4_table1(p4_reference(), c(1.5), c(DT));
    params.position_delay = c(0.5);
    CascadePid::new(params).ok()
}

/// P4's synchronisation controller with the gains of scenarios/p4_delay_synchronization.toml
/// (0.5 s delay, prediction on), drone 1 of a ring of 3.
pub fn p4_delay_synchronization<T: Real>() -> Option<P4DelaySynchronization<T>> {
    let params = DelaySynchronizationParams {
        reference: p4_reference(),
        mass: c(1.5),
        gravity: c(9.81),
        lambda1: Vec3::repeat(c(0.4)),
        lambda2: Vec3::repeat(c(0.25)),
        lambda3: Vec3::repeat(c(0.05)),
        chi: c(0.05),
        sync_integral_limit: c(10.0),
        sync_window: c(1.0),
        derivative_filter: c(0.05),
        previous: Some(0),
        next: Some(2),
        attitude: AttitudeLoopParams {
            angle_gain: Vec3::new(c(6.0), c(6.0), c(2.5)),
            rate: PidParams {
                kp: Vec3::new(c(0.1), c(0.1), c(0.2)),
                ki: Vec3::new(c(0.0), c(0.0), c(0.05)),
                kd: Vec3::new(c(0.002), c(0.002), c(0.0)),
                integral_limit: Vec3::repeat(c(0.05)),
                derivative_filter: c(0.01),
                output_limit: Vec3::repeat(c(1.0)),
            },
            delay: c(0.0),
        },
        position_delay: c(0.5),
        predict: true,
        period: c(DT),
        max_tilt: c(35.0_f64.to_radians()),
        max_thrust: c(1.5 * 9.81 * 2.0),
    };
    DelaySynchronization::new(params).ok()
}

/// A P4 reference: the centre at the bench drone, 50 m/s at 30 degrees, a 20 m circle slot.
fn p4_reference<T: Real>() -> FormationReferenceParams<T> {
    FormationReferenceParams {
        centre: Vec3::new(c(3.0), c(-2.0), c(120.0)),
        speed: Schedule::constant(c(50.0)),
        heading: Schedule::constant(c(30.0_f64.to_radians())),
        path_angle: Schedule::constant(c(0.0)),
        shape: Some(SuperEllipseParams {
            a: Schedule::constant(c(20.0)),
            b: Schedule::constant(c(20.0)),
            exponent: Schedule::constant(c(1.0)),
            phase: c(90.0_f64.to_radians()),
            phase_rate: c(0.0),
        }),
    }
}

/// P1 formation slot of the bench drone relative to the leader [m].
fn slot<T: Real>() -> Vec3<T> {
    Vec3::new(c(-30.0), c(0.0), c(0.0))
}

/// P2 Table 1 drone (1.8 kg, arm 0.2 m, inertia of Table 1) with P2's IPPC + IBSMC + EDO
/// (Tables 2 and 3, the gains and limits of scenarios/p2_slung_load_transport.toml), in the
/// slot `[1.5, 0, 2.598]` m of that scenario's first drone. The load's path is the
/// scenario's sinusoids carried along at the bench drone's velocity and placed so that the
/// slot is at the bench drone at the bench time (1 s), so that the tick starts inside every
/// envelope. One tick a period earlier is run first (it warm-starts the EDOs and the
/// formation generator), so the measured tick is not the first.
pub fn p2_slung_load_transport<T: Real>() -> Option<SlungLoadTransport<T>> {
    let row = |r0: f64, ri: f64, a: f64, g1: f64| EnvelopeParams {
        rho_0: c(r0),
        rho_inf: c(ri),
        alpha: c(a),
        gamma_1: c(g1),
        gamma_2: c(2.0),
        gamma_3: c(2.0),
        delta: c(0.8),
    };
    let own = own_state::<T>();
    let offset = Vec3::new(c(1.5), c(0.0), c(2.598_076_211_353_316));
    let amplitude = [3.0, 2.0, 0.5];
    let angular_frequency = [0.05, 0.1, 0.2];
    let phase = -core::f64::consts::FRAC_PI_2;
    let t = 1.0;
    // start + v t + A sin(w t + phase) + offset = own position at t = 1 s
    let start: [T; 3] = core::array::from_fn(|k| {
        own.position[k] - offset[k] - own.velocity[k] * c(t) - c(amplitude[k] * sin(angular_frequency[k] * t + phase))
    });
    let params = SlungLoadTransportParams {
        mass: c(1.8),
        gravity: c(9.81),
        inertia: [c(0.03), c(0.03), c(0.04)],
        arm_length: c(0.2),
        load: LoadTrajectoryParams {
            start,
            velocity: [own.velocity.x, own.velocity.y, own.velocity.z],
            amplitude: amplitude.map(c),
            angular_frequency: angular_frequency.map(c),
            phase: [c(phase); 3],
        },
        offset,
        coupling: c(1.0),
        envelope: Some(EnvelopeKind::Adaptive),
        envelopes: [
            row(0.5, 0.3, 0.5, 5.0),
            row(1.0, 0.5, 0.5, 5.0),
            row(1.0, 0.5, 0.8, 10.0),
            row(0.2, 0.1, 0.8, 10.0),
        ],
        gains: [
            IbsmcGains { k: [c(0.2), c(0.1), c(0.1), c(1.0), c(2.0)] },
            IbsmcGains { k: [c(20.0), c(15.0), c(2.0), c(1.0), c(2.0)] },
            IbsmcGains { k: [c(10.0), c(5.0), c(1.0), c(1.0), c(0.5)] },
        ],
        switching: [BoundaryLayer::Tanh { width: c(0.05) }, BoundaryLayer::Tanh { width: c(0.05) }],
        integral: true,
        observer: Some([
            EdoParams { l: [c(5.0), c(50.0), c(100.0)], phi_gain: c(0.0) },
            EdoParams { l: [c(5.0), c(50.0), c(100.0)], phi_gain: c(0.0) },
        ]),
        aux_gain: Some(c(5.0)),
        input_limits: [c(60.0), c(15.0), c(15.0), c(1.0)],
        yaw: c(0.0),
        max_tilt: c(35.0_f64.to_radians()),
        derivative_filter: c(0.02),
    };
    let mut ctrl = SlungLoadTransport::new(params).ok()?;
    // the warm-up tick one period earlier, one period's flight back along the path
    let mut warm = own;
    warm.position -= own.velocity * c::<T>(DT);
    formation_core::Controller::tick(&mut ctrl, &Observation::alone(c(t - DT), warm), c(DT));
    Some(ctrl)
}

/// P3 eq. (22) with the scenario-2 gains of scenarios/p3_fencing_manoeuvring_target.toml
/// (c1 = 0.7, c2 = 0.5, c3 = 1, k_c = 0.001, tau = 0.5, mu = 100 m, r_in = 10 m, D_s = 60 m,
/// chi = 2, varpi = 1.5, k_o = 1, the observer of that file) on P3's bounded fixed-wing
/// (section 4: 20 kg, T, n, phi bounds), the observer warm-started 0.6 m off the bench target.
pub fn p3_target_fencing<T: Real>() -> Option<TargetFencing<T>> {
    let (mu, r_in) = (c(100.0), c(10.0));
    let params = TargetFencingParams {
        c1: c(0.7),
        c2: c(0.5),
        c3: c(1.0),
        kc: c(0.001),
        weight: RangeWeightParams { sensing_range: mu, decay_rate: c(0.5) },
        pair: CollisionConnectivityParams {
            body_radius: r_in,
            avoidance_radius: c(60.0),
            sensing_range: mu,
            attraction: true,
            form: PairPotentialForm::ExponentOfRatio,
        },
        obstacle: ObstaclePotentialParams {
            body_radius: r_in,
            margin: c(2.0),
            sensing_range: mu,
            gain: c(1.0),
            varpi: c(1.5),
        },
        observer: FixedTimeDifferentiatorParams {
            alpha: c(0.9),
            beta: c(1.1),
            kappa: [c(15.0), c(75.0), c(125.0)],
            kappa_bar: [c(15.0), c(75.0), c(125.0)],
            substeps: 10,
        },
        actuator: FencingActuator::FixedWing(ThrustLoadBankModel::p3()),
    };
    let mut ctrl = TargetFencing::new(params).ok()?;
    let own = own_state::<T>();
    // 0.6 m off the measurement: the observer's error is not zero (at zero error its
    // `|e|^p` terms skip `powf`, which would hide most of its cost)
    ctrl.warm_start(TargetEstimate {
        position: target::<T>().position + Vec3::new(c(0.5), c(-0.3), c(0.2)),
        velocity: own.velocity,
        acceleration: Vec3::zeros(),
    });
    Some(ctrl)
}

/// The target every [`Case`] reports (P3 reads it; the other controllers ignore it): 10 m
/// to the bench drone's left, level with it, flying with it.
pub fn target<T: Real>() -> TargetReading<T> {
    TargetReading { position: own_state::<T>().position + Vec3::new(c(-5.0), c(8.66), c(0.0)) }
}

/// The bench drone: level flight at 50 m/s heading 30 degrees, 120 m up, in a local frame.
pub fn own_state<T: Real>() -> OwnState<T> {
    OwnState::new(Vec3::new(c(3.0), c(-2.0), c(120.0)), Vec3::new(c(43.3), c(25.0), c(0.5)))
}

/// The inputs of one tick with [`NEIGHBOURS`] neighbours (each both heard over the network
/// and sensed on board) and `obstacle_count` obstacles, as the benches' `Case`.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// own state
    pub own: OwnState<f32>,
    /// messages received
    pub received: [Received<f32>; NEIGHBOURS],
    /// neighbours sensed
    pub sensed: [SensedNeighbour<f32>; NEIGHBOURS],
    /// obstacles sensed (the first `obstacle_count`)
    pub obstacles: [ObstacleReading<f32>; MAX_OBSTACLES],
    /// obstacles in use
    pub obstacle_count: usize,
    /// the leader's state as heard (`None` in every bench case)
    pub leader: Option<LeaderReading<f32>>,
}

impl Case {
    /// Neighbours on a slightly irregular shell of 20 to 45 m around the drone, a little
    /// faster or slower than it; obstacles 30 to 60 m away (the benches' values).
    pub fn new(obstacle_count: usize) -> Self {
        let own = own_state::<f32>();
        let zero = Vec3::zeros();
        let mut received = [Received { weight: 0.0, message: Message::new(0, 0.0, zero, zero) }; NEIGHBOURS];
        let mut sensed = [SensedNeighbour { id: 0, relative_position: zero, relative_velocity: zero }; NEIGHBOURS];
        for k in 0..NEIGHBOURS {
            let a = k as f64 * 2.399_963; // golden angle: no two neighbours aligned
            let r = 20.0 + (k % 6) as f64 * 5.0;
            let rel = Vec3::new(c::<f32>(r * cos(a)), c(r * sin(a)), c(((k % 3) as f64 - 1.0) * 3.0));
            let dv = Vec3::new(c::<f32>(0.3 * sin(a)), c(-0.2 * cos(a)), c(0.05));
            let message = Message::new(k as u16 + 1, 0.0, own.position - rel, own.velocity - dv);
            received[k] = Received { weight: 1.0, message };
            sensed[k] = SensedNeighbour { id: k as u16 + 1, relative_position: rel, relative_velocity: dv };
        }
        let mut obstacles = [ObstacleReading { distance: 0.0, normal: zero }; MAX_OBSTACLES];
        for (k, o) in obstacles.iter_mut().enumerate() {
            let a = k as f64 * 1.7;
            *o = ObstacleReading {
                distance: c(30.0 + (k % 4) as f64 * 10.0),
                normal: Vec3::new(c(cos(a)), c(sin(a)), 0.0),
            };
        }
        Self { own, received, sensed, obstacles, obstacle_count: obstacle_count.min(MAX_OBSTACLES), leader: None }
    }

    /// As [`Case::new`] without obstacles, and the leader heard: 30 m ahead of the drone's
    /// slot, flying as the drone flies (50 m/s, heading 30 degrees), climbing at 2 degrees,
    /// so that the leader estimator's angles are not zero (not a bench case: the benches
    /// hear no leader, and their zero angles take libm's small-argument shortcut).
    pub fn with_leader() -> Self {
        let own = own_state::<f32>();
        let leader = LeaderReading {
            position: own.position + Vec3::new(26.0, 15.0, 0.0),
            speed: 50.0,
            heading: c(30.0_f64.to_radians()),
            path_angle: c(2.0_f64.to_radians()),
        };
        Self { leader: Some(leader), ..Self::new(0) }
    }

    /// The observation a tick reads (time 1 s, the target of [`target`]).
    pub fn observation(&self) -> Observation<'_, f32> {
        Observation {
            time: 1.0,
            own: self.own,
            received: &self.received,
            sensed: &self.sensed,
            obstacles: self.obstacles.get(..self.obstacle_count).unwrap_or(&[]),
            target: Some(target()),
            leader: self.leader,
        }
    }
}
