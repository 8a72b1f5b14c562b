//! One out-of-line `f32` tick per controller of `formation-core`, so that each is one
//! symbol of the image (`<controller>_tick`) whose worst-case stack `scripts/stack-sizes`
//! measures and whose code `scripts/firmware-size` counts.
//!
//! The example runs only P0's tick (`p0_tick` in `main.rs`); these are linked, not run:
//! [`tick_addresses`] takes their addresses so that the linker keeps them. Their stack bound is a
//! static one (frames and direct calls of the linked code), which does not need them to run.

use formation_core::control::{
    CascadeCommand, CascadePid, CollisionFreeFormation, ConsensusFormation, DelaySyncCommand, DelaySynchronization,
    FencingCommand, FormationCommand, ImprovedSmc, KinematicFormationCommand, Pbsmc, SlungLoadCommand,
    SlungLoadTransport, TargetFencing,
};
use formation_core::{Controller, Observation};

/// The control period every wrapper ticks with [s] (P0: 100 Hz).
const DT: f32 = 0.01;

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

        /// The wrappers' addresses, one per controller, in `for_each_controller!` order:
        /// read (through `black_box`) by the reset handler, so that the linker keeps each
        /// wrapper and the tick it calls.
        pub fn tick_addresses() -> [usize; [$(stringify!($name)),*].len()] {
            [$($name as *const () as usize),*]
        }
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
