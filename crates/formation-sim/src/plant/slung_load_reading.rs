//! P2: what the slung-load plant knows at one instant and the controllers do not: the load's
//! state, every cable's tension (negative: the cable would go slack), and the parts of each
//! drone's unmodelled force (cable, wind gust, actuator fault) the extended disturbance
//! observer lumps into one estimate (P2 section 2.3.3), with the downwash on the load.

use formation_core::{Actuation, Vec3};

use super::Environment;
use super::quadrotor::body_z;
use super::quadrotor_slung_load::QuadrotorSlungLoad;

const D: usize = 12;

/// One instant of the load and its cables.
#[derive(Clone, Debug, PartialEq)]
pub struct SlungLoadReading {
    /// load position [m]
    pub load_position: Vec3<f64>,
    /// load velocity [m/s]
    pub load_velocity: Vec3<f64>,
    /// per cable: tension [N] (negative: slack, the rigid model pushes)
    pub tensions: Vec<f64>,
    /// per cable: `|zeta_i - zeta_l|` [m]
    pub cable_lengths: Vec<f64>,
    /// per drone: the cable's force on it [N]
    pub cable_forces: Vec<Vec3<f64>>,
    /// the wind gust force on each drone [N] (the same on all)
    pub wind: Vec3<f64>,
    /// per drone: what the actuator fault and the saturation add to the nominal thrust (`(U1_real - lim tanh(U1/lim)) b_z`) [N]
    pub fault_forces: Vec<Vec3<f64>>,
    /// the downwash force on the load [N]
    pub downwash: Vec3<f64>,
}

impl QuadrotorSlungLoad {
    /// The reading at `(t, x)` with the drones' `inputs` held.
    pub fn reading<E: Environment>(&self, t: f64, x: &[f64], inputs: &[Actuation<f64>], env: &E) -> SlungLoadReading {
        let n = self.drones.len().min(inputs.len());
        let (cables, cable_forces) = self.cables_and_forces(t, x, inputs, env);
        let (load_position, load_velocity) = self.load_state(x);
        let c = &self.config;
        let fault_forces = (0..n)
            .map(|i| {
                let xi = &x[i * D..(i + 1) * D];
                let nominal = match inputs[i] {
                    Actuation::ThrustTorque { thrust, .. } => c.input_limits[0] * (thrust / c.input_limits[0]).tanh(),
                    _ => 0.0,
                };
                body_z(xi[6], xi[7], xi[8]) * (self.realised(t, &inputs[i])[0] - nominal)
            })
            .collect();
        SlungLoadReading {
            load_position,
            load_velocity,
            tensions: cables.iter().map(|c| c.tension).collect(),
            cable_lengths: cables.iter().map(|c| c.length).collect(),
            cable_forces,
            wind: self.wind(t),
            fault_forces,
            downwash: self.downwash(x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{CalmAir, Plant};
    use crate::scenario::{PlantConfig, Scenario};

    fn p2() -> (QuadrotorSlungLoad, Scenario) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/p2_slung_load_transport.toml");
        let s = Scenario::from_file(path).expect("the shipped P2 scenario loads");
        let PlantConfig::QuadrotorSlungLoad(c) = &s.plant else { panic!("P2 has the slung-load plant") };
        let drones = s
            .agents
            .iter()
            .map(|a| crate::plant::quadrotor_slung_load::SlungDrone {
                mass: a.mass,
                position: a.initial_position(),
                velocity: a.initial_velocity(),
            })
            .collect();
        (QuadrotorSlungLoad::new((**c).clone(), drones), s)
    }

    #[test]
    fn hovering_drones_hold_the_load_on_taut_cables_and_the_parts_add_up_to_the_truth() {
        let (plant, s) = p2();
        let x = plant.initial_state();
        let hover = 9.81 * (1.8 + 0.6 / 4.0) / (2.598076211353316 / 3.0);
        let inputs = vec![Actuation::ThrustTorque { thrust: hover, torque: Vec3::zeros() }; s.agents.len()];
        // after the fault, so that the fault force is not zero
        let t = 45.0;
        let r = plant.reading(t, &x, &inputs, &CalmAir);
        assert_eq!(r.tensions.len(), 4);
        assert!(r.tensions.iter().all(|f| *f > 0.0), "taut cables: {:?}", r.tensions);
        assert!(r.cable_lengths.iter().all(|l| (l - 3.0).abs() < 1e-9));
        assert_eq!(r.load_position, Vec3::new(0.0, 0.0, 2.0));
        assert!(r.fault_forces.iter().all(|f| f.norm() > 0.1), "the fault is on at 45 s: {:?}", r.fault_forces);
        for i in 0..4 {
            let sum = r.cable_forces[i] + r.wind + r.fault_forces[i];
            let truth = plant.true_disturbance(t, &x, &inputs, &CalmAir, i);
            assert!((sum - truth).norm() < 1e-9, "drone {i}: parts {sum:?} truth {truth:?}");
        }
    }
}
