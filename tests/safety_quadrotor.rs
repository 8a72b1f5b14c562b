//! Issue 10, the quadrotor case: on P4's quadrotors the CBF filter acts on the cascade PID's
//! desired acceleration, before `thrust_vector` and the attitude loop. In the shipped
//! head-on crossing of two groups (`scenarios/safety_quadrotor_crossing.toml`) this measures
//! what holds: the PID alone lets the drones collide; behind the filter (both barriers) the
//! filtered acceleration stays inside the tilt/thrust polytope at every tick, and the
//! separation at the control instants is asserted against D. The attitude loop realises the
//! filtered acceleration only with a lag; the test measures how far the realised acceleration
//! is from the filtered one and prints it (docs/safety.md, "Quadrotors").

mod common;

use formation_core::Vec3;
use formation_core::safety::tilt_thrust_polytope;
use formation_sim::scenario::PlantConfig;
use formation_sim::{RunOptions, Scenario, Simulation};

const D: f64 = 1.0;

const CROSSING: &str = "safety_quadrotor_crossing";
const SYNCHRONISATION: &str = "safety_p4_delay_synchronization";

fn scenario(file: &str, label: &str) -> Scenario {
    common::load(file).variant(label).expect("shipped variant")
}

/// What one run shows.
struct Run {
    closest: f64,
    /// largest violation of the polytope by a filtered acceleration [m/s^2]
    worst_polytope_excess: f64,
    /// largest and mean `|a_realised - a_filtered|` over the drone-ticks [m/s^2]
    lag_max: f64,
    lag_mean: f64,
    /// largest and mean distance of a drone from its slot at the end [m]
    final_slot_error: f64,
    infeasible: usize,
}

fn run(label: &str) -> Run {
    run_in(CROSSING, label)
}

fn run_in(file: &str, label: &str) -> Run {
    let s = scenario(file, label);
    let PlantConfig::Quadrotor(q) = &s.plant else { panic!("the case runs on the quadrotor") };
    let bound = tilt_thrust_polytope(q.gravity, 35f64.to_radians(), q.thrust_to_weight * q.gravity).expect("valid");
    let n = s.agents.len();
    let masses: Vec<f64> = s.agents.iter().map(|a| a.mass).collect();
    let dt = s.simulation.control_period;
    let slots: Vec<Vec3<f64>> = s.agents.iter().map(|a| -a.initial_position() + Vec3::new(0.0, 0.0, 20.0)).collect();
    let mut sim = Simulation::new(s, "<quad>", RunOptions::default()).expect("builds");
    let (mut near, mut excess, mut lag_max, mut lag_sum, mut lag_n) =
        (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64, 0.0, 0);
    while !sim.is_finished() {
        let before: Vec<Vec3<f64>> = (0..n).map(|i| sim.own_state(i).velocity).collect();
        sim.step().expect("steps");
        for i in 0..n {
            let Some(f) = common::tick_term(&sim, i, "safety_filtered_force") else { continue };
            let a = f / masses[i];
            excess = excess.max(bound.violation(&a));
            let realised = (sim.own_state(i).velocity - before[i]) / dt;
            let lag = (realised - a).norm();
            lag_max = lag_max.max(lag);
            lag_sum += lag;
            lag_n += 1;
        }
        near = near.min(common::closest_pair(&sim, n));
    }
    let final_slot_error = (0..n).map(|i| (sim.own_state(i).position - slots[i]).norm()).fold(0.0, f64::max);
    let summary = sim.finish().expect("finishes");
    let infeasible = summary.safety.as_ref().map_or(0, |s| s.infeasible_events);
    let r = Run {
        closest: near,
        worst_polytope_excess: excess,
        lag_max,
        lag_mean: if lag_n > 0 { lag_sum / lag_n as f64 } else { 0.0 },
        final_slot_error,
        infeasible,
    };
    eprintln!(
        "{file} {label}: closest {:.4} m, polytope excess {:.3e} m/s^2, |a_realised - a_filtered| max {:.3} mean {:.3} m/s^2, \
         worst final slot error {:.3} m, infeasible drone-ticks {}",
        r.closest, r.worst_polytope_excess, r.lag_max, r.lag_mean, r.final_slot_error, r.infeasible
    );
    r
}

#[test]
fn the_pid_alone_lets_the_crossing_groups_collide() {
    let r = run("pid_only");
    assert!(r.closest < D, "the case should defeat the PID alone: closest {} m", r.closest);
    assert!(r.final_slot_error < 1.0, "the PID alone reaches its slots: {} m off", r.final_slot_error);
}

#[test]
fn the_filtered_acceleration_stays_in_the_tilt_and_thrust_polytope_and_keeps_d_at_the_control_instants() {
    for label in ["cbf_braking", "cbf_exponential"] {
        let r = run(label);
        assert!(
            r.worst_polytope_excess <= 1e-9,
            "{label}: the filtered acceleration left the polytope by {}",
            r.worst_polytope_excess
        );
        assert!(r.closest >= D * (1.0 - 1e-3), "{label}: closest approach {} m < D = {D} m", r.closest);
        assert_eq!(r.infeasible, 0, "{label}");
        // measured, not hoped for: the six drones meet symmetrically at the centre and the
        // filter holds them there (a deadlock, no drone reaches its slot within 12 s)
        assert!(
            r.final_slot_error > 5.0,
            "{label}: the crossing no longer deadlocks ({} m): update docs/safety.md",
            r.final_slot_error
        );
    }
}

#[test]
fn with_a_slower_attitude_loop_the_lag_defeats_the_braking_barrier_but_not_the_exponential_one() {
    // measured facts (docs/safety.md, "Quadrotors"): only the attitude angle gain differs
    // from the runs above (2 against P4's 6 1/s)
    let braking = run("cbf_braking_slow_attitude");
    assert!(braking.worst_polytope_excess <= 1e-9, "{}", braking.worst_polytope_excess);
    assert!(braking.closest < D, "the braking barrier now keeps D ({} m): update docs/safety.md", braking.closest);
    assert!(braking.infeasible > 0, "the lagging state leaves the braking barrier's safe set");
    let exponential = run("cbf_exponential_slow_attitude");
    assert!(exponential.closest >= D * (1.0 - 1e-3), "closest approach {} m < D = {D} m", exponential.closest);
    assert_eq!(exponential.infeasible, 0);
    assert!(braking.lag_mean > 0.0 && exponential.lag_mean > 0.0);
}

#[test]
fn the_attitude_lag_margin_keeps_d_with_the_slow_attitude_loop_at_the_price_of_infeasible_ticks() {
    // measured facts (docs/safety.md, "The attitude-lag margin"): the slow-attitude runs above
    // with `attitude_lag_margin = true`, nothing else changed
    for label in ["cbf_braking_slow_attitude_lag_margin", "cbf_exponential_slow_attitude_lag_margin"] {
        let r = run(label);
        assert!(r.worst_polytope_excess <= 1e-9, "{label}: {}", r.worst_polytope_excess);
        assert!(r.closest >= D, "{label}: closest approach {} m < D = {D} m with the margin", r.closest);
        // the margin is reactive (the gap now, not the next turn of the command): it makes the
        // QP infeasible on some ticks, the slack fallback then runs (counted, not hidden)
        assert!(r.infeasible > 0, "{label}: no longer infeasible: update docs/safety.md");
    }
}

#[test]
fn the_right_hand_rule_resolves_the_symmetric_deadlock_and_keeps_d() {
    // measured facts (docs/safety.md, "The symmetric deadlock"): without the bias both
    // barriers end 10.7 m from the slots (asserted above); with it the braking barrier's
    // drones get within 1.9 m in 12 s, the exponential barrier's only within 6.8 m
    for (label, reached) in [("cbf_braking_right_hand", 2.5), ("cbf_exponential_right_hand", 9.0)] {
        let r = run(label);
        assert!(r.worst_polytope_excess <= 1e-9, "{label}: {}", r.worst_polytope_excess);
        assert!(r.closest >= D * (1.0 - 1e-3), "{label}: closest approach {} m < D = {D} m", r.closest);
        assert_eq!(r.infeasible, 0, "{label}");
        assert!(r.final_slot_error < reached, "{label}: {} m from a slot at the end", r.final_slot_error);
    }
}

#[test]
fn behind_the_filter_p4s_synchronisation_law_keeps_d_where_alone_it_collides() {
    // safety_p4_delay_synchronization: three drones under P4's law with its 0.5 s loop delay
    // (compensated) meet at the centre
    let alone = run_in(SYNCHRONISATION, "sync_only");
    assert!(alone.closest < D, "the law alone now keeps D ({} m): update docs/safety.md", alone.closest);
    assert!(alone.final_slot_error < 0.5, "the law alone reaches its slots: {} m off", alone.final_slot_error);
    for label in ["cbf_braking", "cbf_exponential", "cbf_braking_right_hand"] {
        let r = run_in(SYNCHRONISATION, label);
        assert!(r.worst_polytope_excess <= 1e-9, "{label}: {}", r.worst_polytope_excess);
        assert!(r.closest >= D * (1.0 - 1e-3), "{label}: closest approach {} m < D = {D} m", r.closest);
        assert_eq!(r.infeasible, 0, "{label}");
        // the three-way meeting deadlocks behind the filter (4.8 m from the slots at the end);
        // the right-hand rule resolves it (0.14 m)
        if label == "cbf_braking_right_hand" {
            assert!(r.final_slot_error < 0.5, "{label}: {} m from a slot", r.final_slot_error);
        } else {
            assert!(r.final_slot_error > 3.0, "{label}: no longer deadlocked: update docs/safety.md");
        }
    }
}
