//! P0, section 1.1: the fixed-wing point mass, integrated in Cartesian form
//! `p' = v`, `m v' = -D(v_a, L) v_a/|v_a| - m g e_z + R(v) F + d`, which is P0's
//! `(V, chi, gamma)` model without its singularity at `cos(gamma) = 0`.
//!
//! The input `F = [T, L sin(phi), L cos(phi)]` acts in the wind-axis frame of the
//! velocity (P0's `R_i`); drag acts along the air-relative velocity `v_a = v - w`, so the
//! wind enters as the difference between the drag at `v_a` and the drag at `v` that the
//! on-board model assumes.

use formation_core::model::{FixedWingParams, wind_axes};
use formation_core::{Actuation, OwnState, Vec3};

use super::AgentModel;
use super::swarm::{fixed_wing_own_state, point_mass_derivative, point_mass_state};

/// One fixed-wing aircraft.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedWingPointMass {
    /// airframe (its mass included)
    pub airframe: FixedWingParams<f64>,
    /// initial position [m]
    pub position: Vec3<f64>,
    /// initial velocity [m/s]
    pub velocity: Vec3<f64>,
    /// below this airspeed the point-mass model is meaningless and the run stops [m/s]
    pub min_speed: f64,
    /// above this speed the run is taken as diverged [m/s]
    pub max_speed: f64,
}

impl FixedWingPointMass {
    /// Drag force vector [N] at air-relative velocity `v_air` with lift `lift` [N].
    fn drag_force(&self, v_air: &Vec3<f64>, lift: f64) -> Vec3<f64> {
        let speed = v_air.norm();
        if speed <= 0.0 {
            return Vec3::zeros();
        }
        -v_air * (self.airframe.drag(speed, lift) / speed)
    }

    /// The inertial force of the input at velocity `v`, and the lift it carries.
    fn input_force(v: &Vec3<f64>, input: &Actuation<f64>) -> (Vec3<f64>, f64) {
        match input {
            Actuation::WindAxisForce(f) => match wind_axes(v) {
                Some(axes) => (axes.rotation * f, (f.y * f.y + f.z * f.z).sqrt()),
                None => (Vec3::zeros(), 0.0),
            },
            Actuation::Force(f) => (*f, 0.0),
            // refused at validation for this plant
            Actuation::SpeedHeadingPath(_) | Actuation::ThrustTorque { .. } => (Vec3::zeros(), 0.0),
            // P3's inputs go to `plant::fixed_wing_load_factor`, which converts them first
            Actuation::ThrustLoadBank(_) => (Vec3::zeros(), 0.0),
        }
    }
}

impl AgentModel for FixedWingPointMass {
    const STATE_LEN: usize = 6;
    const NAME: &'static str = "fixed_wing_point_mass";
    const ATTITUDE: super::AttitudeAngles = super::AttitudeAngles::Path;

    fn initial_state(&self) -> Vec<f64> {
        point_mass_state(&self.position, &self.velocity)
    }

    fn derivative(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>, wind: Vec3<f64>, dx: &mut [f64]) {
        let v = Vec3::new(x[3], x[4], x[5]);
        let (input_force, lift) = Self::input_force(&v, input);
        let m = self.airframe.mass;
        let weight = Vec3::new(0.0, 0.0, -m * self.airframe.gravity);
        let a = (self.drag_force(&(v - wind), lift) + weight + input_force + force) / m;
        point_mass_derivative(x, &a, dx);
    }

    fn own_state(&self, x: &[f64]) -> OwnState<f64> {
        fixed_wing_own_state(x)
    }

    /// `v` of `x = [p, v]`, without the heading and path angle `own_state` adds.
    fn velocity(&self, x: &[f64]) -> Vec3<f64> {
        Vec3::new(x[3], x[4], x[5])
    }

    fn unknown_force(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>, wind: Vec3<f64>) -> Vec3<f64> {
        let v = Vec3::new(x[3], x[4], x[5]);
        let (_, lift) = Self::input_force(&v, input);
        force + self.drag_force(&(v - wind), lift) - self.drag_force(&v, lift)
    }

    fn fault(&self, x: &[f64]) -> Option<String> {
        speed_fault(x, self.min_speed, self.max_speed)
    }
}

/// The fault of a fixed-wing point mass whose speed (state `x[3..6]`) left `[min, max]` [m/s]:
/// below `min` the model stalls, above `max` the run has diverged.
pub(crate) fn speed_fault(x: &[f64], min: f64, max: f64) -> Option<String> {
    let speed = Vec3::new(x[3], x[4], x[5]).norm();
    if speed < min {
        Some(format!("airspeed {speed:.2} m/s fell below {min} m/s: the point-mass model stalls"))
    } else if speed > max {
        Some(format!("speed {speed:.1} m/s exceeds {max} m/s: the run diverged"))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn aircraft() -> FixedWingPointMass {
        FixedWingPointMass {
            airframe: FixedWingParams::default(),
            position: Vec3::zeros(),
            velocity: Vec3::new(60.0, 0.0, 0.0),
            min_speed: 5.0,
            max_speed: 500.0,
        }
    }

    #[test]
    fn trim_input_holds_level_flight() {
        let a = aircraft();
        let p = a.airframe;
        let lift = p.mass * p.gravity;
        let f = Vec3::new(p.drag(60.0, lift), 0.0, lift);
        let mut dx = [0.0; 6];
        a.derivative(&a.initial_state(), &Actuation::WindAxisForce(f), Vec3::zeros(), Vec3::zeros(), &mut dx);
        assert!(dx[3..].iter().all(|v| v.abs() < 1e-12), "{dx:?}");
    }

    #[test]
    fn headwind_is_an_unknown_drag_force_against_the_motion() {
        // fast enough for parasitic drag to dominate (below ~80 m/s a headwind lowers the
        // induced drag of this airframe more than it raises the parasitic drag)
        let a = FixedWingPointMass { velocity: Vec3::new(150.0, 0.0, 0.0), ..aircraft() };
        let input = Actuation::WindAxisForce(Vec3::new(0.0, 0.0, 2000.0));
        let d = a.unknown_force(&a.initial_state(), &input, Vec3::zeros(), Vec3::new(-5.0, 0.0, 0.0));
        assert!(d.x < 0.0 && d.y.abs() < 1e-12 && d.z.abs() < 1e-12);
        let calm = a.unknown_force(&a.initial_state(), &input, Vec3::new(1.0, 2.0, 3.0), Vec3::zeros());
        assert_eq!(calm, Vec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn own_state_reports_heading_and_path_angle() {
        let a = aircraft();
        let s = a.own_state(&[0.0, 0.0, 0.0, 0.0, 30.0, 30.0]);
        assert!((s.attitude.z - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((s.attitude.y - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        assert!(a.fault(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]).is_some());
    }
}
