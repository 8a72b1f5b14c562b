//! The command line in a shell: the shipped scenarios run by name from any folder (their
//! report finds the paper figures without the file), `list` shows what the binary ships,
//! and `completions` prints a script for each shell, even into a closed pipe.

mod common;

use std::io::Read as _;
use std::process::{Command, Output, Stdio};

fn formation_in(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_formation")).current_dir(dir).args(args).output().expect("run formation")
}

#[test]
fn a_shipped_scenario_runs_by_name_from_a_folder_without_scenarios() {
    let dir = common::temp_dir("by_name");
    let out = formation_in(&dir, &["run", "p1_pbsmc_formation", "--duration", "20", "--out", "p1", "--report"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let html = std::fs::read_to_string(dir.join("p1/report.html")).expect("the report");
    assert!(html.contains("p1-formation-error"), "the report of a run by name lacks P1's figures");
    let missing = formation_in(&dir, &["run", "no_such_scenario"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("nor is it a shipped one"));
}

#[test]
fn list_shows_every_shipped_scenario_from_any_folder() {
    let dir = common::temp_dir("list");
    let out = formation_in(&dir, &["list"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let files = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).expect("scenarios");
    let shipped: Vec<String> =
        files.filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".toml").map(str::to_string)).collect();
    assert_eq!(text.lines().count(), shipped.len(), "{text}");
    for name in &shipped {
        assert!(text.lines().any(|l| l.starts_with(&format!("{name} "))), "`{name}` not listed");
    }
    assert!(!text.contains("(invalid"), "{text}");
}

#[test]
fn completions_are_printed_for_each_shell_and_a_closed_pipe_is_no_panic() {
    let dir = common::temp_dir("completions");
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let out = formation_in(&dir, &["completions", shell]);
        assert!(out.status.success(), "{shell}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).contains("campaign"), "{shell}: no `campaign` subcommand");
    }
    for args in [["list"], ["completions"]] {
        let mut args: Vec<&str> = args.to_vec();
        if args[0] == "completions" {
            args.push("zsh");
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        drop(child.stdout.take());
        let status = child.wait().expect("wait");
        let mut err = String::new();
        child.stderr.take().expect("stderr").read_to_string(&mut err).expect("read");
        assert!(status.success() && !err.contains("panicked"), "{args:?}: {status:?} {err}");
    }
}

#[test]
fn a_report_draws_the_paper_figures_from_its_log_when_the_scenario_file_is_gone() {
    let dir = common::temp_dir("gone");
    let file = dir.join("my_p1.toml");
    std::fs::copy(common::scenario_path("p1_pbsmc_formation"), &file).expect("copy the scenario");
    let file = file.to_str().expect("utf-8").to_string();
    let out = formation_in(&dir, &["run", &file, "--duration", "20", "--out", "run"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::remove_file(&file).expect("remove the scenario file");
    let out = formation_in(&dir, &["report", "run/run.mcap"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let html = std::fs::read_to_string(dir.join("run/report.html")).expect("the report");
    assert!(html.contains("p1-formation-error") && html.contains("V_max"), "no P1 figures with their limits");
}
