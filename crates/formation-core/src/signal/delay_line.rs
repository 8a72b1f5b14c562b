//! P4, dual-PID structure: a pure delay `y(t) = x(t - tau)` inserted in a loop, as a
//! fixed-capacity ring buffer (const-generic capacity `N`, no allocation).

use crate::error::ParamError;
use crate::real::Real;

/// A delay of a whole number of samples, at most `N - 1`, refused at construction beyond that.
#[derive(Clone, Copy, Debug)]
pub struct DelayLine<I: Copy, const N: usize> {
    buffer: [I; N],
    head: usize,
    delay: usize,
    primed: bool,
}

/// The number of samples of period `period` [s] closest to `delay` [s]; refused (naming
/// `name`) when the delay is negative, not finite, or longer than a ring of `capacity` holds.
pub fn delay_samples<T: Real>(name: &'static str, delay: T, period: T, capacity: usize) -> Result<usize, ParamError> {
    crate::error::positive("period", period)?;
    crate::error::non_negative(name, delay)?;
    let max_samples = capacity.saturating_sub(1);
    let samples = (delay / period).round();
    let limit: T = nalgebra::convert(max_samples as f64);
    if samples > limit {
        let p: f64 = nalgebra::try_convert(period).unwrap_or(f64::NAN);
        return Err(ParamError::OutOfRange { name, min: 0.0, max: max_samples as f64 * p });
    }
    let s: f64 = nalgebra::try_convert(samples).unwrap_or(0.0);
    Ok(s as usize)
}

impl<I: Copy, const N: usize> DelayLine<I, N> {
    /// A delay of `delay` samples (`delay <= N - 1`); `fill` is the output until primed.
    pub fn new(name: &'static str, delay: usize, fill: I) -> Result<Self, ParamError> {
        if N == 0 || delay >= N {
            return Err(ParamError::OutOfRange { name, min: 0.0, max: N.saturating_sub(1) as f64 });
        }
        Ok(Self { buffer: [fill; N], head: 0, delay, primed: false })
    }

    /// Like [`DelayLine::new`], but `fill` is taken as the history before the first push
    /// (for a moving sum that starts from nothing) instead of the first pushed value.
    pub fn with_history(name: &'static str, delay: usize, fill: I) -> Result<Self, ParamError> {
        let mut d = Self::new(name, delay, fill)?;
        d.primed = true;
        Ok(d)
    }

    /// The delay [samples].
    pub fn delay(&self) -> usize {
        self.delay
    }

    /// Stores `x` and returns the sample stored `delay` pushes ago. The first push fills
    /// the whole history with `x` (the signal is taken as constant before the start).
    pub fn push(&mut self, x: I) -> I {
        if !self.primed {
            self.buffer = [x; N];
            self.primed = true;
        }
        // `head < N` and `delay < N` hold by construction; the reductions say so to the
        // compiler, so that no bounds check (and no panic path) is compiled into a tick
        let head = self.head % N;
        self.buffer[head] = x;
        let out = self.buffer[(head + N - self.delay % N) % N];
        self.head = (head + 1) % N;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_is_the_input_delay_samples_earlier() {
        let mut d = DelayLine::<f64, 8>::new("d", 3, 0.0).unwrap();
        let out: std::vec::Vec<f64> = (1..=6).map(|k| d.push(k as f64)).collect();
        assert_eq!(out, [1.0, 1.0, 1.0, 1.0, 2.0, 3.0]);
        let mut z = DelayLine::<f32, 2>::new("d", 0, 0.0).unwrap();
        assert_eq!(z.push(5.0), 5.0);
        let mut h = DelayLine::<f64, 8>::with_history("d", 2, 0.0).unwrap();
        assert_eq!([h.push(1.0), h.push(2.0), h.push(3.0)], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn a_delay_longer_than_the_ring_is_refused() {
        assert!(DelayLine::<f64, 4>::new("position_delay", 4, 0.0).is_err());
        assert!(DelayLine::<f64, 4>::new("position_delay", 3, 0.0).is_ok());
        let e = delay_samples("position_delay", 0.5_f64, 0.002, 200).unwrap_err();
        assert_eq!(e.parameter(), "position_delay");
        assert_eq!(delay_samples("position_delay", 0.5_f64, 0.002, 1024).unwrap(), 250);
        assert!(delay_samples("position_delay", f64::NAN, 0.002, 1024).is_err());
    }
}
