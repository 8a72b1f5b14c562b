//! One id per run, carried by `summary.json` and by the log's metadata so that a report can
//! tell a summary and a log of different runs apart. It is derived from what determines the
//! run (the scenario after every override, its seed and duration included, and the source
//! name), so that two runs of the same scenario and seed still write the same bytes.

use crate::scenario::Scenario;

/// FNV-1a 64-bit offset basis.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a 64-bit prime.
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a of `bytes` from `hash`: stable across platforms and releases (unlike `std`'s hasher).
fn fnv1a(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, b| (h ^ u64::from(*b)).wrapping_mul(FNV_PRIME))
}

/// The run id of `scenario` run from `source`: 16 hexadecimal digits.
pub fn run_id(scenario: &Scenario, source: &str) -> String {
    let text = serde_json::to_string(scenario).unwrap_or_default();
    let hash = fnv1a(fnv1a(FNV_OFFSET, text.as_bytes()), source.as_bytes());
    format!("{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_its_reference_values() {
        assert_eq!(fnv1a(FNV_OFFSET, b""), FNV_OFFSET);
        assert_eq!(fnv1a(FNV_OFFSET, b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
