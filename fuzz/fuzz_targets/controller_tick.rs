//! Every shipped controller, built as the benches and the firmware image build it
//! (`formation_firmware_example::cases`), in `f32` or `f64`, ticked a few times on
//! observations whose numbers are arbitrary: the benches' values, nudged, replaced by any
//! number, by NaN, by an infinity or by a huge one. After every tick the command is finite
//! and within the kind's bound (the limits the controller's parameters give it).
#![no_main]

use arbitrary::{Arbitrary, Unstructured};
use formation_core::control::{
    CascadeCommand, DelaySyncCommand, FencingCommand, FormationCommand, KinematicFormationCommand, SlungLoadCommand,
};
use formation_core::math::cst;
use formation_core::model::KinematicLimits;
use formation_core::model::ThrustLoadBankLimits;
use formation_core::{
    Actuation, Controller, LeaderReading, Message, Observation, ObstacleReading, OwnState, Real, Received,
    SensedNeighbour, TargetReading, Vec3,
};
use formation_firmware_example::cases::{self, Case, MAX_OBSTACLES, NEIGHBOURS};
use libfuzzer_sys::fuzz_target;

/// Most ticks of one input.
const MAX_TICKS: usize = 8;

/// The benches' control period [s].
const DT: f64 = 0.01;

/// Relative slack of a bound: the rounding of the clamp's arithmetic in `f32`.
const RELATIVE_SLACK: f64 = 1e-5;

/// P2's `COMMAND_LIMIT_MULTIPLE` times the case's `input_limits` `[U1, U2, U3, U4]`, with its arm
/// length: the box of `(T, l U2, l U3, U4)`.
const P2_LIMITS: [f64; 4] = [3.0 * 60.0, 3.0 * 15.0 * 0.2, 3.0 * 15.0 * 0.2, 3.0 * 1.0];

/// P4's `max_thrust` (1.5 kg, two weights) and its rate loop's `output_limit` [N, N m].
const P4_LIMITS: [f64; 2] = [1.5 * 9.81 * 2.0, 1.0];

/// One number of the observation: the bench value, or something else.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Num {
    Bench,
    Nudged(i16),
    Scaled(i8),
    Any(f64),
    Nan,
    Inf,
    NegInf,
    Huge,
}

impl Num {
    fn apply(self, bench: f64) -> f64 {
        match self {
            Num::Bench => bench,
            Num::Nudged(d) => bench + f64::from(d) * 1e-2,
            Num::Scaled(e) => bench * 10f64.powi(i32::from(e) / 8),
            Num::Any(x) => x,
            Num::Nan => f64::NAN,
            Num::Inf => f64::INFINITY,
            Num::NegInf => f64::NEG_INFINITY,
            Num::Huge => 1e300,
        }
    }
}

/// One tick's observation: which numbers of the bench case change, and how.
#[derive(Arbitrary, Debug)]
struct Tick {
    time: Num,
    /// position, velocity, attitude, angular rate
    own: [Num; 12],
    neighbours: u8,
    obstacles: u8,
    target: Option<[Num; 3]>,
    leader: Option<[Num; 6]>,
    /// `(index, value)` changes of the neighbours' and obstacles' numbers
    changes: Vec<(u16, Num)>,
}

/// What is fuzzed.
#[derive(Arbitrary, Debug)]
struct Input {
    kind: u8,
    single: bool,
    ticks: Vec<Tick>,
}

/// Numbers per neighbour: a message (stamp, position, velocity, weight) and a sensing.
const PER_NEIGHBOUR: usize = 14;

/// Numbers per obstacle: distance and normal.
const PER_OBSTACLE: usize = 4;

/// The inputs of one tick in `T`.
struct Inputs<T: Real> {
    time: T,
    own: OwnState<T>,
    received: Vec<Received<T>>,
    sensed: Vec<SensedNeighbour<T>>,
    obstacles: Vec<ObstacleReading<T>>,
    target: Option<TargetReading<T>>,
    leader: Option<LeaderReading<T>>,
}

fn v3<T: Real>(x: [f64; 3]) -> Vec3<T> {
    Vec3::new(cst(x[0]), cst(x[1]), cst(x[2]))
}

fn f64s(v: &Vec3<f32>) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

impl<T: Real> Inputs<T> {
    /// The bench case with `tick`'s changes.
    fn of(tick: &Tick, base: &Case) -> Self {
        let mut numbers: Vec<f64> = Vec::with_capacity(NEIGHBOURS * PER_NEIGHBOUR + MAX_OBSTACLES * PER_OBSTACLE);
        for (r, s) in base.received.iter().zip(&base.sensed) {
            let m = &r.message;
            numbers.push(f64::from(m.stamp));
            numbers.extend(f64s(&m.position));
            numbers.extend(f64s(&m.velocity));
            numbers.push(f64::from(r.weight));
            numbers.extend(f64s(&s.relative_position));
            numbers.extend(f64s(&s.relative_velocity));
        }
        for o in &base.obstacles {
            numbers.push(f64::from(o.distance));
            numbers.extend(f64s(&o.normal));
        }
        for &(k, change) in tick.changes.iter().take(64) {
            let k = usize::from(k) % numbers.len();
            numbers[k] = change.apply(numbers[k]);
        }
        let own_bench: Vec<f64> = [base.own.position, base.own.velocity, base.own.attitude, base.own.angular_rate]
            .iter()
            .flat_map(f64s)
            .collect();
        let own: Vec<f64> = tick.own.iter().zip(&own_bench).map(|(n, &b)| n.apply(b)).collect();
        let neighbours = usize::from(tick.neighbours) % (NEIGHBOURS + 1);
        let mut received = Vec::new();
        let mut sensed = Vec::new();
        for (k, x) in numbers.chunks(PER_NEIGHBOUR).take(neighbours).enumerate() {
            let id = k as u16 + 1;
            let mut message = Message::new(id, cst(x[0]), v3([x[1], x[2], x[3]]), v3([x[4], x[5], x[6]]));
            message.shared = core::array::from_fn(|s| cst(x[(s % 6) + 1]));
            received.push(Received { weight: cst(x[7]), message });
            sensed.push(SensedNeighbour {
                id,
                relative_position: v3([x[8], x[9], x[10]]),
                relative_velocity: v3([x[11], x[12], x[13]]),
            });
        }
        let obstacle_numbers = &numbers[NEIGHBOURS * PER_NEIGHBOUR..];
        let obstacles = obstacle_numbers
            .chunks(PER_OBSTACLE)
            .take(usize::from(tick.obstacles) % (MAX_OBSTACLES + 1))
            .map(|x| ObstacleReading { distance: cst(x[0]), normal: v3([x[1], x[2], x[3]]) })
            .collect();
        let bench_target = f64s(&cases::target::<f32>().position);
        let target =
            tick.target.map(|t| TargetReading { position: v3(core::array::from_fn(|k| t[k].apply(bench_target[k]))) });
        let leader_bench =
            [base.own.position.x + 26.0, base.own.position.y + 15.0, base.own.position.z, 50.0, 0.52, 0.03];
        let leader = tick.leader.map(|l| {
            let x: [f64; 6] = core::array::from_fn(|k| l[k].apply(f64::from(leader_bench[k])));
            LeaderReading {
                position: v3([x[0], x[1], x[2]]),
                speed: cst(x[3]),
                heading: cst(x[4]),
                path_angle: cst(x[5]),
            }
        });
        Self {
            time: cst(tick.time.apply(1.0)),
            own: OwnState {
                position: v3([own[0], own[1], own[2]]),
                velocity: v3([own[3], own[4], own[5]]),
                attitude: v3([own[6], own[7], own[8]]),
                angular_rate: v3([own[9], own[10], own[11]]),
            },
            received,
            sensed,
            obstacles,
            target,
            leader,
        }
    }

    fn observation(&self) -> Observation<'_, T> {
        Observation {
            time: self.time,
            own: self.own,
            received: &self.received,
            sensed: &self.sensed,
            obstacles: &self.obstacles,
            target: self.target,
            leader: self.leader,
        }
    }
}

/// Whether `x` lies in `[lo, hi]` up to [`RELATIVE_SLACK`].
fn within<T: Real>(x: T, lo: f64, hi: f64) -> bool {
    let slack = RELATIVE_SLACK * lo.abs().max(hi.abs()).max(1.0);
    x.is_finite() && x >= cst(lo - slack) && x <= cst(hi + slack)
}

fn finite3<T: Real>(v: &Vec3<T>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// A command's bound: the check of one tick's output.
trait Bounded {
    /// `Err` names what is out of bound.
    fn check(&self) -> Result<(), String>;
}

fn thrust_torque<T: Real>(a: &Actuation<T>, thrust_max: f64, torque_max: [f64; 3]) -> Result<(), String> {
    let Actuation::ThrustTorque { thrust, torque } = *a else { return Err(format!("{a:?}: not a thrust and torque")) };
    let ok = within(thrust, 0.0, thrust_max) && (0..3).all(|k| within(torque[k], -torque_max[k], torque_max[k]));
    if ok { Ok(()) } else { Err(format!("{a:?} outside T in [0, {thrust_max}], |torque| <= {torque_max:?}")) }
}

impl<T: Real> Bounded for FormationCommand<T> {
    /// P0: `|F - trim| <= F_max` (the controller's own tolerance for the trim's rounding).
    fn check(&self) -> Result<(), String> {
        let f_max: T = cst(50.0);
        let tolerance = (self.trim.norm() + f_max) * T::default_epsilon() * cst(64.0);
        let manoeuvre = (self.applied - self.trim).norm();
        let ok = finite3(&self.actuation.as_vec3()) && finite3(&self.applied) && manoeuvre <= f_max + tolerance;
        if ok {
            Ok(())
        } else {
            Err(format!("{:?} with trim {:?}: |F - trim| = {manoeuvre:?} > F_max", self.applied, self.trim))
        }
    }
}

impl<T: Real> Bounded for KinematicFormationCommand<T> {
    /// P1: `V in [V_min, V_max]`, `chi in [-pi, pi]`, `gamma in [gamma_min, gamma_max]`.
    fn check(&self) -> Result<(), String> {
        let l = KinematicLimits::<f64>::default();
        let Actuation::SpeedHeadingPath(c) = self.actuation else { return Err(format!("{:?}", self.actuation)) };
        let pi = core::f64::consts::PI;
        let ok = within(c.x, l.min_speed, l.max_speed)
            && within(c.y, -pi, pi)
            && within(c.z, l.min_path_angle, l.max_path_angle);
        if ok { Ok(()) } else { Err(format!("{c:?} outside the P1 limits")) }
    }
}

impl<T: Real> Bounded for CascadeCommand<T> {
    /// P4: `T in [0, T_max]`, each torque within the rate loop's output limit.
    fn check(&self) -> Result<(), String> {
        thrust_torque(&self.actuation, P4_LIMITS[0], [P4_LIMITS[1]; 3])
    }
}

impl<T: Real> Bounded for DelaySyncCommand<T> {
    /// P4, as [`CascadeCommand`].
    fn check(&self) -> Result<(), String> {
        thrust_torque(&self.actuation, P4_LIMITS[0], [P4_LIMITS[1]; 3])
    }
}

impl<T: Real> Bounded for SlungLoadCommand<T> {
    /// P2: `U1 in [0, 3 U1_max]`, `|U_k| <= 3 U_k,max` (torques `l U2, l U3, U4`).
    fn check(&self) -> Result<(), String> {
        thrust_torque(&self.actuation, P2_LIMITS[0], [P2_LIMITS[1], P2_LIMITS[2], P2_LIMITS[3]])
    }
}

impl<T: Real> Bounded for FencingCommand<T> {
    /// P3: `T`, `n` and `|phi|` within the fixed-wing's limits.
    fn check(&self) -> Result<(), String> {
        let l = ThrustLoadBankLimits::<f64>::default();
        let Actuation::ThrustLoadBank(c) = self.actuation else { return Err(format!("{:?}", self.actuation)) };
        let ok = within(c.x, l.thrust[0], l.thrust[1])
            && within(c.y, l.load_factor[0], l.load_factor[1])
            && within(c.z, -l.bank, l.bank);
        if ok { Ok(()) } else { Err(format!("{c:?} outside the P3 limits")) }
    }
}

/// Builds a controller with `build`, then ticks it on every tick's observation.
fn ticks<T: Real, C>(build: fn() -> Option<C>, input: &Input, base: &Case)
where
    C: Controller<T>,
    C::Output: Bounded + core::fmt::Debug,
{
    let Some(mut ctrl) = build() else { panic!("the bench controller builds") };
    for (k, tick) in input.ticks.iter().take(MAX_TICKS).enumerate() {
        let inputs = Inputs::<T>::of(tick, base);
        let out = ctrl.tick(&inputs.observation(), cst(DT));
        if let Err(e) = out.check() {
            panic!("tick {k}: {e}\n{tick:?}");
        }
    }
}

/// Every kind in one scalar.
fn run<T: Real>(input: &Input) {
    let plain = Case::new(0);
    match input.kind % 8 {
        0 => ticks::<T, _>(cases::p0_collision_free_formation::<T>, input, &plain),
        1 => ticks::<T, _>(cases::p1_pbsmc::<T>, input, &Case::with_leader()),
        2 => ticks::<T, _>(cases::p1_consensus_formation::<T>, input, &Case::with_leader()),
        3 => ticks::<T, _>(cases::p1_improved_smc::<T>, input, &Case::with_leader()),
        4 => ticks::<T, _>(cases::p4_cascade_pid::<T>, input, &plain),
        5 => ticks::<T, _>(cases::p4_delay_synchronization::<T>, input, &plain),
        6 => ticks::<T, _>(cases::p2_slung_load_transport::<T>, input, &plain),
        _ => ticks::<T, _>(cases::p3_target_fencing::<T>, input, &Case::new(MAX_OBSTACLES)),
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) else { return };
    if input.single { run::<f32>(&input) } else { run::<f64>(&input) }
});
