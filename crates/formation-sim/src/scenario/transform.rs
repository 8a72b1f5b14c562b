//! The same world seen differently: a scenario turned about the vertical axis, translated,
//! or with its drones relabelled. Every vector-valued key of the scenario moves with the
//! world (agents, formation offsets, leader, target, obstacles, disturbance forces, wind,
//! P0's `xi(0)`, P2's load and P4's reference centre and heading); a key whose law holds a
//! fixed axis of the world, so that no scenario of the same kind can express the turned
//! world, is refused by name ([`TransformError`]) rather than left unturned.
//!
//! A physically invariant law gives the same metrics on the transformed scenario up to
//! rounding (docs/scenarios.md, "Invariance").

use formation_core::Vec3;
use nalgebra::{Rotation3, UnitQuaternion};

use super::agent_selector::AgentSelector;
use super::disturbance_config::ForceDisturbance;
use super::fault_config::FaultConfig;
use super::topology_config::{Edge, TopologyConfig};
use super::vector_profile::VectorProfile;
use super::{ControllerConfig, PlantConfig, Scenario};

/// A transform the scenario's own keys cannot express.
#[derive(Clone, Debug, PartialEq)]
pub struct TransformError {
    /// the key that holds a fixed axis (`target.amplitude`, `disturbance.wind.turbulence`)
    pub key: String,
    /// why it cannot follow the transform
    pub reason: String,
}

impl std::fmt::Display for TransformError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}` cannot follow the transform: {}", self.key, self.reason)
    }
}

impl std::error::Error for TransformError {}

fn refuse(key: &str, reason: &str) -> TransformError {
    TransformError { key: key.to_string(), reason: reason.to_string() }
}

/// Amplitudes, angular frequencies and phases of a per-axis sinusoid.
type PerAxisSinusoid = ([f64; 3], [f64; 3], [f64; 3]);

/// A turn about the vertical axis by `degrees` (x towards y), exact at multiples of 90.
#[derive(Clone, Copy, Debug)]
struct Turn {
    degrees: f64,
    cos: f64,
    sin: f64,
}

/// Quarter turns are applied with exact cosines and sines.
const QUARTER_TURN_DEG: f64 = 90.0;

impl Turn {
    fn new(degrees: f64) -> Self {
        let quarters = degrees / QUARTER_TURN_DEG;
        let (cos, sin) = if quarters.fract() == 0.0 {
            match quarters.rem_euclid(4.0) as u8 {
                0 => (1.0, 0.0),
                1 => (0.0, 1.0),
                2 => (-1.0, 0.0),
                _ => (0.0, -1.0),
            }
        } else {
            let a = degrees.to_radians();
            (a.cos(), a.sin())
        };
        Self { degrees, cos, sin }
    }

    fn is_identity(&self) -> bool {
        self.cos == 1.0 && self.sin == 0.0
    }

    fn is_quarter(&self) -> bool {
        self.cos == 0.0 || self.sin == 0.0
    }

    fn vector(&self, v: [f64; 3]) -> [f64; 3] {
        [self.cos * v[0] - self.sin * v[1], self.sin * v[0] + self.cos * v[1], v[2]]
    }

    /// A per-axis quantity that does not rotate (variances, periods) under a quarter turn:
    /// its x and y entries swap at odd quarters.
    fn axes(&self, v: [f64; 3]) -> [f64; 3] {
        if self.sin == 0.0 { v } else { [v[1], v[0], v[2]] }
    }

    fn heading(&self, deg: f64) -> f64 {
        deg + self.degrees
    }

    /// An axis-angle vector of a frame, turned with the world.
    fn axis_angle(&self, v: [f64; 3]) -> [f64; 3] {
        let turn = UnitQuaternion::from_rotation_matrix(&Rotation3::from_axis_angle(
            &nalgebra::Vector3::z_axis(),
            self.degrees.to_radians(),
        ));
        let turned = turn * UnitQuaternion::from_scaled_axis(nalgebra::Vector3::from(v));
        let a = turned.scaled_axis();
        [a.x, a.y, a.z]
    }

    /// A per-axis sinusoid `A_k sin(w_k t + phi_k)` turned: the amplitudes rotate as a vector
    /// when x and y share the frequency and phase, or swap (with signs) at quarter turns.
    fn per_axis_sinusoid(
        &self,
        key: &str,
        amplitude: [f64; 3],
        frequency: [f64; 3],
        phase: [f64; 3],
    ) -> Result<PerAxisSinusoid, TransformError> {
        let shared = frequency[0] == frequency[1] && phase[0] == phase[1];
        if shared || amplitude[0] == 0.0 && amplitude[1] == 0.0 {
            return Ok((self.vector(amplitude), frequency, phase));
        }
        if self.is_quarter() {
            return Ok((self.vector(amplitude), self.axes(frequency), self.axes(phase)));
        }
        Err(refuse(key, "x and y follow different sinusoids: a turned world needs their sum on each axis"))
    }
}

/// A profile turned with the world, as one or more profiles whose sum is the turned one.
fn turned_profile(turn: &Turn, p: &VectorProfile) -> Vec<VectorProfile> {
    match *p {
        VectorProfile::Constant { value } => vec![VectorProfile::Constant { value: turn.vector(value) }],
        VectorProfile::OneMinusCosine { start, duration, amplitude } => {
            vec![VectorProfile::OneMinusCosine { start, duration, amplitude: turn.vector(amplitude) }]
        }
        VectorProfile::Step { time, before, after } => {
            vec![VectorProfile::Step { time, before: turn.vector(before), after: turn.vector(after) }]
        }
        VectorProfile::Sinusoid { amplitude, frequency, phase, offset } => {
            if let Ok((amplitude, frequency, phase)) = turn.per_axis_sinusoid("", amplitude, frequency, phase) {
                return vec![VectorProfile::Sinusoid { amplitude, frequency, phase, offset: turn.vector(offset) }];
            }
            // one sinusoid per horizontal axis, each turned; z and the offset in a third
            let axis = |k: usize| {
                let mut a = [0.0; 3];
                a[k] = amplitude[k];
                VectorProfile::Sinusoid {
                    amplitude: turn.vector(a),
                    frequency: [frequency[k]; 3],
                    phase: [phase[k]; 3],
                    offset: [0.0; 3],
                }
            };
            let vertical = VectorProfile::Sinusoid {
                amplitude: [0.0, 0.0, amplitude[2]],
                frequency,
                phase,
                offset: turn.vector(offset),
            };
            vec![axis(0), axis(1), vertical]
        }
    }
}

/// Force disturbances turned with the world (a sinusoid may become several entries).
fn turned_forces(turn: &Turn, forces: &[ForceDisturbance]) -> Vec<ForceDisturbance> {
    forces
        .iter()
        .flat_map(|f| {
            let (agents, frame) = (f.agents.clone(), f.frame);
            // a wind-axis force turns with the drone, not with the world
            let profiles = if frame.is_inertial() { turned_profile(turn, &f.profile) } else { vec![f.profile] };
            profiles.into_iter().map(move |profile| ForceDisturbance { agents: agents.clone(), profile, frame })
        })
        .collect()
}

impl Scenario {
    /// The scenario with the whole world turned by `degrees` about the vertical axis.
    pub fn rotated_about_vertical(&self, degrees: f64) -> Result<Scenario, TransformError> {
        let turn = Turn::new(degrees);
        let mut s = self.clone();
        if turn.is_identity() {
            return Ok(s);
        }
        for a in &mut s.agents {
            a.position = turn.vector(a.position);
            a.velocity = a.velocity.map(|v| turn.vector(v));
            a.heading_deg = a.heading_deg.map(|h| turn.heading(h)).or(a.speed.map(|_| turn.degrees));
            a.formation_offset = a.formation_offset.map(|o| turn.vector(o));
        }
        if let Some(l) = &mut s.leader {
            l.position = turn.vector(l.position);
            l.heading_deg = turn.heading(l.heading_deg);
        }
        turn_plant(&turn, &s.plant)?;
        if !matches!(self.plant, PlantConfig::KinematicFixedWing(_)) {
            s.disturbance.forces = turned_forces(&turn, &self.disturbance.forces);
        }
        let wind = &mut s.disturbance.wind;
        wind.mean = turn.vector(wind.mean);
        wind.gusts = wind.gusts.iter().flat_map(|g| turned_profile(&turn, g)).collect();
        if wind.turbulence.is_some() {
            return Err(refuse(
                "disturbance.wind.turbulence",
                "Dryden turbulence is drawn per inertial axis from the seed: a turned world draws another realisation (the same statistics)",
            ));
        }
        if self.faults.iter().any(|f| matches!(f, FaultConfig::SensorNoise { .. } | FaultConfig::Outliers { .. })) {
            return Err(refuse(
                "faults",
                "sensor noise and outliers are drawn per inertial axis from the seed: a turned world draws another realisation (the same statistics)",
            ));
        }
        if let Some(t) = &mut s.target {
            t.position = turn.vector(t.position);
            t.velocity = turn.vector(t.velocity);
            (t.amplitude, t.angular_frequency, t.phase) =
                turn.per_axis_sinusoid("target.amplitude", t.amplitude, t.angular_frequency, t.phase)?;
        }
        for o in &mut s.obstacles {
            o.center = turn.vector(o.center);
            o.rotation = turn.axis_angle(o.rotation);
        }
        turn_controller(&turn, &mut s.controller, "controller")?;
        if let Some(c) = &mut s.compare {
            for (k, v) in c.variants.iter_mut().enumerate() {
                turn_controller(&turn, &mut v.controller, &format!("compare.variants[{k}].controller"))?;
            }
        }
        Ok(s)
    }

    /// The scenario with the whole world moved by `offset` [m].
    pub fn translated(&self, offset: [f64; 3]) -> Result<Scenario, TransformError> {
        let shift = |p: &mut [f64; 3]| (0..3).for_each(|k| p[k] += offset[k]);
        let mut s = self.clone();
        s.agents.iter_mut().for_each(|a| shift(&mut a.position));
        if let Some(l) = &mut s.leader {
            shift(&mut l.position);
        }
        if let Some(t) = &mut s.target {
            shift(&mut t.position);
        }
        s.obstacles.iter_mut().for_each(|o| shift(&mut o.center));
        if let PlantConfig::QuadrotorSlungLoad(p) = &mut s.plant {
            shift(&mut p.load.position);
        }
        let mut controllers = vec![&mut s.controller];
        if let Some(c) = &mut s.compare {
            controllers.extend(c.variants.iter_mut().map(|v| &mut v.controller));
        }
        for c in controllers {
            match c {
                ControllerConfig::CascadePid(p) => shift(&mut p.reference.centre),
                ControllerConfig::DelaySynchronization(p) => shift(&mut p.reference.centre),
                ControllerConfig::SlungLoadTransport(p) => shift(&mut p.load_trajectory.start),
                _ => {}
            }
        }
        Ok(s)
    }

    /// The scenario with drone `k` of the result being drone `order[k]` of this one; the
    /// graph, the link delays, the force selectors and the leader's pinned set follow.
    pub fn relabelled(&self, order: &[usize]) -> Result<Scenario, TransformError> {
        let n = self.agents.len();
        let mut new_of = vec![usize::MAX; n];
        for (k, &old) in order.iter().enumerate() {
            if old >= n || new_of[old] != usize::MAX {
                return Err(refuse("agents", "the order is not a permutation of the agents"));
            }
            new_of[old] = k;
        }
        if order.len() != n {
            return Err(refuse("agents", "the order is not a permutation of the agents"));
        }
        if self.disturbance.wind.turbulence.is_some() {
            return Err(refuse(
                "disturbance.wind.turbulence",
                "each drone's Dryden stream is drawn by its index: relabelled drones draw other realisations",
            ));
        }
        let mut s = self.clone();
        s.agents = order.iter().map(|&old| self.agents[old].clone()).collect();
        let links = self.network.topology.links(n).map_err(|e| refuse("network.topology", &e.to_string()))?;
        if !matches!(self.network.topology, TopologyConfig::Complete { .. }) {
            let edges = links.iter().map(|e| Edge { from: new_of[e.from], to: new_of[e.to], weight: e.weight });
            s.network.topology = TopologyConfig::Directed { edges: edges.collect() };
        }
        for d in &mut s.network.link_delays {
            (d.from, d.to) = (new_of[d.from], new_of[d.to]);
        }
        for f in &mut s.disturbance.forces {
            if let AgentSelector::List(list) = &mut f.agents {
                list.iter_mut().for_each(|i| *i = new_of[*i]);
            }
        }
        if let Some(l) = &mut s.leader {
            l.pinned.iter_mut().for_each(|i| *i = new_of[*i]);
        }
        relabel_faults(&mut s.faults, &new_of)?;
        relabel_controller(&mut s.controller, order)?;
        if let Some(c) = &mut s.compare {
            for v in &mut c.variants {
                relabel_controller(&mut v.controller, order)?;
            }
        }
        Ok(s)
    }
}

/// Per-drone lists inside a controller follow the new order.
fn relabel_faults(faults: &mut [FaultConfig], new_of: &[usize]) -> Result<(), TransformError> {
    let relabel = |agents: &mut AgentSelector| {
        if let AgentSelector::List(list) = agents {
            list.iter_mut().for_each(|i| *i = new_of[*i]);
        }
    };
    for f in faults {
        match f {
            FaultConfig::Dropout { agent, .. } => *agent = new_of[*agent],
            FaultConfig::LinkCut { link, .. } => *link = [new_of[link[0]], new_of[link[1]]],
            FaultConfig::NonFinite { agents, .. } => relabel(agents),
            _ => {
                return Err(refuse(
                    "faults",
                    "random faults draw per drone or per link index: relabelled drones draw other realisations",
                ));
            }
        }
    }
    Ok(())
}

fn relabel_controller(c: &mut ControllerConfig, order: &[usize]) -> Result<(), TransformError> {
    let reference = match c {
        ControllerConfig::CascadePid(p) => &mut p.reference,
        ControllerConfig::DelaySynchronization(p) => &mut p.reference,
        _ => return Ok(()),
    };
    let n = order.len();
    if let Some(shape) = &mut reference.shape {
        // the default phases are 360 i / n: written out, then reordered
        let phases = shape.phases_deg.clone().unwrap_or_else(|| (0..n).map(|i| 360.0 * i as f64 / n as f64).collect());
        if phases.len() != n {
            return Err(refuse("reference.shape.phases_deg", "one phase per agent expected"));
        }
        shape.phases_deg = Some(order.iter().map(|&old| phases[old]).collect());
    }
    Ok(())
}

/// The kinematic fixed-wing reads a drone's "force" as the input disturbance
/// `[d_V, d_chi, d_gamma]` (P1 section 5.4), which does not turn; a quadrotor starts at yaw 0
/// whatever the world (`[[agents]]` has no initial attitude), so a turned world would start it
/// turned against its heading.
fn turn_plant(turn: &Turn, plant: &PlantConfig) -> Result<(), TransformError> {
    if matches!(plant, PlantConfig::Quadrotor(_) | PlantConfig::QuadrotorSlungLoad(_)) {
        return Err(refuse(
            "agents",
            "a quadrotor starts at yaw 0 in any world (no initial attitude key): a turned world is another manoeuvre",
        ));
    }
    let _ = turn;
    Ok(())
}

/// Gains given per inertial axis must agree on x and y for a turn to leave the law alone.
fn same_horizontal_gains(key: &str, gains: &[f64]) -> Result<(), TransformError> {
    if gains[0] == gains[1] {
        Ok(())
    } else {
        Err(refuse(key, "x and y gains differ: the law has fixed horizontal axes"))
    }
}

fn turn_controller(turn: &Turn, c: &mut ControllerConfig, key: &str) -> Result<(), TransformError> {
    let half_turn = turn.is_quarter() && turn.sin == 0.0;
    match c {
        ControllerConfig::CollisionFreeFormation(p) => p.anti_windup.initial = turn.vector(p.anti_windup.initial),
        ControllerConfig::Pbsmc(p) if !half_turn => {
            same_horizontal_gains(&format!("{key}.pbsmc.k"), &p.k)?;
            same_horizontal_gains(&format!("{key}.pbsmc.kp"), &p.kp)?;
            same_horizontal_gains(&format!("{key}.pbsmc.kd"), &p.kd)?;
            same_horizontal_gains(&format!("{key}.pbsmc.ks"), &p.ks)?;
        }
        ControllerConfig::CascadePid(p) => turn_reference(turn, &mut p.reference, &format!("{key}.cascade_pid"))?,
        ControllerConfig::DelaySynchronization(p) => {
            turn_reference(turn, &mut p.reference, &format!("{key}.delay_synchronization"))?;
        }
        ControllerConfig::SlungLoadTransport(p) => {
            let t = &mut p.load_trajectory;
            t.start = turn.vector(t.start);
            t.velocity = turn.vector(t.velocity);
            (t.amplitude, t.angular_frequency, t.phase) = turn.per_axis_sinusoid(
                &format!("{key}.slung_load_transport.load_trajectory"),
                t.amplitude,
                t.angular_frequency,
                t.phase,
            )?;
            p.yaw += turn.degrees.to_radians();
        }
        _ => {}
    }
    Ok(())
}

fn turn_reference(
    turn: &Turn,
    r: &mut super::quadrotor_control_config::ReferenceConfig,
    key: &str,
) -> Result<(), TransformError> {
    r.centre = turn.vector(r.centre);
    r.heading_deg.iter_mut().for_each(|f| f[1] = turn.heading(f[1]));
    if r.shape.is_some() {
        return Err(refuse(
            &format!("{key}.reference.shape"),
            "P4's super-ellipse is drawn in the fixed x and y axes, not along the heading",
        ));
    }
    Ok(())
}

/// The turn of a vector, for the tests and tools that compare a turned run with its original.
pub fn rotate_about_vertical(degrees: f64, v: Vec3<f64>) -> Vec3<f64> {
    Vec3::from(Turn::new(degrees).vector([v.x, v.y, v.z]))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn at(p: &VectorProfile, t: f64) -> [f64; 3] {
        match *p {
            VectorProfile::Sinusoid { amplitude, frequency, phase, offset } => {
                core::array::from_fn(|k| amplitude[k] * (frequency[k] * t + phase[k]).sin() + offset[k])
            }
            _ => unreachable!("sinusoids only"),
        }
    }

    #[test]
    fn quarter_turns_are_exact_and_compose() {
        let v = [3.0, -2.0, 1.0];
        assert_eq!(Turn::new(90.0).vector(v), [2.0, 3.0, 1.0]);
        assert_eq!(Turn::new(180.0).vector(v), [-3.0, 2.0, 1.0]);
        assert_eq!(Turn::new(-90.0).vector(v), Turn::new(270.0).vector(v));
        let odd = Turn::new(37.0).vector(Turn::new(-37.0).vector(v));
        assert!((0..3).all(|k| (odd[k] - v[k]).abs() < 1e-12));
    }

    #[test]
    fn a_sinusoid_with_different_axes_is_split_into_parts_that_sum_to_the_turned_one() {
        let p = VectorProfile::Sinusoid {
            amplitude: [15.0, 10.0, 5.0],
            frequency: [0.2, 0.15, 0.3],
            phase: [0.0, 0.5, 0.0],
            offset: [1.0, 2.0, 3.0],
        };
        let turn = Turn::new(37.0);
        let parts = turned_profile(&turn, &p);
        assert_eq!(parts.len(), 3);
        for t in [0.0, 1.3, 7.9] {
            let sum = parts.iter().map(|q| at(q, t)).fold([0.0; 3], |a, b| core::array::from_fn(|k| a[k] + b[k]));
            let want = turn.vector(at(&p, t));
            assert!((0..3).all(|k| (sum[k] - want[k]).abs() < 1e-12), "{sum:?} against {want:?}");
        }
        // at a quarter turn the axes swap instead
        assert_eq!(turned_profile(&Turn::new(90.0), &p).len(), 1);
    }

    #[test]
    fn a_frame_turns_with_the_world() {
        let turned = Turn::new(90.0).axis_angle([0.0; 3]);
        assert!((turned[2] - core::f64::consts::FRAC_PI_2).abs() < 1e-12 && turned[0].abs() < 1e-12);
    }
}
