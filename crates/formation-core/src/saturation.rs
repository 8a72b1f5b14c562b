//! Input bounds and the compensators that keep a controller sane when it hits them.

pub mod anti_windup;
pub mod auxiliary_anti_windup;
pub mod auxiliary_system;
pub mod boundary_layer;
pub mod norm;

pub use anti_windup::{AntiWindup, AntiWindupParams};
pub use auxiliary_anti_windup::AuxiliaryAntiWindup;
pub use auxiliary_system::AuxiliarySystem;
pub use boundary_layer::BoundaryLayer;
pub use norm::{NormSaturation, saturate_norm};
