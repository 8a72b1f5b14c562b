//! P3 scenarios that would make a run meaningless are refused before it starts, each error
//! naming its key.

mod common;

use formation_sim::{Scenario, ScenarioError};

/// The error key and message of the shipped P3 scenario 2 after replacing `from` by `to`.
fn error_after(from: &str, to: &str) -> (String, String) {
    let text = std::fs::read_to_string(common::scenario_path("p3_fencing_manoeuvring_target")).expect("shipped");
    assert!(text.contains(from), "the shipped scenario no longer contains {from:?}");
    match Scenario::from_toml(&text.replacen(from, to, 1), "p3.toml") {
        Err(ScenarioError::Invalid { key, message, .. }) => (key, message),
        Err(other) => panic!("unexpected error {other}"),
        Ok(_) => panic!("the scenario with {to:?} was accepted"),
    }
}

#[test]
fn an_obstacle_containing_a_drone_start_is_refused() {
    let (key, msg) = error_after("center = [1300.0, 70.0, 1000.0]", "center = [-150.0, -30.0, 1000.0]");
    assert_eq!(key, "obstacles[0]");
    assert!(msg.contains("agent 0"), "{msg}");
}

#[test]
fn a_sensing_range_within_two_body_radii_is_refused() {
    let (key, msg) = error_after("sensing_range = 100.0", "sensing_range = 20.0");
    assert_eq!(key, "controller.target_fencing.sensing_range");
    assert!(msg.contains("2 r_in"), "{msg}");
}

#[test]
fn a_decay_rate_outside_the_unit_interval_is_refused() {
    for bad in ["0.0", "1.0", "1.5"] {
        let (key, _) = error_after("decay_rate = 0.5", &format!("decay_rate = {bad}"));
        assert_eq!(key, "controller.target_fencing.decay_rate");
    }
}

#[test]
fn observer_exponents_out_of_range_are_refused() {
    let (key, msg) = error_after("alpha = 0.9", "alpha = 0.6");
    assert_eq!(key, "controller.target_fencing.observer.alpha");
    assert!(msg.contains("2/3"), "{msg}");
    let (key, _) = error_after("beta = 1.1", "beta = 0.9");
    assert_eq!(key, "controller.target_fencing.observer.beta");
}

#[test]
fn non_hurwitz_observer_gains_are_refused() {
    let (key, msg) = error_after("kappa = [15.0, 75.0, 125.0]", "kappa = [1.0, 1.0, 5.0]");
    assert_eq!(key, "controller.target_fencing.observer.kappa");
    assert!(msg.contains("Hurwitz"), "{msg}");
    let (key, _) = error_after("kappa_bar = [15.0, 75.0, 125.0]", "kappa_bar = [15.0, -75.0, 125.0]");
    assert_eq!(key, "controller.target_fencing.observer.kappa_bar");
}

#[test]
fn a_degenerate_convex_mesh_is_refused() {
    let flat = r#"shape = { kind = "convex_mesh", points = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 10.0, 0.0], [10.0, 10.0, 0.0]] }"#;
    let (key, msg) = error_after(r#"shape = { kind = "ball", radius = 30.0 }"#, flat);
    assert_eq!(key, "obstacles[0].shape.points");
    assert!(msg.contains("degenerate"), "{msg}");
}

#[test]
fn unknown_keys_in_p3_sections_are_refused() {
    let (key, _) = error_after("decay_rate = 0.5", "decay_rate = 0.5\ncolour = 1");
    assert_eq!(key, "controller.target_fencing.colour");
    let (key, _) = error_after("velocity = [65.0, 0.0, 0.0]", "velocity = [65.0, 0.0, 0.0]\nspin = 1.0");
    assert_eq!(key, "target.spin");
}

#[test]
fn a_convex_mesh_in_general_position_is_accepted() {
    let text = std::fs::read_to_string(common::scenario_path("p3_fencing_manoeuvring_target")).expect("shipped");
    let mesh = r#"shape = { kind = "convex_mesh", points = [[-30.0, -30.0, -30.0], [30.0, -30.0, -30.0], [0.0, 30.0, -30.0], [0.0, 0.0, 30.0]] }"#;
    let s = Scenario::from_toml(&text.replacen(r#"shape = { kind = "ball", radius = 30.0 }"#, mesh, 1), "p3.toml");
    assert!(s.is_ok(), "{:?}", s.err());
}

#[test]
fn drones_starting_within_two_body_radii_are_refused() {
    // P3 Assumption 2: every pair starts beyond 2 r_in = 20 m; these two start 5 m apart
    let (key, msg) = error_after("position = [-160.0, 30.0, 1010.0]", "position = [-150.0, -25.0, 990.0]");
    assert_eq!(key, "agents[1].position");
    assert!(msg.contains("5.00 m apart") && msg.contains("20 m"), "{msg}");
    // and co-located drones too
    let (key, _) = error_after("position = [-160.0, 30.0, 1010.0]", "position = [-150.0, -30.0, 990.0]");
    assert_eq!(key, "agents[1].position");
}

#[test]
fn a_one_drone_team_with_claims_on_pairs_is_refused() {
    let text = std::fs::read_to_string(common::scenario_path("p3_fencing_manoeuvring_target")).expect("shipped");
    // keep the first [[agents]] table only
    let first = text.find("[[agents]]").expect("agents");
    let second = first + 1 + text[first + 1..].find("[[agents]]").expect("a second drone");
    let end = text.find("[target]").expect("target");
    let one = format!("{}{}", &text[..second], &text[end..]);
    match Scenario::from_toml(&one, "p3.toml") {
        Err(ScenarioError::Invalid { key, message, .. }) => {
            assert!(key.starts_with("claims[") && key.ends_with("].metric"), "{key}");
            assert!(message.contains("at least two"), "{message}");
        }
        Err(other) => panic!("unexpected error {other}"),
        Ok(_) => panic!("a one-drone P3 team was accepted"),
    }
}

#[test]
fn a_start_speed_above_the_plants_max_speed_is_refused() {
    let (key, msg) = error_after("speed = 62.0", "speed = 250.0");
    assert_eq!(key, "agents[0].speed");
    assert!(msg.contains("max_speed"), "{msg}");
}
