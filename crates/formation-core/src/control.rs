//! One controller per paper, each fed only by what its drone knows.

pub mod attitude_loop;
pub mod cascade_pid;
pub mod collision_free_formation;
pub mod consensus_formation;
pub mod delay_synchronization;
pub mod improved_smc;
pub mod integral_backstepping_smc;
pub mod kinematic_formation;
pub mod pbsmc;
pub mod pid;
pub mod port_hamiltonian;
pub mod slung_load_transport;
pub mod target_fencing;

pub use attitude_loop::{AttitudeLoop, AttitudeLoopParams};
pub use cascade_pid::{CascadeCommand, CascadePid, CascadePidParams};
pub use collision_free_formation::{
    AntiWindupLaw, CollisionFreeFormation, CollisionFreeFormationParams, DEFAULT_AUXILIARY_THRESHOLD, DisturbanceSign,
    FormationCommand, SaturationScope,
};
pub use consensus_formation::{ConsensusFormation, ConsensusFormationParams};
pub use delay_synchronization::{DelaySyncCommand, DelaySynchronization, DelaySynchronizationParams};
pub use improved_smc::{ImprovedSmc, ImprovedSmcParams};
pub use integral_backstepping_smc::{ChannelInput, ChannelOutput, IbsmcChannel, IbsmcGains};
pub use kinematic_formation::{KinematicFormationBase, KinematicFormationCommand, Prepared};
pub use pbsmc::{Pbsmc, PbsmcParams};
pub use pid::{Pid3, PidParams, PidTerms};
pub use slung_load_transport::{
    SlungLoadCommand, SlungLoadTransport, SlungLoadTransportParams, tanh_saturation, tilt_cosine,
};
pub use target_fencing::{FencingActuator, FencingCommand, TargetFencing, TargetFencingParams};
