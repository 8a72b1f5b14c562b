//! An arbitrary sequence of broadcasts and delayed reads on a small network (any delay
//! profile, loss, broadcast period and history the checks accept): no panic, every read
//! answers one message per in-link, and no read returns a broadcast newer than the time it
//! asked for, `t - T_ij(t)` (P0 eq. (control law): `v_j(t - T_ij(t))`).
#![no_main]

use arbitrary::{Arbitrary, Unstructured};
use formation_core::{Message, Received, Vec3};
use formation_sim::network::{DelayProfile, Network, NetworkConfig, TopologyConfig};
use libfuzzer_sys::fuzz_target;

/// Most agents of a fuzzed network.
const MAX_AGENTS: usize = 4;

/// Most broadcasts a sender keeps in a fuzzed network (beyond, the histories alone would
/// take the fuzzer's memory; the scenario check bounds them for real runs).
const MAX_SLOTS: f64 = 1.0e5;

/// Longest fuzzed run [s].
const MAX_DURATION: f64 = 1.0e4;

/// Relative slack of the interpolated stamp over the asked time: the rounding of
/// `t_a + (t_b - t_a) s` with `s = (tau - t_a) / (t_b - t_a)`.
const STAMP_SLACK: f64 = 1e-9;

/// One step of the sequence.
#[derive(Arbitrary, Debug)]
enum Op {
    /// the clock moves on by `steps` hundredths of a second
    Advance { steps: u16 },
    /// the clock moves on by an arbitrary amount (ignored unless finite, >= 0 and in the run)
    AdvanceBy(f64),
    /// the first `count` agents offer a message at the clock
    Broadcast { count: u8, value: f64 },
    /// a broadcast at an arbitrary time before the clock or not finite (refused or kept)
    BroadcastAt { time: f64, count: u8 },
    /// `receiver` reads its in-links at the clock
    Receive { receiver: u8 },
}

/// The delay of every link.
#[derive(Arbitrary, Debug)]
enum Delay {
    None,
    Constant(f64),
    Decaying(f64, f64),
    Growing(f64, f64, f64),
    Piecewise(Vec<(f64, f64)>),
    Random(f64, f64, f64),
}

impl Delay {
    fn profile(self) -> DelayProfile {
        match self {
            Delay::None => DelayProfile::None,
            Delay::Constant(value) => DelayProfile::Constant { value },
            Delay::Decaying(a, b) => DelayProfile::Decaying { a, b },
            Delay::Growing(a, b, cap) => DelayProfile::Growing { a, b, cap },
            Delay::Piecewise(p) => {
                DelayProfile::Piecewise { points: p.into_iter().take(8).map(|(t, d)| [t, d]).collect() }
            }
            Delay::Random(min, max, hold) => DelayProfile::Random { min, max, hold },
        }
    }
}

/// The network and what is checked of it.
#[derive(Arbitrary, Debug)]
struct Input {
    agents: u8,
    ring: bool,
    delay: Delay,
    loss: f64,
    message_period: f64,
    history: f64,
    duration: f64,
    seed: u64,
    ops: Vec<Op>,
}

/// The message agent `j` offers at `t`.
fn message(j: usize, t: f64, value: f64) -> Message<f64> {
    Message::new(j as u16, t, Vec3::new(value, j as f64, t), Vec3::new(1.0, value, -value))
}

/// Checks one read by `receiver` at `t`: one answer per in-link, none newer than asked.
fn check_read(net: &Network, t: f64, receiver: usize, out: &[Received<f64>]) {
    assert_eq!(out.len(), net.in_degree(receiver), "one answer per in-link");
    for r in out {
        let from = usize::from(r.message.sender);
        let delay = net.delay(from, receiver, t).expect("an answer comes over a link");
        let delay = if delay.is_finite() && delay > 0.0 { delay } else { 0.0 };
        let asked = t - delay;
        let stamp = r.message.stamp;
        assert!(
            stamp == f64::NEG_INFINITY || stamp <= asked + STAMP_SLACK * (1.0 + asked.abs()),
            "link {from} -> {receiver}: at t = {t} with delay {delay} the read returned the broadcast of {stamp}, newer than {asked}"
        );
    }
}

fn run(input: Input) {
    let n = 1 + usize::from(input.agents) % MAX_AGENTS;
    let topology = if input.ring {
        TopologyConfig::Ring { weight: 1.0, bidirectional: false }
    } else {
        TopologyConfig::Complete { weight: 1.0 }
    };
    let config = NetworkConfig {
        topology,
        delay: input.delay.profile(),
        link_delays: Vec::new(),
        loss_probability: input.loss,
        message_period: input.message_period,
        history: input.history,
    };
    // histories too long for the fuzzer's memory are the scenario check's to refuse
    if !(config.history / config.message_period <= MAX_SLOTS) {
        return;
    }
    let duration = input.duration;
    if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION) {
        return;
    }
    let initial: Vec<Message<f64>> = (0..n).map(|j| message(j, 0.0, -1.0)).collect();
    let checked = config.validate(n, duration).is_ok();
    let Ok(mut net) = Network::new(&config, n, input.seed, &initial) else { return };
    let mut clock = 0.0_f64;
    let mut out = Vec::new();
    for op in input.ops {
        match op {
            Op::Advance { steps } => clock = (clock + f64::from(steps) * 0.01).min(duration),
            Op::AdvanceBy(dt) => {
                if dt.is_finite() && dt >= 0.0 && clock + dt <= duration {
                    clock += dt;
                }
            }
            Op::Broadcast { count, value } => {
                let messages: Vec<_> = (0..usize::from(count).min(n)).map(|j| message(j, clock, value)).collect();
                net.broadcast(clock, &messages);
            }
            Op::BroadcastAt { time, count } => {
                // a time after the clock would be a broadcast from the future of the reads
                if time.is_finite() && time > clock {
                    continue;
                }
                let messages: Vec<_> = (0..usize::from(count).min(n)).map(|j| message(j, time, 0.0)).collect();
                net.broadcast(time, &messages);
            }
            Op::Receive { receiver } => {
                let receiver = usize::from(receiver) % (n + 1);
                net.receive(clock, receiver, &mut out);
                // the bound holds for what the checks accept: every delay within the history
                if checked {
                    check_read(&net, clock, receiver, &out);
                }
            }
        }
    }
    let _ = net.stats();
}

fuzz_target!(|data: &[u8]| {
    if let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) {
        run(input);
    }
});
