//! The hook that picks a paper's own figures for a run: one line per paper, chosen by the
//! run's controller. A new paper adds a module of its figures, named for what they draw, and
//! appends one line to [`PAPERS`].

use super::figures::Figure;
use super::{kinematic_formation_figures, setpoint_tracking_figures, slung_load_figures, target_fencing_figures};
use crate::record::RunLog;
use crate::scenario::Scenario;

/// The figures of one paper, from the log and (when it could be read) the run's scenario.
pub type PaperFigures = fn(&RunLog, Option<&Scenario>) -> Vec<Figure>;

/// Controller names (as in `[controller.<name>]`) and the figures of their paper.
/// Append new papers at the end.
pub const PAPERS: &[(&[&str], PaperFigures)] = &[
    (&["pbsmc", "consensus_formation", "improved_smc", "dmpc"], kinematic_formation_figures::figures),
    (&["cascade_pid", "delay_synchronization"], setpoint_tracking_figures::figures),
    (&["slung_load_transport"], |log, _| slung_load_figures::figures(log)),
    (&["target_fencing"], target_fencing_figures::figures),
];

/// The paper figures of the run recorded in `log` (none when its controller is of no listed paper).
pub fn paper_figures(log: &RunLog, scenario: Option<&Scenario>) -> Vec<Figure> {
    let Some(controller) = log.meta.as_ref().map(|m| m.controller.as_str()) else { return Vec::new() };
    PAPERS
        .iter()
        .filter(|(names, _)| names.contains(&controller))
        .flat_map(|(_, figures)| figures(log, scenario))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_controller_belongs_to_at_most_one_paper() {
        for (k, (names, _)) in PAPERS.iter().enumerate() {
            for name in *names {
                let owners = PAPERS.iter().filter(|(n, _)| n.contains(name)).count();
                assert_eq!(owners, 1, "controller `{name}` (entry {k}) is listed for {owners} papers");
            }
        }
    }

    #[test]
    fn a_log_without_metadata_gets_no_paper_figures() {
        assert!(paper_figures(&RunLog::default(), None).is_empty());
    }
}
