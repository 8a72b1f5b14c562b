//! One controller per paper, each fed only by what its drone knows.

pub mod attitude_loop;
pub mod cascade_pid;
pub mod collision_free_formation;
pub mod delay_synchronization;
pub mod pid;

pub use attitude_loop::{AttitudeLoop, AttitudeLoopParams};
pub use cascade_pid::{CascadeCommand, CascadePid, CascadePidParams};
pub use collision_free_formation::{
    CollisionFreeFormation, CollisionFreeFormationParams, DisturbanceSign, FormationCommand, SaturationScope,
};
pub use delay_synchronization::{DelaySyncCommand, DelaySynchronization, DelaySynchronizationParams};
pub use pid::{Pid3, PidParams, PidTerms};
