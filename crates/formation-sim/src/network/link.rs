//! One directed link `j -> i`: its weight, its delay, and which broadcasts it delivered.

use super::delay::{RealisedDelay, link_id};
use crate::rng::Rng;

/// Top bits tagging the loss streams of the run's [`Rng`], apart from other subsystems.
const LOSS_STREAM_TAG: u64 = 0x1055 << 48;

/// A link `from -> to` with a bounded, bit-packed record of which of the sender's
/// broadcasts arrived (slot `seq % capacity`, aligned with the sender's history).
#[derive(Debug, Clone)]
pub(crate) struct Link {
    /// sender `j`
    pub(crate) from: usize,
    /// receiver `i`
    pub(crate) to: usize,
    /// `c_ij`
    pub(crate) weight: f64,
    /// `T_ij(t)`
    pub(crate) delay: RealisedDelay,
    /// this link's loss draws
    rng: Rng,
    /// one bit per history slot: 1 = delivered
    bits: Vec<u64>,
    /// messages delivered so far
    pub(crate) delivered: u64,
    /// messages lost so far
    pub(crate) lost: u64,
}

impl Link {
    /// A link whose record has `capacity` slots (a power of two, at least 64: the sender history's).
    pub(crate) fn new(from: usize, to: usize, weight: f64, delay: RealisedDelay, seed: u64, capacity: usize) -> Self {
        debug_assert!(capacity.is_power_of_two() && capacity >= 64);
        let rng = Rng::new(seed, LOSS_STREAM_TAG ^ link_id(from, to));
        Self { from, to, weight, delay, rng, bits: vec![0; capacity / 64], delivered: 0, lost: 0 }
    }

    fn slots(&self) -> u64 {
        self.bits.len() as u64 * 64
    }

    /// Draws whether the sender's broadcast `seq` gets through (probability `1 - loss`).
    /// A certain outcome (`loss <= 0` or `>= 1`) draws nothing: the draw could not change
    /// it, and the stream serves only this link's losses, whose probability is fixed.
    pub(crate) fn transmit(&mut self, seq: u64, loss: f64) {
        self.transmit_unless(seq, loss, false);
    }

    /// [`Link::transmit`], the broadcast then dropped when `dropped` (a link fault): the
    /// loss draw is made either way, so a fault does not shift this link's loss stream.
    pub(crate) fn transmit_unless(&mut self, seq: u64, loss: f64, dropped: bool) {
        let through = if loss <= 0.0 {
            true
        } else if loss >= 1.0 {
            false
        } else {
            !self.rng.bernoulli(loss)
        };
        let delivered = through && !dropped;
        let pos = (seq & (self.slots() - 1)) as usize;
        let (w, b) = (pos / 64, pos % 64);
        if delivered {
            self.bits[w] |= 1 << b;
            self.delivered += 1;
        } else {
            self.bits[w] &= !(1 << b);
            self.lost += 1;
        }
    }

    /// Whether broadcast `seq` (still in the history) was delivered.
    pub(crate) fn is_delivered(&self, seq: u64) -> bool {
        let pos = (seq & (self.slots() - 1)) as usize;
        self.bits[pos / 64] >> (pos % 64) & 1 == 1
    }

    /// The latest delivered broadcast with sequence number in `[oldest, seq]`, scanning 64
    /// slots at a time (at most `capacity / 64 + 1` words).
    pub(crate) fn latest_delivered(&self, seq: u64, oldest: u64) -> Option<u64> {
        let slots = self.slots();
        let mut s = seq;
        loop {
            if s < oldest {
                return None;
            }
            let pos = (s & (slots - 1)) as usize;
            let b = pos % 64;
            let mask = if b == 63 { u64::MAX } else { (1u64 << (b + 1)) - 1 };
            let word = self.bits[pos / 64] & mask;
            if word != 0 {
                let high = 63 - word.leading_zeros() as u64;
                // lower slots of this word hold broadcasts s - (b - high); older than
                // `oldest` means the slot was overwritten by a newer broadcast
                let found = s - (b as u64 - high);
                return (found >= oldest).then_some(found);
            }
            s = s.checked_sub(b as u64 + 1)?;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::DelayProfile;

    fn link(capacity: usize, seed: u64) -> Link {
        Link::new(0, 1, 1.0, RealisedDelay::new(DelayProfile::None, seed, 0, 1), seed, capacity)
    }

    #[test]
    fn latest_delivered_skips_lost_broadcasts_across_words_and_wrap() {
        let mut l = link(128, 1);
        // deliver everything, then lose 70 in a row (crossing a word), over a wrap-around
        for seq in 0..200 {
            l.transmit(seq, 0.0);
        }
        for seq in 200..270 {
            l.transmit(seq, 0.999_999_999);
        }
        assert_eq!(l.lost, 70);
        let oldest = 270 - 128;
        assert_eq!(l.latest_delivered(269, oldest), Some(199));
        assert_eq!(l.latest_delivered(199, oldest), Some(199));
        assert_eq!(l.latest_delivered(150, oldest), Some(150));
        assert_eq!(l.latest_delivered(150, 160), None);
        assert!(!l.is_delivered(230) && l.is_delivered(190));
    }

    #[test]
    fn nothing_delivered_gives_none() {
        let mut l = link(64, 2);
        for seq in 0..10 {
            l.transmit(seq, 0.999_999_999);
        }
        assert_eq!(l.latest_delivered(9, 0), None);
    }
}
