//! P2 in the log, the summary, the report and the compare page: the `/payload` channel (load,
//! reference, tensions, slack flags, parts of the true disturbance) only in P2 logs, the slack
//! events in `summary.json`, P2's claims table, every P2 figure present as well-formed SVG
//! without NaN, and `formation compare` on P2 writing compare.html with every controller overlaid.

mod common;

use common::xml::{svgs, well_formed};
use common::{P2_FIGURES, load, run, temp_dir};
use formation_sim::record::{PAYLOAD_TOPIC, RunLog};
use formation_sim::{RunOptions, Simulation};

const NAME: &str = "p2_slung_load_transport";

/// Every figure in `ids`, every SVG well-formed, no NaN or infinity, no script.
fn assert_clean(html: &str, ids: &[&str]) {
    for id in ids {
        assert!(html.contains(&format!("id=\"{id}\"")), "figure `{id}` missing");
    }
    let all = svgs(html);
    assert_eq!(all.len(), html.matches("<svg ").count());
    assert_eq!(all.len(), html.matches("</svg>").count());
    for svg in all {
        if let Err(e) = well_formed(svg) {
            panic!("an SVG is not well-formed XML: {e}\n{}", &svg[..svg.len().min(200)]);
        }
    }
    for bad in ["NaN", "inf\"", "Infinity"] {
        assert!(!html.contains(bad), "the page contains {bad}");
    }
    assert!(!html.contains("<script"), "the page must not need JavaScript");
}

/// The part of `html` that is figure `id`'s SVG.
fn figure<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html.find(&format!("<svg id=\"{id}\"")).or_else(|| html.find(&format!("id=\"{id}\""))).expect("figure");
    let svg = &html[start..];
    &svg[..svg.find("</svg>").expect("end")]
}

fn topics(path: &std::path::Path) -> Vec<String> {
    let bytes = std::fs::read(path).expect("log");
    let summary = mcap::Summary::read(&bytes).expect("readable").expect("a summary section");
    let mut t: Vec<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
    t.sort();
    t
}

#[test]
fn the_svg_checker_refuses_what_is_not_well_formed() {
    assert_eq!(well_formed(r#"<svg a="1"><g><path d="M0 0"/></g><text>a &amp; b</text></svg>"#), Ok(()));
    for bad in [
        r#"<svg><g></svg>"#,
        r#"<svg a=1></svg>"#,
        r#"<svg a="1" a="2"></svg>"#,
        r#"<svg><text>a & b</text></svg>"#,
        r#"<svg t="a<b"></svg>"#,
        r#"<svg></svg><svg></svg>"#,
        r#"<svg>"#,
    ] {
        assert!(well_formed(bad).is_err(), "{bad}");
    }
}

#[test]
fn a_p2_report_from_its_log_has_the_load_cables_observer_and_envelopes_and_the_claims() {
    let dir = temp_dir("report-p2");
    let mut scenario = load(NAME);
    scenario.simulation.duration = 12.0;
    scenario.compare = None;
    let log_path = dir.join("run.mcap");
    let summary = run(scenario, Some(log_path.clone()));
    std::fs::write(dir.join("summary.json"), summary.to_json()).expect("summary");
    // what `formation report LOG.mcap` does: the log and the summary beside it
    let page = dir.join("report.html");
    formation_sim::report::write_report(&log_path, &page).expect("report");
    let html = std::fs::read_to_string(&page).expect("page");
    assert_clean(&html, &P2_FIGURES);
    assert!(html.contains("p2_slung_load_transport — seed 0"), "title with scenario and seed");
    // the claims table: every P2 claim with its verdict; Table 4's MSE does not reproduce
    assert!(html.contains(r#"<table id="claims">"#));
    for c in &summary.claims {
        assert!(html.contains(&format!("<td>{}</td>", c.id)), "claim {} missing", c.id);
    }
    let c6 = summary.claims.iter().find(|c| c.id == "P2-C6").expect("P2-C6");
    assert!(!c6.pass && c6.measured > 1e-4, "P2-C6 measured {}", c6.measured);
    assert!(html.contains(r#"<td class="fail">FAIL</td>"#));
    // the figures carry what they say: reference, zero tension, truth and estimate, units
    let load = figure(&html, "p2-load-3d");
    assert!(load.contains(">load reference zeta_l^d</text>") && load.contains(">load</text>"));
    assert!(figure(&html, "p2-cable-tensions").contains("0 N: slack below"));
    for axis in ["x", "y", "z"] {
        let edo = figure(&html, &format!("p2-edo-{axis}"));
        assert!(
            edo.contains(&format!(">drone 3: d_hat_{axis}</text>"))
                && edo.contains(&format!(">drone 0: d_{axis}</text>"))
        );
        assert!(edo.contains("force [N]"));
    }
    assert!(figure(&html, "p2-load-error").contains("error [m]"));
    assert!(!html.contains("id=\"p1-") && !html.contains("id=\"p3-"));
}

#[test]
fn only_a_p2_log_has_the_payload_channel_and_it_follows_every_frame() {
    let dir = temp_dir("payload-log");
    let mut p2 = load(NAME);
    p2.simulation.duration = 2.0;
    p2.compare = None;
    let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
    let summary = run(p2.clone(), Some(a.clone()));
    run(p2, Some(b.clone()));
    assert!(std::fs::read(&a).expect("a") == std::fs::read(&b).expect("b"), "same scenario, different log bytes");
    assert!(topics(&a).contains(&PAYLOAD_TOPIC.to_string()));
    let log = RunLog::read(&a).expect("log");
    assert_eq!(log.payload.len(), log.times.len());
    for (p, t) in log.payload.iter().zip(&log.times) {
        assert_eq!(p.time, *t);
        assert_eq!(p.tensions.len(), 4);
        assert!(p.tensions.iter().all(|f| f.is_finite()));
        assert_eq!(p.slack_count, p.tensions.iter().filter(|f| **f < 0.0).count());
        let r = p.load_reference.expect("P2's controller has a load reference");
        let e = ((0..3).map(|k| (p.load_position[k] - r[k]).powi(2)).sum::<f64>()).sqrt();
        assert!(e < 0.5, "load {e} m from its reference at {t} s");
    }
    // the parts of drone i's truth add up to the /swarm/state truth (P2 has no [disturbance]
    // forces), up to the cable force of the other drones' inputs: /payload holds every drone's
    // new input, /swarm/state the others' of one period before (the plant's `unknown_force`)
    let k = log.times.len() / 2;
    for i in 0..4 {
        let p = &log.payload[k];
        let d = log.disturbances[k][i];
        for (axis, truth) in d.iter().enumerate() {
            let parts = p.cable_forces[i][axis] + p.wind[axis] + p.fault_forces[i][axis];
            assert!((parts - truth).abs() < 0.05, "drone {i} axis {axis}: {parts} vs {truth}");
        }
    }
    let payload = summary.payload.as_ref().expect("summary.json has the load");
    assert_eq!(payload.samples as f64, 2.0 / 0.005);
    assert!(payload.min_cable_tension > 0.0 && payload.slack_events.is_empty());

    let mut p0 = load("p0_collision_free_formation");
    p0.simulation.duration = 1.0;
    let c = dir.join("p0.mcap");
    let summary = run(p0, Some(c.clone()));
    assert_eq!(topics(&c), ["/meta", "/metrics", "/scene", "/swarm/state", "/tf"]);
    assert!(RunLog::read(&c).expect("log").payload.is_empty());
    assert!(summary.payload.is_none() && !summary.to_json().contains("\"payload\""));
}

#[test]
fn slack_cables_of_the_diverging_smc_baseline_reach_the_summary_and_the_log() {
    // the plain SMC baseline loses the formation within about a second (docs/papers.md, P2)
    let dir = temp_dir("payload-slack");
    let s = load(NAME).variant("smc").expect("smc variant");
    let log = dir.join("smc.mcap");
    let mut sim = Simulation::new(s, "<test>", RunOptions { log: Some(log.clone()) }).expect("builds");
    let mut stopped = None;
    while !sim.is_finished() {
        if let Err(e) = sim.step() {
            stopped = Some(e.to_string());
            break;
        }
    }
    assert!(stopped.is_some(), "the SMC baseline was expected to diverge");
    let summary = sim.finish().expect("summary");
    let p = summary.payload.as_ref().expect("payload");
    eprintln!(
        "smc: stopped {stopped:?}; min tension {:.3} N, {} slack steps, {} slack stretches, the first {:?}",
        p.min_cable_tension,
        p.slack_samples,
        p.slack_event_count,
        p.slack_events.first()
    );
    assert!(p.min_cable_tension < 0.0 && p.slack_samples > 0);
    assert!(!p.slack_events.is_empty() && p.slack_event_count >= p.slack_events.len());
    assert!(p.slack_events.len() <= formation_sim::world::payload_watch::MAX_SLACK_EVENTS);
    for e in &p.slack_events {
        assert!(e.start <= e.end && e.min_tension < 0.0 && e.cable < 4);
        assert!(e.min_tension >= p.min_cable_tension);
    }
    let json: serde_json::Value = serde_json::from_str(&summary.to_json()).expect("json");
    assert!(json["payload"]["slack_events"].as_array().is_some_and(|a| !a.is_empty()));
    let frames = RunLog::read(&log).expect("log").payload;
    // the log samples every 0.05 s: it sees slack if a stretch spans a recorded step
    let slack_frames = frames.iter().filter(|f| f.slack.iter().any(|s| *s)).count();
    let spans = p.slack_events.iter().any(|e| e.end - e.start >= 0.05);
    assert!(!spans || slack_frames > 0, "a slack stretch of 0.05 s or more is in the log");
}

#[test]
fn the_p2_compare_page_overlays_every_controller_beside_table_4() {
    let dir = temp_dir("report-compare-p2");
    let mut scenario = load(NAME);
    scenario.simulation.duration = 3.0;
    let rows =
        formation_sim::compare_slung_load::compare_slung_load_recorded(&scenario, &[], Some(&dir)).expect("compare");
    let labels: Vec<&str> = rows.iter().map(|r| r.label.as_str()).collect();
    assert_eq!(labels, ["ippc_ibsmc_edo", "ppc_smc", "smc"]);
    let page = dir.join("compare.html");
    formation_sim::report::write_slung_load_compare_report(&scenario, &rows, &dir, &page).expect("page");
    let html = std::fs::read_to_string(&page).expect("page");
    let ids = [
        "compare",
        "compare-p2-position-error",
        "compare-p2-attitude-error",
        "compare-p2-load-error",
        "compare-p2-min-tension",
        "compare-p2-u1",
        "compare-p2-u2",
        "compare-p2-u3",
        "compare-p2-u4",
    ];
    assert_clean(&html, &ids);
    assert!(html.contains("p2_slung_load_transport — compare, seed 0"));
    for id in &ids[1..] {
        let svg = figure(&html, id);
        for label in &labels {
            assert!(svg.contains(&format!(">{label}</text>")), "{id}: no curve labelled {label}");
        }
    }
    // the table's rows, as the Markdown prints them
    for row in formation_sim::compare_slung_load::cells(&rows) {
        assert!(html.contains(&format!("<td>{}</td>", row[0])) && html.contains(&format!("<td>{}</td>", row[1])));
    }
    assert!(formation_sim::compare_slung_load::to_markdown(&rows).contains(&format!("| {} |", rows[0].label)));
}

#[test]
fn a_load_claim_on_a_scenario_without_a_load_is_refused_naming_the_key() {
    let path = common::scenario_path("p0_collision_free_formation");
    let text = std::fs::read_to_string(&path).expect("P0");
    let from = "metric = \"min_pairwise_distance\"";
    assert!(text.contains(from), "the shipped P0 scenario no longer contains {from}");
    let changed = text.replacen(from, "metric = \"min_cable_tension\"", 1);
    match formation_sim::Scenario::from_toml(&changed, "p0.toml") {
        Err(formation_sim::ScenarioError::Invalid { key, line, message, .. }) => {
            assert_eq!(key, "claims[0].metric");
            assert!(changed.lines().nth(line - 1).is_some_and(|l| l.contains("min_cable_tension")), "line {line}");
            assert!(message.contains("slung load"), "{message}");
        }
        other => panic!("expected a refusal naming the key, got {other:?}"),
    }
    // an unknown P2 claim metric is refused too
    let changed = text.replacen(from, "metric = \"cable_slackness\"", 1);
    assert!(formation_sim::Scenario::from_toml(&changed, "p0.toml").is_err());
}
