//! One controller per paper, each fed only by what its drone knows.

pub mod collision_free_formation;

pub use collision_free_formation::{
    CollisionFreeFormation, CollisionFreeFormationParams, DisturbanceSign, FormationCommand, SaturationScope,
};
