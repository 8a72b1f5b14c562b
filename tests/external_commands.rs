//! Commands from outside the simulator (`Simulation::step_with`, Python's `sim.step(commands=)`)
//! pass through the controller's own input limits (P0's `F_max`) before the same plant.

mod common;

use common::load;
use formation_core::{Actuation, Vec3};
use formation_sim::{RunOptions, Simulation};

#[test]
fn an_outside_command_beyond_f_max_is_cut_to_f_max_around_the_trim() {
    let scenario = load("p0_collision_free_formation");
    let f_max = formation_sim::kinds::controller_kind(&scenario.controller)
        .expect("a shipped kind")
        .command_limit()
        .expect("P0 has F_max");
    let mut native = Simulation::new(scenario.clone(), "<test>", RunOptions::default()).expect("builds");
    let mut driven = Simulation::new(scenario, "<test>", RunOptions::default()).expect("builds");
    native.step().expect("steps");
    // the native commands plus a huge side force: only F_max of the manoeuvre may remain
    let n = native.commands().len();
    let asked: Vec<Actuation<f64>> =
        native.commands().iter().map(|c| Actuation::WindAxisForce(c.as_vec3() + Vec3::new(0.0, 1e5, 0.0))).collect();
    driven.step().expect("steps");
    driven.step_with(Some(&asked)).expect("steps");
    assert_eq!(driven.commands().len(), n);
    for (i, (applied, asked)) in driven.commands().iter().zip(&asked).enumerate() {
        let applied = applied.as_vec3();
        assert!(applied.iter().all(|x| x.is_finite()));
        let excess = (applied - asked.as_vec3()).norm();
        assert!(excess > 1e5 - 3.0 * f_max, "drone {i}: the command was not bounded ({applied:?})");
    }
    // within the limit a command goes through bit for bit: the simulator's unit test
    // `commands_from_outside_drive_the_same_plant` replays a native run exactly
}
