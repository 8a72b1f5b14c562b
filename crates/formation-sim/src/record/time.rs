//! Simulation time as MCAP log times (nanoseconds) and as Foxglove `{sec, nsec}` stamps.

use serde::Serialize;

use super::protobuf::{ProtoMessage, ProtoWriter};

/// A Foxglove `time` or `duration`: whole seconds and the nanoseconds past them.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Stamp {
    sec: u64,
    nsec: u32,
}

impl Stamp {
    /// Zero, also the "forever" lifetime of a Foxglove entity.
    pub(crate) const ZERO: Self = Self { sec: 0, nsec: 0 };

    /// The stamp of `nanos` nanoseconds.
    pub(crate) fn from_nanos(nanos: u64) -> Self {
        // the remainder is below 10^9 and so fits a u32
        Self { sec: nanos / 1_000_000_000, nsec: (nanos % 1_000_000_000) as u32 }
    }
}

impl ProtoMessage for Stamp {
    /// `google.protobuf.Timestamp` / `Duration`: `seconds` = 1, `nanos` = 2.
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.uint(1, self.sec);
        w.uint(2, u64::from(self.nsec));
    }
}

/// `seconds` rounded to whole nanoseconds, or `None` when it is negative, not finite,
/// or beyond `u64` nanoseconds (about 584 years).
pub(crate) fn nanos(seconds: f64) -> Option<u64> {
    let ns = (seconds * 1e9).round();
    // u64::MAX as f64 rounds up to 2^64, so `<` keeps the cast exact
    (ns.is_finite() && ns >= 0.0 && ns < u64::MAX as f64).then_some(ns as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_round_to_nanoseconds() {
        assert_eq!(nanos(0.0), Some(0));
        assert_eq!(nanos(1.5), Some(1_500_000_000));
        assert_eq!(nanos(0.1 + 0.2), Some(300_000_000));
        assert_eq!(nanos(-1e-3), None);
        assert_eq!(nanos(f64::NAN), None);
        assert_eq!(nanos(f64::INFINITY), None);
        assert_eq!(nanos(1e30), None);
    }

    #[test]
    fn stamp_splits_seconds_and_nanoseconds() {
        assert_eq!(Stamp::from_nanos(2_000_000_007), Stamp { sec: 2, nsec: 7 });
        assert_eq!(Stamp::from_nanos(0), Stamp::ZERO);
    }
}
