//! Issue 10 item 2a: on P0's fixed-wing point mass the CBF filter works in inertial
//! acceleration. In the shipped crossing case the filtered wind-axis command stays inside
//! the controller's real bound `|F_k - trim_k| <= F_max / sqrt(3)` at every tick and the pair
//! keeps D, while P0's barrier potential alone lets the two aircraft collide.

mod common;

use formation_core::Actuation;
use formation_core::safety::{wind_axis_box_excess, wind_axis_trim};
use formation_sim::scenario::PlantConfig;
use formation_sim::{RunOptions, Scenario, Simulation};

const D: f64 = 10.0;

fn scenario(label: &str) -> Scenario {
    common::load("safety_fixed_wing_crossing").variant(label).expect("shipped variant")
}

fn min_distance(sim: &Simulation) -> f64 {
    let (a, b) = (sim.own_state(0).position, sim.own_state(1).position);
    (a - b).norm()
}

#[test]
fn the_filtered_command_stays_in_the_real_bound_and_keeps_separation() {
    let s = scenario("cbf_braking");
    let PlantConfig::FixedWingPointMass(plant) = &s.plant else { panic!("the case runs on the fixed-wing point mass") };
    let plant = plant.clone();
    let f_max = formation_sim::kinds::controller_kind(&s.controller)
        .expect("a shipped kind")
        .command_limit()
        .expect("P0's F_max");
    let half_width = f_max / 3f64.sqrt();
    let masses: Vec<f64> = s.agents.iter().map(|a| a.mass).collect();
    let mut sim = Simulation::new(s, "<fw>", RunOptions::default()).expect("builds");
    let mut lifts: Vec<f64> = masses.iter().map(|m| m * plant.gravity).collect();
    let (mut worst_excess, mut closest, mut ticks) = (f64::NEG_INFINITY, f64::INFINITY, 0);
    while !sim.is_finished() {
        let velocities: Vec<_> = (0..2).map(|i| sim.own_state(i).velocity).collect();
        sim.step().expect("steps");
        for i in 0..2 {
            let Actuation::WindAxisForce(f) = sim.commands()[i] else { panic!("a wind-axis command") };
            let trim = wind_axis_trim(&plant.airframe(masses[i]), &velocities[i], lifts[i]).expect("flying");
            worst_excess = worst_excess.max(wind_axis_box_excess(&f, &trim, half_width));
            lifts[i] = (f.y * f.y + f.z * f.z).sqrt();
        }
        closest = closest.min(min_distance(&sim));
        ticks += 1;
    }
    let summary = sim.finish().expect("finishes");
    let safety = summary.safety.as_ref().expect("filtered");
    eprintln!(
        "fixed-wing crossing, braking barrier: {ticks} ticks, worst bound excess {worst_excess:.3e} N, \
         closest {closest:.4} m, infeasible {}",
        safety.infeasible_events
    );
    assert!(worst_excess <= 1e-6 * f_max, "the filtered command left the bound by {worst_excess} N");
    assert_eq!(safety.infeasible_events, 0);
    assert!(closest >= D, "closest approach {closest} m < D = {D} m");
}

#[test]
fn without_the_filter_the_crossing_aircraft_collide() {
    let mut sim = Simulation::new(scenario("potential_only"), "<fw>", RunOptions::default()).expect("builds");
    let mut closest = f64::INFINITY;
    while !sim.is_finished() {
        sim.step().expect("steps");
        closest = closest.min(min_distance(&sim));
    }
    eprintln!("fixed-wing crossing, potential alone: closest {closest:.4} m");
    assert!(closest < D, "the case should defeat P0's potential alone: closest {closest} m");
}

/// P1's kinematic fixed-wing was refused until the filter learnt its lag inversion
/// (docs/safety.md, "P1's kinematic fixed-wing"): its paper scenario with a filter now builds and steps.
#[test]
fn the_kinematic_fixed_wing_is_served_by_the_filter() {
    let p1 = std::fs::read_to_string(common::scenario_path("p1_pbsmc_formation")).expect("shipped");
    let s = Scenario::from_toml(&format!("{p1}\n[safety]\nfilter = \"cbf\"\nsafety_distance = 5.0\n"), "<p1>")
        .unwrap_or_else(|e| panic!("P1 with the filter is refused: {e}"));
    let mut sim = Simulation::new(s, "<p1>", RunOptions::default()).expect("builds");
    for _ in 0..10 {
        sim.step().expect("steps");
    }
    assert!((0..2).all(|i| sim.own_state(i).position.iter().all(|x| x.is_finite())));
}

#[test]
fn filtered_fixed_wing_runs_are_deterministic() {
    for (name, label) in
        [("safety_fixed_wing_crossing", "cbf_braking"), ("safety_p3_fixed_wing_manoeuvring_target", "cbf")]
    {
        let run = || {
            let mut s = common::load(name).variant(label).expect("shipped variant");
            s.simulation.duration = 3.0;
            let mut sim = Simulation::new(s, "<fw>", RunOptions::default()).expect("builds");
            sim.run(&mut |_, _| {}).expect("runs");
            sim.finish().expect("finishes").to_json()
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b, "{name}");
        assert!(a.contains("\"safety\""), "{name}");
    }
}
