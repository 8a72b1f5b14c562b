//! P3 section 4: the uncooperative target, `p_T'' = u_T(t)` with
//! `u_T = A o sin(w t + phase)` per axis (scenario 2: `A = [0.2, 0.2, 0.01]`, `w = [0.05 pi, 0.05 pi, 0.2 pi]`,
//! phase `[0, pi/2, 0]`) or a constant velocity (scenario 1), in closed form.

use formation_core::Vec3;

pub use crate::scenario::target_config::TargetConfig;

/// The target's state at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetState {
    /// `p_T` [m]
    pub position: Vec3<f64>,
    /// `V_T` [m/s]
    pub velocity: Vec3<f64>,
    /// `u_T` [m/s^2]
    pub acceleration: Vec3<f64>,
}

impl TargetConfig {
    /// The target's exact state at time `t` [s].
    pub fn at(&self, t: f64) -> TargetState {
        let mut s = TargetState { position: Vec3::zeros(), velocity: Vec3::zeros(), acceleration: Vec3::zeros() };
        for k in 0..3 {
            let (a, w, ph) = (self.amplitude[k], self.angular_frequency[k], self.phase[k]);
            let (p0, v0) = (self.position[k], self.velocity[k]);
            if w == 0.0 {
                let u = a * ph.sin();
                s.acceleration[k] = u;
                s.velocity[k] = v0 + u * t;
                s.position[k] = p0 + v0 * t + 0.5 * u * t * t;
            } else {
                s.acceleration[k] = a * (w * t + ph).sin();
                s.velocity[k] = v0 + a / w * (ph.cos() - (w * t + ph).cos());
                s.position[k] = p0 + v0 * t + a / w * (t * ph.cos() - ((w * t + ph).sin() - ph.sin()) / w);
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_is_consistent_with_its_derivatives() {
        let c = TargetConfig {
            position: [0.0, 0.0, 500.0],
            velocity: [65.0, 0.0, 0.0],
            amplitude: [0.2, 0.2, 0.01],
            angular_frequency: [0.05 * std::f64::consts::PI, 0.05 * std::f64::consts::PI, 0.2 * std::f64::consts::PI],
            phase: [0.0, std::f64::consts::FRAC_PI_2, 0.0],
        };
        let h = 1e-4;
        for t in [0.0, 3.0, 17.5] {
            let (m, s, p) = (c.at(t - h), c.at(t), c.at(t + h));
            assert!(((p.position - m.position) / (2.0 * h) - s.velocity).norm() < 1e-6);
            assert!(((p.velocity - m.velocity) / (2.0 * h) - s.acceleration).norm() < 1e-6);
        }
        assert_eq!(c.at(0.0).position, Vec3::new(0.0, 0.0, 500.0));
        assert!((c.at(0.0).acceleration.y - 0.2).abs() < 1e-12, "0.2 cos(0) on y");
    }
}
