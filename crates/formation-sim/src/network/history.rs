//! Every sender's bounded broadcast history and the delayed read `x_j(t - T_ij(t))`.
//!
//! The histories are stored **time-major within blocks of senders**: the senders are cut
//! into blocks of up to 256 consecutive indices, and within a block the broadcasts of
//! one slot (one instant, when all senders broadcast together) lie side by side. A
//! broadcast instant then writes one contiguous row per block, and the delayed reads of
//! neighbouring receivers (which hear neighbouring senders at about the same `t - T`) fall
//! in the same rows, instead of striding one whole history (64 messages, 8.7 kB) per
//! sender. Each block is written by one task, so the pushes run in parallel without
//! sharing. Every sender keeps its own sequence numbers: the layout changes where a
//! broadcast is stored, never which one a read finds.
//!
//! A slot is one cache line: the broadcast time with the position and velocity (a read
//! touches the two slots bracketing `t - T`, the times it compares and the values it
//! interpolates on the same lines). The controller-specific `shared` values lie apart and
//! are stored only for blocks in which some drone has broadcast one that is not +0.0 (P0's
//! controller shares nothing): until then every stored `shared` would be +0.0, and so would
//! every read of it, interpolated or held, so the block neither writes nor reads them.

use formation_core::{Message, SHARED_LEN, Vec3};
use rayon::prelude::*;

use super::link::Link;

/// Most senders per block (a power of two): a block's row of one slot is 256 slots, 16 kB.
const MAX_BLOCK: usize = 256;

/// One kept broadcast, on one cache line: its time and what every controller reads of it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Slot {
    /// broadcast time (the message's stamp) [s]
    time: f64,
    /// sender's position [m]
    position: Vec3<f64>,
    /// sender's velocity [m/s]
    velocity: Vec3<f64>,
}

impl Slot {
    fn of(message: &Message<f64>) -> Self {
        Self { time: message.stamp, position: message.position, velocity: message.velocity }
    }
}

/// The controller-specific part of a broadcast.
type Shared = [f64; SHARED_LEN];

/// Whether `shared` is all +0.0 (bit for bit: a -0.0 counts as a value).
fn is_plain_zero(shared: &Shared) -> bool {
    shared.iter().all(|x| x.to_bits() == 0)
}

/// What one sender keeps beside its slots.
#[derive(Debug, Clone)]
struct SenderHead {
    /// sequence number of the next broadcast (= broadcasts so far)
    next_seq: u64,
    /// the initial function of the delay system: what this agent "broadcast" before t = 0
    initial: Message<f64>,
    /// whether this agent broadcast at the last broadcast instant
    fresh: bool,
}

/// The last `capacity` broadcasts of every agent in ring buffers (never grow), each shared
/// by all the agent's outgoing links; before its first broadcast an agent reads as its
/// initial message.
#[derive(Debug, Clone)]
pub(crate) struct BroadcastHistory {
    /// slots per sender (a power of two)
    capacity: usize,
    /// senders per block (a power of two, at most [`MAX_BLOCK`])
    block: usize,
    /// `log2(block)`: the block of sender `j` is `j >> block_shift`, its column
    /// `j & (block - 1)` (a shift and a mask, not a division by a run-time block size)
    block_shift: u32,
    /// the broadcasts, times per sender strictly increasing in sequence order; sender `j`'s
    /// slot `k` is at [`BroadcastHistory::index`]`(j, k)`
    slots: Vec<Slot>,
    /// their `shared` values, same places (zero-initialised: pages of a block that never
    /// shares are never touched)
    shared: Vec<Shared>,
    /// per block: whether a `shared` not all +0.0 has been broadcast (or was initial) in it,
    /// from when on the block stores and reads `shared`
    shares: Vec<bool>,
    /// one per sender
    heads: Vec<SenderHead>,
    /// `1 / message_period` [1/s]: first guess of where a time lies in a history
    rate: f64,
}

/// How a delayed read was answered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Read {
    /// interpolated between two delivered broadcasts, or held on the latest delivered one
    Sample(Message<f64>),
    /// nothing delivered yet (or nothing left in the history): the initial message
    Initial(Message<f64>),
}

/// One block's rows as `push_all` hands them to a task: the block's index, its senders' heads,
/// its slots and shared values (time-major), and whether it shares.
type BlockRows<'a> = (usize, (((&'a mut [SenderHead], &'a mut [Slot]), &'a mut [Shared]), &'a mut bool));
impl BroadcastHistory {
    /// Empty histories of `capacity` slots (a power of two) for the agents whose initial
    /// messages are `initial` (agent `j` = `initial[j]`, renamed sender `j`), broadcasting
    /// about every `period` seconds.
    pub(crate) fn new(capacity: usize, period: f64, initial: &[Message<f64>]) -> Self {
        debug_assert!(capacity.is_power_of_two());
        let block = initial.len().next_power_of_two().min(MAX_BLOCK);
        let heads: Vec<SenderHead> = initial
            .iter()
            .enumerate()
            .map(|(j, m)| SenderHead {
                next_seq: 0,
                initial: Message { sender: j as u16, stamp: f64::NEG_INFINITY, ..*m },
                fresh: false,
            })
            .collect();
        let blocks = initial.len().div_ceil(block);
        let mut slots = Vec::with_capacity(blocks * block * capacity);
        let mut shared = vec![[0.0; SHARED_LEN]; blocks * block * capacity];
        let mut shares = vec![false; blocks];
        for (b, block_shares) in shares.iter_mut().enumerate() {
            *block_shares = heads.iter().skip(b * block).take(block).any(|h| !is_plain_zero(&h.initial.shared));
            for _slot in 0..capacity {
                for c in 0..block {
                    // the padding of the last block is never read
                    let head = heads.get(b * block + c).unwrap_or(&heads[0]);
                    if *block_shares {
                        shared[slots.len()] = head.initial.shared;
                    }
                    slots.push(Slot::of(&head.initial));
                }
            }
        }
        Self { capacity, block, block_shift: block.trailing_zeros(), slots, shared, shares, heads, rate: 1.0 / period }
    }

    /// Number of senders.
    pub(crate) fn senders(&self) -> usize {
        self.heads.len()
    }

    /// Where sender `j`'s slot `k` is stored: its block, then the slot's row, then its column.
    #[inline]
    fn index(&self, j: usize, k: usize) -> usize {
        let (b, c) = (j >> self.block_shift, j & (self.block - 1));
        ((b * self.capacity + k) << self.block_shift) + c
    }

    /// Every agent `j` broadcasts `messages[j]` at `t` (overwriting its oldest slot); an
    /// agent without a message, or whose `t` is not finite or not after its previous
    /// broadcast, does not (its `fresh` is false). In parallel, one task per block, when asked.
    pub(crate) fn push_all(&mut self, t: f64, messages: &[Message<f64>], parallel: bool) {
        let (block, capacity) = (self.block, self.capacity);
        let rows = block * capacity;
        let push = |(b, (((heads, slots), shared), shares)): BlockRows<'_>| {
            for (c, head) in heads.iter_mut().enumerate() {
                let mut column =
                    ColumnMut { slots: &mut slots[c..], shared: &mut shared[c..], shares, block, head, capacity };
                column.head.fresh = messages.get(b * block + c).is_some_and(|m| column.push(t, m));
            }
        };
        let blocks = self
            .heads
            .chunks_mut(block)
            .zip(self.slots.chunks_mut(rows))
            .zip(self.shared.chunks_mut(rows))
            .zip(self.shares.iter_mut());
        if parallel {
            let blocks = self
                .heads
                .par_chunks_mut(block)
                .zip(self.slots.par_chunks_mut(rows))
                .zip(self.shared.par_chunks_mut(rows))
                .zip(self.shares.par_iter_mut());
            blocks.enumerate().for_each(push);
        } else {
            blocks.enumerate().for_each(push);
        }
    }

    /// Whether agent `j` broadcast at the last broadcast instant.
    pub(crate) fn fresh(&self, j: usize) -> bool {
        self.heads.get(j).is_some_and(|h| h.fresh)
    }

    /// Sequence number of agent `j`'s latest broadcast.
    pub(crate) fn last_seq(&self, j: usize) -> Option<u64> {
        self.heads.get(j)?.next_seq.checked_sub(1)
    }

    /// Sender `j`'s history, for reading.
    fn column(&self, j: usize) -> Column<'_> {
        let start = self.index(j, 0);
        // = index(j, capacity - 1) + 1, without a second index computation
        let end = start + ((self.capacity - 1) << self.block_shift) + 1;
        Column {
            slots: &self.slots[start..end],
            shared: self.shares[j >> self.block_shift].then(|| &self.shared[start..end]),
            block: self.block,
            head: &self.heads[j],
            capacity: self.capacity as u64,
            rate: self.rate,
        }
    }

    /// What the receiver of `link` knows of sender `j`'s broadcast at time `tau`: linear
    /// interpolation between the delivered broadcasts bracketing `tau`; the latest delivered
    /// one held if the broadcast right after `tau` was lost or not yet made.
    /// P0 eq. (control law): `v_j(t - T_ij(t))`.
    pub(crate) fn read(&self, j: usize, tau: f64, link: &Link) -> Read {
        self.column(j).read(tau, link)
    }
}

/// One sender's slots for writing: slot `k` at `k * block` of `slots` and `shared`.
struct ColumnMut<'a> {
    slots: &'a mut [Slot],
    shared: &'a mut [Shared],
    /// whether the sender's block stores `shared`
    shares: &'a mut bool,
    block: usize,
    head: &'a mut SenderHead,
    capacity: usize,
}

impl ColumnMut<'_> {
    /// Records the broadcast `message` at time `t` (overwriting the oldest); refuses (false)
    /// a time that is not finite or not after the previous broadcast.
    fn push(&mut self, t: f64, message: &Message<f64>) -> bool {
        let mask = self.capacity as u64 - 1;
        let after_last =
            self.head.next_seq.checked_sub(1).is_none_or(|s| t > self.slots[(s & mask) as usize * self.block].time);
        if !t.is_finite() || !after_last {
            return false;
        }
        let k = (self.head.next_seq & mask) as usize * self.block;
        self.slots[k] = Slot { time: t, position: message.position, velocity: message.velocity };
        *self.shares = *self.shares || !is_plain_zero(&message.shared);
        if *self.shares {
            self.shared[k] = message.shared;
        }
        self.head.next_seq += 1;
        true
    }
}

/// One sender's slots for reading: slot `k` at `k * block` of `slots` and `shared`.
struct Column<'a> {
    slots: &'a [Slot],
    /// `None` while the sender's block has shared nothing but +0.0
    shared: Option<&'a [Shared]>,
    block: usize,
    head: &'a SenderHead,
    capacity: u64,
    rate: f64,
}

impl Column<'_> {
    fn len(&self) -> u64 {
        self.head.next_seq.min(self.capacity)
    }

    fn oldest(&self) -> u64 {
        self.head.next_seq - self.len()
    }

    fn slot(&self, seq: u64) -> usize {
        (seq & (self.capacity - 1)) as usize
    }

    /// The kept broadcast `seq` as it was sent.
    fn message(&self, seq: u64) -> Message<f64> {
        let k = self.slot(seq) * self.block;
        let slot = &self.slots[k];
        let shared = self.shared.map_or([0.0; SHARED_LEN], |s| s[k]);
        Message {
            sender: self.head.initial.sender,
            stamp: slot.time,
            position: slot.position,
            velocity: slot.velocity,
            shared,
        }
    }

    /// Time of the `m`-th kept broadcast (0 = the oldest), `m < len`, from the oldest's slot
    /// `base` without a division.
    #[inline]
    fn time_at(&self, base: usize, m: u64) -> f64 {
        let k = base + m as usize;
        let capacity = self.capacity as usize;
        self.slots[if k >= capacity { k - capacity } else { k } * self.block].time
    }

    /// Number of kept broadcasts with time `<= tau`. The broadcasts come about every
    /// `period`: the count is first guessed from the oldest time and checked against its
    /// two neighbours (one or two reads); a binary search settles any other case. Times are
    /// strictly increasing, so both give the one count bracketing `tau`.
    fn count_at_or_before(&self, tau: f64) -> u64 {
        let len = self.len();
        let base = self.slot(self.oldest());
        if len == 0 || tau.is_nan() || tau < self.time_at(base, 0) {
            return 0;
        }
        let guess = ((tau - self.time_at(base, 0)) * self.rate).floor();
        if guess.is_finite() && guess >= 0.0 {
            // count = guess + 1 if time(guess) <= tau < time(guess + 1)
            let g = (guess as u64).min(len - 1);
            if self.time_at(base, g) <= tau {
                if g + 1 == len || self.time_at(base, g + 1) > tau {
                    return g + 1;
                }
            } else if self.time_at(base, g - 1) <= tau {
                // g >= 1 here: time(0) <= tau
                return g;
            }
        }
        let (mut lo, mut hi) = (0u64, len);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.time_at(base, mid) <= tau {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// See [`BroadcastHistory::read`].
    fn read(&self, tau: f64, link: &Link) -> Read {
        let oldest = self.oldest();
        let mut count = self.count_at_or_before(tau);
        if count == 0 {
            if oldest == 0 {
                return Read::Initial(self.head.initial);
            }
            // older than the history (only with a delay beyond `history`): the oldest kept
            count = 1;
        }
        let at = oldest + count - 1;
        let Some(a) = link.latest_delivered(at, oldest) else {
            return Read::Initial(self.head.initial);
        };
        let ma = self.message(a);
        let b = at + 1;
        if b >= self.head.next_seq || !link.is_delivered(b) {
            return Read::Sample(ma);
        }
        let mb = self.message(b);
        let (ta, tb) = (ma.stamp, mb.stamp);
        let s = ((tau - ta) / (tb - ta)).clamp(0.0, 1.0);
        if !s.is_finite() {
            return Read::Sample(ma);
        }
        Read::Sample(interpolate(&ma, &mb, s))
    }
}

/// `a + s (b - a)` for every field (stamp included), component-wise.
fn interpolate(a: &Message<f64>, b: &Message<f64>, s: f64) -> Message<f64> {
    let mut shared = [0.0; SHARED_LEN];
    for (k, x) in shared.iter_mut().enumerate() {
        *x = a.shared[k] + (b.shared[k] - a.shared[k]) * s;
    }
    Message {
        sender: a.sender,
        stamp: a.stamp + (b.stamp - a.stamp) * s,
        position: a.position + (b.position - a.position) * s,
        velocity: a.velocity + (b.velocity - a.velocity) * s,
        shared,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::DelayProfile;
    use crate::network::delay::RealisedDelay;
    use crate::rng::Rng;
    use formation_core::Vec3;

    fn message(t: f64) -> Message<f64> {
        let mut m = Message::new(0, t, Vec3::new(t, 2.0 * t, -t), Vec3::new(1.0, t, 3.0 * t));
        m.shared[SHARED_LEN - 1] = 10.0 * t;
        m
    }

    fn link(capacity: usize) -> Link {
        Link::new(0, 1, 1.0, RealisedDelay::new(DelayProfile::None, 0, 0, 1), 0, capacity)
    }

    #[test]
    fn every_field_is_interpolated() {
        let m = interpolate(&message(1.0), &message(2.0), 0.25);
        assert_eq!(m, Message { stamp: 1.25, ..message(1.25) });
    }

    #[test]
    fn history_never_grows_and_keeps_the_latest() {
        let mut h = BroadcastHistory::new(64, 1.0, &[message(0.0)]);
        let mut l = link(64);
        for k in 0..1000 {
            h.push_all(k as f64, &[message(k as f64)], false);
            assert!(h.fresh(0));
            l.transmit(k, 0.0);
        }
        assert_eq!((h.slots.len(), h.shared.len()), (64, 64));
        assert_eq!(h.slots.capacity(), 64);
        assert_eq!(h.read(0, 998.5, &l), Read::Sample(interpolate(&message(998.0), &message(999.0), 0.5)));
        // older than what is kept: the oldest kept broadcast, never a panic
        assert_eq!(h.read(0, 3.0, &l), Read::Sample(message(936.0)));
    }

    #[test]
    fn the_guessed_count_is_the_counted_one_on_any_schedule() {
        // broadcasts every 0.01 s but for gaps and jitter (a control period that does not
        // divide the message period), over a wrap-around of the 64 slots
        let mut h = BroadcastHistory::new(64, 0.01, &[message(0.0)]);
        let mut t = 0.0;
        for k in 0..150u64 {
            t += if k % 17 == 0 { 0.037 } else { 0.01 + 0.003 * (k % 3) as f64 };
            h.push_all(t, &[message(t)], false);
            assert!(h.fresh(0));
        }
        let column = h.column(0);
        let times: Vec<f64> = (column.oldest()..column.head.next_seq).map(|s| h.slots[column.slot(s)].time).collect();
        let (first, last) = (times[0], times[times.len() - 1]);
        for q in 0..2000 {
            let tau = first - 0.05 + (last - first + 0.1) * q as f64 / 1999.0;
            let counted = times.iter().filter(|&&x| x <= tau).count() as u64;
            assert_eq!(column.count_at_or_before(tau), counted, "tau = {tau}");
        }
        for &x in &times {
            let at = times.iter().filter(|&&y| y <= x).count() as u64;
            assert_eq!(column.count_at_or_before(x), at);
        }
        assert_eq!(column.count_at_or_before(f64::NAN), 0);
        assert_eq!(column.count_at_or_before(f64::INFINITY), 64);
    }

    #[test]
    fn refuses_times_that_do_not_increase() {
        let mut h = BroadcastHistory::new(64, 1.0, &[message(0.0)]);
        h.push_all(1.0, &[message(1.0)], false);
        assert!(h.fresh(0));
        for t in [1.0, 0.5, f64::NAN] {
            h.push_all(t, &[message(0.5)], false);
            assert!(!h.fresh(0));
        }
        assert_eq!(h.last_seq(0), Some(0));
        // a missing message is no broadcast
        h.push_all(2.0, &[], false);
        assert!(!h.fresh(0) && h.last_seq(0) == Some(0));
    }

    /// The delayed read restated without a ring, a guess or bit words: every broadcast a
    /// sender made (`sent`, in order) and whether the link delivered it; the last
    /// `capacity` are kept.
    fn naive_read(
        sent: &[Message<f64>],
        delivered: &[bool],
        initial: &Message<f64>,
        capacity: usize,
        tau: f64,
    ) -> Read {
        let oldest = sent.len().saturating_sub(capacity);
        let kept = &sent[oldest..];
        let mut count = kept.iter().filter(|m| m.stamp <= tau).count();
        if count == 0 {
            if oldest == 0 {
                return Read::Initial(*initial);
            }
            count = 1;
        }
        let at = oldest + count - 1;
        let Some(a) = (oldest..=at).rev().find(|&s| delivered[s]) else {
            return Read::Initial(*initial);
        };
        let b = at + 1;
        if b >= sent.len() || !delivered[b] {
            return Read::Sample(sent[a]);
        }
        let s = ((tau - sent[a].stamp) / (sent[b].stamp - sent[a].stamp)).clamp(0.0, 1.0);
        if !s.is_finite() {
            return Read::Sample(sent[a]);
        }
        Read::Sample(interpolate(&sent[a], &sent[b], s))
    }

    #[test]
    fn blocked_time_major_reads_are_the_per_sender_reads_on_random_delays_and_losses() {
        // 600 senders: two full blocks and a partial one; some senders skip instants (no
        // message), so their sequence numbers drift apart; links lose 30 %. The first block
        // shares nothing but +0.0 until step 150, the second from the start (its initial
        // messages too), the third never: all three ways a block stores `shared`
        let n = 600;
        let capacity = 64;
        let plain = |j: usize, step: usize| (j < 256 && step < 150) || j >= 512;
        let without_shared = |m: Message<f64>| Message { shared: [0.0; SHARED_LEN], ..m };
        let initial: Vec<Message<f64>> = (0..n)
            .map(|j| Message { sender: j as u16, ..message(-1.0 - j as f64) })
            .map(|m| if plain(usize::from(m.sender), 0) { without_shared(m) } else { m })
            .collect();
        let mut h = BroadcastHistory::new(capacity, 0.01, &initial);
        let mut links: Vec<Link> = (0..n).map(|_| link(capacity)).collect();
        let mut sent: Vec<Vec<Message<f64>>> = vec![Vec::new(); n];
        let mut delivered: Vec<Vec<bool>> = vec![Vec::new(); n];
        let mut rng = Rng::new(7, 1);
        let (mut reads, mut samples) = (0, 0);
        for step in 0..300 {
            let t = step as f64 * 0.01;
            let offered: Vec<Message<f64>> = (0..n)
                .map(|j| {
                    let mut m = message(t + j as f64);
                    m.sender = 9; // renamed to the sender's index on push
                    if plain(j, step) { without_shared(m) } else { m }
                })
                .collect();
            // a sender past the end of `messages` does not broadcast at this instant
            let present = if rng.bernoulli(0.1) { rng.uniform_in(0.0, n as f64) as usize } else { n };
            h.push_all(t, &offered[..present], step % 2 == 0);
            for j in 0..n {
                assert_eq!(h.fresh(j), j < present);
                if j < present {
                    let before = links[j].delivered;
                    let seq = h.last_seq(j).expect("broadcast");
                    assert_eq!(seq as usize, sent[j].len());
                    links[j].transmit(seq, 0.3);
                    sent[j].push(Message { sender: j as u16, stamp: t, ..offered[j] });
                    delivered[j].push(links[j].delivered > before);
                }
            }
            for _ in 0..50 {
                let j = rng.uniform_in(0.0, n as f64) as usize;
                let tau = t - rng.uniform_in(-0.02, 0.8);
                let expected = naive_read(&sent[j], &delivered[j], &initial[j], capacity, tau);
                let expected = match expected {
                    Read::Initial(m) => Read::Initial(Message { stamp: f64::NEG_INFINITY, ..m }),
                    r => r,
                };
                let got = h.read(j, tau, &links[j]);
                assert_eq!(got, expected, "sender {j}, tau = {tau}, step {step}");
                reads += 1;
                samples += usize::from(matches!(got, Read::Sample(_)));
            }
        }
        // both kinds of answer were checked, over many wrap-arounds of the slots
        assert!(samples > reads / 2 && samples < reads, "{samples} samples of {reads} reads");
        assert_eq!(h.shares, [true, true, false], "the blocks' ways of storing `shared`");
    }
}
