//! P3 eq. (1) with eq. (38): the fixed-wing point mass driven by thrust `T`, load factor `n` and
//! bank `phi`, integrated in Cartesian form `p' = v`,
//! `m v' = (T - D(V, n)) e_V + m g n (sin(phi) e_psi + cos(phi) e_gamma) - m g e_z + d`.
//!
//! The input bounds of section 4 are enforced here, whatever the controller asks; the speed
//! and flight-path-angle bounds cannot be enforced by a point mass and are counted by the P3
//! metrics (`metrics::fencing`). Wind is refused at validation (drag acts along the inertial
//! velocity, as in the paper).

use formation_core::model::ThrustLoadBankModel;
use formation_core::{Actuation, OwnState, Vec3};

use super::AgentModel;
use super::swarm::{fixed_wing_own_state, point_mass_derivative, point_mass_state};

/// One P3 aircraft.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedWingLoadFactor {
    /// airframe and input bounds
    pub model: ThrustLoadBankModel<f64>,
    /// initial position [m]
    pub position: Vec3<f64>,
    /// initial velocity [m/s]
    pub velocity: Vec3<f64>,
    /// below this speed the point-mass model is meaningless and the run stops [m/s]
    pub stall_speed: f64,
    /// above this speed the run is taken as diverged [m/s]
    pub max_speed: f64,
}

impl FixedWingLoadFactor {
    /// The input as the airframe realises it: `[T, n, phi]` clamped to the bounds; other kinds
    /// (refused at validation) give idle thrust in level flight.
    pub fn realised(&self, input: &Actuation<f64>) -> Vec3<f64> {
        let l = &self.model.limits;
        match input {
            Actuation::ThrustLoadBank(u) if u.iter().all(|x| x.is_finite()) => Vec3::new(
                u.x.clamp(l.thrust[0], l.thrust[1]),
                u.y.clamp(l.load_factor[0], l.load_factor[1]),
                u.z.clamp(-l.bank, l.bank),
            ),
            _ => Vec3::new(l.thrust[0], 1.0_f64.clamp(l.load_factor[0], l.load_factor[1]), 0.0),
        }
    }
}

impl AgentModel for FixedWingLoadFactor {
    const STATE_LEN: usize = 6;
    const NAME: &'static str = "fixed_wing_load_factor";
    const ATTITUDE: super::AttitudeAngles = super::AttitudeAngles::Path;

    fn initial_state(&self) -> Vec<f64> {
        point_mass_state(&self.position, &self.velocity)
    }

    fn derivative(&self, x: &[f64], input: &Actuation<f64>, force: Vec3<f64>, _wind: Vec3<f64>, dx: &mut [f64]) {
        let v = Vec3::new(x[3], x[4], x[5]);
        let a = self.model.acceleration(&self.realised(input), &v) + force / self.model.airframe.mass;
        point_mass_derivative(x, &a, dx);
    }

    fn own_state(&self, x: &[f64]) -> OwnState<f64> {
        fixed_wing_own_state(x)
    }

    /// `v` of `x = [p, v]`, without the heading and path angle `own_state` adds.
    fn velocity(&self, x: &[f64]) -> Vec3<f64> {
        Vec3::new(x[3], x[4], x[5])
    }

    fn unknown_force(&self, _x: &[f64], _input: &Actuation<f64>, force: Vec3<f64>, _wind: Vec3<f64>) -> Vec3<f64> {
        force
    }

    fn fault(&self, x: &[f64]) -> Option<String> {
        super::fixed_wing_point_mass::speed_fault(x, self.stall_speed, self.max_speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn aircraft() -> FixedWingLoadFactor {
        FixedWingLoadFactor {
            model: ThrustLoadBankModel::p3(),
            position: Vec3::zeros(),
            velocity: Vec3::new(65.0, 0.0, 0.0),
            stall_speed: 20.0,
            max_speed: 200.0,
        }
    }

    #[test]
    fn trim_holds_level_flight_and_bounds_are_enforced() {
        let a = aircraft();
        let trim = Vec3::new(a.model.drag(65.0, 1.0), 1.0, 0.0);
        let mut dx = [0.0; 6];
        a.derivative(&a.initial_state(), &Actuation::ThrustLoadBank(trim), Vec3::zeros(), Vec3::zeros(), &mut dx);
        assert!(dx[3..].iter().all(|v| v.abs() < 1e-12), "{dx:?}");
        let over = a.realised(&Actuation::ThrustLoadBank(Vec3::new(500.0, 9.0, 3.0)));
        assert_eq!(over, Vec3::new(125.0, 2.0, 80.0_f64.to_radians()));
        let idle = a.realised(&Actuation::Force(Vec3::x()));
        assert_eq!(idle, Vec3::new(10.0, 1.0, 0.0));
    }

    #[test]
    fn a_banked_turn_turns_towards_the_bank() {
        let a = aircraft();
        let mut dx = [0.0; 6];
        let u = Actuation::ThrustLoadBank(Vec3::new(60.0, 1.5, 0.8));
        a.derivative(&a.initial_state(), &u, Vec3::zeros(), Vec3::zeros(), &mut dx);
        assert!(dx[4] > 0.0, "positive bank turns left (towards +y) when flying along +x");
    }
}
