//! Issue 10, P2's plant: on `[plant.quadrotor_slung_load]` the CBF filter acts on P2's transport
//! controller between its position channels and the attitude reference of section 2.3.6, on the
//! realised acceleration `a_cmd + d_hat` (the EDO's estimate, cable tension included) inside P2's
//! input limits (`U1 <= limit_u1`, the 35 deg tilt) shifted by `d_hat`. In the shipped slot swap
//! (`scenarios/safety_p2_slung_load_swap.toml`) this measures what holds: P2's controller alone
//! brings the swapping pair closer than D; behind the filter every command stays within P2's
//! input limits at every tick, both barriers keep D and the swap stalls, asserted as measured
//! (docs/safety.md, "P2's slung load").

mod common;

use formation_core::Vec3;
use formation_core::control::tilt_cosine;
use formation_core::safety::slung_load_polytope;
use formation_sim::scenario::PlantConfig;
use formation_sim::{RunOptions, Scenario, Simulation};

const D: f64 = 1.0;
const MAX_TILT: f64 = 35.0;

fn scenario(label: &str) -> Scenario {
    common::load("safety_p2_slung_load_swap").variant(label).expect("shipped variant")
}

/// What one run shows.
struct Run {
    closest: f64,
    /// filter calls (drone-ticks)
    filtered: usize,
    /// largest `U1 / limit_u1` and smallest `U1` over the drone-ticks [-, N]
    u1_max_ratio: f64,
    u1_min: f64,
    /// largest violation of the shifted polytope by a filtered realised acceleration [m/s^2]
    worst_polytope_excess: f64,
    /// drone-ticks whose roll or pitch reference sits on the tilt limit
    tilt_clamped: usize,
    infeasible: usize,
    min_tension: f64,
    slack_events: usize,
    max_load_error: f64,
    /// largest distance of a drone from its slot at the end [m]
    final_slot_error: f64,
    /// the plant's divergence report, when the run stopped early
    diverged: Option<String>,
}

fn run(label: &str) -> Run {
    let s = scenario(label);
    let PlantConfig::QuadrotorSlungLoad(plant) = &s.plant else { panic!("the case runs on P2's plant") };
    let (g, limit, tilt) = (plant.gravity, plant.input_limits[0], MAX_TILT.to_radians());
    let n = s.agents.len();
    let masses: Vec<f64> = s.agents.iter().map(|a| a.mass).collect();
    let slots: Vec<Vec3<f64>> = s.agents.iter().map(|a| a.offset() + Vec3::from(plant.load.position)).collect();
    let mut sim = Simulation::new(s, "<p2>", RunOptions::default()).expect("builds");
    let mut r = Run {
        closest: common::closest_pair(&sim, n),
        filtered: 0,
        u1_max_ratio: 0.0,
        u1_min: f64::INFINITY,
        worst_polytope_excess: f64::NEG_INFINITY,
        tilt_clamped: 0,
        infeasible: 0,
        min_tension: 0.0,
        slack_events: 0,
        max_load_error: 0.0,
        final_slot_error: 0.0,
        diverged: None,
    };
    while !sim.is_finished() {
        let attitudes: Vec<Vec3<f64>> = (0..n).map(|i| sim.own_state(i).attitude).collect();
        if let Err(e) = sim.step() {
            r.diverged = Some(format!("{e:?}"));
            break;
        }
        for i in 0..n {
            let u1 = common::tick_term(&sim, i, "inputs_u1_u2_u3").expect("P2's terms").x;
            r.u1_max_ratio = r.u1_max_ratio.max(u1 / limit);
            r.u1_min = r.u1_min.min(u1);
            let reference = common::tick_term(&sim, i, "attitude_reference").expect("P2's terms");
            if reference.x.abs().max(reference.y.abs()) >= tilt * (1.0 - 1e-9) {
                r.tilt_clamped += 1;
            }
            let Some(f) = common::tick_term(&sim, i, "safety_filtered_force") else { continue };
            r.filtered += 1;
            let d_hat = common::tick_term(&sim, i, "disturbance_estimate").expect("P2's terms") / masses[i];
            let bound = slung_load_polytope(g, tilt, limit / masses[i], tilt_cosine(&attitudes[i])).expect("valid");
            r.worst_polytope_excess = r.worst_polytope_excess.max(bound.translated(&d_hat).violation(&(f / masses[i])));
        }
        r.closest = r.closest.min(common::closest_pair(&sim, n));
    }
    r.final_slot_error = (0..n).map(|i| (sim.own_state(i).position - slots[i]).norm()).fold(0.0, f64::max);
    if r.diverged.is_some() {
        eprintln!(
            "{label}: {:?}, closest {:.4} m, filter calls {}, U1/limit max {:.4}, U1 min {:.3} N, polytope excess {:.3e}, \
             tilt-clamped references {}",
            r.diverged, r.closest, r.filtered, r.u1_max_ratio, r.u1_min, r.worst_polytope_excess, r.tilt_clamped
        );
        return r;
    }
    let summary = sim.finish().expect("finishes");
    r.infeasible = summary.safety.as_ref().map_or(0, |s| s.infeasible_events);
    let payload = summary.payload.as_ref().expect("P2's plant reports its load");
    r.min_tension = payload.min_cable_tension;
    r.slack_events = payload.slack_event_count;
    r.max_load_error = payload.max_load_error;
    eprintln!(
        "{label}: closest {:.4} m, filter calls {}, U1/limit max {:.4}, U1 min {:.3} N, polytope excess {:.3e}, \
         tilt-clamped references {}, infeasible {}, min tension {:.3} N, slack events {}, max load error {:.3} m, \
         worst final slot error {:.3} m",
        r.closest,
        r.filtered,
        r.u1_max_ratio,
        r.u1_min,
        r.worst_polytope_excess,
        r.tilt_clamped,
        r.infeasible,
        r.min_tension,
        r.slack_events,
        r.max_load_error,
        r.final_slot_error
    );
    r
}

#[test]
fn p2s_controller_alone_brings_the_crossing_pair_closer_than_d() {
    let r = run("ibsmc_only");
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    assert!(r.closest < D, "the case should defeat P2's controller alone: closest {} m", r.closest);
    assert!(r.final_slot_error < 0.1, "P2's controller reaches its slots: {} m off", r.final_slot_error);
    assert!(r.u1_max_ratio < 1.0, "U1 within its limit: {}", r.u1_max_ratio);
}

#[test]
fn behind_the_filter_every_command_is_within_p2s_limits() {
    for label in ["cbf_exponential", "cbf_braking"] {
        let r = run(label);
        assert!(r.filtered > 0, "{label}: the filter ran");
        assert!(r.u1_max_ratio <= 1.0 + 1e-9, "{label}: U1 / limit reached {}", r.u1_max_ratio);
        assert!(r.u1_min >= 0.0, "{label}: U1 fell to {}", r.u1_min);
        assert!(r.worst_polytope_excess <= 1e-9, "{label}: left the shifted polytope by {}", r.worst_polytope_excess);
    }
}

/// With the position channels' envelopes waiting for the error and held while the filter cuts
/// their progress (`IbsmcChannel::wait_for_the_error`, `hold`), both barriers keep D and the runs
/// complete; the swap stalls (docs/safety.md, "P2's slung load").
#[test]
fn behind_the_filter_the_pair_keeps_d_and_the_swap_stalls() {
    for label in ["cbf_exponential", "cbf_braking"] {
        let r = run(label);
        assert!(r.diverged.is_none(), "{label}: {:?}", r.diverged);
        assert!(r.closest >= D, "{label}: closest {} m", r.closest);
        assert_eq!(r.infeasible, 0, "{label}");
        assert_eq!(r.tilt_clamped, 0, "{label}: references on the tilt clamp");
        // measured, not hoped for: the two drones wait for each other and do not reach their slots
        assert!(
            r.final_slot_error > 0.5,
            "{label}: the swap now completes ({} m): update docs/safety.md",
            r.final_slot_error
        );
    }
}
