//! Properties of the network's delayed reads over random delays, periods and losses
//! (proptest): P0 eq. (control law) reads `v_j(t - T_ij)`. A read never returns a broadcast
//! newer than `t - T_ij`; without loss it is never older than one broadcast period either,
//! and it is the linear interpolation of what was sent (a sender moving linearly is read
//! exactly where it was at the stamp).

use formation_core::{Message, Received, Vec3};
use formation_sim::network::{DelayProfile, Network, NetworkConfig, TopologyConfig};
use proptest::prelude::*;

/// History kept [s]: longer than every tested delay.
const HISTORY: f64 = 5.0;

/// Rounding allowed on interpolated stamps and positions [s, m].
const ROUNDING: f64 = 1e-9;

/// Agent 0's broadcast at `t`: on the line `p = (t, 2 t, 0)`.
fn on_the_line(t: f64) -> Message<f64> {
    Message::new(0, t, Vec3::new(t, 2.0 * t, 0.0), Vec3::new(1.0, 2.0, 0.0))
}

fn network(delay: f64, period: f64, loss: f64, seed: u64) -> Network {
    let config = NetworkConfig {
        topology: TopologyConfig::Complete { weight: 1.0 },
        delay: DelayProfile::Constant { value: delay },
        link_delays: Vec::new(),
        loss_probability: loss,
        message_period: period,
        history: HISTORY,
    };
    let initial = [on_the_line(0.0), on_the_line(0.0)];
    Network::new(&config, 2, seed, &initial).expect("a valid network")
}

proptest! {
    #[test]
    fn delayed_reads_are_never_newer_than_asked(
        delay in 0.0..2.0f64,
        period in prop_oneof![Just(0.01), Just(0.02), Just(0.05), Just(0.1)],
        loss in prop_oneof![Just(0.0), 0.0..0.5f64],
        steps in 1usize..400,
        seed in any::<u64>(),
    ) {
        let mut net = network(delay, period, loss, seed);
        let mut out: Vec<Received<f64>> = Vec::new();
        for k in 0..steps {
            let t = k as f64 * period;
            net.broadcast(t, &[on_the_line(t), on_the_line(t)]);
            net.receive(t, 1, &mut out);
            prop_assert_eq!(out.len(), 1);
            let m = out[0].message;
            let asked = t - delay;
            if m.stamp == f64::NEG_INFINITY {
                // the initial message: nothing delivered at or before the asked time
                prop_assert!(loss > 0.0 || asked < 0.0, "initial message at t = {t}, asked {asked}");
                continue;
            }
            prop_assert!(m.stamp <= asked + ROUNDING, "stamp {} newer than {asked} at t = {t}", m.stamp);
            if loss == 0.0 {
                prop_assert!(m.stamp >= asked - period - ROUNDING, "stamp {} older than {asked} by a period", m.stamp);
                prop_assert!((m.position.x - m.stamp).abs() <= ROUNDING * (1.0 + t), "{:?}", m);
                prop_assert!((m.position.y - 2.0 * m.stamp).abs() <= ROUNDING * (1.0 + t), "{:?}", m);
            }
        }
    }
}
