//! P2's claims on its slung-load scenario: the tracking errors stay inside their envelopes
//! through the payload changes and the 40 s fault, no drone meets another or the load, the
//! load tracks its reference, the EDO estimates the lumped disturbance, the cables keep their
//! length, and the proposed law is compared with P2's two baselines (Table 4).
//! Measured values beside P2's: docs/papers.md (P2).

mod common;

use std::sync::OnceLock;

use common::load;
use formation_sim::run_traces::{SlungLoadTrace, record_slung_load};
use formation_sim::{Scenario, ScenarioError};

const NAME: &str = "p2_slung_load_transport";

fn trace_of(label: &str) -> SlungLoadTrace {
    let s = load(NAME).variant(label).unwrap_or_else(|| panic!("no variant {label}"));
    record_slung_load(s).unwrap_or_else(|e| panic!("{label}: {e}"))
}

fn proposed() -> &'static SlungLoadTrace {
    static T: OnceLock<SlungLoadTrace> = OnceLock::new();
    T.get_or_init(|| trace_of("ippc_ibsmc_edo"))
}

#[test]
fn the_run_completes_and_every_error_stays_inside_its_envelope() {
    let t = proposed();
    assert_eq!(t.diverged, None);
    assert!(t.time.last().copied().unwrap_or(0.0) > 59.9);
    let (pos, att) = t.envelope_violations();
    eprintln!("samples outside the envelope: position {pos}, attitude {att}");
    assert_eq!(pos, 0, "a position error left its envelope");
    assert_eq!(att, 0, "an attitude error left its envelope");
}

#[test]
fn no_drone_meets_another_or_the_load() {
    let t = proposed();
    let dd = t.min_drone_distance.iter().copied().fold(f64::INFINITY, f64::min);
    let dl = t.min_load_distance.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!("closest drones {dd:.3} m (start 2.121 m), closest drone to load {dl:.3} m");
    // 1 m: ten arm lengths (0.2 m) between rotor centres of a 0.4 m-wide airframe
    assert!(dd > 1.0, "drones came {dd} m close");
    assert!(dl > 2.9, "a drone came {dl} m close to the load");
}

#[test]
fn the_load_tracks_its_reference() {
    let t = proposed();
    let err: Vec<f64> = t.load.iter().zip(&t.load_reference).map(|(p, r)| (p - r).norm()).collect();
    let max = err.iter().copied().fold(0.0, f64::max);
    let rms = (err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64).sqrt();
    eprintln!("load error: max {max:.3} m, rms {rms:.3} m");
    // the load follows the drones' envelopes: their x, y width 0.5 m at most (Table 2)
    assert!(max < 0.5, "load error {max} m");
}

#[test]
fn the_cables_keep_their_length_and_slack_is_reported() {
    let t = proposed();
    let drift = t.cable_drift(3.0);
    let (min_tension, slack) = t.slack();
    eprintln!("cable drift {drift:.2e} m, smallest tension {min_tension:.3} N, slack samples {slack}");
    assert!(drift < 1e-3, "cable-length drift {drift} m");
    assert!(min_tension.is_finite());
}

#[test]
fn the_observer_estimates_the_lumped_disturbance() {
    let t = proposed();
    // after the initial transient, away from the jumps at 30, 40 and 50 s
    let quiet = |s: f64| s > 5.0 && ![30.0, 40.0, 50.0].iter().any(|e| s >= *e && s < e + 2.0);
    let (mut err, mut mag, mut count) = (0.0, 0.0, 0);
    for i in 0..t.estimate.len() {
        for (k, s) in t.time.iter().enumerate() {
            if quiet(*s) {
                err += (t.estimate[i][k] - t.truth[i][k]).norm();
                mag += t.truth[i][k].norm();
                count += 1;
            }
        }
    }
    let (err, mag) = (err / count as f64, mag / count as f64);
    eprintln!("EDO: mean |d_hat - d| {err:.3} N against mean |d| {mag:.3} N");
    assert!(err < 0.1 * mag, "estimate error {err} N for a disturbance of {mag} N");
}

#[test]
fn the_proposed_law_is_compared_with_both_baselines() {
    let ppc = trace_of("ppc_smc");
    let smc = trace_of("smc");
    let whole = [("proposed", proposed()), ("ppc_smc", &ppc), ("smc", &smc)];
    for (label, t) in whole {
        let i = t.indices(0.0);
        eprintln!(
            "{label} (whole run, to {:.2} s): diverged {:?}, position MSE {:.2e} m^2, MAE {:.3} m, attitude MSE {:.2e} rad^2, ISE {:.3} m^2 s, chattering U1..U4 {:.3?}",
            t.end_time(),
            t.diverged,
            i.position_mse,
            i.position_mae,
            i.attitude_mse,
            i.position_ise,
            i.chattering
        );
    }
    let (p40, q40) = (proposed().indices_between(0.0, 40.0), ppc.indices_between(0.0, 40.0));
    eprintln!(
        "[0, 40) s, before the fault: proposed MSE {:.2e} MAE {:.3} att MSE {:.2e}; ppc_smc MSE {:.2e} MAE {:.3} att MSE {:.2e} chattering {:.3?}",
        p40.position_mse,
        p40.position_mae,
        p40.attitude_mse,
        q40.position_mse,
        q40.position_mae,
        q40.attitude_mse,
        q40.chattering
    );
    // the proposed law carries the load through the whole run
    assert_eq!(proposed().diverged, None);
    // each baseline is compared on the part of the run it survives (both lose the formation:
    // docs/papers.md (P2) gives the times and why)
    let tv = |i: &formation_sim::metrics::TrackingIndices| i.chattering.iter().sum::<f64>();
    for (label, base) in [("ppc_smc", &ppc), ("smc", &smc)] {
        let to = base.end_time();
        let (p, b) = (proposed().indices_between(0.0, to), base.indices_between(0.0, to));
        eprintln!(
            "[0, {to:.2}) s: proposed MSE {:.2e}, chattering {:.1}; {label} MSE {:.2e}, chattering {:.1}",
            p.position_mse,
            tv(&p),
            b.position_mse,
            tv(&b)
        );
        assert!(p.position_mse < b.position_mse, "{label}: proposed MSE {} vs {}", p.position_mse, b.position_mse);
        assert!(tv(&p) < tv(&b), "{label}: proposed chattering {} vs {}", tv(&p), tv(&b));
    }
}

#[test]
fn the_same_scenario_gives_the_same_run() {
    let text = std::fs::read_to_string(common::scenario_path(NAME)).expect("reads");
    let short = text.replace("duration = 60.0", "duration = 1.0").replace("bound_after = 10.0", "bound_after = 0.5");
    let s = Scenario::from_toml(&short, "short").expect("valid");
    let a = record_slung_load(s.clone()).expect("runs");
    let b = record_slung_load(s).expect("runs");
    assert_eq!(a.position, b.position);
    assert_eq!(a.inputs, b.inputs);
}

fn refused(from: &str, to: &str) -> (String, String) {
    let text = std::fs::read_to_string(common::scenario_path(NAME)).expect("reads");
    assert!(text.contains(from), "the scenario has no `{from}`");
    match Scenario::from_toml(&text.replacen(from, to, 1), "bad.toml") {
        Err(ScenarioError::Invalid { key, message, .. }) => (key, message),
        other => panic!("`{to}` accepted: {other:?}"),
    }
}

#[test]
fn bad_p2_scenarios_are_refused_naming_the_key() {
    let cases = [
        ("inertia = [0.03, 0.03, 0.04]", "inertia = [0.03, 0.0, 0.04]", "plant.quadrotor_slung_load.inertia[1]"),
        ("mass = 1.8                      # [T1]", "mass = -1.8 #", "agents[0].mass"),
        ("cable_length = 3.0", "cable_length = 2.5", "agents[0].formation_offset"),
        (
            "rho_0 = 0.5\nrho_inf = 0.3",
            "rho_0 = 0.5\nrho_inf = 0.7",
            "controller.slung_load_transport.envelope_xy.rho_inf",
        ),
        (
            "rho_0 = 1.0\nrho_inf = 0.5\nalpha = 0.5\ngamma_1 = 5.0\ngamma_2 = 2.0\ngamma_3 = 2.0\ndelta = 0.8",
            "rho_0 = 1.0\nrho_inf = 0.5\nalpha = 0.5\ngamma_1 = 5.0\ngamma_2 = 2.0\ngamma_3 = 2.0\ndelta = 1.5",
            "controller.slung_load_transport.envelope_z.delta",
        ),
    ];
    for (from, to, key) in cases {
        let (k, m) = refused(from, to);
        eprintln!("{k}: {m}");
        assert_eq!(k, key, "{m}");
    }
    // an initial error outside its envelope: the load's reference starts 0.6 m away along x
    // (drones and load unchanged, cables taut: only the envelope check can refuse it)
    let text = std::fs::read_to_string(common::scenario_path(NAME)).expect("reads");
    let moved = text.replacen("start = [3.0, 2.0, 2.5]", "start = [3.6, 2.0, 2.5]", 1);
    match Scenario::from_toml(&moved, "bad.toml") {
        Err(ScenarioError::Invalid { key, message, .. }) => {
            eprintln!("{key}: {message}");
            assert_eq!(key, "agents[0].position");
            assert!(message.contains("envelope"));
        }
        other => panic!("accepted: {other:?}"),
    }
}

#[test]
fn the_report_shows_the_p2_figures() {
    let text = std::fs::read_to_string(common::scenario_path(NAME)).expect("reads");
    let short = text.replace("duration = 60.0", "duration = 2.0").replace("bound_after = 10.0", "bound_after = 0.5");
    let s = Scenario::from_toml(&short, "short").expect("valid");
    let dir = common::temp_dir("p2-report");
    common::run(s, Some(dir.join("run.mcap")));
    let log = formation_sim::record::RunLog::read(&dir.join("run.mcap")).expect("reads the log");
    let ids: Vec<&str> = formation_sim::report::slung_load_figures::figures(&log).iter().map(|f| f.id).collect();
    assert_eq!(ids, common::P2_FIGURES);
}
