//! P0's claims on the shipped scenario, the delays its proof does not cover, the
//! double integrator of its proof, and determinism. Measured values: docs/papers.md (P0).

mod common;

use common::{claim, load, run, temp_dir};
use formation_core::control::AntiWindupLaw;
use formation_sim::network::DelayProfile;
use formation_sim::scenario::{ControllerConfig, DoubleIntegratorConfig, PlantConfig};
use formation_sim::world::WindConfig;

const SAFETY_DISTANCE: f64 = 10.0;

#[test]
fn shipped_scenario_keeps_every_pair_apart_and_synchronises_velocities() {
    let s = run(load("p0_collision_free_formation"), None);
    // C1, Theorem 2: E_ij(t) > 10 m for all t and every one of the 45 pairs
    assert_eq!(s.metrics.pair_min_distance.len(), 45);
    for p in &s.metrics.pair_min_distance {
        assert!(p.distance > SAFETY_DISTANCE, "pair {:?} came to {} m at t = {} s", p.pair, p.distance, p.time);
    }
    assert!(claim(&s, "P0-C1") > SAFETY_DISTANCE);
    // C2/C3: mu(t) falls by more than two orders of magnitude and ends below 0.1 m^2/s^2
    assert!(claim(&s, "P0-C2") < 0.01, "mu(T)/mu(0) = {}", claim(&s, "P0-C2"));
    assert!(claim(&s, "P0-C3") < 0.1, "mu(T) = {}", claim(&s, "P0-C3"));
    assert_eq!(s.metrics.non_finite_input_ticks, 0);
}

#[test]
fn eso_removes_only_part_of_a_time_varying_disturbance_with_p0_gains() {
    // P0-C4 ("converges rapidly to a very small value") does not reproduce: with l3 = 0.1 and
    // m ~ 200 kg the disturbance channel's slowest pole is about -0.027 1/s. What holds: the
    // estimate is finite and bounded, and its error is smaller than the disturbance itself.
    let s = run(load("p0_collision_free_formation"), None);
    let c4 = claim(&s, "P0-C4");
    assert!(c4.is_finite() && c4 < 100.0, "max |d - d_hat| after 100 s = {c4} N");
    let m = &s.metrics;
    for (i, rms) in m.disturbance_error_rms.iter().enumerate() {
        assert!(rms.is_finite(), "agent {i}");
    }
    for (i, (err, d)) in m.disturbance_error_rms.iter().zip(&m.disturbance_rms).enumerate() {
        eprintln!("agent {i}: RMS |d| = {d:.2} N, RMS |d - d_hat| = {err:.2} N");
        assert!(err < d, "agent {i}: the ESO error RMS {err} N is not below the disturbance RMS {d} N");
    }
    eprintln!("P0-C4 max error after 100 s = {c4:.2} N");
}

/// The shipped scenario with every link given `delay` (the per-link overrides removed).
fn with_uniform_delay(delay: DelayProfile) -> formation_sim::Scenario {
    let mut scenario = load("p0_collision_free_formation");
    scenario.network.link_delays.clear();
    scenario.network.delay = delay;
    scenario
}

#[test]
fn constant_two_second_delays_outside_the_proof_still_synchronise_here() {
    // Theorem 2 assumes T_ij(t) -> 0. With every link at a constant 2 s the run still
    // synchronises: the consensus gains (c_ij / m_i ~ 0.05 1/s) leave a wide delay margin.
    let s = run(with_uniform_delay(DelayProfile::Constant { value: 2.0 }), None);
    eprintln!(
        "constant 2 s: min E_ij = {:.3} m, mu(T) = {:.4}, mu(T)/mu(0) = {:.2e}",
        claim(&s, "P0-C1"),
        claim(&s, "P0-C3"),
        claim(&s, "P0-C2")
    );
    assert!(claim(&s, "P0-C1") > SAFETY_DISTANCE);
    assert!(claim(&s, "P0-C2") < 0.01);
    assert!(s.network.max_age >= 2.0);
}

#[test]
fn growing_delays_outside_the_proof_leave_a_larger_residual_sync_error() {
    // 2 e^{0.01 t} (14.8 s at t = 200 s): separation holds, mu falls, but it ends above the
    // 0.1 m^2/s^2 that the vanishing-delay scenario reaches (measured 0.18)
    let s = run(with_uniform_delay(DelayProfile::Growing { a: 2.0, b: 0.01, cap: 20.0 }), None);
    let shipped = run(load("p0_collision_free_formation"), None);
    eprintln!("growing: min E_ij = {:.3} m, mu(T) = {:.4}", claim(&s, "P0-C1"), claim(&s, "P0-C3"));
    assert!(claim(&s, "P0-C1") > SAFETY_DISTANCE);
    assert!(claim(&s, "P0-C3") > claim(&shipped, "P0-C3"), "growing delays should not synchronise better");
    assert!(s.network.max_age > 14.0);
}

#[test]
fn the_same_controller_runs_on_the_double_integrator_of_the_proof() {
    let mut scenario = load("p0_collision_free_formation");
    scenario.plant = PlantConfig::DoubleIntegrator(DoubleIntegratorConfig { max_speed: 1000.0 });
    scenario.disturbance.wind = WindConfig::default();
    let s = run(scenario, None);
    assert_eq!(s.plant, "double_integrator");
    assert!(claim(&s, "P0-C1") > SAFETY_DISTANCE);
    assert!(claim(&s, "P0-C2") < 0.01);
}

#[test]
fn same_seed_gives_byte_identical_log_and_summary() {
    let dir = temp_dir("p0-determinism");
    let runs: Vec<(Vec<u8>, String)> = (0..2)
        .map(|k| {
            let mut scenario = load("p0_collision_free_formation_turbulence");
            scenario.simulation.duration = 20.0;
            let log = dir.join(format!("run{k}.mcap"));
            let summary = run(scenario, Some(log.clone()));
            (std::fs::read(&log).expect("log written"), summary.to_json())
        })
        .collect();
    assert!(runs[0].0.len() > 1000);
    assert!(runs[0].0 == runs[1].0, "MCAP logs differ");
    assert_eq!(runs[0].1, runs[1].1);
    let mut other = load("p0_collision_free_formation_turbulence");
    other.simulation.duration = 20.0;
    other.simulation.seed = 2;
    assert_ne!(run(other, None).to_json(), runs[0].1, "another seed must give another turbulence");
}

#[test]
fn under_f_max_the_barrier_alone_cannot_stop_a_head_on_pair() {
    // Theorem 2's separation needs unbounded inputs: with F_max = 50 N the pair closes to
    // about 1 m (measured 1.07 m) at 10 m/s closing speed
    let s = run(load("p0_head_on"), None);
    let closest = claim(&s, "P0-C1");
    eprintln!("head-on, F_max = 50 N: closest approach {closest:.3} m");
    assert!(closest < SAFETY_DISTANCE, "the bounded barrier held ({closest} m)");
    assert!(s.metrics.barrier_breached_ticks > 0);
}

#[test]
fn unbounded_the_sampled_barrier_catapults_at_100_hz_and_holds_at_2_khz() {
    // continuous-time barrier, sampled by the controller: at 100 Hz the force held over one
    // period near the barrier throws a drone away (the run stops as diverged); at 2 kHz the
    // separation holds
    let mut scenario = load("p0_head_on");
    let formation_sim::scenario::ControllerConfig::CollisionFreeFormation(c) = &mut scenario.controller else {
        panic!("p0_head_on runs the P0 controller")
    };
    c.max_force = 1e9;
    let mut sim = formation_sim::Simulation::new(scenario.clone(), "<test>", Default::default()).unwrap();
    let err = sim.run(&mut |_, _| {}).expect_err("the 100 Hz unbounded barrier should diverge");
    assert!(err.to_string().contains("diverged"), "{err}");
    scenario.simulation.control_period = 0.0005;
    let s = run(scenario, None);
    eprintln!("unbounded at 2 kHz: closest approach {:.4} m", claim(&s, "P0-C1"));
    assert!(claim(&s, "P0-C1") > SAFETY_DISTANCE);
}

/// P0 turned by `degrees` about the vertical under `law`, `xi(0)` as each law has it: Table
/// 1's `[1, 1, 1]` in the fixed axes for the printed law, zero for the auxiliary one.
fn turned_p0(degrees: f64, law: AntiWindupLaw) -> formation_sim::Scenario {
    let mut s = load("p0_collision_free_formation").rotated_about_vertical(degrees).unwrap_or_else(|e| panic!("{e}"));
    let ControllerConfig::CollisionFreeFormation(c) = &mut s.controller else { unreachable!("P0's controller") };
    c.anti_windup.law = law;
    c.anti_windup.initial = if law == AntiWindupLaw::PrintedDirection { [1.0; 3] } else { [0.0; 3] };
    s
}

/// The run to its end or its divergence: the summary, and the error if it stopped.
fn run_to_end(scenario: formation_sim::Scenario) -> (formation_sim::Summary, Option<String>) {
    let scenario = scenario.validated("", "<test>").unwrap_or_else(|e| panic!("{e}"));
    let options = formation_sim::RunOptions { log: None };
    let mut sim = formation_sim::Simulation::new(scenario, "<test>", options).unwrap_or_else(|e| panic!("{e}"));
    let stopped = sim.run(&mut |_, _| {}).err().map(|e| e.to_string());
    (sim.finish().unwrap_or_else(|e| panic!("{e}")), stopped)
}

#[test]
fn the_printed_anti_windup_depends_on_the_heading_and_the_auxiliary_one_does_not() {
    // reading R7: xi only scales along [1, 1, 1]; flying west the run stalls (docs/papers.md, P0 R9)
    let (west, stopped) = run_to_end(turned_p0(180.0, AntiWindupLaw::PrintedDirection));
    assert!(stopped.as_deref().is_some_and(|e| e.contains("stalls")), "{stopped:?}");
    assert!(west.simulated_time < 110.0, "stopped at {} s", west.simulated_time);
    // reading R9: the same run at every heading
    let (east, none) = run_to_end(turned_p0(0.0, AntiWindupLaw::Auxiliary));
    assert!(none.is_none(), "{none:?}");
    for degrees in [90.0, 180.0, 270.0] {
        let (turned, stopped) = run_to_end(turned_p0(degrees, AntiWindupLaw::Auxiliary));
        assert!(stopped.is_none(), "{degrees} deg: {stopped:?}");
        for id in ["P0-C1", "P0-C2", "P0-C3", "P0-C4"] {
            let (a, b) = (claim(&east, id), claim(&turned, id));
            assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{degrees} deg, {id}: {a} against {b}");
        }
    }
    // ... but, with the compensation held inside k1 mu = 0.05 N, a pair comes within d_ij
    assert!(claim(&east, "P0-C1") < SAFETY_DISTANCE, "C1 = {} m", claim(&east, "P0-C1"));
    assert!(claim(&east, "P0-C3") < 0.1);
}
