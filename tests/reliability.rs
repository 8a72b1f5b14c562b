//! The command line on accepted input that used to abort or lose work: runs too large for
//! memory refused at `check`, logs that survive an interrupted or killed run, one run per
//! output folder with one run id, and clear messages for bad arguments.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::grid_swarm::GridSwarm;

fn formation(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_formation")).args(args).output().expect("run formation")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A grid swarm of `n` drones with `topology` in place of its lattice edges and 30 s of history.
fn swarm_file(dir: &Path, n: usize, topology: &str) -> PathBuf {
    let text = GridSwarm::of(n).toml().replace("history = 0.3", "history = 30.0");
    let start = text.find("[network.topology]").expect("a topology");
    let end = start + text[start..].find("\n]\n").expect("the edge list ends") + 3;
    let text = format!("{}[network.topology]\n{topology}\n{}", &text[..start], &text[end..]);
    let path = dir.join(format!("swarm_{n}.toml"));
    std::fs::write(&path, text).expect("write the scenario");
    path
}

#[test]
fn a_ring_of_65535_drones_is_refused_at_check_for_its_histories() {
    let dir = common::temp_dir("memory_ring");
    let file = swarm_file(&dir, 65_535, "kind = \"ring\"\nweight = 10.0");
    let out = formation(&["check", file.to_str().expect("utf-8 path")]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("`network.history`") && err.contains("GiB") && err.contains("4.0 GiB budget"), "{err}");
}

#[test]
fn a_complete_graph_of_20000_drones_is_refused_at_check_without_building_it() {
    let dir = common::temp_dir("memory_complete");
    let file = swarm_file(&dir, 20_000, "kind = \"complete\"\nweight = 10.0");
    let started = Instant::now();
    let out = formation(&["check", file.to_str().expect("utf-8 path")]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("`network.topology`") && err.contains("links"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(60), "check took {:?}", started.elapsed());
}

#[test]
fn a_swarm_within_the_budget_still_checks() {
    let dir = common::temp_dir("memory_ok");
    let file = swarm_file(&dir, 1000, "kind = \"ring\"\nweight = 10.0");
    let out = formation(&["check", file.to_str().expect("utf-8 path")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

/// P0, the shipped scenario.
fn p0() -> String {
    common::scenario_path("p0_collision_free_formation").display().to_string()
}

/// `formation run` of P0 for a simulated time far longer than any test waits for.
fn long_run(out: &Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["run", &p0(), "--duration", "100000", "--out"])
        .arg(out)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start formation run")
}

/// Waits until the run has written some of its log (at least `bytes`), at most a minute.
fn wait_for_log(out: &Path, bytes: u64) {
    let started = Instant::now();
    while std::fs::metadata(out.join("run.mcap")).map_or(0, |m| m.len()) < bytes {
        assert!(started.elapsed() < Duration::from_secs(60), "the run wrote no log");
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn send(child: &std::process::Child, signal: &str) {
    let status = Command::new("kill").args([signal, &child.id().to_string()]).status().expect("kill");
    assert!(status.success());
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("a summary")).expect("json")
}

/// SIGINT and SIGTERM stop the run between steps: exit 130 and 143, a complete log, a summary.
#[test]
fn an_interrupted_run_finishes_its_log_and_writes_its_summary() {
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let out = common::temp_dir(&format!("interrupt{signal}"));
        let child = long_run(&out);
        wait_for_log(&out, 200_000);
        send(&child, signal);
        let done = child.wait_with_output().expect("wait");
        assert_eq!(done.status.code(), Some(code), "{}", stderr(&done));
        let text = stdout(&done);
        assert!(text.contains("interrupted at t = "), "{text}");
        let s = summary(&out);
        let t = s["simulated_time"].as_f64().expect("a time");
        assert!(t > 0.0 && t < 100_000.0, "{t}");
        assert!(!out.join(".lock").exists(), "the lock is left behind");
        let log = formation_sim::record::RunLog::read(&out.join("run.mcap")).expect("a complete log");
        assert_eq!(log.ends_early, None);
        assert!(log.times.last().is_some_and(|&last| last <= t && last > t - 1.0), "{:?} vs {t}", log.times.last());
        let report = formation(&["report", out.join("run.mcap").to_str().expect("utf-8")]);
        assert_eq!(report.status.code(), Some(0), "{}", stderr(&report));
        assert!(!stderr(&report).contains("warning"), "{}", stderr(&report));
    }
}

/// A run killed with SIGKILL leaves a log cut anywhere: read up to its last whole record,
/// reported with "ends early"; its stale lock is taken over by the next run.
#[test]
fn a_killed_runs_log_is_read_up_to_its_last_whole_record() {
    let out = common::temp_dir("sigkill");
    let mut child = long_run(&out);
    wait_for_log(&out, 2_000_000);
    child.kill().expect("SIGKILL");
    child.wait().expect("wait");
    let log = formation_sim::record::RunLog::read(&out.join("run.mcap")).expect("the log reads");
    assert!(log.ends_early.is_some());
    let end = log.ends_early_at().expect("an end time");
    assert!(end > 1.0, "{end}");
    assert_eq!(log.metrics.last().map(|m| m.time), Some(end));
    let report = formation(&["report", out.join("run.mcap").to_str().expect("utf-8")]);
    assert_eq!(report.status.code(), Some(0), "{}", stderr(&report));
    assert!(stderr(&report).contains("the log ends early at t = "), "{}", stderr(&report));
    let page = std::fs::read_to_string(out.join("report.html")).expect("a page");
    assert!(page.contains("the log ends early at t = "));

    assert!(out.join(".lock").exists(), "a killed run cannot remove its lock");
    let again = formation(&["run", &p0(), "--duration", "1", "--no-log", "--out", out.to_str().expect("utf-8")]);
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    assert!(stderr(&again).contains("taking over the lock of process"), "{}", stderr(&again));
    assert!(!out.join(".lock").exists());
}

#[test]
fn a_second_run_into_a_folder_in_use_is_refused() {
    let out = common::temp_dir("two_runs");
    let first = long_run(&out);
    wait_for_log(&out, 1);
    let second = formation(&["run", &p0(), "--duration", "1", "--out", out.to_str().expect("utf-8")]);
    let err = stderr(&second);
    send(&first, "-INT");
    let first = first.wait_with_output().expect("wait");
    assert_eq!(second.status.code(), Some(1), "{err}");
    assert!(err.contains("another run (process ") && err.contains("--out"), "{err}");
    assert_eq!(first.status.code(), Some(130));
    // the first run's log is whole
    let log = formation_sim::record::RunLog::read(&out.join("run.mcap")).expect("reads");
    assert_eq!(log.ends_early, None);
}

/// "run --duration 5; run --duration 3 --no-log; report": the 3 s summary is not shown over the 5 s curves.
#[test]
fn a_report_does_not_mix_a_summary_and_a_log_of_two_runs() {
    let out = common::temp_dir("two_ids");
    let dir = out.to_str().expect("utf-8");
    let run5 = formation(&["run", &p0(), "--duration", "5", "--out", dir]);
    assert_eq!(run5.status.code(), Some(0), "{}", stderr(&run5));
    let id5 = summary(&out)["run_id"].as_str().expect("a run id").to_string();
    let log = formation_sim::record::RunLog::read(&out.join("run.mcap")).expect("reads");
    assert_eq!(log.meta.and_then(|m| m.run_id).as_deref(), Some(id5.as_str()));
    let same = formation(&["report", out.join("run.mcap").to_str().expect("utf-8")]);
    assert!(!stderr(&same).contains("warning"), "{}", stderr(&same));

    let run3 = formation(&["run", &p0(), "--duration", "3", "--no-log", "--out", dir]);
    assert_eq!(run3.status.code(), Some(0), "{}", stderr(&run3));
    assert_ne!(summary(&out)["run_id"].as_str(), Some(id5.as_str()));
    let mixed = formation(&["report", out.join("run.mcap").to_str().expect("utf-8")]);
    assert!(stderr(&mixed).contains("is of another run"), "{}", stderr(&mixed));
    let page = std::fs::read_to_string(out.join("report.html")).expect("a page");
    assert!(page.contains("is of another run") && !page.contains("P0-C2"));
}

#[test]
fn bad_arguments_are_reported_against_their_option() {
    let seed = formation(&["run", &p0(), "--seed", "-1", "--no-log"]);
    assert_eq!(seed.status.code(), Some(2));
    assert!(stderr(&seed).contains("--seed") && stderr(&seed).contains("non-negative integer"), "{}", stderr(&seed));
    assert!(!stderr(&seed).contains("-- -1"), "{}", stderr(&seed));

    let duration = formation(&["run", &p0(), "--duration", "-5", "--no-log"]);
    assert_eq!(duration.status.code(), Some(1));
    assert!(stderr(&duration).starts_with("error: --duration -5: "), "{}", stderr(&duration));

    let p4 = common::scenario_path("p4_delay_synchronization").display().to_string();
    let nan = formation(&["sweep", &p4, "--tolerance", "nan"]);
    assert_eq!(nan.status.code(), Some(1));
    assert!(stderr(&nan).contains("--tolerance NaN: "), "{}", stderr(&nan));
}

#[test]
fn a_refused_compare_leaves_no_folder_behind() {
    let out = common::temp_dir("compare").join("new");
    let p1 = common::scenario_path("p1_pbsmc_formation").display().to_string();
    let refused = formation(&["compare", &p1, "--controllers", "no_such_label", "--out", out.to_str().expect("utf-8")]);
    assert_eq!(refused.status.code(), Some(1), "{}", stderr(&refused));
    assert!(!out.exists(), "{} is left behind", out.display());
}

#[test]
fn a_file_that_is_not_utf8_is_refused_with_the_offset_of_its_bad_byte() {
    let dir = common::temp_dir("utf8");
    let file = dir.join("bad.toml");
    std::fs::write(&file, b"name = \"x\"\n# caf\xe9\n").expect("write");
    let out = formation(&["check", file.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains(":2: ") && stderr(&out).contains("byte offset 16"), "{}", stderr(&out));
}

#[test]
fn a_shipped_scenario_runs_shorter_than_its_compare_window_and_compare_says_why_it_cannot() {
    let dir = common::temp_dir("short_run");
    let p3 = common::scenario_path("p3_fencing_manoeuvring_target").display().to_string();
    let out_dir = dir.join("p3");
    let out = formation(&["run", &p3, "--duration", "2", "--no-log", "--out", out_dir.to_str().expect("utf-8")]);
    assert!(out.status.success(), "a 2 s run of P3 is refused: {}", stderr(&out));
    assert_eq!(summary(&out_dir)["status"]["state"], "completed", "{}", stdout(&out));
    let p1 = common::scenario_path("p1_pbsmc_formation").display().to_string();
    let cmp_dir = dir.join("p1");
    let out = formation(&["compare", &p1, "--duration", "5", "--out", cmp_dir.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("`compare.bound_after` = 100 s") && err.contains("(5 s)"), "{err}");
}
