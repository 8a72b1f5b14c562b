//! A user's own controller, run by the simulator without editing it: the spring-consensus
//! kind registers itself, then its scenario runs through the same run, compare and CBF
//! safety-filter code paths as the shipped controllers. `cargo run --release -p custom-controller`.

mod kind;
mod spring_consensus;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use formation_sim::compare::compare;
use formation_sim::{RunOptions, Scenario, Simulation, Summary};

/// The example's scenario, beside this crate's manifest.
fn scenario_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("spring_consensus.toml")
}

/// The scenario's run: its summary and how many ticks the safety filter changed.
fn run(s: &Scenario, source: &str) -> Result<(Summary, u64), Box<dyn std::error::Error>> {
    let mut sim = Simulation::new(s.clone(), source, RunOptions { log: None })?;
    sim.run(&mut |_, _| {})?;
    let modified = sim.safety_stats().iter().map(|st| st.modified).sum();
    Ok((sim.finish()?, modified))
}

fn main() -> ExitCode {
    match try_main() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn try_main() -> Result<bool, Box<dyn std::error::Error>> {
    kind::register()?;
    let path = scenario_path();
    let source = path.display().to_string();
    let s = Scenario::from_file(&path)?;
    let (summary, modified) = run(&s, &source)?;
    let m = &summary.metrics;
    println!("{} ({} drones, controller `{}`)", summary.scenario, summary.agents, summary.controller);
    if let Some(d) = &m.min_pairwise_distance {
        println!(
            "  min pairwise distance {:.3} m (agents {} and {}, t = {:.2} s)",
            d.distance, d.pair[0], d.pair[1], d.time
        );
    }
    println!("  sync error mu: {:.4} -> {:.6} m^2/s^2", m.sync_error_initial, m.sync_error_final);
    println!("  safety filter changed {modified} ticks");
    for c in &summary.claims {
        println!(
            "  {} {}: measured {:.4} {} {} ",
            if c.pass { "pass" } else { "FAIL" },
            c.id,
            c.measured,
            c.comparison,
            c.bound
        );
    }
    let table = compare(&s, &[], &source)?;
    println!("\ncompare (mean effort per drone and tick):");
    for r in &table.rows {
        println!("  {:<12} {:>8.3} {}", r.label, r.control_effort, r.effort_unit);
    }
    if let Some(safety) = table.safety_text() {
        println!("\n{safety}");
    }
    Ok(summary.claims_failed == 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_sim::safety::FilterKind;

    fn scenario() -> Scenario {
        kind::register().expect("registers");
        Scenario::from_file(scenario_path()).expect("the example's scenario loads")
    }

    #[test]
    fn the_registered_kind_runs_and_its_claims_hold() {
        let (summary, _) = run(&scenario(), "test").expect("runs");
        assert_eq!(summary.controller, kind::NAME);
        assert!(!summary.claims.is_empty());
        assert_eq!(summary.claims_failed, 0, "{:?}", summary.claims);
    }

    #[test]
    fn the_safety_filter_wraps_the_registered_kind() {
        let s = scenario();
        assert_eq!(s.safety.as_ref().map(|x| x.filter), Some(FilterKind::Cbf));
        let (_, modified) = run(&s, "test").expect("runs");
        assert!(modified > 0, "the filter never changed a command");
    }

    #[test]
    fn compare_runs_every_variant_of_the_registered_kind() {
        let s = scenario();
        let table = compare(&s, &[], "test").expect("compares");
        let labels: Vec<&str> = table.rows.iter().map(|r| r.label.as_str()).collect();
        assert_eq!(labels, ["cbf", "unfiltered", "stiff"]);
        assert!(table.rows.iter().all(|r| r.controller == kind::NAME));
    }

    #[test]
    fn a_bad_parameter_is_refused_at_its_key() {
        kind::register().expect("registers");
        let text = std::fs::read_to_string(scenario_path()).expect("reads").replacen(
            "max_force = 400.0",
            "max_force = -1.0",
            1,
        );
        let e = Scenario::from_toml(&text, "x.toml").expect_err("refused").to_string();
        assert!(e.contains("controller.spring_consensus.max_force"), "{e}");
    }

    #[test]
    fn an_unregistered_name_is_refused_with_the_kinds_listed() {
        let text =
            std::fs::read_to_string(scenario_path()).expect("reads").replace("spring_consensus", "spring_consensos");
        let e = Scenario::from_toml(&text, "x.toml").expect_err("refused").to_string();
        assert!(e.contains("no controller kind of this name") && e.contains("collision_free_formation"), "{e}");
    }
}
