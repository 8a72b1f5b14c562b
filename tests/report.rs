//! The HTML report of a P0 run: every expected figure, the claims table, no NaN.

mod common;

use common::{load, run, temp_dir};

const FIGURES: [&str; 12] = [
    "trajectories-top",
    "trajectories-side",
    "trajectories-3d",
    "distances",
    "velocity-errors",
    "sync-error",
    "disturbance-estimate",
    "disturbance-error",
    "effort",
    "saturation",
    "links",
    "claims",
];

#[test]
fn the_p0_report_has_every_figure_and_the_claims_and_no_nan() {
    let dir = temp_dir("report");
    let mut scenario = load("p0_collision_free_formation");
    scenario.simulation.duration = 20.0;
    let log = dir.join("run.mcap");
    let summary = run(scenario, Some(log.clone()));
    std::fs::write(dir.join("summary.json"), summary.to_json()).expect("summary");
    let page = dir.join("report.html");
    formation_sim::report::write_report(&log, &page).expect("report");
    let html = std::fs::read_to_string(&page).expect("page");
    for id in FIGURES {
        assert!(html.contains(&format!("id=\"{id}\"")), "figure `{id}` missing");
    }
    assert_eq!(html.matches("<svg ").count(), FIGURES.len() - 1);
    assert_eq!(html.matches("<svg ").count(), html.matches("</svg>").count());
    for bad in ["NaN", "inf\"", "Infinity"] {
        assert!(!html.contains(bad), "the page contains {bad}");
    }
    // the claims table lists each claim with its measured value and verdict
    for c in &summary.claims {
        assert!(html.contains(&c.id), "claim {} missing", c.id);
    }
    assert!(html.contains("p0_collision_free_formation — seed 1"));
    assert!(!html.contains("<script"), "the page must not need JavaScript");
}

#[test]
fn a_file_that_is_not_a_log_is_refused_with_its_name() {
    let dir = temp_dir("report-bad");
    let bogus = dir.join("bogus.mcap");
    std::fs::write(&bogus, b"not an mcap").expect("write");
    let err = formation_sim::report::write_report(&bogus, &dir.join("r.html")).expect_err("refused");
    assert!(err.to_string().contains("bogus.mcap"), "{err}");
}
