//! P1, section 2.1 and Table 1: the kinematic fixed-wing model with first-order lags on
//! `(V, chi, gamma)` and its operational limits, and the inversion of those lags that turns a
//! desired inertial acceleration into the commands `u = [V^c, chi^c, gamma^c]`.
//!
//! Frame: x, y horizontal, z up (P1's `h`); `chi` from x towards y, `gamma` positive climbing.

use crate::error::{ParamError, positive};
use crate::math::{Vec3, clamp, cst};
use crate::real::Real;

/// P1 section 2.1 lags and Table 1 limits.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct KinematicLimits<T: Real> {
    /// speed lag `k_V` [1/s]
    pub k_speed: T,
    /// heading lag `k_chi` [1/s]
    pub k_heading: T,
    /// flight-path lag `k_gamma` [1/s]
    pub k_path: T,
    /// `V_min` [m/s]
    pub min_speed: T,
    /// `V_max` [m/s]
    pub max_speed: T,
    /// `a_max`, bound on `|dV/dt|` [m/s^2]
    pub max_acceleration: T,
    /// `gamma_min` [rad]
    pub min_path_angle: T,
    /// `gamma_max` [rad]
    pub max_path_angle: T,
    /// `omega_max`, bound on `|dchi/dt|` and `|dgamma/dt|` [rad/s]
    pub max_rate: T,
}

impl<T: Real> Default for KinematicLimits<T> {
    /// P1 section 5.1.
    fn default() -> Self {
        Self {
            k_speed: T::one(),
            k_heading: cst(0.6),
            k_path: cst(0.8),
            min_speed: cst(20.0),
            max_speed: cst(50.0),
            max_acceleration: cst(7.0),
            min_path_angle: -T::frac_pi_4(),
            max_path_angle: T::frac_pi_4(),
            max_rate: cst(0.2),
        }
    }
}

/// The commands for one desired acceleration, and what the limits leave of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicCommand<T: Real> {
    /// `[V^c, chi^c, gamma^c]` [m/s, rad, rad]
    pub command: Vec3<T>,
    /// the inertial acceleration the limited command realises (to first order) [m/s^2]
    pub realised: Vec3<T>,
    /// some limit cut the request
    pub saturated: bool,
}

/// `a` wrapped to `[-pi, pi]` (P1 section 2.1: headings are angles). A finite `a` too large
/// for `a - 2 pi round(a / 2 pi)` to be exact (its spacing exceeds a turn, so it names no
/// direction) gives 0; a result a rounding past `+-pi` is turned once more; NaN stays NaN.
pub fn wrap_angle<T: Real>(a: T) -> T {
    let r = a - T::two_pi() * (a / T::two_pi()).round();
    if r.abs() <= T::pi() {
        return r;
    }
    if r.abs() > T::two_pi() {
        return T::zero();
    }
    // one turn back: the same angle, inside the range (NaN stays NaN)
    r - T::two_pi() * r.signum()
}

/// Inertial velocity of `(V, chi, gamma)` (P1 section 2.1, first three rows).
pub fn velocity_of<T: Real>(speed: T, heading: T, path: T) -> Vec3<T> {
    Vec3::new(speed * path.cos() * heading.cos(), speed * path.cos() * heading.sin(), speed * path.sin())
}

/// Path frame of `(chi, gamma)`: tangent, horizontal left normal, upward normal.
pub fn path_frame<T: Real>(heading: T, path: T) -> [Vec3<T>; 3] {
    let (sc, cc) = (heading.sin(), heading.cos());
    let (sg, cg) = (path.sin(), path.cos());
    [Vec3::new(cg * cc, cg * sc, sg), Vec3::new(-sc, cc, T::zero()), Vec3::new(-sg * cc, -sg * sc, cg)]
}

impl<T: Real> KinematicLimits<T> {
    /// Checks every lag and limit (`V_min < V_max`, `gamma_min < gamma_max`, all lags positive).
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("k_speed", self.k_speed)?;
        positive("k_heading", self.k_heading)?;
        positive("k_path", self.k_path)?;
        positive("min_speed", self.min_speed)?;
        positive("max_speed", self.max_speed)?;
        positive("max_acceleration", self.max_acceleration)?;
        positive("max_rate", self.max_rate)?;
        if self.min_speed >= self.max_speed {
            return Err(ParamError::NotBelow { name: "min_speed", other: "max_speed" });
        }
        let half_pi = T::frac_pi_2();
        if !(self.min_path_angle > -half_pi
            && self.min_path_angle < self.max_path_angle
            && self.max_path_angle < half_pi)
        {
            return Err(ParamError::NotBelow {
                name: "min_path_angle",
                other: "max_path_angle (both within (-pi/2, pi/2))",
            });
        }
        Ok(())
    }

    /// The commands that make the lags produce the acceleration `a` (inertial) from
    /// `(V, chi, gamma)`: `V^c = V + a_t/k_V`, `chi^c = chi + a_n/(V cos(gamma) k_chi)`,
    /// `gamma^c = gamma + a_b/(V k_gamma)`, each rate clamped to Table 1 first.
    pub fn command_for(&self, speed: T, heading: T, path: T, a: &Vec3<T>) -> KinematicCommand<T> {
        let [t, n, b] = path_frame(heading, path);
        let speed = clamp(speed, self.min_speed, self.max_speed);
        let (a_t, a_n, a_b) = (t.dot(a), n.dot(a), b.dot(a));
        let mut saturated = false;
        let mut lim = |x: T, lo: T, hi: T| {
            let y = clamp(x, lo, hi);
            saturated |= y != x;
            y
        };
        let v_dot = lim(a_t, -self.max_acceleration, self.max_acceleration);
        let chi_dot = lim(a_n / (speed * path.cos()), -self.max_rate, self.max_rate);
        let gamma_dot = lim(a_b / speed, -self.max_rate, self.max_rate);
        let v_c = lim(speed + v_dot / self.k_speed, self.min_speed, self.max_speed);
        let gamma_c = lim(path + gamma_dot / self.k_path, self.min_path_angle, self.max_path_angle);
        let chi_c = wrap_angle(heading + chi_dot / self.k_heading);
        let realised_v = (v_c - speed) * self.k_speed;
        let realised_g = (gamma_c - path) * self.k_path;
        let realised = t * realised_v + n * (speed * path.cos() * chi_dot) + b * (speed * realised_g);
        KinematicCommand { command: Vec3::new(v_c, chi_c, gamma_c), realised, saturated }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_requests_are_realised_exactly() {
        let l = KinematicLimits::<f64>::default();
        let a = Vec3::new(0.5, 0.3, -0.2);
        let c = l.command_for(30.0, 0.4, 0.1, &a);
        assert!(!c.saturated);
        assert!((c.realised - a).norm() < 1e-9, "{:?}", c.realised);
    }

    #[test]
    fn large_requests_are_cut_to_table_1() {
        let l = KinematicLimits::<f32>::default();
        let c = l.command_for(49.0, 0.0, 0.0, &Vec3::new(100.0, 100.0, 100.0));
        assert!(c.saturated);
        assert!(c.command.x <= 50.0 && c.command.z <= core::f32::consts::FRAC_PI_4);
        assert!((c.command.y * 0.6 - 0.2).abs() < 1e-5);
    }

    #[test]
    fn v_min_not_below_v_max_is_refused() {
        let l = KinematicLimits::<f64> { min_speed: 50.0, ..Default::default() };
        assert!(matches!(l.validate(), Err(ParamError::NotBelow { name: "min_speed", .. })));
        let l = KinematicLimits::<f64> { k_heading: 0.0, ..Default::default() };
        assert_eq!(l.validate(), Err(ParamError::NotPositive { name: "k_heading" }));
        assert!(KinematicLimits::<f64>::default().validate().is_ok());
    }

    #[test]
    fn huge_angles_wrap_into_minus_pi_pi() {
        // the controller_tick fuzz target: a finite heading of 5.6e141 rad gave a P1 heading
        // command of 6.8e125 rad (docs/fuzzing.md)
        for a in [5.595_045_655_437_669_7e141, -3.8e267, 1.0e17, f64::MAX, -f64::MAX] {
            let w = wrap_angle(a);
            assert!(w.abs() <= core::f64::consts::PI, "wrap_angle({a}) = {w}");
        }
        assert!(wrap_angle(3.0e38_f32).abs() <= core::f32::consts::PI);
        assert!(wrap_angle(f64::NAN).is_nan());
    }

    #[test]
    fn angles_wrap_into_minus_pi_pi() {
        assert!((wrap_angle(3.0 * core::f64::consts::PI / 2.0) + core::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((wrap_angle(0.3_f64) - 0.3).abs() < 1e-12);
    }
}
