//! Scenarios that would make a run meaningless are refused before it starts, and every
//! error names the file, the key, the line and the column.

mod common;

use formation_sim::{Scenario, ScenarioError};

fn shipped_text() -> String {
    std::fs::read_to_string(common::scenario_path("p0_collision_free_formation")).expect("shipped scenario")
}

/// The error of the shipped P0 scenario after replacing `from` (which must occur) by `to`.
fn error_after(from: &str, to: &str) -> (String, usize, usize, String) {
    let text = shipped_text();
    assert!(text.contains(from), "the shipped scenario no longer contains {from:?}");
    let changed = text.replacen(from, to, 1);
    match Scenario::from_toml(&changed, "p0.toml") {
        Err(ScenarioError::Invalid { file, key, line, column, message }) => {
            assert_eq!(file, "p0.toml");
            // the reported line is the line of the offending text
            let line_text = changed.lines().nth(line - 1).unwrap_or_default();
            eprintln!("{key} at {line}:{column}: {message}\n  line: {line_text}");
            (key, line, column, format!("{message}\n{line_text}"))
        }
        Err(other) => panic!("unexpected error {other}"),
        Ok(_) => panic!("the scenario with {to:?} was accepted"),
    }
}

#[test]
fn every_shipped_scenario_is_valid_and_described() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).expect("scenarios/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(!s.description.is_empty(), "{} has no description", path.display());
            count += 1;
        }
    }
    assert!(count >= 3);
}

#[test]
fn unknown_keys_are_refused_with_their_path_and_line() {
    let (key, _, column, detail) = error_after("physics_substeps = 2", "physics_substeps = 2\ncolour = \"red\"");
    assert_eq!(key, "simulation.colour");
    assert_eq!(column, 1);
    assert!(detail.contains("unknown field `colour`") && detail.contains("colour = \"red\""), "{detail}");
}

#[test]
fn an_unknown_anti_windup_law_is_refused_and_old_files_keep_the_printed_one() {
    let (key, line, column, detail) = error_after("law = \"printed_direction\"", "law = \"sideways\"");
    assert_eq!(key, "controller.collision_free_formation.anti_windup.law");
    assert!(line > 1 && column == 7, "{line}:{column}");
    assert!(detail.contains("expected `auxiliary` or `printed_direction`"), "{detail}");
    // without the key the printed law (reading R7) is read, as before the key existed
    let text = shipped_text();
    let old: String = text.lines().filter(|l| !l.starts_with("law = ")).map(|l| format!("{l}\n")).collect();
    let (Scenario { controller: new, .. }, Scenario { controller: before, .. }) = (
        Scenario::from_toml(&text, "p0.toml").expect("shipped"),
        Scenario::from_toml(&old, "p0.toml").expect("without the key"),
    );
    assert_eq!(new, before);
}

#[test]
fn a_non_positive_mass_is_refused() {
    let (key, _, _, detail) = error_after("mass = 215.0", "mass = -5.0");
    assert_eq!(key, "agents[2].mass");
    assert!(detail.contains("must be positive") && detail.contains("mass = -5.0"), "{detail}");
}

#[test]
fn eso_gains_that_break_the_hurwitz_condition_are_refused() {
    let (key, _, _, detail) = error_after("l = [2.0, 0.1, 0.1]", "l = [0.01, 0.01, 5.0]");
    assert_eq!(key, "controller.collision_free_formation.eso.l");
    assert!(detail.contains("Hurwitz") && detail.contains("l = [0.01, 0.01, 5.0]"), "{detail}");
}

#[test]
fn drones_that_start_inside_the_safety_distance_are_refused() {
    let (key, _, _, detail) = error_after("position = [-40.0, 70.0, 1010.0]", "position = [4.0, 3.0, 1000.0]");
    assert_eq!(key, "agents[1].position");
    assert!(detail.contains("agents 0 and 1 start 5.00 m apart"), "{detail}");
}

#[test]
fn a_graph_that_is_not_strongly_connected_is_refused() {
    let (key, _, _, detail) = error_after("  { from = 9, to = 0, weight = 10.0 },\n", "");
    assert_eq!(key, "network.topology");
    assert!(detail.contains("not strongly connected"), "{detail}");
}

#[test]
fn a_delay_longer_than_the_history_is_refused() {
    let (key, _, _, detail) = error_after("history = 30.0", "history = 5.0");
    assert_eq!(key, "network.history");
    assert!(detail.contains("history"), "{detail}");
}

#[test]
fn bad_toml_is_located() {
    let (_, line, _, detail) = error_after("duration = 200.0", "duration = = 200.0");
    assert!(detail.contains("duration = = 200.0"), "{detail}");
    assert!(line > 1);
}

#[test]
fn the_command_line_reports_bad_input_and_strict_failures_by_exit_status() {
    let bin = env!("CARGO_BIN_EXE_formation");
    let dir = common::temp_dir("cli");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, shipped_text().replacen("mass = 215.0", "mass = 0.0", 1)).expect("write");
    let out = std::process::Command::new(bin).arg("check").arg(&bad).output().expect("run formation");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains(&format!("{}:", bad.display())) && stderr.contains("`agents[2].mass`"), "{stderr}");

    let scenario = common::scenario_path("p0_collision_free_formation");
    let run = |strict: bool| {
        let mut cmd = std::process::Command::new(bin);
        cmd.args(["run", "--duration", "5", "--no-log", "--out"]).arg(&dir).arg(&scenario);
        if strict {
            cmd.arg("--strict");
        }
        cmd.output().expect("run formation")
    };
    let ok = run(false);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("summary")).expect("json");
    assert_eq!(summary["agents"], 10);
    // in 5 s mu cannot fall 100-fold: P0-C2 fails where the scenario expects it to hold, and
    // --strict turns that regression into exit status 3 (2 is clap's usage error)
    assert_eq!(run(true).status.code(), Some(3));
}

#[test]
fn a_start_speed_above_the_plants_max_speed_is_refused() {
    let (key, _, _, detail) = error_after("speed = 60.0", "speed = 400.0");
    assert_eq!(key, "agents[0].speed");
    assert!(detail.contains("above the plant's `max_speed` 300"), "{detail}");
}

#[test]
fn absurd_start_values_are_refused_with_their_key() {
    let (key, _, _, detail) = error_after("speed = 60.0", "speed = 1e308");
    assert_eq!(key, "agents[0].speed");
    assert!(detail.contains("the simulator accepts"), "{detail}");
    let (key, _, _, detail) = error_after("position = [0.0, 0.0, 1000.0]", "position = [0.0, 2e6, 1000.0]");
    assert_eq!(key, "agents[0].position");
    assert!(detail.contains("beyond"), "{detail}");
}
