//! Time profiles of a 3-vector: the shapes of force disturbances and wind gusts.

use nalgebra::Vector3;

use crate::gust::one_minus_cosine;
pub use crate::scenario::vector_profile::VectorProfile;

impl VectorProfile {
    /// The value at time `t` [s].
    pub fn value(&self, t: f64) -> Vector3<f64> {
        match self {
            Self::Constant { value } => Vector3::from(*value),
            Self::Sinusoid { amplitude, frequency, phase, offset } => {
                Vector3::from_fn(|k, _| amplitude[k] * (frequency[k] * t + phase[k]).sin() + offset[k])
            }
            Self::OneMinusCosine { start, duration, amplitude } => {
                Vector3::from_fn(|k, _| one_minus_cosine(t, *start, *duration, amplitude[k]))
            }
            Self::Step { time, before, after } => Vector3::from(if t < *time { *before } else { *after }),
        }
    }

    /// True when the profile is zero at every time (lets the runtime drop it).
    pub fn is_identically_zero(&self) -> bool {
        let zero = |v: &[f64; 3]| v.iter().all(|&x| x == 0.0);
        match self {
            Self::Constant { value } => zero(value),
            Self::Sinusoid { amplitude, offset, .. } => zero(amplitude) && zero(offset),
            Self::OneMinusCosine { amplitude, .. } => zero(amplitude),
            Self::Step { before, after, .. } => zero(before) && zero(after),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    fn close(a: Vector3<f64>, b: [f64; 3]) -> bool {
        (a - Vector3::from(b)).norm() < 1e-12
    }

    #[test]
    fn constant_is_the_same_at_all_times() {
        let p = VectorProfile::Constant { value: [1.0, -2.0, 3.0] };
        for t in [-5.0, 0.0, 1e6] {
            assert!(close(p.value(t), [1.0, -2.0, 3.0]));
        }
    }

    #[test]
    fn sinusoid_expresses_p1_disturbance() {
        // P1, robustness test: d_i = [0.3 sin t, 0.03 cos 2t, 0.01 cos t]
        let p = VectorProfile::Sinusoid {
            amplitude: [0.3, 0.03, 0.01],
            frequency: [1.0, 2.0, 1.0],
            phase: [0.0, FRAC_PI_2, FRAC_PI_2],
            offset: [0.0; 3],
        };
        for t in [0.0, 0.4, 1.0, 2.5, 10.0, 123.4] {
            let expected = [0.3 * f64::sin(t), 0.03 * f64::cos(2.0 * t), 0.01 * f64::cos(t)];
            assert!(close(p.value(t), expected), "t = {t}");
        }
    }

    #[test]
    fn sinusoid_adds_its_offset() {
        let p = VectorProfile::Sinusoid {
            amplitude: [2.0, 0.0, 0.0],
            frequency: [FRAC_PI_2, 0.0, 0.0],
            phase: [0.0; 3],
            offset: [1.0, 5.0, -1.0],
        };
        assert!(close(p.value(1.0), [3.0, 5.0, -1.0]));
    }

    #[test]
    fn one_minus_cosine_peaks_mid_gust_and_vanishes_outside() {
        let p = VectorProfile::OneMinusCosine { start: 2.0, duration: 4.0, amplitude: [1.0, 0.0, -3.0] };
        assert!(close(p.value(4.0), [1.0, 0.0, -3.0]));
        assert!(close(p.value(3.0), [0.5, 0.0, -1.5]));
        for t in [0.0, 1.999, 2.0, 6.0, 6.001, 50.0] {
            assert!(p.value(t).norm() < 1e-12, "t = {t}");
        }
    }

    #[test]
    fn step_switches_at_its_time() {
        let p = VectorProfile::Step { time: 3.0, before: [1.0, 1.0, 1.0], after: [0.0, 2.0, 0.0] };
        assert!(close(p.value(2.999), [1.0, 1.0, 1.0]));
        assert!(close(p.value(3.0), [0.0, 2.0, 0.0]));
        assert!(close(p.value(9.0), [0.0, 2.0, 0.0]));
    }

    #[test]
    fn zero_profiles_are_recognised() {
        assert!(VectorProfile::Constant { value: [0.0; 3] }.is_identically_zero());
        assert!(
            VectorProfile::Sinusoid { amplitude: [0.0; 3], frequency: [1.0; 3], phase: [1.0; 3], offset: [0.0; 3] }
                .is_identically_zero()
        );
        assert!(!VectorProfile::Step { time: 1.0, before: [0.0; 3], after: [0.0, 0.0, 1.0] }.is_identically_zero());
    }
}
