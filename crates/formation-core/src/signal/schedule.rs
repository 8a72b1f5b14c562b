//! P4, experiment section: commands that change over time (speed, yaw, pitch, semi-axes,
//! shape exponent) as piecewise-linear keyframes, held constant outside them.

use crate::error::ParamError;
use crate::real::Real;

/// Largest number of keyframes one schedule holds.
pub const SCHEDULE_CAPACITY: usize = 32;

/// A piecewise-linear function of time through up to [`SCHEDULE_CAPACITY`] keyframes `(t_k, v_k)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule<T: Real> {
    frames: [[T; 2]; SCHEDULE_CAPACITY],
    len: usize,
}

impl<T: Real> Schedule<T> {
    /// A constant value.
    pub fn constant(v: T) -> Self {
        let mut frames = [[T::zero(), v]; SCHEDULE_CAPACITY];
        frames[0] = [T::zero(), v];
        Self { frames, len: 1 }
    }

    /// Keyframes `[t_k, v_k]` [s, unit of the value], times strictly increasing, all finite.
    pub fn new(name: &'static str, frames: &[[T; 2]]) -> Result<Self, ParamError> {
        if frames.is_empty() || frames.len() > SCHEDULE_CAPACITY {
            return Err(ParamError::OutOfRange { name, min: 1.0, max: SCHEDULE_CAPACITY as f64 });
        }
        let mut out = [frames[0]; SCHEDULE_CAPACITY];
        for (k, f) in frames.iter().enumerate() {
            if !(f[0].is_finite() && f[1].is_finite()) {
                return Err(ParamError::NotFinite { name });
            }
            if k > 0 && f[0] <= frames[k - 1][0] {
                return Err(ParamError::OutOfRange { name, min: 0.0, max: f64::INFINITY });
            }
            out[k] = *f;
        }
        Ok(Self { frames: out, len: frames.len() })
    }

    /// The keyframes.
    pub fn frames(&self) -> &[[T; 2]] {
        // `1 <= len <= SCHEDULE_CAPACITY` by construction; `get` keeps a panic out of ticks
        self.frames.get(..self.len).unwrap_or(&self.frames)
    }

    /// Smallest value over all time (the extremes are keyframes).
    pub fn min(&self) -> T {
        self.frames().iter().fold(self.frames[0][1], |m, f| if f[1] < m { f[1] } else { m })
    }

    /// Value and slope `(v(t), dv/dt)` at `t`.
    pub fn eval(&self, t: T) -> (T, T) {
        let f = self.frames();
        let (Some(&[t_first, v_first]), Some(&[_, v_last])) = (f.first(), f.last()) else {
            return (T::zero(), T::zero()); // unreachable: `new` refuses an empty schedule
        };
        if t <= t_first {
            return (v_first, T::zero());
        }
        for w in f.windows(2) {
            if let &[[t0, v0], [t1, v1]] = w
                && t < t1
            {
                let slope = (v1 - v0) / (t1 - t0);
                return (v0 + slope * (t - t0), slope);
            }
        }
        (v_last, T::zero())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_keyframes_and_holds_outside() {
        let s = Schedule::new("speed", &[[0.0_f64, 36.0], [50.0, 43.9], [100.0, 37.0]]).unwrap();
        assert_eq!(s.eval(-1.0), (36.0, 0.0));
        let (v, dv) = s.eval(25.0);
        assert!((v - 39.95).abs() < 1e-12 && (dv - 0.158).abs() < 1e-12);
        assert_eq!(s.eval(200.0), (37.0, 0.0));
        assert_eq!(s.min(), 36.0);
    }

    #[test]
    fn unordered_or_non_finite_keyframes_are_refused() {
        assert!(Schedule::new("a", &[[1.0_f32, 2.0], [1.0, 3.0]]).is_err());
        assert!(Schedule::new("a", &[[0.0, f64::NAN]]).is_err());
        assert!(Schedule::<f64>::new("a", &[]).is_err());
    }
}
