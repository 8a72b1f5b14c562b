//! P4's claims: the Table 1 cascade PID settles without delay and does not with 0.5 s;
//! the synchronisation law with delay compensation repairs it (Table 4), keeps three drones
//! synchronised through 500 s of changing commands, and flies a super-ellipse that changes
//! shape. Measured values beside P4's: docs/papers.md (P4).

mod common;

use common::load;
use formation_sim::run_traces::{Table4Row, TrackingTrace, delay_sweep, first_unstable, record_tracking};
use formation_sim::{Scenario, ScenarioError};

fn trace(name: &str) -> TrackingTrace {
    let t = record_tracking(load(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(t.diverged.is_none(), "{name}: {:?}", t.diverged);
    t
}

#[test]
fn without_delay_the_table1_pid_settles_every_axis() {
    let t = trace("p4_pid_no_delay");
    for (axis, paper) in [(0, 5.0), (1, 6.4), (2, 2.3)] {
        let r2 = t.step(0, axis, 0.02);
        let r5 = t.step(0, axis, 0.05);
        eprintln!(
            "axis {axis}: settling 2 % {:?} s, 5 % {:?} s (P4 {paper} s), rise {:?} s, overshoot {:.1} %",
            r2.settling_time, r5.settling_time, r2.rise_time, r2.overshoot_percent
        );
        let settle = r2.settling_time.expect("settles within 2 %");
        assert!(settle < 12.0, "axis {axis} settles at {settle} s");
    }
    assert!(t.position_mse(15.0) < 1e-4);
}

#[test]
fn with_half_a_second_of_delay_the_pid_oscillates_and_does_not_settle_in_ten_seconds() {
    let t = trace("p4_pid_delay_0_5s");
    for (axis, paper_peak) in [(0, 2.8), (1, 2.8), (2, 8.4)] {
        let r = t.step(0, axis, 0.02);
        let within_ten = t.time.iter().zip(&t.position[0]).filter(|(s, _)| **s <= 10.0).map(|(_, p)| p[axis]);
        let peak_ten = within_ten.fold(f64::NEG_INFINITY, f64::max);
        eprintln!("axis {axis}: peak in 10 s {peak_ten:.2} m (P4 {paper_peak} m), peak in 20 s {:.2} m", r.peak);
        assert_eq!(r.settling_time, None, "axis {axis} settled");
        assert!(r.overshoot_percent > 50.0, "axis {axis}: overshoot {}", r.overshoot_percent);
    }
    // the error keeps oscillating through the second ten seconds
    let late = t
        .time
        .iter()
        .enumerate()
        .filter(|(_, s)| **s >= 10.0)
        .map(|(k, _)| (t.reference[0][k] - t.position[0][k]).norm());
    assert!(late.fold(0.0, f64::max) > 1.0);
}

fn table4() -> (Table4Row, Table4Row) {
    let unc = trace("p4_table4_uncompensated").table4(0.1);
    let comp = trace("p4_table4_compensated").table4(0.1);
    eprintln!(
        "Table 4 (P4: MSE 0.85 -> 0.40 m^2, sync 0.62 -> 0.18, rise 8.2 -> 3.5 s, settling 15.0 -> 6.8 s, overshoot 25 -> 10 %)"
    );
    eprintln!("  uncompensated: {unc:?}");
    eprintln!("  compensated:   {comp:?}");
    (unc, comp)
}

#[test]
fn under_the_same_delay_compensation_cuts_position_and_sync_mse() {
    let (unc, comp) = table4();
    let pos = 1.0 - comp.position_mse / unc.position_mse;
    let sync = 1.0 - comp.sync_mse / unc.sync_mse;
    eprintln!("reduction: position MSE {:.1} %, sync MSE {:.1} %", pos * 100.0, sync * 100.0);
    assert!(pos > 0.5, "P4: > 50 %");
    assert!(sync > 0.7, "P4: > 70 %");
    assert!(comp.overshoot_percent < unc.overshoot_percent);
}

#[test]
fn three_drones_stay_synchronised_in_speed_yaw_and_pitch_for_500_s() {
    let t = trace("p4_delay_synchronization");
    let [speed, course, path] = t.max_spread(60.0);
    eprintln!(
        "after 60 s: max spread speed {speed:.2e} m/s, yaw {:.2e} deg, pitch {:.2e} deg; position MSE {:.2e} m^2, sync MSE {:.2e} m^2",
        course.to_degrees(),
        path.to_degrees(),
        t.position_mse(60.0),
        t.sync_mse(60.0)
    );
    let [s0, c0, p0] = t.max_spread(0.0);
    eprintln!("whole run: speed {s0:.2} m/s, yaw {:.2} deg, pitch {:.2} deg", c0.to_degrees(), p0.to_degrees());
    assert!(speed < 1.0 && course.to_degrees() < 2.0 && path.to_degrees() < 2.0);
    assert!(t.sync_mse(60.0) < 0.1);
    let summary = common::run(load("p4_delay_synchronization"), None);
    eprintln!("P4-C3: max mu(t) after 60 s = {:.2e} m^2/s^2", common::claim(&summary, "P4-C3"));
    assert!(summary.claims.iter().all(|c| c.pass));
}

#[test]
fn the_super_ellipse_changes_shape_while_flying() {
    let t = trace("p4_super_ellipse_reshape");
    let late = t.position_mse(110.0);
    eprintln!("reshape: position MSE after 110 s {late:.5} m^2, over the run {:.4} m^2", t.position_mse(0.0));
    let k = t.time.len() - 1;
    let centre: formation_core::Vec3<f64> = t.position.iter().map(|p| p[k]).sum::<formation_core::Vec3<f64>>() / 4.0;
    let span_x = (t.position[0][k] - t.position[2][k]).x;
    let span_y = (t.position[1][k] - t.position[3][k]).y;
    eprintln!("final spans x {span_x:.2} m (2a = 80), y {span_y:.2} m (2b = 20), centre {centre:?}");
    assert!((span_x - 80.0).abs() < 1.0 && (span_y - 20.0).abs() < 1.0);
    assert!(late < 0.05);
    let summary = common::run(load("p4_super_ellipse_reshape"), None);
    assert!(common::claim(&summary, "P4-S1") < 1e-4);
}

#[test]
fn delay_sweep_shows_the_compensated_law_holds_beyond_the_pid() {
    let delays: Vec<f64> = (0..=10).map(|k| k as f64 * 0.1).collect();
    let pid = delay_sweep(&load("p4_table4_uncompensated"), &delays, 0.2).expect("sweep");
    let comp = delay_sweep(&load("p4_table4_compensated"), &delays, 0.2).expect("sweep");
    for (a, b) in pid.iter().zip(&comp) {
        eprintln!(
            "tau {:.1} s: PID stable {} (late |e| {:.3} m, MSE {:.3}) | compensated stable {} (late |e| {:.3} m, MSE {:.3})",
            a.delay, a.stable, a.late_error, a.position_mse, b.stable, b.late_error, b.position_mse
        );
    }
    let (p, c) = (first_unstable(&pid), first_unstable(&comp));
    eprintln!("first unstable delay: PID {p:?}, compensated {c:?}");
    assert!(pid[0].stable && !pid[5].stable, "PID stable at 0 s, not at 0.5 s");
    assert!(comp[5].stable, "compensated stable at 0.5 s");
    assert!(c.unwrap_or(f64::INFINITY) > p.unwrap_or(f64::INFINITY));
}

/// The error of shipped scenario `name` after replacing `from` (which must occur) by `to`.
fn refused(name: &str, from: &str, to: &str) -> (String, String) {
    let text = std::fs::read_to_string(common::scenario_path(name)).expect("shipped scenario");
    assert!(text.contains(from), "{name} no longer contains {from:?}");
    match Scenario::from_toml(&text.replacen(from, to, 1), "p4.toml") {
        Err(ScenarioError::Invalid { key, message, .. }) => {
            eprintln!("{key}: {message}");
            (key, message)
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted with {to:?}"),
    }
}

#[test]
fn a_loop_delay_longer_than_the_history_kept_is_refused() {
    let (key, msg) = refused("p4_pid_delay_0_5s", "position_delay = 0.5 ", "position_delay = 3.0 ");
    assert_eq!(key, "controller.cascade_pid.position_delay");
    assert!(msg.contains("1024 control periods"), "{msg}");
    let (key, _) = refused("p4_table4_compensated", "attitude_delay = 0.0", "attitude_delay = 2.5");
    assert_eq!(key, "controller.delay_synchronization.attitude_delay");
}

#[test]
fn a_gain_that_is_not_finite_is_refused() {
    let (key, msg) = refused("p4_pid_no_delay", "kp = [0.1, 0.1, 0.1]", "kp = [0.1, nan, 0.1]");
    assert_eq!(key, "controller.cascade_pid.velocity.kp");
    assert!(msg.contains("finite"), "{msg}");
    let (key, _) = refused("p4_pid_no_delay", "kd = [0.002, 0.002, 0.0]", "kd = [0.002, inf, 0.0]");
    assert_eq!(key, "controller.cascade_pid.attitude.rate.kd");
    let (key, _) = refused("p4_table4_compensated", "lambda2 = [0.25, 0.25, 0.25]", "lambda2 = [0.25, 0.25, -inf]");
    assert_eq!(key, "controller.delay_synchronization.lambda2");
}

#[test]
fn chi_outside_zero_one_is_refused() {
    for bad in ["chi = 1.0 ", "chi = 0.0 ", "chi = -0.3 "] {
        let (key, msg) = refused("p4_table4_compensated", "chi = 0.05 ", bad);
        assert_eq!(key, "controller.delay_synchronization.chi");
        assert!(msg.contains("[0, 1]"), "{msg}");
    }
}

#[test]
fn a_super_ellipse_with_a_non_positive_semi_axis_is_refused() {
    let (key, msg) =
        refused("p4_super_ellipse_reshape", "b = [[20.0, 20.0], [60.0, 10.0]]", "b = [[20.0, 20.0], [60.0, 0.0]]");
    assert_eq!(key, "controller.delay_synchronization.reference.shape.b");
    assert!(msg.contains("positive"), "{msg}");
    let (key, _) = refused("p4_table4_uncompensated", "a = [[0.0, 1.0]]", "a = [[0.0, -1.0]]");
    assert_eq!(key, "controller.cascade_pid.reference.shape.a");
}

#[test]
fn a_thrust_torque_controller_on_a_force_plant_is_refused() {
    let (key, _) = refused(
        "p4_pid_no_delay",
        "[plant.quadrotor]\ninertia = [1.04e-3, 1.04e-3, 1.04e-3]\narm_length = 0.1          # [ours] m\nthrust_to_weight = 2.0    # [ours]\nmax_yaw_torque = 0.02     # [ours] N m",
        "[plant.double_integrator]",
    );
    assert_eq!(key, "plant");
}
