//! Deterministic instruction counts (callgrind through gungraun) of one `tick` of every
//! controller, f32 and f64, at 1, 4, 9, 16 and 32 neighbours, and of the blocks.
//!
//! Needs valgrind and `cargo install --locked gungraun-runner --version 0.20.0`; run
//! with `scripts/instructions` (which also checks the counts against
//! `benches/baseline/instructions.toml`), or `cargo bench --bench tick_instructions`.
//! The setup (building the controller and the observation buffers) is not counted; the
//! count is the tick itself and building its `Observation` view (a few stores): the
//! controller is ticked in place through a reference, not moved into the bench function.

// gungraun's macros generate undocumented modules
#![allow(missing_docs)]

// `SAFETY_CONSTRAINTS` is for `tick_time`'s loop; here each count is its own bench
#[allow(dead_code)]
#[path = "support/safety_qp.rs"]
mod safety_qp;
mod support;

use std::hint::black_box;

use formation_core::control::{
    CollisionFreeFormation, ConsensusFormation, ImprovedSmc, Pbsmc, SlungLoadTransport, TargetFencing,
};
use formation_core::observer::{Eso, EsoParams};
use formation_core::potential::{BarrierParams, BarrierPotential};
use formation_core::saturation::{AntiWindup, AntiWindupParams, saturate_norm};
use formation_core::{Controller, Real, Vec3};
use gungraun::{library_benchmark, library_benchmark_group, main};
use support::{Case, DT, P4CascadePid, P4DelaySynchronization, c};

/// The controller and the inputs of one tick, built outside the measurement (both are
/// leaked and passed by reference, so that neither moving nor dropping them is counted:
/// the bench ticks the controller in place, as a firmware does).
pub fn tick_setup<T: Real, C>(build: fn() -> C, neighbours: usize) -> (&'static mut C, &'static Case<T>) {
    (Box::leak(Box::new(build())), Box::leak(Box::new(Case::new(neighbours, 0))))
}

/// Instruction-count benches for each controller, in f32 and f64: one line per
/// controller, `(f32 bench, f64 bench): Type => constructor in support`, then the group
/// lists them all. (gungraun's attributes need plain functions, so the names are spelt out.)
macro_rules! tick_benches {
    ($( ($f32:ident, $f64:ident): $ty:ident => $build:ident ),* $(,)?) => {
        $(
            #[library_benchmark]
            #[benches::neighbours(args = [1, 4, 9, 16, 32], setup = setups::$build::single)]
            fn $f32((ctrl, case): (&'static mut $ty<f32>, &'static Case<f32>)) {
                black_box(ctrl.tick(&case.observation(), c(DT)));
            }

            #[library_benchmark]
            #[benches::neighbours(args = [1, 4, 9, 16, 32], setup = setups::$build::double)]
            fn $f64((ctrl, case): (&'static mut $ty<f64>, &'static Case<f64>)) {
                black_box(ctrl.tick(&case.observation(), c(DT)));
            }
        )*

        /// The setups, one module per controller (gungraun wants paths to functions).
        mod setups {
            $(
                pub mod $build {
                    use crate::$ty;
                    /// the f32 controller and case with `n` neighbours
                    pub fn single(n: usize) -> (&'static mut $ty<f32>, &'static crate::Case<f32>) {
                        crate::tick_setup(crate::support::$build::<f32>, n)
                    }
                    /// the f64 controller and case with `n` neighbours
                    pub fn double(n: usize) -> (&'static mut $ty<f64>, &'static crate::Case<f64>) {
                        crate::tick_setup(crate::support::$build::<f64>, n)
                    }
                }
            )*
        }

        library_benchmark_group!(name = ticks; benchmarks = $( $f32, $f64 ),*);
    };
}

tick_benches! {
    (p0_collision_free_formation_f32, p0_collision_free_formation_f64): CollisionFreeFormation => p0_collision_free_formation,
    (p1_pbsmc_f32, p1_pbsmc_f64): Pbsmc => p1_pbsmc,
    (p1_consensus_formation_f32, p1_consensus_formation_f64): ConsensusFormation => p1_consensus_formation,
    (p1_improved_smc_f32, p1_improved_smc_f64): ImprovedSmc => p1_improved_smc,
    (p4_cascade_pid_f32, p4_cascade_pid_f64): P4CascadePid => p4_cascade_pid,
    (p4_delay_synchronization_f32, p4_delay_synchronization_f64): P4DelaySynchronization => p4_delay_synchronization,
    (p2_slung_load_transport_f32, p2_slung_load_transport_f64): SlungLoadTransport => p2_slung_load_transport,
}

/// The controllers that read obstacles, at 0, 4 and 16 obstacles (the obstacle counts of
/// `for_each_controller!`): one line per controller and obstacle count,
/// `(f32 bench, f64 bench): Type => constructor, obstacles, setup module`.
macro_rules! obstacle_tick_benches {
    ($( ($f32:ident, $f64:ident): $ty:ident => $build:ident, $obstacles:literal, $setup:ident ),* $(,)?) => {
        $(
            #[library_benchmark]
            #[benches::neighbours(args = [1, 4, 9, 16, 32], setup = obstacle_setups::$setup::single)]
            fn $f32((ctrl, case): (&'static mut $ty<f32>, &'static Case<f32>)) {
                black_box(ctrl.tick(&case.observation(), c(DT)));
            }

            #[library_benchmark]
            #[benches::neighbours(args = [1, 4, 9, 16, 32], setup = obstacle_setups::$setup::double)]
            fn $f64((ctrl, case): (&'static mut $ty<f64>, &'static Case<f64>)) {
                black_box(ctrl.tick(&case.observation(), c(DT)));
            }
        )*

        /// The setups, one module per controller and obstacle count.
        mod obstacle_setups {
            $(
                pub mod $setup {
                    use crate::$ty;
                    /// the f32 controller and case with `n` neighbours
                    pub fn single(n: usize) -> (&'static mut $ty<f32>, &'static crate::Case<f32>) {
                        crate::obstacle_tick_setup(crate::support::$build::<f32>, n, $obstacles)
                    }
                    /// the f64 controller and case with `n` neighbours
                    pub fn double(n: usize) -> (&'static mut $ty<f64>, &'static crate::Case<f64>) {
                        crate::obstacle_tick_setup(crate::support::$build::<f64>, n, $obstacles)
                    }
                }
            )*
        }

        library_benchmark_group!(name = obstacle_ticks; benchmarks = $( $f32, $f64 ),*);
    };
}

/// As [`tick_setup`], with `obstacles` obstacles.
pub fn obstacle_tick_setup<T: Real, C>(
    build: fn() -> C,
    neighbours: usize,
    obstacles: usize,
) -> (&'static mut C, &'static Case<T>) {
    (Box::leak(Box::new(build())), Box::leak(Box::new(Case::new(neighbours, obstacles))))
}

obstacle_tick_benches! {
    (p3_target_fencing_obstacles_0_f32, p3_target_fencing_obstacles_0_f64): TargetFencing => p3_target_fencing, 0, p3_target_fencing_0,
    (p3_target_fencing_obstacles_4_f32, p3_target_fencing_obstacles_4_f64): TargetFencing => p3_target_fencing, 4, p3_target_fencing_4,
    (p3_target_fencing_obstacles_16_f32, p3_target_fencing_obstacles_16_f64): TargetFencing => p3_target_fencing, 16, p3_target_fencing_16,
}

/// The observer is leaked and ticked in place, so that its move into the bench function
/// (a copy whose code changes with the inlining around it) is not counted.
fn eso_setup<T: Real>() -> (&'static mut Eso<T>, Vec3<T>, Vec3<T>) {
    let own = support::own_state::<T>();
    let mut eso = Eso::new(EsoParams::<T>::default(), c(205.0)).unwrap_or_else(|e| panic!("{e}"));
    eso.reset(own.position, own.velocity, Vec3::zeros());
    (Box::leak(Box::new(eso)), own.position, Vec3::new(c(0.1), c(-0.05), c(0.02)))
}

#[library_benchmark]
#[bench::f32(setup = eso_setup::<f32>)]
fn eso_update_f32((eso, p, f): (&'static mut Eso<f32>, Vec3<f32>, Vec3<f32>)) {
    black_box(eso.update(&p, &f, c(DT)));
}

#[library_benchmark]
#[bench::f64(setup = eso_setup::<f64>)]
fn eso_update_f64((eso, p, f): (&'static mut Eso<f64>, Vec3<f64>, Vec3<f64>)) {
    black_box(eso.update(&p, &f, c(DT)));
}

fn barrier_setup<T: Real>() -> (BarrierPotential<T>, Vec3<T>) {
    let barrier = BarrierPotential::new(BarrierParams::<T>::default()).unwrap_or_else(|e| panic!("{e}"));
    (barrier, Vec3::new(c(14.0), c(-6.0), c(2.0)))
}

#[library_benchmark]
#[bench::f32(setup = barrier_setup::<f32>)]
fn barrier_gradient_f32((barrier, p_ij): (BarrierPotential<f32>, Vec3<f32>)) {
    black_box(barrier.gradient(&p_ij));
}

#[library_benchmark]
#[bench::f64(setup = barrier_setup::<f64>)]
fn barrier_gradient_f64((barrier, p_ij): (BarrierPotential<f64>, Vec3<f64>)) {
    black_box(barrier.gradient(&p_ij));
}

/// Leaked and updated in place, as the observer above.
fn saturation_setup<T: Real>() -> (&'static mut AntiWindup<T>, Vec3<T>, Vec3<T>) {
    let aw = AntiWindup::new(AntiWindupParams::<T>::default()).unwrap_or_else(|e| panic!("{e}"));
    (Box::leak(Box::new(aw)), Vec3::new(c(60.0), c(-30.0), c(10.0)), support::own_state::<T>().velocity)
}

#[library_benchmark]
#[bench::f32(setup = saturation_setup::<f32>)]
fn saturation_anti_windup_f32((aw, u, v): (&'static mut AntiWindup<f32>, Vec3<f32>, Vec3<f32>)) {
    let s = saturate_norm(u, 50.0);
    black_box(aw.update(&v, &s.deficiency, c(DT)));
    black_box(aw.compensation());
}

#[library_benchmark]
#[bench::f64(setup = saturation_setup::<f64>)]
fn saturation_anti_windup_f64((aw, u, v): (&'static mut AntiWindup<f64>, Vec3<f64>, Vec3<f64>)) {
    let s = saturate_norm(u, 50.0);
    black_box(aw.update(&v, &s.deficiency, c(DT)));
    black_box(aw.compensation());
}

library_benchmark_group!(
    name = blocks;
    benchmarks = eso_update_f32, eso_update_f64, barrier_gradient_f32, barrier_gradient_f64,
        saturation_anti_windup_f32, saturation_anti_windup_f64
);

/// One solve of the safety filter's core QP (`HalfSpaces::project`, Goldfarb-Idnani) on the
/// problems of `tick_time`'s `safety_qp` group: 4, 9 and 16 constraints.
macro_rules! safety_qp_benches {
    ($( ($f32:ident, $f64:ident): $m:literal ),* $(,)?) => {
        $(
            #[library_benchmark]
            #[bench::solve(setup = safety_qp::safety_problem::<f32>, args = ($m))]
            fn $f32((set, x0): (formation_core::safety::HalfSpaces<f32, 16>, [f32; formation_core::safety::MAX_VARS])) {
                black_box(black_box(&set).project(black_box(&x0), 64));
            }

            #[library_benchmark]
            #[bench::solve(setup = safety_qp::safety_problem::<f64>, args = ($m))]
            fn $f64((set, x0): (formation_core::safety::HalfSpaces<f64, 16>, [f64; formation_core::safety::MAX_VARS])) {
                black_box(black_box(&set).project(black_box(&x0), 64));
            }
        )*
        library_benchmark_group!(name = safety_qp_solves; benchmarks = $( $f32, $f64 ),*);
    };
}

safety_qp_benches! {
    (safety_qp_4_f32, safety_qp_4_f64): 4,
    (safety_qp_9_f32, safety_qp_9_f64): 9,
    (safety_qp_16_f32, safety_qp_16_f64): 16,
}

main!(library_benchmark_groups = ticks, obstacle_ticks, blocks, safety_qp_solves);
