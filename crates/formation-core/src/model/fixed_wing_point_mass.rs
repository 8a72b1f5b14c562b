//! P0, section 1.1: the fixed-wing point mass `m v' = alpha + m eps + R F + d` with
//! `alpha = -D e_V`, `eps = -g e_z` (z up; P0 prints `+g`, see docs/papers.md) and
//! `D = q S (C_D0 + k_d C_L^2)`, `q = rho V^2 / 2`, `C_L = L / (q S)`.

use crate::error::{ParamError, positive};
use crate::math::{Mat3, Vec3, cst};
use crate::real::Real;

/// Airframe parameters of a fixed-wing point mass (P0 Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize), serde(deny_unknown_fields))]
pub struct FixedWingParams<T: Real> {
    /// mass `m_i` [kg]
    pub mass: T,
    /// wing area `S` [m^2]
    pub wing_area: T,
    /// zero-lift drag coefficient `C_D0` [-]
    pub cd0: T,
    /// induced-drag factor `k_d` [-]
    pub kd: T,
    /// air density `rho` [kg/m^3]
    #[cfg_attr(feature = "serde", serde(default = "default_air_density"))]
    pub air_density: T,
    /// gravity `g` [m/s^2]
    #[cfg_attr(feature = "serde", serde(default = "default_gravity"))]
    pub gravity: T,
}

#[cfg(feature = "serde")]
fn default_air_density<T: Real>() -> T {
    cst(1.225)
}

#[cfg(feature = "serde")]
fn default_gravity<T: Real>() -> T {
    cst(9.81)
}

impl<T: Real> Default for FixedWingParams<T> {
    /// P0 Table 1 for drone 1: `m = 205 kg`, `S = 1.37 m^2`, `C_D0 = 0.02`, `k_d = 0.1`.
    fn default() -> Self {
        Self {
            mass: cst(205.0),
            wing_area: cst(1.37),
            cd0: cst(0.02),
            kd: cst(0.1),
            air_density: cst(1.225),
            gravity: cst(9.81),
        }
    }
}

impl<T: Real> FixedWingParams<T> {
    /// Checks that every parameter is physical.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("mass", self.mass)?;
        positive("wing_area", self.wing_area)?;
        crate::error::non_negative("cd0", self.cd0)?;
        crate::error::non_negative("kd", self.kd)?;
        positive("air_density", self.air_density)?;
        crate::error::non_negative("gravity", self.gravity)?;
        Ok(())
    }

    /// Drag `D` [N] at airspeed `speed` [m/s] while producing lift `lift` [N].
    #[inline]
    pub fn drag(&self, speed: T, lift: T) -> T {
        let qs = cst::<T>(0.5) * self.air_density * speed * speed * self.wing_area;
        if qs <= T::zero() {
            return T::zero();
        }
        let cl = lift / qs;
        qs * (self.cd0 + self.kd * cl * cl)
    }

    /// `alpha + m eps` [N]: drag along `-e_V` and weight along `-e_z`.
    #[inline]
    pub fn known_force(&self, axes: &WindAxes<T>, lift: T) -> Vec3<T> {
        -axes.e_v * self.drag(axes.speed, lift) - Vec3::z() * (self.mass * self.gravity)
    }
}

/// The wind-axis frame of a velocity: `R = [e_V, e_chi, e_gamma]` (P0's `R_i`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindAxes<T: Real> {
    /// speed `V = |v|` [m/s]
    pub speed: T,
    /// unit vector along the velocity
    pub e_v: Vec3<T>,
    /// the rotation `R_i` (columns `e_V`, `e_chi`, `e_gamma`); `R^-1 = R^T`
    pub rotation: Mat3<T>,
}

/// The wind axes of `velocity`, computed without trigonometry; `None` below 1e-6 m/s.
///
/// `e_V = v/V`, `e_chi = (-v_y, v_x, 0)/V_h`, `e_gamma = e_V x e_chi`; in vertical flight
/// (`V_h = 0`) the heading axis is taken as `e_y`.
#[inline]
pub fn wind_axes<T: Real>(velocity: &Vec3<T>) -> Option<WindAxes<T>> {
    let speed = velocity.norm();
    if !speed.is_finite() || speed <= cst(1e-6) {
        return None;
    }
    let e_v = velocity / speed;
    let horizontal = (velocity.x * velocity.x + velocity.y * velocity.y).sqrt();
    let e_chi = if horizontal > speed * cst(1e-9) {
        Vec3::new(-velocity.y / horizontal, velocity.x / horizontal, T::zero())
    } else {
        Vec3::y()
    };
    let e_gamma = e_v.cross(&e_chi);
    Some(WindAxes { speed, e_v, rotation: Mat3::from_columns(&[e_v, e_chi, e_gamma]) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_axes_match_p0_matrix_from_angles() {
        let (v, chi, gamma) = (60.0_f64, 0.7_f64, -0.2_f64);
        let vel = Vec3::new(v * chi.cos() * gamma.cos(), v * chi.sin() * gamma.cos(), v * gamma.sin());
        let axes = wind_axes(&vel).unwrap();
        let (c, s, cg, sg) = (chi.cos(), chi.sin(), gamma.cos(), gamma.sin());
        let printed = Mat3::new(c * cg, -s, -sg * c, s * cg, c, -s * sg, sg, 0.0, cg);
        assert!((axes.rotation - printed).norm() < 1e-12);
        assert!((axes.rotation.transpose() * axes.rotation - Mat3::identity()).norm() < 1e-12);
    }

    #[test]
    fn p0_channel_equations_follow_from_the_compact_form() {
        // V' = (T - D)/m - g sin(gamma): the e_V component of the compact model
        let p = FixedWingParams::<f64>::default();
        let (v, gamma) = (55.0_f64, 0.1_f64);
        let vel = Vec3::new(v * gamma.cos(), 0.0, v * gamma.sin());
        let axes = wind_axes(&vel).unwrap();
        let f = Vec3::new(300.0, 0.0, 1900.0);
        let accel = (p.known_force(&axes, 1900.0) + axes.rotation * f) / p.mass;
        let v_dot = accel.dot(&axes.e_v);
        let expected = (300.0 - p.drag(v, 1900.0)) / p.mass - p.gravity * gamma.sin();
        assert!((v_dot - expected).abs() < 1e-12);
        // gamma' = (L cos(phi) - m g cos(gamma)) / (m V)
        let gamma_dot = accel.dot(&axes.rotation.column(2).into_owned()) / v;
        let expected = (1900.0 - p.mass * p.gravity * gamma.cos()) / (p.mass * v);
        assert!((gamma_dot - expected).abs() < 1e-12);
    }

    #[test]
    fn standing_still_has_no_wind_axes() {
        assert!(wind_axes(&Vec3::<f32>::zeros()).is_none());
        assert!(wind_axes(&Vec3::new(0.0_f32, 0.0, 30.0)).is_some());
    }
}
