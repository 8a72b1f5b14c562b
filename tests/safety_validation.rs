//! Issue 10: the `[safety]` section is validated like every other (unknown keys, bad values
//! and unsupported plants refused with their key and line), and a filtered run is
//! deterministic and reports what the filter did.

mod common;

use formation_sim::{RunOptions, Scenario, ScenarioError, Simulation};

fn head_on_text() -> String {
    std::fs::read_to_string(common::scenario_path("safety_head_on_groups")).expect("shipped")
}

fn refused(text: &str) -> (String, usize, String) {
    match Scenario::from_toml(text, "<safety>") {
        Err(ScenarioError::Invalid { key, line, message, .. }) => (key, line, message),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

fn with_safety(extra: &str) -> String {
    head_on_text().replace("rate = 0.1                # both ECBF poles at -0.1 1/s", extra)
}

#[test]
fn unknown_safety_keys_are_refused_with_their_line() {
    let text = with_safety("rate = 0.1\nradius = 3.0");
    let (key, line, message) = refused(&text);
    assert_eq!(key, "safety.radius", "{message}");
    assert_eq!(text.lines().nth(line - 1).map(str::trim_start), Some("radius = 3.0"));
}

#[test]
fn bad_filter_parameters_name_their_key() {
    for (extra, key) in [
        ("share = 1.5", "safety.share"),
        ("rate = -1.0", "safety.rate"),
        ("max_force = 0.0", "safety.max_force"),
        ("safety_distance = -2.0", "safety.safety_distance"),
        ("max_iterations = 0", "safety.max_iterations"),
        ("filter2 = \"cbf\"", "safety.filter2"),
    ] {
        let (k, _, message) = refused(&with_safety(extra));
        assert_eq!(k, key, "{extra}: {message}");
    }
}

#[test]
fn plants_without_an_inertial_force_input_are_refused() {
    // P1's kinematic fixed-wing is filtered on its controllers' desired acceleration since the
    // P1 case; the braking barrier needs `braking_acceleration` there (no deceleration is
    // guaranteed at V_min), refused at its key (P4's quadrotors are filtered since the quadrotor case)
    let p1 = std::fs::read_to_string(common::scenario_path("p1_pbsmc_formation")).expect("shipped");
    assert!(
        Scenario::from_toml(&format!("{p1}\n[safety]\nfilter = \"cbf\"\nsafety_distance = 1.0\n"), "<safety>").is_ok()
    );
    let (key, _, message) =
        refused(&format!("{p1}\n[safety]\nfilter = \"cbf\"\nsafety_distance = 1.0\nbarrier = \"braking\"\n"));
    assert_eq!(key, "safety.braking_acceleration");
    assert!(message.contains("kinematic_fixed_wing") && message.contains("min_speed"), "{message}");
    let p4 = std::fs::read_to_string(common::scenario_path("p4_pid_no_delay")).expect("shipped");
    assert!(
        Scenario::from_toml(&format!("{p4}\n[safety]\nfilter = \"cbf\"\nsafety_distance = 1.0\n"), "<safety>").is_ok()
    );
    // P2's slung-load plant is filtered since the P2 case; a U1 limit below a drone's weight is refused
    let p2 = std::fs::read_to_string(common::scenario_path("p2_slung_load_transport")).expect("shipped");
    let section = "\n[safety]\nfilter = \"cbf\"\nsafety_distance = 1.0\n";
    assert!(Scenario::from_toml(&format!("{p2}{section}"), "<safety>").is_ok());
    let weak = p2.replace("input_limits = [60.0, 15.0, 15.0, 1.0]", "input_limits = [15.0, 15.0, 15.0, 1.0]");
    let (key, _, message) = refused(&format!("{weak}{section}"));
    assert_eq!(key, "safety.filter");
    assert!(message.contains("input_limits[0]") && message.contains("quadrotor_slung_load"), "{message}");
    // P0's fixed-wing point mass is filtered in inertial acceleration since issue 10 item 2a
    let p0 = std::fs::read_to_string(common::scenario_path("p0_collision_free_formation")).expect("shipped");
    assert!(Scenario::from_toml(&format!("{p0}\n[safety]\nfilter = \"cbf\"\n"), "<safety>").is_ok());
}

#[test]
fn a_filtered_run_is_deterministic_and_reports_its_filter() {
    let run = || {
        let mut s = Scenario::from_toml(&head_on_text(), "<safety>").expect("valid");
        s.simulation.duration = 2.0;
        let mut sim = Simulation::new(s, "<safety>", RunOptions::default()).expect("builds");
        sim.run(&mut |_, _| {}).expect("runs");
        let names = sim.tick_record(0).names.clone();
        (sim.finish().expect("finishes").to_json(), names)
    };
    let (a, names) = run();
    let (b, _) = run();
    assert_eq!(a, b);
    assert!(a.contains("\"safety\""));
    for term in ["safety_nominal_force", "safety_filtered_force", "safety_constraints", "safety_status"] {
        assert!(names.contains(&term), "{term} missing from {names:?}");
    }
}

#[test]
fn the_clarabel_solver_gives_the_core_solver_result() {
    let summary = |solver: &str| {
        let text = with_safety(&format!("rate = 0.5\nsolver = \"{solver}\""));
        let mut s = Scenario::from_toml(&text, "<safety>").expect("valid");
        s.simulation.duration = 3.0;
        let mut sim = Simulation::new(s, "<safety>", RunOptions::default()).expect("builds");
        sim.run(&mut |_, _| {}).expect("runs");
        sim.finish().expect("finishes")
    };
    let (core, clarabel) = (summary("core"), summary("clarabel"));
    let d = |s: &formation_sim::Summary| s.metrics.min_pairwise_distance.map(|m| m.distance).unwrap_or(0.0);
    assert!((d(&core) - d(&clarabel)).abs() < 1e-3, "{} vs {}", d(&core), d(&clarabel));
}

#[test]
fn the_barrier_keys_are_validated_with_their_key_and_line() {
    // an unknown barrier name: the key, its line, and the accepted names
    let text = with_safety("rate = 0.1\nbarrier = \"quadratic\"");
    let (key, line, message) = refused(&text);
    assert_eq!(key, "safety.barrier", "{message}");
    assert_eq!(text.lines().nth(line - 1).map(str::trim_start), Some("barrier = \"quadratic\""));
    assert!(message.contains("braking") && message.contains("exponential"), "{message}");
    // a braking acceleration that is not positive (given, or implied by max_force)
    for (extra, key) in [
        ("barrier = \"braking\"\nbraking_acceleration = 0.0", "safety.braking_acceleration"),
        ("barrier = \"braking\"\nbraking_acceleration = -1.0", "safety.braking_acceleration"),
        ("barrier = \"braking\"\nbraking_acceleration = nan", "safety.braking_acceleration"),
    ] {
        let (k, _, message) = refused(&with_safety(extra));
        assert_eq!(k, key, "{extra}: {message}");
    }
    // accepted, and the default stays the exponential barrier
    let s = Scenario::from_toml(&with_safety("barrier = \"braking\"\nbraking_acceleration = 0.1"), "<safety>");
    assert!(s.is_ok(), "{s:?}");
    let default = Scenario::from_toml(&head_on_text(), "<safety>").expect("shipped");
    assert_eq!(default.safety.as_ref().map(|s| s.barrier), Some(formation_core::safety::BarrierKind::Exponential));
}

#[test]
fn a_braking_run_is_deterministic() {
    let run = || {
        let mut s = Scenario::from_toml(&with_safety("rate = 0.1\nbarrier = \"braking\""), "<safety>").expect("valid");
        s.simulation.duration = 2.0;
        let mut sim = Simulation::new(s, "<safety>", RunOptions::default()).expect("builds");
        sim.run(&mut |_, _| {}).expect("runs");
        sim.finish().expect("finishes").to_json()
    };
    assert_eq!(run(), run());
}

#[test]
fn p3_fixed_wing_filter_keys_are_checked() {
    let text =
        std::fs::read_to_string(common::scenario_path("safety_p3_fixed_wing_manoeuvring_target")).expect("shipped");
    assert!(Scenario::from_toml(&text, "<p3>").is_ok());
    // the braking barrier on P3's plant needs its braking acceleration given
    let braking = text.replacen(
        "rate = 1.0                  # both ECBF poles at -1 1/s",
        "rate = 1.0\nbarrier = \"braking\"",
        1,
    );
    let (key, line, message) = refused(&braking);
    assert_eq!(key, "safety.braking_acceleration", "{message}");
    assert!(line > 0 && message.contains("fixed_wing_load_factor"), "{message}");
    // a load-factor range that excludes zero lift is refused at the filter
    let lifted = text.replacen("load_factor = [-1.5, 2.0]", "load_factor = [0.5, 2.0]", 1);
    let (key, _, message) = refused(&lifted);
    assert_eq!(key, "safety.filter", "{message}");
}
