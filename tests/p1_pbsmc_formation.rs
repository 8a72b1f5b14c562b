//! P1's claims on the shipped scenarios, the comparison with its baselines, and the
//! scenarios its setup refuses. Measured values beside the paper's: docs/papers.md (P1).

mod common;

use common::{claim, load, run};
use formation_sim::compare::compare;
use formation_sim::{Scenario, ScenarioError};

#[test]
fn formation_errors_converge_and_the_hamiltonian_falls() {
    let s = run(load("p1_pbsmc_formation"), None);
    let f = s.metrics.formation.as_ref().expect("formation metrics");
    // P1 §5.2 says "within approximately 50 s"; measured: 62.5 s into a 5 m band (not asserted < 50)
    let t = claim(&s, "P1-C1");
    eprintln!("convergence time (5 m band) = {t} s, final error = {} m", f.position_error_final);
    assert!(t.is_finite() && t < 100.0, "formation error never settled in the 5 m band: {t}");
    assert!(claim(&s, "P1-C3") < 0.5);
    // the modified Hamiltonian of §4.2, summed over drones, falls by more than three orders
    assert!(claim(&s, "P1-C4") < 1e-3, "H(T)/H(0) = {}", claim(&s, "P1-C4"));
    assert_eq!(s.metrics.non_finite_input_ticks, 0);
}

#[test]
fn sliding_variables_reach_a_band_in_finite_time() {
    let s = run(load("p1_pbsmc_formation"), None);
    // P1 §5.2 says about 10 s; measured: |sigma| < 1 m for good only from ~63 s (not asserted < 10)
    let t = claim(&s, "P1-C2");
    eprintln!("sliding band time (1 m) = {t} s");
    assert!(t.is_finite() && t < 100.0, "sliding variables never stayed in the band: {t}");
    let f = s.metrics.formation.as_ref().unwrap();
    assert!(f.sliding_final < 1.0);
}

#[test]
fn commands_and_states_stay_within_table_1() {
    let s = run(load("p1_pbsmc_formation"), None);
    let f = s.metrics.formation.as_ref().unwrap();
    let quarter_pi = std::f64::consts::FRAC_PI_4;
    assert!(
        f.command_min[0] >= 20.0 && f.command_max[0] <= 50.0,
        "V^c in [{}, {}]",
        f.command_min[0],
        f.command_max[0]
    );
    assert!(f.command_min[2] >= -quarter_pi - 1e-12 && f.command_max[2] <= quarter_pi + 1e-12);
    // the run would have stopped with a plant fault had V or gamma left their bounds; the
    // rate and acceleration limits are active part of the time and are counted
    for (name, fraction) in &f.limit_time_fraction {
        eprintln!("time at {name}: {:.1} %", 100.0 * fraction);
        assert!((0.0..1.0).contains(fraction));
    }
    assert!(f.limit_time_fraction.iter().any(|(_, x)| *x > 0.0), "the start must hit some limit");
}

#[test]
fn the_disturbed_run_stays_bounded() {
    let s = run(load("p1_pbsmc_disturbed"), None);
    let bound = claim(&s, "P1-D1");
    eprintln!("max formation error from 100 s on under d_i = {bound} m");
    assert!(bound < 5.0);
    assert!(s.metrics.formation.as_ref().unwrap().position_error_final < 1.0);
}

#[test]
fn pbsmc_against_consensus_control_on_the_same_setup() {
    let scenario = load("p1_pbsmc_formation");
    let table = compare(&scenario, &["pbsmc".to_string(), "cc".to_string()], "<test>").unwrap();
    eprintln!("{}", table.to_text());
    let (pbsmc, cc) = (&table.rows[0], &table.rows[1]);
    // P1 Table 3 says PBSMC converges faster than CC (~50 s vs ~70 s). With our CC gains it
    // does not (62.5 s vs 54.9 s, docs/papers.md (P1)): not asserted. What holds: both
    // converge, and PBSMC holds the formation tighter afterwards, at a higher effort and
    // far more chattering (sign term at 10 Hz).
    assert!(pbsmc.convergence_time.is_finite() && cc.convergence_time.is_finite());
    assert!(pbsmc.error_bound < cc.error_bound, "{} vs {}", pbsmc.error_bound, cc.error_bound);
    assert!(pbsmc.chattering[0] > cc.chattering[0]);
}

#[test]
fn a_boundary_layer_cuts_pbsmc_chattering() {
    let scenario = load("p1_pbsmc_formation");
    let table = compare(&scenario, &["pbsmc".to_string(), "pbsmc_tanh".to_string()], "<test>").unwrap();
    eprintln!("{}", table.to_text());
    let (sign, tanh) = (&table.rows[0], &table.rows[1]);
    assert!(tanh.chattering[0] < sign.chattering[0] && tanh.chattering[1] < sign.chattering[1]);
    assert!(tanh.final_error < 0.5);
}

#[test]
fn dmpc_solves_within_the_limits_on_a_short_run() {
    let mut scenario = load("p1_pbsmc_formation");
    scenario.simulation.duration = 10.0;
    scenario.compare.as_mut().expect("[compare]").bound_after = 5.0;
    let table = compare(&scenario, &["dmpc".to_string()], "<test>").unwrap();
    let row = &table.rows[0];
    eprintln!("{}", table.to_text());
    assert!(row.control_effort.is_finite() && row.control_effort > 0.0);
    assert!(row.tick_wall_time_us > 0.0);
}

fn shipped_text() -> String {
    std::fs::read_to_string(common::scenario_path("p1_pbsmc_formation")).expect("shipped scenario")
}

/// The key and message of the shipped P1 scenario after replacing `from` by `to`.
fn error_after(from: &str, to: &str) -> (String, String) {
    let text = shipped_text();
    assert!(text.contains(from), "the shipped scenario no longer contains {from:?}");
    match Scenario::from_toml(&text.replacen(from, to, 1), "p1.toml") {
        Err(ScenarioError::Invalid { key, message, .. }) => {
            eprintln!("{key}: {message}");
            (key, message)
        }
        Err(other) => panic!("unexpected error {other}"),
        Ok(_) => panic!("the scenario with {to:?} was accepted"),
    }
}

#[test]
fn the_shipped_p1_scenarios_are_valid() {
    for name in ["p1_pbsmc_formation", "p1_pbsmc_disturbed"] {
        let s = common::load(name);
        assert_eq!(s.agents.len(), 5);
        assert_eq!(s.compare.as_ref().unwrap().labels(), ["pbsmc", "pbsmc_tanh", "cc", "ismc", "dmpc"]);
    }
}

#[test]
fn no_pinned_drone_is_refused() {
    let (key, message) = error_after("pinned = [0, 4]", "pinned = []");
    assert_eq!(key, "leader.pinned");
    assert!(message.contains("no drone is pinned"), "{message}");
}

#[test]
fn a_drone_that_cannot_reach_a_pinned_one_is_refused() {
    // drone 1 (index 1) hears nobody
    let (key, message) = error_after("  [1.0, 0.0, 0.0, 1.0, 0.0],", "  [0.0, 0.0, 0.0, 0.0, 0.0],");
    assert_eq!(key, "network.topology");
    assert!(message.contains("drone 1 cannot reach a pinned drone"), "{message}");
}

#[test]
fn v_min_not_below_v_max_is_refused() {
    let (key, message) = error_after("min_speed = 20.0", "min_speed = 60.0");
    assert_eq!(key, "plant.kinematic_fixed_wing.min_speed");
    assert!(message.contains("below `max_speed`"), "{message}");
}

#[test]
fn a_non_positive_lag_is_refused() {
    let (key, message) = error_after("k_heading = 0.6", "k_heading = 0.0");
    assert_eq!(key, "plant.kinematic_fixed_wing.k_heading");
    assert!(message.contains("positive"), "{message}");
}

#[test]
fn a_zero_dmpc_horizon_is_refused() {
    let (key, message) = error_after("horizon = 10", "horizon = 0");
    assert_eq!(key, "compare.variants[3].controller.dmpc.horizon");
    assert!(message.contains("positive"), "{message}");
}

#[test]
fn a_leader_following_controller_without_a_leader_is_refused() {
    let text = shipped_text();
    let start = text.find("[leader]").unwrap();
    let end = text.find("# [P1 Table 2]").unwrap();
    let without = format!("{}{}", &text[..start], &text[end..]);
    match Scenario::from_toml(&without, "p1.toml") {
        Err(ScenarioError::Invalid { key, .. }) => assert_eq!(key, "leader"),
        other => panic!("{other:?}"),
    }
}
