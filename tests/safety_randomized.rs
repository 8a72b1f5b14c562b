//! Issue 10, item 6: on 200 seeded random stress scenarios (drones on a circle flying
//! through its centre under tight input bounds, some with delayed messages in place of
//! sensing), the CBF filter leaves no pair closer than the safety distance in every run
//! whose QP stayed feasible; the same scenarios without the filter collide.

use formation_sim::rng::Rng;
use formation_sim::{RunOptions, Scenario, Simulation, Summary};

const CASES: usize = 200;
const SAFETY_DISTANCE: f64 = 2.0;

/// Scenario `k` of the stress family, with or without the filter.
fn stress_scenario(k: usize, filtered: bool) -> String {
    let safety = if filtered { "[safety]\nfilter = \"cbf\"\nrate = 1.0\n" } else { "" };
    stress_scenario_with(k, safety)
}

/// Scenario `k` of the stress family with the given `[safety]` section (empty: no filter).
fn stress_scenario_with(k: usize, safety: &str) -> String {
    let mut rng = Rng::new(10, k as u64);
    let n = 2 + k % 3;
    let radius = rng.uniform_in(12.0, 25.0);
    let speed = rng.uniform_in(2.0, 6.0);
    let max_force = rng.uniform_in(3.0, 10.0);
    let delayed = k.is_multiple_of(3);
    let phase = rng.uniform_in(0.0, std::f64::consts::TAU);
    let mut agents = String::new();
    for i in 0..n {
        let angle = phase + std::f64::consts::TAU * i as f64 / n as f64 + rng.uniform_in(-0.2, 0.2);
        let (c, s) = (angle.cos(), angle.sin());
        let z = rng.uniform_in(-1.0, 1.0);
        let mass = rng.uniform_in(1.0, 3.0);
        // towards the centre, a little off
        let (vx, vy) = (-c * speed + rng.uniform_in(-0.3, 0.3), -s * speed + rng.uniform_in(-0.3, 0.3));
        agents.push_str(&format!(
            "[[agents]]\nmass = {mass}\nposition = [{}, {}, {z}]\nvelocity = [{vx}, {vy}, 0.0]\n\n",
            radius * c,
            radius * s
        ));
    }
    let (sensing, delay) = if delayed {
        (format!("[sensing]\nrange = {}\n", rng.uniform_in(6.0, 12.0)), rng.uniform_in(0.05, 0.3))
    } else {
        (String::new(), 0.0)
    };
    format!(
        r#"name = "safety_stress_{k}"

[simulation]
duration = 8.0
control_period = 0.02
record_period = 1.0

[plant.double_integrator]

{agents}
[controller.collision_free_formation]
max_force = {max_force}
formation_gain = 100.0
warm_start_observer = true
eso = {{ delta = 0.2, l = [2.0, 0.1, 0.1] }}
anti_windup = {{ gain = 0.5, initial = [1.0, 1.0, 1.0] }}
barrier = {{ gain = 1.0, safety_distance = {SAFETY_DISTANCE} }}

{sensing}
[network]
topology = {{ kind = "complete", weight = 0.01 }}
delay = {{ kind = "constant", value = {delay} }}

{safety}"#
    )
}

fn run(text: &str) -> Summary {
    let s = Scenario::from_toml(text, "<stress>").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let mut sim = Simulation::new(s, "<stress>", RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    sim.run(&mut |_, _| {}).unwrap_or_else(|e| panic!("{e}"));
    sim.finish().unwrap_or_else(|e| panic!("{e}"))
}

fn min_distance(s: &Summary) -> f64 {
    s.metrics.min_pairwise_distance.map_or(f64::INFINITY, |m| m.distance)
}

#[test]
fn the_filter_keeps_separation_whenever_its_qp_stays_feasible() {
    let (mut feasible_runs, mut infeasible_runs, mut violations_feasible, mut violations_infeasible) = (0, 0, 0, 0);
    let (mut unfiltered_collisions, mut worst_feasible) = (0, f64::INFINITY);
    for k in 0..CASES {
        let with = run(&stress_scenario(k, true));
        let without = run(&stress_scenario(k, false));
        let safety = with.safety.as_ref().expect("the filtered run has a safety summary");
        let d = min_distance(&with);
        if safety.infeasible_events == 0 {
            feasible_runs += 1;
            worst_feasible = worst_feasible.min(d);
            if d < SAFETY_DISTANCE {
                violations_feasible += 1;
                eprintln!("case {k}: feasible throughout, yet min distance {d:.4} m < {SAFETY_DISTANCE} m");
            }
        } else {
            infeasible_runs += 1;
            if d < SAFETY_DISTANCE {
                violations_infeasible += 1;
            }
        }
        if min_distance(&without) < SAFETY_DISTANCE {
            unfiltered_collisions += 1;
        }
    }
    eprintln!(
        "{CASES} scenarios: filter feasible throughout in {feasible_runs} (closest approach {worst_feasible:.4} m), \
         infeasible at some tick in {infeasible_runs} ({violations_infeasible} of them closer than D); \
         without the filter {unfiltered_collisions} runs came closer than D = {SAFETY_DISTANCE} m"
    );
    assert_eq!(violations_feasible, 0, "separation violated in runs whose QP stayed feasible");
    assert!(feasible_runs >= CASES / 2, "the stress family should mostly stay feasible: {feasible_runs} of {CASES}");
    assert!(
        unfiltered_collisions >= CASES / 4,
        "the stress family should defeat the potential field alone: {unfiltered_collisions} of {CASES}"
    );
}

/// Issue 10 (bound-aware barrier): the same 200 scenarios with Wang, Ames and Egerstedt's
/// braking barrier. Zero separation violations in every run whose QP stayed feasible; the
/// infeasible runs are counted beside the exponential barrier's on the same scenarios, and
/// the unfiltered runs' collisions reported.
#[test]
fn the_braking_barrier_keeps_separation_whenever_its_qp_stays_feasible() {
    let braking = "[safety]\nfilter = \"cbf\"\nrate = 1.0\nbarrier = \"braking\"\n";
    let exponential = "[safety]\nfilter = \"cbf\"\nrate = 1.0\n";
    let (mut feasible_runs, mut violations_feasible, mut violations_infeasible) = (0, 0, 0);
    let (mut events, mut exponential_events, mut exponential_infeasible_runs) = (0u64, 0u64, 0);
    let (mut unfiltered_collisions, mut exponential_collisions, mut worst_feasible) = (0, 0, f64::INFINITY);
    for k in 0..CASES {
        let with = run(&stress_scenario_with(k, braking));
        let safety = with.safety.as_ref().expect("the filtered run has a safety summary");
        let d = min_distance(&with);
        events += safety.infeasible_events as u64;
        if safety.infeasible_events == 0 {
            feasible_runs += 1;
            worst_feasible = worst_feasible.min(d);
            if d < SAFETY_DISTANCE {
                violations_feasible += 1;
                eprintln!(
                    "case {k}: braking barrier feasible throughout, yet min distance {d:.4} m < {SAFETY_DISTANCE} m"
                );
            }
        } else if d < SAFETY_DISTANCE {
            violations_infeasible += 1;
        }
        let ecbf = run(&stress_scenario_with(k, exponential));
        let ecbf_events = ecbf.safety.as_ref().map_or(0, |s| s.infeasible_events as u64);
        exponential_events += ecbf_events;
        if ecbf_events > 0 {
            exponential_infeasible_runs += 1;
        }
        if min_distance(&ecbf) < SAFETY_DISTANCE {
            exponential_collisions += 1;
        }
        if min_distance(&run(&stress_scenario_with(k, ""))) < SAFETY_DISTANCE {
            unfiltered_collisions += 1;
        }
    }
    let infeasible_runs = CASES - feasible_runs;
    eprintln!(
        "{CASES} scenarios, braking barrier: feasible throughout in {feasible_runs} (closest approach \
         {worst_feasible:.4} m), infeasible at some tick in {infeasible_runs} ({events} drone-ticks, \
         {violations_infeasible} runs closer than D); exponential barrier: infeasible in \
         {exponential_infeasible_runs} runs ({exponential_events} drone-ticks, {exponential_collisions} runs \
         closer than D); without the filter {unfiltered_collisions} runs came closer than D = {SAFETY_DISTANCE} m"
    );
    assert_eq!(violations_feasible, 0, "separation violated in runs whose braking QP stayed feasible");
    assert!(
        infeasible_runs < exponential_infeasible_runs,
        "the bound-aware barrier should be infeasible in fewer runs: {infeasible_runs} against {exponential_infeasible_runs}"
    );
    assert!(feasible_runs >= CASES / 2, "the stress family should mostly stay feasible: {feasible_runs} of {CASES}");
    assert!(
        unfiltered_collisions >= CASES / 4,
        "the stress family should defeat the potential field alone: {unfiltered_collisions} of {CASES}"
    );
}
