//! The paper figures of the report (P1, P4) and the `formation compare` page: every expected
//! figure present, SVG balanced, no NaN or infinity in the page.

mod common;

use common::{load, run, temp_dir};
use formation_sim::record::RunLog;
use formation_sim::report::render_with;

fn assert_clean(html: &str, ids: &[&str]) {
    for id in ids {
        assert!(html.contains(&format!("id=\"{id}\"")), "figure `{id}` missing");
    }
    assert_eq!(html.matches("<svg ").count(), html.matches("</svg>").count());
    for bad in ["NaN", "inf\"", "Infinity"] {
        assert!(!html.contains(bad), "the page contains {bad}");
    }
    assert!(!html.contains("<script"), "the page must not need JavaScript");
    let svgs = common::xml::svgs(html);
    assert_eq!(svgs.len(), html.matches("<svg ").count());
    for svg in svgs {
        if let Err(e) = common::xml::well_formed(svg) {
            panic!("an SVG is not well-formed XML: {e}\n{}", &svg[..svg.len().min(200)]);
        }
    }
}

#[test]
fn a_p1_report_has_the_formation_errors_sliding_variables_and_commands_against_the_limits() {
    let dir = temp_dir("report-p1");
    let mut scenario = load("p1_pbsmc_formation");
    scenario.simulation.duration = 30.0;
    scenario.compare = None;
    let log_path = dir.join("run.mcap");
    run(scenario.clone(), Some(log_path.clone()));
    let log = RunLog::read(&log_path).expect("log");
    let html = render_with(&log, None, Some(&scenario));
    assert_clean(
        &html,
        &[
            "p1-formation-error",
            "p1-sliding-variable",
            "p1-speed-command",
            "p1-heading-command",
            "p1-path-command",
            "p1-heading-rate",
        ],
    );
    // Table 1's limits are drawn with their values
    assert!(html.contains("V_min 20 m/s") && html.contains("V_max 50 m/s"), "speed limits missing");
    assert!(html.contains("omega_max"), "rate limit missing");
    // no P4 figure on a P1 page
    assert!(!html.contains("id=\"p4-"));
}

#[test]
fn a_p1_report_without_its_scenario_says_the_limits_are_not_drawn() {
    let dir = temp_dir("report-p1-no-scenario");
    let mut scenario = load("p1_pbsmc_formation");
    scenario.simulation.duration = 5.0;
    scenario.compare = None;
    let log_path = dir.join("run.mcap");
    run(scenario, Some(log_path.clone()));
    let log = RunLog::read(&log_path).expect("log");
    let html = render_with(&log, None, None);
    assert!(html.contains("limits not drawn"));
    assert!(!html.contains("V_min"));
}

#[test]
fn a_p4_report_has_positions_against_setpoints_and_speed_pitch_yaw() {
    let dir = temp_dir("report-p4");
    let mut scenario = load("p4_table4_uncompensated");
    scenario.simulation.duration = 4.0;
    let log_path = dir.join("run.mcap");
    run(scenario.clone(), Some(log_path.clone()));
    let log = RunLog::read(&log_path).expect("log");
    let html = render_with(&log, None, Some(&scenario));
    assert_clean(
        &html,
        &["p4-position-x", "p4-position-y", "p4-position-z", "p4-tracking-error", "p4-speed", "p4-pitch", "p4-yaw"],
    );
    assert!(html.contains("drone 2 setpoint"));
    assert!(!html.contains("id=\"p1-"));
}

#[test]
fn the_compare_page_overlays_every_controller_and_carries_the_table() {
    let dir = temp_dir("report-compare");
    let mut scenario = load("p1_pbsmc_formation");
    scenario.simulation.duration = 10.0;
    scenario.compare.as_mut().expect("[compare]").bound_after = 5.0;
    let labels = ["pbsmc".to_string(), "cc".to_string()];
    let table = formation_sim::compare::compare_recorded(&scenario, &labels, "<test>", Some(&dir)).expect("compare");
    let page = dir.join("compare.html");
    formation_sim::report::write_compare_report(&table, &dir, scenario.simulation.seed, &page).expect("page");
    let html = std::fs::read_to_string(&page).expect("page");
    assert_clean(
        &html,
        &[
            "compare",
            "compare-formation-error",
            "compare-min-distance",
            "compare-effort",
            "compare-command-0",
            "compare-command-1",
            "compare-command-2",
        ],
    );
    assert!(html.contains("p1_pbsmc_formation — compare, seed 1"));
    // one legend entry per controller in the overlaid formation error
    let error = &html[html.find("id=\"compare-formation-error\"").expect("figure")..];
    let error = &error[..error.find("</svg>").expect("end")];
    for label in &labels {
        assert!(error.contains(&format!(">{label}</text>")), "no curve labelled {label}");
    }
    // the table's rows are on the page
    for row in table.cells() {
        assert!(html.contains(&format!("<td>{}</td>", row[0])));
    }
}

const P3_FIGURES: [&str; 11] = [
    "p3-trajectories-top",
    "p3-trajectories-side",
    "p3-fencing-error",
    "p3-pair-distances",
    "p3-target-distances",
    "p3-speed",
    "p3-heading",
    "p3-path-angle",
    "p3-thrust",
    "p3-load-factor",
    "p3-bank",
];

#[test]
fn a_p3_report_has_the_obstacles_fencing_error_distances_kinematics_and_inputs_against_their_bounds() {
    let dir = temp_dir("report-p3");
    let mut scenario = load("p3_fencing_manoeuvring_target");
    scenario.simulation.duration = 5.0;
    scenario.compare = None;
    let log_path = dir.join("run.mcap");
    run(scenario.clone(), Some(log_path.clone()));
    let log = RunLog::read(&log_path).expect("log");
    let html = render_with(&log, None, Some(&scenario));
    assert_clean(&html, &P3_FIGURES);
    // both distance bounds and section 4's input bounds, with their values
    for label in ["2 r_in 20 m", "mu 100 m", "T_min 10", "T_max 125", "n_min -1.5", "n_max 2", "phi_max 80"] {
        assert!(html.contains(label), "bound `{label}` missing");
    }
    // the target and the three obstacles' footprints are in the top view
    let top = &html[html.find("id=\"p3-trajectories-top\"").expect("figure")..];
    let top = &top[..top.find("</svg>").expect("end")];
    assert!(top.contains(">target</text>") && top.contains("obstacles (section at centre height)"));
    assert!(!top.contains("not drawn"), "the top view left something out");
    assert!(!html.contains("id=\"p1-") && !html.contains("id=\"p4-"));
}

#[test]
fn a_p3_report_without_its_scenario_says_what_is_not_drawn() {
    let dir = temp_dir("report-p3-no-scenario");
    let mut scenario = load("p3_fencing_manoeuvring_target_double_integrator");
    scenario.simulation.duration = 2.0;
    scenario.compare = None;
    let log_path = dir.join("run.mcap");
    run(scenario, Some(log_path.clone()));
    let log = RunLog::read(&log_path).expect("log");
    let html = render_with(&log, None, None);
    assert_clean(&html, &P3_FIGURES);
    assert!(html.contains("H(p) not drawn") && html.contains("obstacles not drawn"));
    assert!(html.contains("takes no T, n, phi"), "the double integrator's inputs are not P3's");
    assert!(!html.contains("2 r_in 20 m") && !html.contains("T_max"));
}
