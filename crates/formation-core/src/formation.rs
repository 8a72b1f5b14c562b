//! The formation a mission flies: P4's super-elliptic shape around a moving centre.

pub mod reference;
pub mod super_ellipse;

pub use reference::{FormationReference, FormationReferenceParams, ReferencePoint};
pub use super_ellipse::{SuperEllipse, SuperEllipseParams};
