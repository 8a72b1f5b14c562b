//! P3 (Drones 2024, 8(7), 317): one test per claim C1..C4, each on the double integrator of
//! the proofs and on the bounded fixed-wing (T, n, phi), plus the ablation of Figure 20b.
//! Where a claim does not hold on a plant, the test asserts what does hold and
//! docs/papers.md (P3) gives the measured numbers beside the paper's.

mod common;

use formation_core::observer::fixed_time_differentiator::fixed_time_bound;
use formation_core::potential::PairPotentialForm;
use formation_sim::metrics::{FencingMetrics, FencingSummary};
use formation_sim::scenario::{ControllerConfig, DoubleIntegratorConfig, PlantConfig};
use formation_sim::{RunOptions, Scenario, Simulation};

const R_IN: f64 = 10.0;
const MU: f64 = 100.0;

/// Runs a shipped scenario, optionally on the double integrator instead of its own plant.
/// Scenario 2 (and its ablation) on the double integrator diverges under the printed eq. (17)
/// (docs/papers.md, P3): there it runs with the earlier reading, as its shipped file does.
fn run(name: &str, double_integrator: bool) -> (Scenario, FencingMetrics) {
    let mut s = common::load(name);
    if double_integrator {
        s.plant = PlantConfig::DoubleIntegrator(DoubleIntegratorConfig { max_speed: 500.0 });
        if let ControllerConfig::TargetFencing(c) = &mut s.controller
            && name != "p3_fencing_constant_target"
        {
            c.pair_potential = PairPotentialForm::RatioOfExponential;
        }
    }
    let s = s.validated("", "<test>").unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(s.clone(), "<test>", RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    sim.run(&mut |_, _| {}).unwrap_or_else(|e| panic!("{name}: {e}"));
    let metrics = sim.fencing().expect("a P3 scenario has a target").metrics().clone();
    (s, metrics)
}

fn summary(name: &str, double_integrator: bool) -> (Scenario, FencingSummary) {
    let (s, m) = run(name, double_integrator);
    let f = m.summary();
    eprintln!("{name} (double integrator: {double_integrator}): {f:?}");
    (s, f)
}

const SCENARIOS: [&str; 2] = ["p3_fencing_constant_target", "p3_fencing_manoeuvring_target"];

#[test]
fn c1_observer_settles_within_the_fixed_time_bound_on_both_plants() {
    for name in SCENARIOS {
        for di in [true, false] {
            let (s, f) = summary(name, di);
            let ControllerConfig::TargetFencing(c) = &s.controller else { panic!("P3 controller") };
            let bound = fixed_time_bound(&c.observer).expect("Lyapunov equations solvable");
            eprintln!("{name}: observer settled at {} s, bound (9) {bound} s", f.observer_settling_time);
            assert!(
                f.observer_settling_time <= bound,
                "{name}: settled at {} s, bound (9) {bound} s",
                f.observer_settling_time
            );
            // the observer sees only the target, so the plant does not change it: 1.91 s measured
            assert!(f.observer_settling_time < 3.0, "{name}: {}", f.observer_settling_time);
        }
    }
}

#[test]
fn c2_fencing_error_vanishes_on_the_double_integrator_and_stays_small_on_the_fixed_wing() {
    // double integrator: the target ends inside the hull (H = 0 to solver precision)
    for name in SCENARIOS {
        let (_, f) = summary(name, true);
        assert!(f.late_max_fencing_error < 1e-6, "{name}: H late max {}", f.late_max_fencing_error);
    }
    // fixed-wing with T, n, phi bounds under the printed eq. (17): the target ends inside the
    // hull too; measured 2e-15 m (scenario 1), 8e-15 m (scenario 2) (earlier reading: 0.29, 1.69 m)
    for name in SCENARIOS {
        let (_, f) = summary(name, false);
        assert!(f.late_max_fencing_error < 1e-6, "{name}: H late max {}", f.late_max_fencing_error);
    }
}

#[test]
fn c2_speeds_approach_the_targets_but_do_not_converge_at_the_paper_gains() {
    // measured max_i |q_i - V_T| at 60 s: DI 1.9e-7 m/s (printed eq. (17)) / 2.66 m/s (earlier
    // reading: chattering against its stiff 2 r_in barrier at a 10 ms control period),
    // fixed-wing 2.5e-6 / 0.002 m/s
    let bounds = [(true, [15.0, 4.0]), (false, [1.0, 1.5])];
    for (di, limit) in bounds {
        for (name, l) in SCENARIOS.iter().zip(limit) {
            let (_, f) = summary(name, di);
            assert!(f.final_speed_error < l, "{name} (di {di}): {}", f.final_speed_error);
        }
    }
}

#[test]
fn c3_connectivity_holds_but_the_collision_bound_is_grazed_on_both_plants() {
    for name in SCENARIOS {
        for di in [true, false] {
            let (_, f) = summary(name, di);
            // |p_ij| <= mu throughout: holds (the largest distance is the initial one)
            assert!(f.max_pair_distance <= MU, "{name}: max {}", f.max_pair_distance);
            assert_eq!(f.links_vanished, 0, "{name}: no link is lost");
            // 2 r_in < |p_ij| does not hold against the manoeuvring target in a sampled
            // implementation (measured 19.75 m fixed-wing, 18.05 m DI under the earlier reading).
            // What holds: > 0.85 * 2 r_in everywhere, and > 2 r_in for the constant target under
            // the printed eq. (17) (measured 20.14 m fixed-wing, 20.22 m DI).
            assert!(f.min_pair_distance > 0.85 * 2.0 * R_IN, "{name} (di {di}): min {}", f.min_pair_distance);
            if name == "p3_fencing_constant_target" {
                assert!(f.min_pair_distance > 2.0 * R_IN, "{name} (di {di}): min {}", f.min_pair_distance);
            }
        }
    }
}

#[test]
fn c4_obstacle_clearance_stays_above_the_body_radius_on_both_plants() {
    for di in [true, false] {
        let (s, f) = summary("p3_fencing_manoeuvring_target", di);
        assert!(s.obstacles.iter().any(|o| !matches!(o.shape, formation_sim::world::ShapeConfig::Ball { .. })));
        // P3 (C4) for spheres |p - o| > r_in + r_o is a centre-to-surface clearance above r_in
        assert!(f.min_obstacle_clearance > R_IN, "di {di}: {}", f.min_obstacle_clearance);
        // and the obstacles were met: the clearance came within the sensing range
        assert!(f.min_obstacle_clearance < MU, "di {di}: obstacles never sensed");
    }
}

#[test]
fn ablation_without_attraction_keeps_connectivity_here_unlike_figure_20b() {
    // P3 Figure 20b: without the attractive term the largest distance exceeds mu. With c1 = 0.7
    // pulling every drone to the target, it does not here: measured max 82.9 m (the start).
    for di in [true, false] {
        let (s, f) = summary("p3_fencing_no_attraction", di);
        let ControllerConfig::TargetFencing(c) = &s.controller else { panic!("P3 controller") };
        assert!(!c.attraction);
        assert!(f.max_pair_distance <= MU, "di {di}: {}", f.max_pair_distance);
        assert!(f.min_obstacle_clearance > R_IN, "di {di}: {}", f.min_obstacle_clearance);
    }
}

#[test]
fn fixed_wing_inputs_stay_inside_their_bounds_and_hit_them() {
    let (s, m) = run("p3_fencing_manoeuvring_target", false);
    let PlantConfig::FixedWingLoadFactor(p) = &s.plant else { panic!("fixed-wing") };
    for point in &m.series {
        for u in &point.input {
            assert!(u[0] >= p.thrust[0] && u[0] <= p.thrust[1]);
            assert!(u[1] >= p.load_factor[0] && u[1] <= p.load_factor[1]);
            assert!(u[2].abs() <= p.bank_deg.to_radians() + 1e-12);
        }
    }
    let b = m.bound_ticks;
    assert!(b.total > 0 && b.thrust > 0 && b.load_factor > 0, "{b:?}");
}

#[test]
fn the_same_scenario_gives_the_same_run() {
    let (_, a) = run("p3_fencing_manoeuvring_target", false);
    let (_, b) = run("p3_fencing_manoeuvring_target", false);
    assert_eq!(a.series, b.series);
}
