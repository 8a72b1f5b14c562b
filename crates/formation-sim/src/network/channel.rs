//! The network at run time: broadcasts go into each sender's history, each link draws its
//! losses, and a receiver reads every in-link at `t - T_ij(t)`.

use core::ops::Range;
use core::sync::atomic::{AtomicU64, Ordering};

use formation_core::{Message, Received};
use rayon::prelude::*;

use super::config::NetworkConfig;
use super::delay::RealisedDelay;
use super::history::{BroadcastHistory, Read};
use super::link::Link;
use super::link_faults::{LinkFault, LinkFaults};
use crate::ConfigError;

/// Extra history slots beyond `history / message_period`: the sample just before the oldest
/// readable time, the one being written, and rounding of the broadcast schedule.
const HISTORY_MARGIN: f64 = 3.0;

/// Most history slots a sender may keep (beyond, the run would not fit in memory).
pub(crate) const MAX_HISTORY_SLOTS: f64 = 1.0e7;

/// From this many agents the broadcast runs across all cores.
const PARALLEL_MIN_AGENTS: usize = 256;

/// Senders (or links) per rayon task of the broadcast.
const PER_TASK: usize = 256;

/// History slots each sender needs: `history / message_period` and the margin.
pub(crate) fn history_slots(config: &NetworkConfig) -> f64 {
    (config.history / config.message_period).ceil() + HISTORY_MARGIN
}

/// Slots each sender's ring buffer holds for `slots` needed: a power of two (at least the
/// 64 of one delivery bit word), so slots are masks, not divisions.
pub(crate) fn history_capacity(slots: f64) -> usize {
    (slots as usize).next_power_of_two().max(64)
}

/// The simulated communication network: topology, per-link delays and losses, and the
/// bounded history from which `v_j(t - T_ij(t))` is read (P0 section 3.3).
#[derive(Debug)]
pub struct Network {
    /// broadcast period [s]
    period: f64,
    /// loss probability per message per link
    loss: f64,
    /// every agent's history, shared by its outgoing links
    senders: BroadcastHistory,
    /// every link, sorted by receiver then sender
    links: Vec<Link>,
    /// the distinct delays: one per link for `Random` profiles (their realisation depends
    /// on the link), one per distinct profile otherwise
    delays: Vec<RealisedDelay>,
    /// `delays` index of every link
    delay_of: Vec<u32>,
    /// `delays[k]` at `delay_time` [s]: each distinct delay computed once per instant
    delay_now: Vec<f64>,
    /// the instant `delay_now` holds (NaN before the first broadcast)
    delay_time: f64,
    /// in-links of agent `i` are `links[in_offsets[i]..in_offsets[i + 1]]`
    in_offsets: Vec<usize>,
    /// index `k` of the next due broadcast instant `k * period`
    next_broadcast: u64,
    /// broadcast instants so far
    broadcasts: u64,
    /// time of the last broadcast [s] (-inf before the first)
    last_broadcast: f64,
    /// largest age `t - stamp` of a broadcast a receiver read, as `f64` bits (>= 0, so the
    /// bit order is the number order); atomic so `receive` can take `&self`
    max_age_bits: AtomicU64,
    /// the `[[faults]]` on the links, aligned with `links` (empty: none)
    faults: LinkFaults,
}

/// One link as metrics see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInfo {
    /// sender `j`
    pub from: usize,
    /// receiver `i`
    pub to: usize,
    /// weight `c_ij`
    pub weight: f64,
    /// `T_ij` at the last broadcast instant (at `t = 0` before any) [s]
    pub delay_now: f64,
    /// messages delivered on this link so far
    pub delivered: u64,
    /// messages lost on this link so far
    pub lost: u64,
}

/// Totals over the run so far.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NetworkStats {
    /// broadcast instants (every agent broadcasts at each)
    pub broadcasts: u64,
    /// messages put on links (one per link per broadcast)
    pub sent: u64,
    /// messages that arrived
    pub delivered: u64,
    /// messages lost
    pub lost: u64,
    /// largest age `t - stamp` of a broadcast read by a receiver [s] (the initial messages,
    /// stamped `-inf`, are not counted); 0 before any read
    pub max_age: f64,
}

impl Network {
    /// The network of `config` over `n_agents` agents for the run seeded by `seed`;
    /// `initial[j]` is what agent `j` reads as before its first broadcast (the initial
    /// function of the delay system). Checks `config` but for the run-length bound on
    /// delays, which [`NetworkConfig::validate`] does with the duration.
    pub fn new(
        config: &NetworkConfig,
        n_agents: usize,
        seed: u64,
        initial: &[Message<f64>],
    ) -> Result<Self, ConfigError> {
        let links = config.resolve(n_agents)?;
        if initial.len() != n_agents {
            return Err(ConfigError::new(
                "",
                format!("{} initial messages for {n_agents} agents: give one per agent", initial.len()),
            ));
        }
        if n_agents > usize::from(u16::MAX) + 1 {
            return Err(ConfigError::new(
                "",
                format!("{n_agents} agents: a message names its sender in 16 bits, at most 65536 agents"),
            ));
        }
        let slots = history_slots(config);
        if slots.is_nan() || slots > MAX_HISTORY_SLOTS {
            return Err(ConfigError::new(
                "history",
                format!(
                    "history / message_period = {} broadcasts to keep per agent, more than {MAX_HISTORY_SLOTS}: shorten `history` or lengthen `message_period`",
                    slots - HISTORY_MARGIN
                ),
            ));
        }
        let capacity = history_capacity(slots);
        let period = config.message_period;
        let senders = BroadcastHistory::new(capacity, period, initial);
        let mut in_offsets = vec![0usize; n_agents + 1];
        for (e, _) in &links {
            in_offsets[e.to + 1] += 1;
        }
        for i in 0..n_agents {
            in_offsets[i + 1] += in_offsets[i];
        }
        let mut delays: Vec<RealisedDelay> = Vec::new();
        let mut delay_of = Vec::with_capacity(links.len());
        let mut default_delay: Option<u32> = None;
        let links = links
            .into_iter()
            .map(|(e, d)| {
                let delay = RealisedDelay::new(d, seed, e.from, e.to);
                // the links of the default profile share one delay (but for `Random`, whose
                // realisation is the link's); each override has its own
                let shared = !delay.is_random() && *delay.profile() == config.delay;
                match default_delay.filter(|_| shared) {
                    Some(k) => delay_of.push(k),
                    None => {
                        delay_of.push(delays.len() as u32);
                        if shared {
                            default_delay = Some(delays.len() as u32);
                        }
                        delays.push(delay.clone());
                    }
                }
                Link::new(e.from, e.to, e.weight, delay, seed, capacity)
            })
            .collect();
        Ok(Self {
            period: config.message_period,
            loss: config.loss_probability,
            senders,
            links,
            delay_now: vec![0.0; delays.len()],
            delays,
            delay_of,
            delay_time: f64::NAN,
            in_offsets,
            next_broadcast: 0,
            broadcasts: 0,
            last_broadcast: f64::NEG_INFINITY,
            max_age_bits: AtomicU64::new(0.0f64.to_bits()),
            faults: LinkFaults::default(),
        })
    }

    /// Every link as `(sender, receiver)`, in the order [`LinkFaults::new`] takes them.
    pub fn link_pairs(&self) -> Vec<(usize, usize)> {
        self.links.iter().map(|l| (l.from, l.to)).collect()
    }

    /// Sets the link faults of the run (built over [`Network::link_pairs`]).
    pub fn set_faults(&mut self, faults: LinkFaults) {
        self.faults = faults;
    }

    /// The link faults of the run.
    pub fn faults(&self) -> &LinkFaults {
        &self.faults
    }

    /// Every agent `j` offers `messages[j]` at time `t` [s]; called at each control instant.
    /// The network broadcasts it if one is due (first call, then every `message_period`)
    /// and draws its loss on each outgoing link (one random stream per link, so results
    /// do not depend on iteration order). Missing entries, non-finite or repeated times are
    /// skipped.
    ///
    /// It also evaluates every distinct link delay at `t`, once, for the receives at `t`.
    /// From 256 agents the senders' pushes and the links' draws run across all cores: each
    /// writes only its own history or link, so the result does not depend on the threads.
    pub fn broadcast(&mut self, t: f64, messages: &[Message<f64>]) {
        if t.is_finite() && t.to_bits() != self.delay_time.to_bits() {
            for (now, d) in self.delay_now.iter_mut().zip(&self.delays) {
                *now = d.at(t);
            }
            self.delay_time = t;
        }
        // tolerance so that accumulated control instants (0.1 + 0.2 ...) hit the schedule
        let due = self.next_broadcast as f64 * self.period - 1e-6 * self.period;
        if !t.is_finite() || t < due || t <= self.last_broadcast {
            return;
        }
        self.next_broadcast = ((t / self.period + 1e-6).floor() as u64).saturating_add(1);
        self.broadcasts += 1;
        self.last_broadcast = t;
        let parallel = self.senders.senders() >= PARALLEL_MIN_AGENTS;
        self.senders.push_all(t, messages, parallel);
        let (senders, loss) = (&self.senders, self.loss);
        if !self.faults.is_empty() {
            return self.transmit_with_faults(t, parallel);
        }
        let transmit = |link: &mut Link| {
            if let (true, Some(seq)) = (senders.fresh(link.from), senders.last_seq(link.from)) {
                link.transmit(seq, loss);
            }
        };
        if parallel {
            self.links.par_iter_mut().with_min_len(PER_TASK).for_each(transmit);
        } else {
            self.links.iter_mut().for_each(transmit);
        }
    }

    /// The transmission of the broadcast at `t` on every link, each dropped when one of the
    /// link's faults drops it (every fault draws, in its own stream, whatever the others do).
    fn transmit_with_faults(&mut self, t: f64, parallel: bool) {
        let (senders, loss) = (&self.senders, self.loss);
        let transmit = |(link, faults): (&mut Link, &mut Vec<LinkFault>)| {
            if let (true, Some(seq)) = (senders.fresh(link.from), senders.last_seq(link.from)) {
                let dropped = faults.iter_mut().fold(false, |d, f| f.drops(t) | d);
                link.transmit_unless(seq, loss, dropped);
            }
        };
        let per_link = &mut self.faults.per_link;
        if parallel {
            self.links.par_iter_mut().zip(per_link.par_iter_mut()).with_min_len(PER_TASK).for_each(transmit);
        } else {
            self.links.iter_mut().zip(per_link.iter_mut()).for_each(transmit);
        }
    }

    /// Clears `out` and fills it with what `receiver` knows at time `t` [s]: per in-link
    /// `j -> i`, the sender's broadcast at `tau = t - T_ij(t)`, interpolated between the
    /// two delivered broadcasts bracketing `tau` (stamp `tau`), or the latest delivered one
    /// held if the next was lost (its own stamp), or the initial message (stamp `-inf`).
    /// P0 eq. (control law): `v_j(t - T_ij(t))`. No allocation once `out` holds
    /// `in_degree(receiver)`; never panics.
    pub fn receive(&self, t: f64, receiver: usize, out: &mut Vec<Received<f64>>) {
        out.clear();
        let mut max_age: f64 = 0.0;
        let range = self.in_range(receiver);
        let cached = t.to_bits() == self.delay_time.to_bits();
        for (link, &k) in self.links[range.clone()].iter().zip(&self.delay_of[range]) {
            let delay = if cached { self.delay_now[k as usize] } else { link.delay.at(t) };
            let delay = if delay.is_finite() && delay > 0.0 { delay } else { 0.0 };
            let message = match self.senders.read(link.from, t - delay, link) {
                Read::Sample(m) => {
                    max_age = max_age.max(t - m.stamp);
                    m
                }
                Read::Initial(m) => m,
            };
            out.push(Received { weight: link.weight, message });
        }
        if max_age > 0.0 && max_age.is_finite() {
            let bits = max_age.to_bits();
            if bits > self.max_age_bits.load(Ordering::Relaxed) {
                self.max_age_bits.fetch_max(bits, Ordering::Relaxed);
            }
        }
    }

    fn in_range(&self, i: usize) -> Range<usize> {
        match (self.in_offsets.get(i), self.in_offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => a..b,
            _ => 0..0,
        }
    }

    /// Number of agents agent `i` hears directly (0 for an unknown agent).
    pub fn in_degree(&self, i: usize) -> usize {
        self.in_range(i).len()
    }

    /// Number of directed links.
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// Every link with its current delay and delivery counts, sorted by receiver then sender.
    pub fn links(&self) -> impl Iterator<Item = LinkInfo> + '_ {
        let t = if self.last_broadcast.is_finite() { self.last_broadcast } else { 0.0 };
        self.links.iter().map(move |l| LinkInfo {
            from: l.from,
            to: l.to,
            weight: l.weight,
            delay_now: l.delay.at(t),
            delivered: l.delivered,
            lost: l.lost,
        })
    }

    /// `T_ij(t)` [s] of the link `from -> to`, if there is one.
    pub fn delay(&self, from: usize, to: usize, t: f64) -> Option<f64> {
        let links = &self.links[self.in_range(to)];
        let k = links.binary_search_by_key(&from, |l| l.from).ok()?;
        Some(links[k].delay.at(t))
    }

    /// Totals over the run so far.
    pub fn stats(&self) -> NetworkStats {
        let (delivered, lost) = self.links.iter().fold((0, 0), |(d, l), link| (d + link.delivered, l + link.lost));
        NetworkStats {
            broadcasts: self.broadcasts,
            sent: delivered + lost,
            delivered,
            lost,
            max_age: f64::from_bits(self.max_age_bits.load(Ordering::Relaxed)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::{DelayProfile, Edge, LinkDelay, TopologyConfig};
    use formation_core::{SHARED_LEN, Vec3};

    /// Agent `j`'s broadcast at `t`: velocity a linear ramp `(1 + j) t + 1` in every component.
    fn ramp(j: usize, t: f64) -> Message<f64> {
        let v = (1.0 + j as f64) * t + 1.0;
        let mut m = Message::new(j as u16, t, Vec3::new(v, -v, 2.0 * v), Vec3::new(v, 2.0 * v, 3.0 * v));
        m.shared = [v; SHARED_LEN];
        m
    }

    fn initial(n: usize) -> Vec<Message<f64>> {
        (0..n).map(|j| ramp(j, -1.0)).collect()
    }

    fn config(topology: TopologyConfig, delay: DelayProfile) -> NetworkConfig {
        NetworkConfig {
            topology,
            delay,
            link_delays: vec![],
            loss_probability: 0.0,
            message_period: 0.01,
            history: 30.0,
        }
    }

    fn pair(delay: DelayProfile) -> NetworkConfig {
        config(TopologyConfig::Directed { edges: vec![Edge { from: 0, to: 1, weight: 2.0 }] }, delay)
    }

    /// Runs `net` with ramp broadcasts at every `dt` up to `t_end` (inclusive, by step count).
    fn run(net: &mut Network, n: usize, dt: f64, steps: usize) {
        for k in 0..=steps {
            let t = k as f64 * dt;
            let msgs: Vec<_> = (0..n).map(|j| ramp(j, t)).collect();
            net.broadcast(t, &msgs);
        }
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn ramp_is_read_back_exactly_at_t_minus_constant_delay() {
        let mut net = Network::new(&pair(DelayProfile::Constant { value: 0.155 }), 2, 1, &initial(2)).expect("valid");
        run(&mut net, 2, 0.01, 100);
        let mut out = Vec::new();
        net.receive(1.0, 1, &mut out);
        assert_eq!(out.len(), 1);
        let r = out[0];
        let tau = 1.0 - 0.155;
        let v = tau + 1.0;
        assert_eq!(r.weight, 2.0);
        assert_eq!(r.message.sender, 0);
        assert!(close(r.message.stamp, tau, 1e-12));
        assert!(close(r.message.velocity.x, v, 1e-12) && close(r.message.velocity.z, 3.0 * v, 1e-12));
        assert!(close(r.message.position.y, -v, 1e-12));
        assert!(r.message.shared.iter().all(|&x| close(x, v, 1e-12)));
        // agent 0 hears nobody
        net.receive(1.0, 0, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn decaying_delay_tends_to_the_undelayed_value() {
        let mut net = Network::new(&pair(DelayProfile::Decaying { a: 2.0, b: 1.0 }), 2, 1, &initial(2)).expect("valid");
        run(&mut net, 2, 0.01, 2000);
        let mut out = Vec::new();
        let mut errors = Vec::new();
        for t in [1.0, 5.0, 10.0, 20.0] {
            net.receive(t, 1, &mut out);
            let expected = (t - 2.0 * (-t).exp()) + 1.0;
            assert!(close(out[0].message.velocity.x, expected, 1e-9));
            errors.push((out[0].message.velocity.x - (t + 1.0)).abs());
        }
        assert!(errors.windows(2).all(|w| w[1] < w[0]));
        assert!(errors[3] < 1e-8);
    }

    #[test]
    fn initial_message_before_any_broadcast_or_with_a_delay_longer_than_t() {
        let init = initial(2);
        let net = Network::new(&pair(DelayProfile::None), 2, 1, &init).expect("valid");
        let mut out = Vec::new();
        net.receive(0.0, 1, &mut out);
        assert_eq!(out[0].message, Message { stamp: f64::NEG_INFINITY, ..init[0] });

        let mut net = Network::new(&pair(DelayProfile::Constant { value: 2.0 }), 2, 1, &init).expect("valid");
        run(&mut net, 2, 0.01, 150);
        net.receive(1.5, 1, &mut out);
        assert_eq!(out[0].message.velocity, init[0].velocity);
        assert_eq!(out[0].message.stamp, f64::NEG_INFINITY);
        // once t - T passes the first broadcast, the broadcasts are read
        run(&mut net, 2, 0.01, 300);
        net.receive(2.5, 1, &mut out);
        assert!(close(out[0].message.velocity.x, 1.5, 1e-12));
    }

    #[test]
    fn half_of_the_messages_are_lost_with_probability_half() {
        let mut c = config(TopologyConfig::Complete { weight: 1.0 }, DelayProfile::None);
        c.loss_probability = 0.5;
        let mut net = Network::new(&c, 5, 3, &initial(5)).expect("valid");
        run(&mut net, 5, 0.01, 999);
        let s = net.stats();
        assert_eq!(s.broadcasts, 1000);
        assert_eq!(s.sent, 20 * 1000);
        assert_eq!(s.delivered + s.lost, s.sent);
        let fraction = s.lost as f64 / s.sent as f64;
        assert!((fraction - 0.5).abs() < 0.02, "lost fraction {fraction}");
        // every link loses about half, independently
        for l in net.links() {
            let f = l.lost as f64 / 1000.0;
            assert!((f - 0.5).abs() < 0.07, "link {} -> {} lost {f}", l.from, l.to);
        }
    }

    #[test]
    fn lost_latest_broadcast_makes_the_receiver_hold_the_previous_delivered_one() {
        let mut c = pair(DelayProfile::None);
        c.loss_probability = 0.5;
        let mut net = Network::new(&c, 2, 11, &initial(2)).expect("valid");
        let mut out = Vec::new();
        let mut last_delivered: Option<f64> = None;
        let (mut holds, mut fresh) = (0, 0);
        for k in 0..400 {
            let t = k as f64 * 0.01;
            let lost_before = net.links().next().map(|l| l.lost);
            net.broadcast(t, &[ramp(0, t), ramp(1, t)]);
            let lost_now = net.links().next().map(|l| l.lost) != lost_before;
            net.receive(t, 1, &mut out);
            let m = out[0].message;
            if lost_now {
                holds += 1;
                match last_delivered {
                    Some(s) => {
                        assert_eq!(m.stamp, s);
                        assert!(close(m.velocity.x, s + 1.0, 1e-12));
                    }
                    None => assert_eq!(m.stamp, f64::NEG_INFINITY),
                }
            } else {
                fresh += 1;
                assert_eq!(m.stamp, t);
                last_delivered = Some(t);
            }
        }
        assert!(holds > 100 && fresh > 100);
        assert!(net.stats().max_age > 0.02);
    }

    #[test]
    fn zero_loss_delivers_everything() {
        let mut net = Network::new(
            &config(TopologyConfig::Ring { weight: 1.0, bidirectional: true }, DelayProfile::None),
            4,
            5,
            &initial(4),
        )
        .expect("valid");
        run(&mut net, 4, 0.01, 499);
        let s = net.stats();
        assert_eq!((s.sent, s.delivered, s.lost), (8 * 500, 8 * 500, 0));
        assert_eq!(s.max_age, 0.0);
    }

    #[test]
    fn broadcasts_follow_the_message_period() {
        let mut c = pair(DelayProfile::None);
        c.message_period = 0.1;
        let mut net = Network::new(&c, 2, 1, &initial(2)).expect("valid");
        // control instants every 0.01 s, accumulated the way a simulator does
        let mut t = 0.0;
        for _ in 0..1000 {
            net.broadcast(t, &[ramp(0, t), ramp(1, t)]);
            t += 0.01;
        }
        assert_eq!(net.stats().broadcasts, 100);
        // between broadcasts the receiver interpolates: t = 0.95 reads 0.95 exactly
        let mut out = Vec::new();
        net.receive(0.95, 1, &mut out);
        assert!(close(out[0].message.velocity.x, 1.95, 1e-9));
    }

    #[test]
    fn same_seed_gives_identical_received_values() {
        let mut c =
            config(TopologyConfig::Complete { weight: 1.0 }, DelayProfile::Random { min: 0.0, max: 0.5, hold: 0.3 });
        c.loss_probability = 0.3;
        let read_all = |seed: u64| {
            let mut net = Network::new(&c, 4, seed, &initial(4)).expect("valid");
            run(&mut net, 4, 0.01, 300);
            let mut all = Vec::new();
            let mut out = Vec::new();
            // read in reverse agent order: the results must not depend on the order
            for i in (0..4).rev() {
                net.receive(3.0, i, &mut out);
                all.extend(out.iter().copied());
            }
            (all, net.stats())
        };
        let (a, sa) = read_all(9);
        let (b, sb) = read_all(9);
        let (d, _) = read_all(10);
        assert_eq!(a, b);
        assert_eq!(sa, sb);
        assert_ne!(a, d);
    }

    #[test]
    fn receive_does_not_reallocate_once_out_has_capacity() {
        let mut net = Network::new(
            &config(TopologyConfig::Complete { weight: 1.0 }, DelayProfile::Constant { value: 0.03 }),
            6,
            1,
            &initial(6),
        )
        .expect("valid");
        run(&mut net, 6, 0.01, 100);
        let mut out = Vec::with_capacity(net.in_degree(0));
        let (ptr, cap) = (out.as_ptr(), out.capacity());
        for i in 0..6 {
            net.receive(1.0, i, &mut out);
            assert_eq!(out.len(), 5);
        }
        assert_eq!((out.as_ptr(), out.capacity()), (ptr, cap));
    }

    #[test]
    fn never_panics_on_odd_inputs() {
        let mut c = pair(DelayProfile::Constant { value: 5.0 });
        c.history = 1.0; // shorter than the delay: refused by validate, but must not panic
        assert!(c.validate(2, 10.0).is_err());
        let mut net = Network::new(&c, 2, 1, &initial(2)).expect("structurally valid");
        let mut out = Vec::new();
        for t in [f64::NAN, f64::NEG_INFINITY, f64::INFINITY, -3.0, 0.0] {
            net.receive(t, 1, &mut out);
            net.receive(t, 99, &mut out);
            net.broadcast(t, &[]);
        }
        run(&mut net, 2, 0.01, 1000);
        net.broadcast(20.0, &[ramp(0, 20.0)]); // one message for two agents
        net.broadcast(19.0, &[ramp(0, 19.0), ramp(1, 19.0)]); // time going back
        net.receive(10.0, 1, &mut out);
        assert_eq!(out.len(), 1);
        // 10 - 5 s is older than the 128 broadcasts kept (0.01 ... 10 s and 20 s): the oldest
        // kept, at 8.74 s, is held; the odd calls did not derail the schedule
        assert!(close(out[0].message.stamp, 8.74, 1e-9));
        assert!(close(out[0].message.velocity.x, 9.74, 1e-9));
    }

    #[test]
    fn lookups_by_link() {
        let mut c = config(
            TopologyConfig::Adjacency { matrix: vec![vec![0.0, 0.0, 1.5], vec![3.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]] },
            DelayProfile::Constant { value: 1.0 },
        );
        c.link_delays = vec![LinkDelay { from: 2, to: 0, delay: DelayProfile::Decaying { a: 0.2, b: 0.4 } }];
        let net = Network::new(&c, 3, 1, &initial(3)).expect("valid");
        assert_eq!(net.link_count(), 3);
        assert_eq!((net.in_degree(0), net.in_degree(1), net.in_degree(7)), (1, 1, 0));
        assert_eq!(net.delay(0, 1, 5.0), Some(1.0));
        assert_eq!(net.delay(2, 0, 0.0), Some(0.2));
        assert_eq!(net.delay(1, 0, 0.0), None);
        let links: Vec<_> = net.links().map(|l| (l.from, l.to, l.weight)).collect();
        assert_eq!(links, vec![(2, 0, 1.5), (0, 1, 3.0), (1, 2, 1.0)]);
        let mut out = Vec::new();
        net.receive(0.0, 1, &mut out);
        assert_eq!((out[0].message.sender, out[0].weight), (0, 3.0));
    }

    #[test]
    fn new_refuses_bad_config_and_initial_messages() {
        let c = pair(DelayProfile::Decaying { a: 1.0, b: 0.0 });
        assert_eq!(Network::new(&c, 2, 1, &initial(2)).err().map(|e| e.path), Some("delay.b".into()));
        assert!(Network::new(&pair(DelayProfile::None), 2, 1, &initial(1)).is_err());
        let mut huge = pair(DelayProfile::None);
        huge.message_period = 1e-9;
        assert_eq!(Network::new(&huge, 2, 1, &initial(2)).err().map(|e| e.path), Some("history".into()));
    }
}
