//! The random streams of the faults: each drawn from the run seed and the fault's index
//! (and the drone and step, or the link), so adding a fault changes no other draw and the
//! draws do not depend on the order the drones are ticked in.

use crate::rng::Rng;

/// Top bits tagging the fault streams apart from the other subsystems' streams.
const FAULT_STREAM_TAG: u64 = 0xFA17 << 48;

/// SplitMix64's finaliser: a bijection that spreads nearby inputs apart.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The stream id of fault `fault` for the pair `(a, b)` (a drone and a step, or a link).
fn stream(fault: usize, a: u64, b: u64) -> u64 {
    let h = mix(FAULT_STREAM_TAG ^ fault as u64);
    let h = mix(h ^ a.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    mix(h ^ b.wrapping_mul(0xD1B5_4A32_D192_ED03))
}

/// The draws of fault `fault` on drone `agent`'s readings at control step `step`: a fresh
/// stream per step, so a drone's draws need no state carried between steps or threads.
pub fn reading_rng(seed: u64, fault: usize, agent: usize, step: u64) -> Rng {
    Rng::new(seed, stream(fault, agent as u64, step))
}

/// The draws of fault `fault` on the link `from -> to`, message after message.
pub fn link_rng(seed: u64, fault: usize, from: usize, to: usize) -> Rng {
    Rng::new(seed, stream(fault, (from as u64) << 32 | 1, to as u64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_fault_drone_step_and_link() {
        let first = |mut r: Rng| r.next_u64();
        let base = first(reading_rng(1, 0, 0, 0));
        assert_eq!(base, first(reading_rng(1, 0, 0, 0)));
        for other in
            [reading_rng(1, 1, 0, 0), reading_rng(1, 0, 1, 0), reading_rng(1, 0, 0, 1), reading_rng(2, 0, 0, 0)]
        {
            assert_ne!(base, first(other));
        }
        assert_ne!(first(link_rng(1, 0, 0, 1)), first(link_rng(1, 0, 1, 0)));
    }
}
