//! The runtime that evaluates the scenario's `[disturbance]` section: explicit force
//! disturbances `d_i` (P0, P1) and the wind at each drone (mean + gusts + Dryden turbulence).

use formation_core::Vec3;
use nalgebra::Vector3;

use super::agent_selector::AgentSelector;
use super::dryden::DrydenTurbulence;
use super::profile::VectorProfile;
use crate::ConfigError;
use crate::plant::Environment;
pub use crate::scenario::disturbance_config::{DisturbanceConfig, ForceDisturbance, ForceFrame, WindConfig};

/// The disturbances of a run, ready to evaluate: per agent, the force `d_i(t)` [N] and
/// the wind [m/s], both in the inertial frame, deterministic for the seed.
///
/// Force profiles are sorted once into those acting on every agent and, contiguously per
/// agent, those acting on listed agents; `force` and `wind` never allocate.
#[derive(Debug, Clone)]
pub struct Disturbances {
    /// number of agents
    n_agents: usize,
    /// force profiles acting on every agent
    common_forces: Vec<VectorProfile>,
    /// `listed_forces[listed_start[a]..listed_start[a + 1]]` act on agent `a` only
    listed_start: Vec<usize>,
    /// force profiles of listed agents, grouped by agent in scenario order
    listed_forces: Vec<VectorProfile>,
    /// force profiles in the drones' wind axes, with the agents they act on
    wind_axis_forces: Vec<(AgentSelector, VectorProfile)>,
    /// mean wind [m/s]
    mean_wind: Vector3<f64>,
    /// wind gust profiles [m/s]
    gusts: Vec<VectorProfile>,
    /// per-agent turbulence, absent when not configured or of zero intensity
    turbulence: Option<DrydenTurbulence>,
}

impl Disturbances {
    /// Validates `config` for `n_agents` agents and builds the runtime; turbulence of agent
    /// `a` uses the stream `TURBULENCE_STREAM_BASE + a` of `seed`. Profiles that are zero at
    /// all times are dropped.
    pub fn new(config: &DisturbanceConfig, n_agents: usize, seed: u64) -> Result<Self, ConfigError> {
        config.validate(n_agents)?;
        let nonzero = config.forces.iter().filter(|f| !f.profile.is_identically_zero());
        let wind_axis_forces =
            nonzero.clone().filter(|f| !f.frame.is_inertial()).map(|f| (f.agents.clone(), f.profile)).collect();
        let active = nonzero.filter(|f| f.frame.is_inertial());
        let common_forces = active.clone().filter(|f| f.agents == AgentSelector::All).map(|f| f.profile).collect();

        // counting sort of the listed entries by agent, keeping scenario order per agent
        let mut listed_start = vec![0usize; n_agents + 1];
        for force in active.clone() {
            if let AgentSelector::List(list) = &force.agents {
                for &a in list {
                    listed_start[a + 1] += 1;
                }
            }
        }
        for a in 0..n_agents {
            listed_start[a + 1] += listed_start[a];
        }
        let mut next = listed_start.clone();
        let mut listed_forces = vec![VectorProfile::Constant { value: [0.0; 3] }; listed_start[n_agents]];
        for force in active {
            if let AgentSelector::List(list) = &force.agents {
                for &a in list {
                    listed_forces[next[a]] = force.profile;
                    next[a] += 1;
                }
            }
        }

        let turbulence = match &config.wind.turbulence {
            Some(c) => Some(DrydenTurbulence::new(c, n_agents, seed).map_err(|e| e.within("wind.turbulence"))?)
                .filter(|t| !t.is_zero()),
            None => None,
        };
        Ok(Self {
            n_agents,
            common_forces,
            listed_start,
            listed_forces,
            wind_axis_forces,
            mean_wind: Vector3::from(config.wind.mean),
            gusts: config.wind.gusts.iter().copied().filter(|g| !g.is_identically_zero()).collect(),
            turbulence,
        })
    }

    /// Sum of the explicit force disturbances on `agent` at time `t` [N] (zero for an
    /// index out of range).
    pub fn force(&self, agent: usize, t: f64) -> Vector3<f64> {
        let listed = match (self.listed_start.get(agent), self.listed_start.get(agent + 1)) {
            (Some(&from), Some(&to)) => &self.listed_forces[from..to],
            _ => return Vector3::zeros(),
        };
        self.common_forces.iter().chain(listed).fold(Vector3::zeros(), |sum, p| sum + p.value(t))
    }

    /// Sum of the wind-axis force disturbances on `agent` at `t` [N], `[d_V, d_chi, d_gamma]`;
    /// `None` when the scenario has none.
    pub fn wind_axis_force(&self, agent: usize, t: f64) -> Option<Vector3<f64>> {
        if self.wind_axis_forces.is_empty() {
            return None;
        }
        let acting = self.wind_axis_forces.iter().filter(|(agents, _)| agents.contains(agent));
        Some(acting.fold(Vector3::zeros(), |sum, (_, p)| sum + p.value(t)))
    }

    /// [`Disturbances::force`] at `t`, the same sum in the same order, when no force acts on
    /// listed agents only: then it is the same for every agent, and a swarm evaluates it
    /// (its sines) once per instant.
    pub fn uniform_force(&self, t: f64) -> Option<Vector3<f64>> {
        self.listed_forces
            .is_empty()
            .then(|| self.common_forces.iter().fold(Vector3::zeros(), |sum, p| sum + p.value(t)))
    }

    /// [`Disturbances::wind`] at `t`, the same sum in the same order, without turbulence (the
    /// only part that differs between agents).
    pub fn uniform_wind(&self, t: f64) -> Option<Vector3<f64>> {
        self.turbulence
            .is_none()
            .then(|| self.gusts.iter().fold(self.mean_wind + Vector3::zeros(), |sum, g| sum + g.value(t)))
    }

    /// Wind at `agent` at time `t` [m/s]: mean + gusts(t) + the agent's turbulence, held
    /// since the last [`Disturbances::advance_to`] (zero for an index out of range).
    pub fn wind(&self, agent: usize, t: f64) -> Vector3<f64> {
        if agent >= self.n_agents {
            return Vector3::zeros();
        }
        let turbulence = self.turbulence.as_ref().map_or_else(Vector3::zeros, |d| d.velocity(agent));
        self.gusts.iter().fold(self.mean_wind + turbulence, |sum, g| sum + g.value(t))
    }

    /// Steps every agent's turbulence filters to time `t` [s] in whole sample periods
    /// (call with nondecreasing `t`; earlier `t` is a no-op); a no-op without turbulence.
    pub fn advance_to(&mut self, t: f64) {
        if let Some(turbulence) = &mut self.turbulence {
            turbulence.advance_to(t);
        }
    }

    /// True when `force` and `wind` are zero for every agent at every time.
    pub fn is_zero(&self) -> bool {
        self.common_forces.is_empty()
            && self.listed_forces.is_empty()
            && self.wind_axis_forces.is_empty()
            && self.mean_wind == Vector3::zeros()
            && self.gusts.is_empty()
            && self.turbulence.is_none()
    }

    /// The number of agents.
    pub fn n_agents(&self) -> usize {
        self.n_agents
    }

    /// The turbulence in use, if any (its parameters are worth logging).
    pub fn turbulence(&self) -> Option<&DrydenTurbulence> {
        self.turbulence.as_ref()
    }
}

/// The scenario's disturbances as the plant reads them.
impl Environment for Disturbances {
    fn force(&self, agent: usize, t: f64) -> Vec3<f64> {
        Disturbances::force(self, agent, t)
    }

    fn wind(&self, agent: usize, t: f64) -> Vec3<f64> {
        Disturbances::wind(self, agent, t)
    }

    fn wind_axis_force(&self, agent: usize, t: f64) -> Option<Vec3<f64>> {
        Disturbances::wind_axis_force(self, agent, t)
    }

    fn uniform_force(&self, t: f64) -> Option<Vec3<f64>> {
        Disturbances::uniform_force(self, t)
    }

    fn uniform_wind(&self, t: f64) -> Option<Vec3<f64>> {
        Disturbances::uniform_wind(self, t)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::world::dryden::{DrydenConfig, TurbulenceIntensity};
    use core::f64::consts::FRAC_PI_2;
    use serde::Deserialize;

    /// The example `[disturbance]` section of the documentation.
    const EXAMPLE: &str = r#"
[disturbance]

# a 1-cosine force gust on agents 0 and 3: 20 N north, peaking at t = 6 s
[[disturbance.forces]]
agents = [0, 3]
profile = { kind = "one_minus_cosine", start = 5.0, duration = 2.0, amplitude = [0.0, 20.0, 0.0] }

# P1's d_i = [0.3 sin t, 0.03 cos 2t, 0.01 cos t] on every agent (agents = "all" is the default)
[[disturbance.forces]]
agents = "all"
profile = { kind = "sinusoid", amplitude = [0.3, 0.03, 0.01], frequency = [1.0, 2.0, 1.0], phase = [0.0, 1.5707963267948966, 1.5707963267948966] }

[disturbance.wind]
mean = [3.0, -1.0, 0.0]
gusts = [{ kind = "one_minus_cosine", start = 10.0, duration = 3.0, amplitude = [4.0, 0.0, -1.0] }]

[disturbance.wind.turbulence]
intensity = "light"
altitude = 300.0
airspeed = 25.0
sample_period = 0.01
"#;

    #[derive(Deserialize)]
    struct Scenario {
        disturbance: DisturbanceConfig,
    }

    fn example() -> DisturbanceConfig {
        toml::from_str::<Scenario>(EXAMPLE).unwrap().disturbance
    }

    #[test]
    fn uniform_force_and_wind_are_every_agents_bit_for_bit() {
        // the example has listed forces and turbulence: nothing is uniform
        let d = Disturbances::new(&example(), 4, 1).unwrap();
        assert_eq!((d.uniform_force(6.0), d.uniform_wind(6.0)), (None, None));
        // forces on every agent only, gusts without turbulence: the same for all
        let mut c = example();
        c.forces.retain(|f| f.agents == AgentSelector::All);
        c.wind.turbulence = None;
        let d = Disturbances::new(&c, 4, 1).unwrap();
        for t in [0.0, 1.3, 11.5] {
            let (force, wind) = (d.uniform_force(t).unwrap(), d.uniform_wind(t).unwrap());
            for a in 0..4 {
                assert_eq!(force.map(f64::to_bits), d.force(a, t).map(f64::to_bits));
                assert_eq!(wind.map(f64::to_bits), d.wind(a, t).map(f64::to_bits));
            }
        }
        assert_ne!(d.uniform_wind(11.5), d.uniform_wind(0.0), "the gust blows at 11.5 s");
    }

    fn sinusoid_p1(t: f64) -> Vector3<f64> {
        Vector3::new(0.3 * t.sin(), 0.03 * (2.0 * t).cos(), 0.01 * t.cos())
    }

    #[test]
    fn example_section_parses_into_the_expected_config() {
        let c = example();
        assert_eq!(c.forces.len(), 2);
        assert_eq!(c.forces[0].agents, AgentSelector::List(vec![0, 3]));
        assert_eq!(c.forces[1].agents, AgentSelector::All);
        assert_eq!(
            c.forces[1].profile,
            VectorProfile::Sinusoid {
                amplitude: [0.3, 0.03, 0.01],
                frequency: [1.0, 2.0, 1.0],
                phase: [0.0, FRAC_PI_2, FRAC_PI_2],
                offset: [0.0; 3]
            }
        );
        assert_eq!(c.wind.mean, [3.0, -1.0, 0.0]);
        let turbulence = c.wind.turbulence.as_ref().unwrap();
        assert_eq!(turbulence.intensity, Some(TurbulenceIntensity::Light));
        assert!(c.validate(10).is_ok());
        // and it survives a round trip
        let text = toml::to_string(&c).unwrap();
        assert_eq!(toml::from_str::<DisturbanceConfig>(&text).unwrap(), c);
    }

    #[test]
    fn forces_sum_per_agent() {
        let d = Disturbances::new(&example(), 10, 1).unwrap();
        let t = 6.0; // mid-gust
        let gust = Vector3::new(0.0, 20.0, 0.0);
        assert!((d.force(0, t) - (gust + sinusoid_p1(t))).norm() < 1e-12);
        assert!((d.force(3, t) - (gust + sinusoid_p1(t))).norm() < 1e-12);
        assert!((d.force(1, t) - sinusoid_p1(t)).norm() < 1e-12);
        assert!((d.force(0, 1.0) - sinusoid_p1(1.0)).norm() < 1e-12);
        assert_eq!(d.force(10, t), Vector3::zeros());
    }

    #[test]
    fn wind_is_mean_plus_gusts_plus_turbulence() {
        let mut c = example();
        c.wind.turbulence = None;
        let d = Disturbances::new(&c, 4, 1).unwrap();
        assert_eq!(d.wind(2, 0.0), Vector3::new(3.0, -1.0, 0.0));
        assert!((d.wind(2, 11.5) - Vector3::new(7.0, -1.0, -1.0)).norm() < 1e-12);
        assert_eq!(d.wind(4, 0.0), Vector3::zeros());

        let with_turbulence = Disturbances::new(&example(), 4, 1).unwrap();
        let turbulence = with_turbulence.turbulence().unwrap().velocity(2);
        assert!(turbulence.norm() > 0.0);
        assert!((with_turbulence.wind(2, 11.5) - d.wind(2, 11.5) - turbulence).norm() < 1e-12);
    }

    #[test]
    fn same_seed_gives_identical_winds_and_other_seeds_differ() {
        let c = example();
        let mut a = Disturbances::new(&c, 5, 7).unwrap();
        let mut b = Disturbances::new(&c, 5, 7).unwrap();
        let mut other = Disturbances::new(&c, 5, 8).unwrap();
        let mut differ = false;
        for i in 0..2000 {
            let t = i as f64 * 0.005;
            for d in [&mut a, &mut b, &mut other] {
                d.advance_to(t);
            }
            for agent in 0..5 {
                assert_eq!(a.wind(agent, t), b.wind(agent, t));
                differ |= a.wind(agent, t) != other.wind(agent, t);
            }
        }
        assert!(differ);
        // agents see different turbulence
        assert_ne!(a.wind(0, 1.0), a.wind(1, 1.0));
    }

    #[test]
    fn no_disturbance_is_zero() {
        let d = Disturbances::new(&DisturbanceConfig::default(), 3, 0).unwrap();
        assert!(d.is_zero());
        assert_eq!(d.force(1, 2.0), Vector3::zeros());
        assert_eq!(d.wind(1, 2.0), Vector3::zeros());
        // profiles that vanish identically, and turbulence of zero sigma, count as nothing
        let c = DisturbanceConfig {
            forces: vec![ForceDisturbance {
                agents: AgentSelector::List(vec![1]),
                profile: VectorProfile::Constant { value: [0.0; 3] },
                frame: ForceFrame::Inertial,
            }],
            wind: WindConfig {
                mean: [0.0; 3],
                gusts: vec![VectorProfile::OneMinusCosine { start: 0.0, duration: 1.0, amplitude: [0.0; 3] }],
                turbulence: Some(DrydenConfig {
                    intensity: None,
                    sigma: Some([0.0; 3]),
                    altitude: 100.0,
                    airspeed: 20.0,
                    sample_period: 0.01,
                }),
            },
        };
        assert!(Disturbances::new(&c, 3, 0).unwrap().is_zero());
        assert!(!Disturbances::new(&example(), 4, 0).unwrap().is_zero());
    }

    #[test]
    fn validation_errors_carry_the_key_path() {
        let path = |c: &DisturbanceConfig, n: usize| c.validate(n).unwrap_err().path;

        let mut c = example();
        c.forces.swap(0, 1);
        c.forces[1].agents = AgentSelector::List(vec![12]);
        let e = c.validate(10).unwrap_err();
        assert_eq!(e.path, "forces[1].agents[0]");
        assert_eq!(e.message, "agent index 12 out of range: the scenario has 10 agents");
        assert_eq!(path(&example(), 3), "forces[0].agents[1]"); // agent 3 of 3

        let mut c = example();
        c.forces[0].profile = VectorProfile::OneMinusCosine { start: 0.0, duration: 0.0, amplitude: [1.0; 3] };
        let e = c.validate(10).unwrap_err();
        assert_eq!((e.path.as_str(), e.message.as_str()), ("forces[0].profile.duration", "must be positive"));

        let mut c = example();
        c.forces[1].profile = VectorProfile::Constant { value: [0.0, f64::NAN, 0.0] };
        assert_eq!(path(&c, 10), "forces[1].profile.value[1]");

        let mut c = example();
        c.wind.mean[2] = f64::INFINITY;
        assert_eq!(path(&c, 10), "wind.mean[2]");

        let mut c = example();
        c.wind.gusts.push(VectorProfile::Step { time: f64::NAN, before: [0.0; 3], after: [0.0; 3] });
        assert_eq!(path(&c, 10), "wind.gusts[1].time");

        for (key, set) in [
            ("altitude", (|t: &mut DrydenConfig| t.altitude = 0.0) as fn(&mut DrydenConfig)),
            ("airspeed", |t| t.airspeed = -1.0),
            ("sample_period", |t| t.sample_period = f64::NAN),
        ] {
            let mut c = example();
            set(c.wind.turbulence.as_mut().unwrap());
            assert_eq!(path(&c, 10), format!("wind.turbulence.{key}"));
            // `new` validates too, with the same path
            assert_eq!(Disturbances::new(&c, 10, 0).unwrap_err().path, format!("wind.turbulence.{key}"));
        }
    }

    #[test]
    fn unknown_keys_are_refused() {
        assert!(toml::from_str::<DisturbanceConfig>("[wind]\nmeen = [1.0, 0.0, 0.0]").is_err());
        assert!(
            toml::from_str::<DisturbanceConfig>(
                "[[forces]]\nagent = [0]\nprofile = { kind = \"constant\", value = [1.0, 0.0, 0.0] }"
            )
            .is_err()
        );
    }

    #[test]
    fn many_agents_share_common_forces_without_copies() {
        let mut c = example();
        c.wind.turbulence = None;
        let d = Disturbances::new(&c, 10_000, 0).unwrap();
        assert_eq!(d.common_forces.len(), 1);
        assert_eq!(d.listed_forces.len(), 2);
        assert!((d.force(9_999, 6.0) - sinusoid_p1(6.0)).norm() < 1e-12);
    }
}
