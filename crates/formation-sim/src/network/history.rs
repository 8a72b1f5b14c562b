//! A sender's bounded broadcast history and the delayed read `x_j(t - T_ij(t))`.

use formation_core::{Message, SHARED_LEN};

use super::link::Link;

/// The last `capacity` broadcasts of one agent in a ring buffer (never grows), shared by
/// all its outgoing links; before its first broadcast it reads as its initial message.
#[derive(Debug, Clone)]
pub(crate) struct SenderHistory {
    /// broadcast times [s], strictly increasing in sequence order (slot `seq % capacity`)
    times: Vec<f64>,
    /// the broadcasts, same slots
    messages: Vec<Message<f64>>,
    /// sequence number of the next broadcast (= broadcasts so far)
    next_seq: u64,
    /// the initial function of the delay system: what this agent "broadcast" before t = 0
    initial: Message<f64>,
    /// whether this agent broadcast at the last broadcast instant
    pub(crate) fresh: bool,
    /// `1 / message_period` [1/s]: first guess of where a time lies in the history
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

impl SenderHistory {
    /// An empty history of `capacity` slots (a power of two) for agent `sender`, broadcasting about every
    /// `period` seconds, reading `initial` until it broadcasts.
    pub(crate) fn new(sender: u16, capacity: usize, period: f64, initial: &Message<f64>) -> Self {
        debug_assert!(capacity.is_power_of_two());
        let initial = Message { sender, stamp: f64::NEG_INFINITY, ..*initial };
        Self {
            times: vec![f64::NEG_INFINITY; capacity],
            messages: vec![initial; capacity],
            next_seq: 0,
            initial,
            fresh: false,
            rate: 1.0 / period,
        }
    }

    fn capacity(&self) -> u64 {
        self.times.len() as u64
    }

    fn len(&self) -> u64 {
        self.next_seq.min(self.capacity())
    }

    fn oldest(&self) -> u64 {
        self.next_seq - self.len()
    }

    fn slot(&self, seq: u64) -> usize {
        (seq & (self.capacity() - 1)) as usize
    }

    /// Sequence number of the latest broadcast.
    pub(crate) fn last_seq(&self) -> Option<u64> {
        self.next_seq.checked_sub(1)
    }

    /// Records the broadcast `message` at time `t` (overwriting the oldest); refuses (false)
    /// a time that is not finite or not after the previous broadcast.
    pub(crate) fn push(&mut self, t: f64, message: &Message<f64>) -> bool {
        let after_last = self.last_seq().is_none_or(|s| t > self.times[self.slot(s)]);
        if !t.is_finite() || !after_last {
            return false;
        }
        let k = self.slot(self.next_seq);
        self.times[k] = t;
        self.messages[k] = Message { sender: self.initial.sender, stamp: t, ..*message };
        self.next_seq += 1;
        true
    }

    /// Time of the `m`-th kept broadcast (0 = the oldest), `m < len`, from the oldest's slot
    /// `base` without a division.
    #[inline]
    fn time_at(&self, base: usize, m: u64) -> f64 {
        let k = base + m as usize;
        let capacity = self.times.len();
        self.times[if k >= capacity { k - capacity } else { k }]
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

    /// What the receiver of `link` knows of this sender's broadcast at time `tau`: linear
    /// interpolation between the delivered broadcasts bracketing `tau`; the latest delivered
    /// one held if the broadcast right after `tau` was lost or not yet made.
    /// P0 eq. (control law): `v_j(t - T_ij(t))`.
    pub(crate) fn read(&self, tau: f64, link: &Link) -> Read {
        let oldest = self.oldest();
        let mut count = self.count_at_or_before(tau);
        if count == 0 {
            if oldest == 0 {
                return Read::Initial(self.initial);
            }
            // older than the history (only with a delay beyond `history`): the oldest kept
            count = 1;
        }
        let at = oldest + count - 1;
        let Some(a) = link.latest_delivered(at, oldest) else {
            return Read::Initial(self.initial);
        };
        let ma = &self.messages[self.slot(a)];
        let b = at + 1;
        if b >= self.next_seq || !link.is_delivered(b) {
            return Read::Sample(*ma);
        }
        let mb = &self.messages[self.slot(b)];
        let (ta, tb) = (ma.stamp, mb.stamp);
        let s = ((tau - ta) / (tb - ta)).clamp(0.0, 1.0);
        if !s.is_finite() {
            return Read::Sample(*ma);
        }
        Read::Sample(interpolate(ma, mb, s))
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
        let mut h = SenderHistory::new(0, 64, 1.0, &message(0.0));
        let mut l = link(64);
        for k in 0..1000 {
            assert!(h.push(k as f64, &message(k as f64)));
            l.transmit(k, 0.0);
        }
        assert_eq!((h.times.len(), h.messages.len()), (64, 64));
        assert_eq!(h.times.capacity(), 64);
        assert_eq!(h.read(998.5, &l), Read::Sample(interpolate(&message(998.0), &message(999.0), 0.5)));
        // older than what is kept: the oldest kept broadcast, never a panic
        assert_eq!(h.read(3.0, &l), Read::Sample(message(936.0)));
    }

    #[test]
    fn the_guessed_count_is_the_counted_one_on_any_schedule() {
        // broadcasts every 0.01 s but for gaps and jitter (a control period that does not
        // divide the message period), over a wrap-around of the 64 slots
        let mut h = SenderHistory::new(0, 64, 0.01, &message(0.0));
        let mut t = 0.0;
        for k in 0..150u64 {
            t += if k % 17 == 0 { 0.037 } else { 0.01 + 0.003 * (k % 3) as f64 };
            assert!(h.push(t, &message(t)));
        }
        let times: Vec<f64> = (h.oldest()..h.next_seq).map(|s| h.times[h.slot(s)]).collect();
        let (first, last) = (times[0], times[times.len() - 1]);
        for q in 0..2000 {
            let tau = first - 0.05 + (last - first + 0.1) * q as f64 / 1999.0;
            let counted = times.iter().filter(|&&x| x <= tau).count() as u64;
            assert_eq!(h.count_at_or_before(tau), counted, "tau = {tau}");
        }
        for &x in &times {
            let at = times.iter().filter(|&&y| y <= x).count() as u64;
            assert_eq!(h.count_at_or_before(x), at);
        }
        assert_eq!(h.count_at_or_before(f64::NAN), 0);
        assert_eq!(h.count_at_or_before(f64::INFINITY), 64);
    }

    #[test]
    fn refuses_times_that_do_not_increase() {
        let mut h = SenderHistory::new(0, 64, 1.0, &message(0.0));
        assert!(h.push(1.0, &message(1.0)));
        assert!(!h.push(1.0, &message(1.0)));
        assert!(!h.push(0.5, &message(0.5)));
        assert!(!h.push(f64::NAN, &message(0.5)));
        assert_eq!(h.last_seq(), Some(0));
    }
}
