//! Issue 10, the P1 case: on P1's kinematic fixed-wing the CBF filter acts on the controller's
//! desired inertial acceleration before the lag inversion to `[V^c, chi^c, gamma^c]`. In the
//! shipped side swap (`scenarios/safety_p1_kinematic_crossing.toml`) this measures what holds:
//! PBSMC alone passes closer than D; behind the filter the filtered acceleration stays inside
//! the path-frame box of the lags and Table 1 limits at every tick, the lag inversion realises
//! it uncut, and the commands stay within every Table 1 limit. The lags realise the held
//! command late: the test measures how far the realised acceleration (velocity change over
//! one control period) is from the filtered one and prints it (docs/safety.md, "P1's
//! kinematic fixed-wing").

mod common;

use formation_core::Vec3;
use formation_core::model::{KinematicLimits, wrap_angle};
use formation_core::safety::speed_heading_path_polytope;
use formation_sim::scenario::PlantConfig;
use formation_sim::{RunOptions, Scenario, Simulation};

const D: f64 = 20.0;

fn scenario(label: &str) -> Scenario {
    common::load("safety_p1_kinematic_crossing").variant(label).expect("shipped variant")
}

/// What one run shows.
struct Run {
    closest: f64,
    /// largest violation of the box by a filtered acceleration [m/s^2]
    worst_box_excess: f64,
    /// largest `|realised - filtered|` of the lag inversion's own first-order model [m/s^2]
    worst_inversion_cut: f64,
    /// largest excess of a command over a Table 1 limit, in the limit's units
    worst_limit_excess: f64,
    /// largest and mean `|a_realised - a_filtered|` over the drone-ticks [m/s^2]
    lag_max: f64,
    lag_mean: f64,
    /// largest formation error at the end [m]
    final_error: f64,
    infeasible: usize,
    filtered_ticks: usize,
}

/// How far command `u` from state `(V, chi, gamma)` goes beyond Table 1 (0 when within):
/// the targets' ranges and the rates the plant's lags would ask for.
fn limit_excess(l: &KinematicLimits<f64>, v: f64, chi: f64, gamma: f64, u: Vec3<f64>) -> f64 {
    [
        l.min_speed - u.x,
        u.x - l.max_speed,
        l.min_path_angle - u.z,
        u.z - l.max_path_angle,
        (l.k_speed * (u.x - v)).abs() - l.max_acceleration,
        (l.k_heading * wrap_angle(u.y - chi)).abs() - l.max_rate,
        (l.k_path * (u.z - gamma)).abs() - l.max_rate,
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

fn run(label: &str) -> Run {
    run_scenario(label, scenario(label))
}

fn run_scenario(label: &str, s: Scenario) -> Run {
    let PlantConfig::KinematicFixedWing(limits) = s.plant.clone() else { panic!("the case runs on P1's plant") };
    let n = s.agents.len();
    let masses: Vec<f64> = s.agents.iter().map(|a| a.mass).collect();
    let dt = s.simulation.control_period;
    let mut sim = Simulation::new(s, "<p1>", RunOptions::default()).expect("builds");
    let mut r = Run {
        closest: f64::INFINITY,
        worst_box_excess: f64::NEG_INFINITY,
        worst_inversion_cut: 0.0,
        worst_limit_excess: 0.0,
        lag_max: 0.0,
        lag_mean: 0.0,
        final_error: 0.0,
        infeasible: 0,
        filtered_ticks: 0,
    };
    let mut lag_sum = 0.0;
    while !sim.is_finished() {
        let before: Vec<_> = (0..n).map(|i| sim.own_state(i)).collect();
        sim.step().expect("steps");
        for (i, own) in before.iter().enumerate() {
            let u = common::tick_term(&sim, i, "command").expect("P1's command");
            let (v, gamma, chi) = (own.velocity.norm(), own.attitude.y, own.attitude.z);
            r.worst_limit_excess = r.worst_limit_excess.max(limit_excess(&limits, v, chi, gamma, u));
            let Some(f) = common::tick_term(&sim, i, "safety_filtered_force") else { continue };
            r.filtered_ticks += 1;
            let a = f / masses[i];
            let bound = speed_heading_path_polytope(&limits, own).expect("a box at every state of the run");
            r.worst_box_excess = r.worst_box_excess.max(bound.violation(&a));
            let realised_model = common::tick_term(&sim, i, "realised").expect("P1's realised term");
            r.worst_inversion_cut = r.worst_inversion_cut.max((realised_model - a).norm());
            let realised = (sim.own_state(i).velocity - own.velocity) / dt;
            let lag = (realised - a).norm();
            r.lag_max = r.lag_max.max(lag);
            lag_sum += lag;
        }
        r.closest = r.closest.min(common::closest_pair(&sim, n));
    }
    r.final_error = (0..n)
        .map(|i| common::tick_term(&sim, i, "position_error").map_or(f64::INFINITY, |e| e.norm()))
        .fold(0.0, f64::max);
    let summary = sim.finish().expect("finishes");
    r.infeasible = summary.safety.as_ref().map_or(0, |s| s.infeasible_events);
    if r.filtered_ticks > 0 {
        r.lag_mean = lag_sum / r.filtered_ticks as f64;
    }
    eprintln!(
        "{label}: closest {:.3} m, box excess {:.3e} m/s^2, inversion cut {:.3e} m/s^2, Table 1 excess {:.3e}, \
         |a_realised - a_filtered| max {:.3} mean {:.3} m/s^2, final formation error {:.3} m, infeasible drone-ticks {} of {}",
        r.closest,
        r.worst_box_excess,
        r.worst_inversion_cut,
        r.worst_limit_excess,
        r.lag_max,
        r.lag_mean,
        r.final_error,
        r.infeasible,
        r.filtered_ticks
    );
    r
}

#[test]
fn pbsmc_alone_passes_closer_than_d_within_table_1() {
    let r = run("pbsmc_only");
    assert!(r.closest < D, "the case should defeat PBSMC alone: closest {} m", r.closest);
    assert!(r.worst_limit_excess <= 1e-9, "PBSMC's own commands left Table 1 by {}", r.worst_limit_excess);
    assert_eq!(r.filtered_ticks, 0);
}

/// The filter ran; at every tick its acceleration was inside the box, the lag inversion realised
/// it uncut and the command was within Table 1; the pair kept D and no tick was infeasible
/// (measured, not hoped for: docs/safety.md, "P1's kinematic fixed-wing").
fn assert_filtered_within_limits_and_apart(label: &str, r: &Run) {
    assert!(r.filtered_ticks > 0, "{label}: the filter ran");
    assert!(r.worst_box_excess <= 1e-9, "{label}: the filtered acceleration left the box by {}", r.worst_box_excess);
    assert!(r.worst_inversion_cut <= 1e-9, "{label}: the inversion cut {} m/s^2", r.worst_inversion_cut);
    assert!(r.worst_limit_excess <= 1e-9, "{label}: a command left Table 1 by {}", r.worst_limit_excess);
    assert!(r.closest >= D, "{label}: closest approach {} m < D = {D} m", r.closest);
    assert_eq!(r.infeasible, 0, "{label}");
}

#[test]
fn behind_the_filter_the_acceleration_stays_in_the_box_and_the_commands_within_table_1() {
    for label in ["cbf_exponential", "cbf_braking"] {
        let r = run(label);
        assert_filtered_within_limits_and_apart(label, &r);
        // the held command's lags: the realised acceleration falls short of the filtered one
        assert!(r.lag_mean > 0.0, "{label}: no lag measured");
        assert!(r.final_error < 1.0, "{label}: the swap is not completed ({} m off)", r.final_error);
    }
}

/// P1's three baselines (consensus, ISMC, DMPC: `p1_pbsmc_formation.toml`'s variants) in the same
/// crossing behind the same filter: each goes through its own `FilteredTick` path.
#[test]
fn p1s_baselines_behind_the_filter_stay_in_the_box_within_table_1() {
    let formation = common::load("p1_pbsmc_formation");
    for label in ["cc", "ismc", "dmpc"] {
        let controller = formation.variant(label).expect("shipped variant").controller;
        let r = run_scenario(label, scenario("cbf_exponential").with_controller(controller));
        assert_filtered_within_limits_and_apart(label, &r);
    }
}
