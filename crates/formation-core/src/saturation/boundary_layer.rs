//! The switching function of a sliding-mode law: `sign(sigma)` as printed (P1 section 4.3),
//! or a boundary layer of width `phi` (`sat(sigma/phi)`, `tanh(sigma/phi)`) that trades
//! chattering against a residual error of order `phi`.

use crate::error::{ParamError, positive};
use crate::math::{Vec3, clamp, sign};
use crate::real::Real;

/// Which switching function replaces `sign`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize, serde::Serialize),
    serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum BoundaryLayer<T: Real> {
    /// `sign(sigma)`: the discontinuous law as printed
    Sign,
    /// `sat(sigma / phi)`, linear inside `|sigma| < phi`
    Saturation {
        /// layer width `phi` [unit of sigma]
        width: T,
    },
    /// `tanh(sigma / phi)`
    Tanh {
        /// layer width `phi` [unit of sigma]
        width: T,
    },
}

impl<T: Real> BoundaryLayer<T> {
    /// Checks `phi > 0`.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            BoundaryLayer::Sign => Ok(()),
            BoundaryLayer::Saturation { width } | BoundaryLayer::Tanh { width } => {
                positive("width", *width).map(|_| ())
            }
        }
    }

    /// The switching function of one component.
    pub fn apply(&self, s: T) -> T {
        match self {
            BoundaryLayer::Sign => sign(s),
            BoundaryLayer::Saturation { width } => clamp(s / *width, -T::one(), T::one()),
            BoundaryLayer::Tanh { width } => (s / *width).tanh(),
        }
    }

    /// Component-wise on a 3-vector.
    pub fn apply3(&self, s: &Vec3<T>) -> Vec3<T> {
        s.map(|x| self.apply(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_option_is_bounded_by_one_and_odd() {
        for b in [BoundaryLayer::Sign, BoundaryLayer::Saturation { width: 0.5 }, BoundaryLayer::Tanh { width: 0.5 }] {
            for s in [-10.0_f64, -0.1, 0.0, 0.1, 10.0] {
                assert!(b.apply(s).abs() <= 1.0);
                assert_eq!(b.apply(-s), -b.apply(s));
            }
        }
    }

    #[test]
    fn saturation_is_linear_inside_the_layer() {
        let b = BoundaryLayer::Saturation { width: 2.0_f32 };
        assert_eq!(b.apply(1.0), 0.5);
        assert_eq!(b.apply(5.0), 1.0);
        assert_eq!(BoundaryLayer::Sign.apply(1e-9_f64), 1.0);
    }

    #[test]
    fn zero_width_is_refused() {
        assert!(BoundaryLayer::Tanh { width: 0.0_f64 }.validate().is_err());
    }
}
