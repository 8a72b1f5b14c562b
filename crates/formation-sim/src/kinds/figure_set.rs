//! Which paper figures `formation report` draws for a controller kind's runs.

/// A set of paper figures, named for what they draw; the report holds the one table from a
/// set to its figures, and each kind names its set (a user's kind may reuse one).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FigureSet {
    /// no paper figures beyond the generic ones
    #[default]
    None,
    /// P1's formation errors, sliding variables and kinematic commands against their limits
    KinematicFormation,
    /// P4's position tracking of the setpoints and its synchronisation
    SetpointTracking,
    /// P2's load tracking, cable tensions and the drones' envelopes
    SlungLoad,
    /// P3's fencing of the target, distances against 2 r_in and mu, and the inputs T, n, phi
    TargetFencing,
}

impl FigureSet {
    /// The set of a shipped controller named `name` (as `[controller.<name>]`), for a log read
    /// without its scenario (an old log whose scenario file is gone): the kinds say the same
    /// of their sections (tested), a user's kind is unknown here.
    pub fn of_shipped_controller(name: &str) -> Self {
        match name {
            "pbsmc" | "consensus_formation" | "improved_smc" | "dmpc" => FigureSet::KinematicFormation,
            "cascade_pid" | "delay_synchronization" => FigureSet::SetpointTracking,
            "slung_load_transport" => FigureSet::SlungLoad,
            "target_fencing" => FigureSet::TargetFencing,
            _ => FigureSet::None,
        }
    }
}
