//! Status of one tick: limits hit and inputs refused. Hitting a limit is a result, not an error.

/// What happened inside one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TickFlags {
    /// the command was cut by an input bound
    pub saturated: bool,
    /// some input was NaN or infinite; the affected term was replaced by its defined value
    pub non_finite_input: bool,
    /// a barrier was breached (a pair closer than its safety distance)
    pub barrier_breached: bool,
}

impl TickFlags {
    /// True when any flag is set.
    pub fn any(&self) -> bool {
        self.saturated || self.non_finite_input || self.barrier_breached
    }
}
