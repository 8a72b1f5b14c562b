//! A fault's window `[from, until)` on the control instants.

/// Slack [s] on the window's ends, so that a control instant `k dt` accumulated with
/// rounding still counts as reaching a bound written as a round number.
const SNAP: f64 = 1e-9;

/// The window `[from, until)` [s] of a fault; `until` infinite: to the end of the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// start [s]
    pub from: f64,
    /// end [s], excluded
    pub until: f64,
}

impl Window {
    /// The window `[from, until)`.
    pub fn new((from, until): (f64, f64)) -> Self {
        Self { from, until }
    }

    /// Whether the control instant `t` lies in the window.
    pub fn contains(&self, t: f64) -> bool {
        t >= self.from - SNAP && t < self.until - SNAP
    }

    /// Whether `t` is at or past the window's end.
    pub fn is_over(&self, t: f64) -> bool {
        t >= self.until - SNAP
    }
}

/// The control step at or after `time` [s] with period `dt` [s].
pub fn step_at_or_after(time: f64, dt: f64) -> u64 {
    (time / dt - SNAP / dt).ceil().max(0.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contains_its_start_not_its_end() {
        let w = Window::new((1.0, 2.0));
        assert!(!w.contains(0.99) && w.contains(100.0 * 0.01) && w.contains(1.99) && !w.contains(2.0));
        assert!(w.is_over(200.0 * 0.01) && !w.is_over(1.5));
        assert_eq!(step_at_or_after(0.5, 0.01), 50);
        assert_eq!(step_at_or_after(0.505, 0.01), 51);
        assert_eq!(step_at_or_after(0.0, 0.01), 0);
    }
}
