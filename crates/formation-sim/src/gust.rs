//! The discrete "1-cosine" gust shape.

use core::f64::consts::PI;

/// The 1-cosine shape of the MIL-F-8785C discrete gust, as a full rise and fall (the
/// standard's form rises over `d_m` and holds; CS-25.341 uses this rise and fall):
/// `A/2 (1 - cos(2 pi (t - start) / duration))` for `t` in `[start, start + duration]`,
/// zero elsewhere; it peaks at `A` at mid-gust and is continuous (with its slope) at both ends.
///
/// `duration` must be positive (checked by the config validation); a non-positive or
/// non-finite `duration`, or a NaN `t`, gives zero.
pub fn one_minus_cosine(t: f64, start: f64, duration: f64, amplitude: f64) -> f64 {
    let s = t - start;
    // every comparison is false for NaN, so NaN lands in the zero branch
    let inside = duration > 0.0 && duration.is_finite() && (0.0..=duration).contains(&s);
    if !inside {
        return 0.0;
    }
    0.5 * amplitude * (1.0 - (2.0 * PI * s / duration).cos())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peaks_at_the_amplitude_at_mid_gust() {
        assert!((one_minus_cosine(6.0, 5.0, 2.0, 3.0) - 3.0).abs() < 1e-12);
        // a quarter of the way: A/2 (1 - cos(pi/2)) = A/2
        assert!((one_minus_cosine(5.5, 5.0, 2.0, 3.0) - 1.5).abs() < 1e-12);
        assert!((one_minus_cosine(6.5, 5.0, 2.0, -4.0) + 2.0).abs() < 1e-12);
    }

    #[test]
    fn is_zero_outside_the_gust() {
        for t in [-1.0, 0.0, 4.999, 7.001, 100.0] {
            assert_eq!(one_minus_cosine(t, 5.0, 2.0, 3.0), 0.0);
        }
    }

    #[test]
    fn is_continuous_at_both_ends() {
        let eps = 1e-7;
        for edge in [5.0, 7.0] {
            for t in [edge - eps, edge, edge + eps] {
                assert!(one_minus_cosine(t, 5.0, 2.0, 3.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn degenerate_inputs_give_zero() {
        assert_eq!(one_minus_cosine(5.0, 5.0, 0.0, 3.0), 0.0);
        assert_eq!(one_minus_cosine(5.0, 5.0, -1.0, 3.0), 0.0);
        assert_eq!(one_minus_cosine(f64::NAN, 5.0, 2.0, 3.0), 0.0);
        assert_eq!(one_minus_cosine(6.0, 5.0, f64::INFINITY, 3.0), 0.0);
    }
}
