//! The hook that picks a paper's own figures for a run: the run's controller kind names its
//! [`FigureSet`], and [`figures_of`] is the one table from a set to its figures. A new paper
//! adds a module of its figures, named for what they draw, a set, and one line here.

use super::figures::Figure;
use super::{kinematic_formation_figures, setpoint_tracking_figures, slung_load_figures, target_fencing_figures};
use crate::kinds::{FigureSet, controller_kind};
use crate::record::RunLog;
use crate::scenario::Scenario;

/// The figures of `set` from the log and (when it could be read) the run's scenario.
fn figures_of(set: FigureSet, log: &RunLog, scenario: Option<&Scenario>) -> Vec<Figure> {
    match set {
        FigureSet::None => Vec::new(),
        FigureSet::KinematicFormation => kinematic_formation_figures::figures(log, scenario),
        FigureSet::SetpointTracking => setpoint_tracking_figures::figures(log, scenario),
        FigureSet::SlungLoad => slung_load_figures::figures(log),
        FigureSet::TargetFencing => target_fencing_figures::figures(log, scenario),
    }
}

/// The paper figures of the run recorded in `log`, chosen by the kind of `scenario`'s
/// controller; without the scenario, by the controller the log names (its figures then say
/// what they cannot draw).
pub fn paper_figures(log: &RunLog, scenario: Option<&Scenario>) -> Vec<Figure> {
    let set = match scenario {
        Some(s) => controller_kind(&s.controller).map_or(FigureSet::None, |k| k.figures()),
        None => log.meta.as_ref().map_or(FigureSet::None, |m| FigureSet::of_shipped_controller(&m.controller)),
    };
    figures_of(set, log, scenario)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str) -> Scenario {
        let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        Scenario::from_file(&path).expect("a shipped scenario loads")
    }

    #[test]
    fn each_paper_kind_names_its_figure_set() {
        let cases = [
            ("p0_collision_free_formation", FigureSet::None),
            ("p1_pbsmc_formation", FigureSet::KinematicFormation),
            ("p2_slung_load_transport", FigureSet::SlungLoad),
            ("p3_fencing_manoeuvring_target", FigureSet::TargetFencing),
            ("p4_delay_synchronization", FigureSet::SetpointTracking),
        ];
        for (name, set) in cases {
            let s = shipped(name);
            assert_eq!(controller_kind(&s.controller).expect("shipped kind").figures(), set, "{name}");
            assert_eq!(FigureSet::of_shipped_controller(s.controller.name()), set, "{name} by name");
        }
    }

    #[test]
    fn every_shipped_scenarios_kind_and_its_name_give_one_set() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
        for name in crate::scenario::shipped::names() {
            let s = Scenario::from_file(format!("{dir}/{name}.toml")).expect("a shipped scenario loads");
            let kind = controller_kind(&s.controller).expect("shipped kind").figures();
            assert_eq!(FigureSet::of_shipped_controller(s.controller.name()), kind, "{name}");
            for v in s.compare.iter().flat_map(|c| &c.variants) {
                let by_kind = controller_kind(&v.controller).expect("shipped kind").figures();
                assert_eq!(FigureSet::of_shipped_controller(v.controller.name()), by_kind, "{name}: {}", v.name);
            }
        }
    }

    #[test]
    fn a_log_without_metadata_or_scenario_gets_no_paper_figures() {
        assert!(paper_figures(&RunLog::default(), None).is_empty());
    }
}
