//! One out-of-line `f32` tick per controller of `formation-core`, so that each is one
//! symbol of the image (`<controller>_tick`) whose worst-case stack `scripts/stack-sizes`
//! measures and whose code `scripts/firmware-size` counts.
//!
//! The image runs each of them once at reset ([`run_every_tick`], on the benches' inputs of
//! [`crate::cases`]), so that `scripts/firmware-instructions` counts the instructions
//! between each wrapper's entry and its return on the emulated Cortex-M4F, and the image's
//! [`Probe`] measures the stack each one used.

use core::hint::black_box;
use formation_core::control::{
    CascadeCommand, CascadePid, CollisionFreeFormation, ConsensusFormation, DelaySyncCommand, DelaySynchronization,
    FencingCommand, FormationCommand, ImprovedSmc, KinematicFormationCommand, Pbsmc, SlungLoadCommand,
    SlungLoadTransport, TargetFencing,
};

use formation_core::{Controller, Observation};

use crate::cases::{self, Case};

/// The control period every wrapper ticks with [s] (P0: 100 Hz).
pub const DT: f32 = 0.01;

/// Delay-ring length of the P4 controllers [control periods]: as in the benches, P4's
/// 0.5 s delay and 1 s synchronisation window at 100 Hz (the ring is in the controller,
/// ticked by reference, so the tick's stack does not depend on it).
pub const P4_DELAY_CAPACITY: usize = 128;

/// Defines `$name(ctrl, obs, out)`: one tick of `$ty` into `*out`, kept out of line.
macro_rules! tick_wrapper {
    ($( $(#[$doc:meta])* $name:ident: $ty:ty => $out:ty; )*) => {
        $(
            $(#[$doc])*
            #[inline(never)]
            #[unsafe(no_mangle)]
            pub extern "C" fn $name(ctrl: &mut $ty, obs: &Observation<'_, f32>, out: &mut $out) {
                *out = ctrl.tick(obs, DT);
            }
        )*

    };
}

tick_wrapper! {
    /// P0 `CollisionFreeFormation` (the same tick as `p0_tick`, reading a ready `Observation`)
    p0_collision_free_formation_tick: CollisionFreeFormation<f32> => FormationCommand<f32>;
    /// P1 `Pbsmc`
    p1_pbsmc_tick: Pbsmc<f32> => KinematicFormationCommand<f32>;
    /// P1 `ConsensusFormation` (CC baseline)
    p1_consensus_formation_tick: ConsensusFormation<f32> => KinematicFormationCommand<f32>;
    /// P1 `ImprovedSmc` (ISMC baseline)
    p1_improved_smc_tick: ImprovedSmc<f32> => KinematicFormationCommand<f32>;
    /// P4 `CascadePid`
    p4_cascade_pid_tick: CascadePid<f32, P4_DELAY_CAPACITY> => CascadeCommand<f32>;
    /// P4 `DelaySynchronization`
    p4_delay_synchronization_tick: DelaySynchronization<f32, P4_DELAY_CAPACITY> => DelaySyncCommand<f32>;
    /// P2 `SlungLoadTransport`
    p2_slung_load_transport_tick: SlungLoadTransport<f32> => SlungLoadCommand<f32>;
    /// P3 `TargetFencing`
    p3_target_fencing_tick: TargetFencing<f32> => FencingCommand<f32>;
}

/// The measured ticks in the order [`run_every_tick`] runs them: the wrapper that runs
/// and the host bench (`benches/tick_instructions.rs`, `benches/baseline/instructions.toml`)
/// that ticks the same controller on the same inputs (the last one has no bench: P1 with
/// the leader heard, [`Case::with_leader`]). Read by
/// `scripts/firmware-instructions`: one line each, `("wrapper", "bench"),`.
pub const MEASURED: [(&str, &str); 11] = [
    ("p0_collision_free_formation_tick", "p0_collision_free_formation_f32/9"),
    ("p1_pbsmc_tick", "p1_pbsmc_f32/9"),
    ("p1_consensus_formation_tick", "p1_consensus_formation_f32/9"),
    ("p1_improved_smc_tick", "p1_improved_smc_f32/9"),
    ("p4_cascade_pid_tick", "p4_cascade_pid_f32/9"),
    ("p4_delay_synchronization_tick", "p4_delay_synchronization_f32/9"),
    ("p2_slung_load_transport_tick", "p2_slung_load_transport_f32/9"),
    ("p3_target_fencing_tick", "p3_target_fencing_obstacles_0_f32/9"),
    ("p3_target_fencing_tick", "p3_target_fencing_obstacles_4_f32/9"),
    ("p3_target_fencing_tick", "p3_target_fencing_obstacles_16_f32/9"),
    ("p1_pbsmc_tick", "p1_pbsmc_leader_heard_f32/9"),
];

/// Runs one measured tick: on the image a stack probe around it, on the host the tick alone.
pub trait Probe {
    /// Runs `tick`, the `index`-th entry of [`MEASURED`].
    fn measure(&mut self, index: usize, tick: impl FnOnce());
}

/// The host's probe: the tick and nothing else.
pub struct NoProbe;

impl Probe for NoProbe {
    fn measure(&mut self, _index: usize, tick: impl FnOnce()) {
        tick();
    }
}

/// Builds every controller as the benches do and runs one tick of each through its wrapper,
/// in the order of [`MEASURED`], each on a freshly built controller (as each bench).
pub fn run_every_tick(probe: &mut impl Probe) {
    let plain = Case::new(0);
    measure(probe, 0, cases::p0_collision_free_formation, p0_collision_free_formation_tick, &plain);
    measure(probe, 1, cases::p1_pbsmc, p1_pbsmc_tick, &plain);
    measure(probe, 2, cases::p1_consensus_formation, p1_consensus_formation_tick, &plain);
    measure(probe, 3, cases::p1_improved_smc, p1_improved_smc_tick, &plain);
    measure(probe, 4, cases::p4_cascade_pid, p4_cascade_pid_tick, &plain);
    measure(probe, 5, cases::p4_delay_synchronization, p4_delay_synchronization_tick, &plain);
    measure(probe, 6, cases::p2_slung_load_transport, p2_slung_load_transport_tick, &plain);
    for (index, obstacles) in [(7, 0), (8, 4), (9, 16)] {
        measure(probe, index, cases::p3_target_fencing, p3_target_fencing_tick, &Case::new(obstacles));
    }
    measure(probe, 10, cases::p1_pbsmc, p1_pbsmc_tick, &Case::with_leader());
}

/// One wrapper's tick.
type Wrapper<C, O> = extern "C" fn(&mut C, &Observation<'_, f32>, &mut O);

/// Builds a controller, then runs one tick of it through `tick` under `probe`. The command
/// the wrapper writes over is a copy's tick, so that the measured tick is the first one of
/// the built controller.
#[inline(never)]
fn measure<C: Controller<f32> + Copy>(
    probe: &mut impl Probe,
    index: usize,
    build: fn() -> Option<C>,
    tick: Wrapper<C, C::Output>,
    case: &Case,
) {
    let Some(mut ctrl) = build() else { return };
    let obs = case.observation();
    let mut out = {
        let mut copy = ctrl;
        copy.tick(&obs, DT)
    };
    probe.measure(index, || tick(black_box(&mut ctrl), black_box(&obs), &mut out));
    black_box(out);
}
