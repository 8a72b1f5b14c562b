//! One P0 tick in `f32` on a Cortex-M4F, with no heap and no OS: the evidence that
//! `formation-core` links into firmware. Build with
//! `cargo build -p formation-firmware-example --target thumbv7em-none-eabihf --release`.
//!
//! The library holds the example's tick and its inputs (so that a host test can run the
//! same tick), and every controller's tick wrapper with the benches' inputs (`ticks`,
//! `cases`); `src/main.rs` is the image: startup, vector table, UART and the frame loop of
//! `formation_wire::Server`.
#![no_std]
// the tick wrappers are exported symbols of the image (`no_mangle`)
#![allow(unsafe_code)]

use core::hint::black_box;

pub mod cases;
pub mod ticks;

use formation_core::control::{CollisionFreeFormation, CollisionFreeFormationParams, FormationCommand};
use formation_core::model::{FixedWingParams, OnboardModel};
use formation_core::{Controller, Message, Observation, OwnState, Received, SensedNeighbour, Vec3};

/// Neighbours of the example drone (P0's nine wingmen).
const NEIGHBOURS: usize = 9;

/// The example drone: level flight at 50 m/s, heading 30 degrees.
fn own_state() -> OwnState<f32> {
    OwnState::new(Vec3::new(3.0, -2.0, 120.0), Vec3::new(43.3, 25.0, 0.5))
}

/// One control period of the P0 controller; kept out of line so that its code and stack
/// are one symbol (`p0_tick`) in the image (`scripts/stack-sizes`).
#[inline(never)]
#[unsafe(no_mangle)]
pub extern "C" fn p0_tick(
    ctrl: &mut CollisionFreeFormation<f32>,
    own: &OwnState<f32>,
    received: &[Received<f32>; NEIGHBOURS],
    sensed: &[SensedNeighbour<f32>; NEIGHBOURS],
    out: &mut FormationCommand<f32>,
) {
    let observation =
        Observation { time: 1.0, own: *own, received, sensed, obstacles: &[], target: None, leader: None };
    *out = ctrl.tick(&observation, 0.01);
}

/// Builds the controller, the inputs of one tick, and runs it; returns the thrust [N].
pub fn run_one_tick() -> f32 {
    let own = own_state();
    let params = CollisionFreeFormationParams::p0(OnboardModel::FixedWing(FixedWingParams::default()));
    let Ok(mut ctrl) = CollisionFreeFormation::new(params) else { return f32::NAN };
    ctrl.warm_start(&own);
    let mut received =
        [Received { weight: 1.0, message: Message::new(0, 0.0, Vec3::zeros(), Vec3::zeros()) }; NEIGHBOURS];
    let mut sensed =
        [SensedNeighbour { id: 0, relative_position: Vec3::zeros(), relative_velocity: Vec3::zeros() }; NEIGHBOURS];
    for k in 0..NEIGHBOURS {
        // a ring of wingmen 20 to 36 m away, alternately a little faster and slower
        let (s, c) = [
            (0.0, 1.0),
            (0.64, 0.77),
            (0.98, 0.17),
            (0.87, -0.5),
            (0.34, -0.94),
            (-0.34, -0.94),
            (-0.87, -0.5),
            (-0.98, 0.17),
            (-0.64, 0.77),
        ][k];
        let r = 20.0 + 2.0 * k as f32;
        let rel = Vec3::new(r * c, r * s, 0.0);
        let dv = Vec3::new(if k % 2 == 0 { 0.3 } else { -0.3 }, 0.0, 0.0);
        received[k] =
            Received { weight: 1.0, message: Message::new(k as u16 + 1, 0.0, own.position - rel, own.velocity - dv) };
        sensed[k] = SensedNeighbour { id: k as u16 + 1, relative_position: rel, relative_velocity: dv };
    }
    let mut out = ctrl.tick(&Observation::alone(0.0, own), 0.01);
    p0_tick(black_box(&mut ctrl), black_box(&own), black_box(&received), black_box(&sensed), &mut out);
    out.applied.x
}
