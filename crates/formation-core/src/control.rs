//! One controller per paper, each fed only by what its drone knows.

pub mod collision_free_formation;
pub mod consensus_formation;
pub mod improved_smc;
pub mod kinematic_formation;
pub mod pbsmc;
pub mod port_hamiltonian;

pub use collision_free_formation::{
    CollisionFreeFormation, CollisionFreeFormationParams, DisturbanceSign, FormationCommand, SaturationScope,
};
pub use consensus_formation::{ConsensusFormation, ConsensusFormationParams};
pub use improved_smc::{ImprovedSmc, ImprovedSmcParams};
pub use kinematic_formation::{KinematicFormationBase, KinematicFormationCommand, Prepared};
pub use pbsmc::{Pbsmc, PbsmcParams};
