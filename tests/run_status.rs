//! A run's status is part of its result, and a claim's verdict says what it means: a run
//! that did not complete passes no claim, an empty window is not evaluated, a claim the docs
//! show does not reproduce is expected to fail, and a verdict that differs from the
//! expectation is a regression (`all_claims_hold` false, `run --strict` exit 3).

mod common;

use formation_sim::claims::{Expected, Verdict};
use formation_sim::{RunOptions, RunState, Scenario, ScenarioError, Simulation, Summary};

/// Runs `scenario` until it ends or stops on an error, and summarises what ran.
fn run_to_stop(scenario: Scenario) -> Summary {
    let scenario = scenario.validated("", "<test>").unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(scenario, "<test>", RunOptions { log: None }).unwrap_or_else(|e| panic!("{e}"));
    let _ = sim.run(&mut |_, _| {});
    sim.finish().unwrap_or_else(|e| panic!("{e}"))
}

/// The shipped P0 scenario shortened to `duration` seconds.
fn p0_for(duration: f64) -> Scenario {
    let mut s = common::load("p0_collision_free_formation");
    s.simulation.duration = duration;
    s
}

#[test]
fn a_diverged_run_says_so_and_passes_no_claim() {
    // drone 0 starts at the plant's min_speed (accepted) and stalls in the first period
    let mut s = p0_for(5.0);
    s.agents[0].speed = Some(20.0);
    let summary = run_to_stop(s);
    assert_eq!(summary.status.state, RunState::Diverged);
    assert!((summary.status.time - summary.simulated_time).abs() < 1e-12);
    assert!(summary.status.reason.as_deref().is_some_and(|r| r.starts_with("agent 0:")), "{:?}", summary.status);
    assert_eq!(summary.claims_passed, 0);
    assert_eq!(summary.claims_not_evaluated, summary.claims.len());
    for c in &summary.claims {
        assert!(!c.pass && c.verdict == Verdict::NotEvaluated, "{c:?}");
        assert!(c.reason.as_deref().is_some_and(|r| r.starts_with("run diverged at t = ")), "{c:?}");
        // not evaluated is a regression of a claim expected to hold, not of an expected failure
        assert_eq!(c.regression, c.expected == Expected::Holds, "{c:?}");
    }
    assert!(!summary.all_claims_hold());
    let json: serde_json::Value = serde_json::from_str(&summary.to_json()).expect("json");
    assert_eq!(json["status"]["state"], "diverged");
    assert_eq!(json["claims"][0]["verdict"], "not_evaluated");
}

#[test]
fn a_window_past_the_end_of_the_run_is_not_evaluated() {
    let summary = common::run(p0_for(5.0), None);
    assert_eq!(summary.status.state, RunState::Completed);
    assert_eq!(summary.status.reason, None);
    let c4 = summary.claims.iter().find(|c| c.id == "P0-C4").expect("P0-C4");
    assert_eq!(c4.verdict, Verdict::NotEvaluated);
    assert_eq!(c4.reason.as_deref(), Some("window after t = 100 s is empty"));
    // P0-C4 is expected to fail on the shipped run: not evaluated is no regression of it
    assert_eq!(c4.expected, Expected::Fails);
    assert!(!c4.regression);
    let counted = summary.claims_passed + summary.claims_failed + summary.claims_not_evaluated;
    assert_eq!(counted, summary.claims.len());
    assert!(summary.claims_not_evaluated >= 1);
}

#[test]
fn a_run_stopped_before_its_end_is_interrupted() {
    let scenario = p0_for(5.0).validated("", "<test>").expect("valid");
    let mut sim = Simulation::new(scenario, "<test>", RunOptions { log: None }).expect("sim");
    for _ in 0..10 {
        sim.step().expect("step");
    }
    assert_eq!(sim.status().state, RunState::Interrupted);
    sim.interrupt("stopped by the test");
    let summary = sim.finish().expect("summary");
    assert_eq!(summary.status.state, RunState::Interrupted);
    assert_eq!(summary.status.reason.as_deref(), Some("stopped by the test"));
    assert_eq!(summary.claims_passed, 0);
    // a completed summary marked afterwards by its caller
    let done = common::run(p0_for(5.0), None);
    assert!(done.claims_passed > 0);
    let marked = done.interrupted("caller gave up");
    assert_eq!((marked.status.state, marked.claims_passed), (RunState::Interrupted, 0));
}

#[test]
fn a_verdict_that_differs_from_the_expectation_flips_all_claims_hold() {
    let short = common::run(p0_for(5.0), None);
    assert!(short.claims.iter().any(|c| c.verdict == Verdict::Fails && c.regression), "{:?}", short.claims);
    assert!(!short.all_claims_hold());

    // every claim that does not hold over 5 s expected to fail: no regression left
    let mut s = p0_for(5.0);
    for (c, r) in s.claims.iter_mut().zip(&short.claims) {
        if r.verdict != Verdict::Holds && c.expected != Some(Expected::Fails) {
            c.expected = Some(Expected::Fails);
            c.expected_reason = Some("5 s is too short".into());
        }
    }
    let marked = common::run(s.clone(), None);
    assert!(marked.all_claims_hold(), "{:?}", marked.claims);

    // a claim that holds, expected to fail: a regression (it was fixed, or the mark is wrong)
    let holds = marked.claims.iter().position(|c| c.pass).expect("a claim that holds");
    s.claims[holds].expected = Some(Expected::Fails);
    s.claims[holds].expected_reason = Some("wrongly marked".into());
    let wrong = common::run(s, None);
    assert!(wrong.claims[holds].pass && wrong.claims[holds].regression);
    assert!(!wrong.all_claims_hold());
}

fn shipped_p0_text() -> String {
    std::fs::read_to_string(common::scenario_path("p0_collision_free_formation")).expect("shipped scenario")
}

#[test]
fn an_expected_failure_without_its_reason_is_refused_with_the_key() {
    let text = shipped_p0_text();
    let reason = text.lines().find(|l| l.starts_with("expected_reason = ")).expect("a marked claim").to_string();
    let changed = text.replacen(&(reason + "\n"), "", 1);
    match Scenario::from_toml(&changed, "p0.toml") {
        Err(ScenarioError::Invalid { key, line, column, message, .. }) => {
            assert_eq!(key, "claims[3].expected");
            assert_eq!(changed.lines().nth(line - 1), Some("expected = \"fails\""));
            assert!(column > 0);
            assert!(message.contains("expected_reason"), "{message}");
        }
        other => panic!("expected a located refusal, got {other:?}"),
    }
    // a reason on a claim expected to hold is refused too
    let on_holds = text.replacen("above = 10.0\n", "above = 10.0\nexpected_reason = \"why\"\n", 1);
    match Scenario::from_toml(&on_holds, "p0.toml") {
        Err(ScenarioError::Invalid { key, .. }) => assert_eq!(key, "claims[0].expected_reason"),
        other => panic!("expected a located refusal, got {other:?}"),
    }
}

#[test]
fn strict_exits_3_on_a_regression_and_0_when_every_failure_is_expected() {
    let bin = env!("CARGO_BIN_EXE_formation");
    let dir = common::temp_dir("strict");
    let run = |file: &std::path::Path| {
        std::process::Command::new(bin)
            .args(["run", "--no-log", "--strict", "--out"])
            .arg(&dir)
            .arg(file)
            .output()
            .expect("run formation")
    };
    // the shipped head-on scenario: its one claim fails, as docs/papers.md shows and the file says
    let shipped = common::scenario_path("p0_head_on");
    let ok = run(&shipped);
    let stdout = String::from_utf8_lossy(&ok.stdout);
    assert_eq!(ok.status.code(), Some(0), "{stdout}{}", String::from_utf8_lossy(&ok.stderr));
    assert!(stdout.starts_with("status: completed at t = 30.000 s\n"), "{stdout}");
    assert!(stdout.contains("[FAILS] P0-C1") && stdout.contains("expected failure: docs/papers.md"), "{stdout}");

    // the same scenario without the mark: the failure is a regression
    let text = std::fs::read_to_string(&shipped).expect("scenario");
    let unmarked: String =
        text.lines().filter(|l| !l.starts_with("expected")).map(|l| format!("{l}\n")).collect::<String>();
    assert_ne!(unmarked, text);
    let file = dir.join("unmarked.toml");
    std::fs::write(&file, unmarked).expect("write");
    let bad = run(&file);
    assert_eq!(bad.status.code(), Some(3), "{}", String::from_utf8_lossy(&bad.stderr));
    assert!(String::from_utf8_lossy(&bad.stdout).contains("REGRESSION"));

    // a diverged run is a failed run (1), and says so first
    let diverging = dir.join("diverging.toml");
    std::fs::write(&diverging, shipped_p0_text().replacen("speed = 60.0", "speed = 20.0", 1)).expect("write");
    let failed = run(&diverging);
    assert_eq!(failed.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&failed.stdout).starts_with("status: diverged at t = 0.010 s: agent 0:"));

    let help = std::process::Command::new(bin).arg("--help").output().expect("help");
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("Exit status:") && help.contains("3  `run --strict`"), "{help}");
}
