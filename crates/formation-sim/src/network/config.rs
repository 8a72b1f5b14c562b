//! The validation of a scenario's `[network]` section and its links, resolved for a run.

use std::collections::HashMap;

use super::delay::DelayProfile;
use super::topology::{Edge, check_agent};
use crate::ConfigError;
pub use crate::scenario::network_config::{LinkDelay, NetworkConfig};

impl NetworkConfig {
    /// Checks the section for `n_agents` agents and a run of `duration` seconds; error paths
    /// are relative to the section (`topology.edges[2].to`, `link_delays[1].delay.cap`).
    pub fn validate(&self, n_agents: usize, duration: f64) -> Result<(), ConfigError> {
        let links = self.resolve(n_agents)?;
        let longest =
            links.iter().map(|(e, d)| (e, d.max_over(duration))).fold(None, |best: Option<(&Edge, f64)>, (e, m)| {
                match best {
                    Some((_, b)) if b >= m => best,
                    _ => Some((e, m)),
                }
            });
        if let Some((e, m)) = longest
            && m > self.history
        {
            return Err(ConfigError::new(
                "history",
                format!(
                    "the longest delay over the run, {m} s on link {} -> {}, exceeds the history kept ({} s): raise `history`",
                    e.from, e.to, self.history
                ),
            ));
        }
        Ok(())
    }

    /// Every check but the run-length one: the links, sorted by receiver then sender, each
    /// with its delay profile.
    pub(crate) fn resolve(&self, n: usize) -> Result<Vec<(Edge, DelayProfile)>, ConfigError> {
        let links = self.topology.links(n).map_err(|e| e.within("topology"))?;
        self.delay.validate().map_err(|e| e.within("delay"))?;
        let mut overrides: HashMap<(usize, usize), usize> = HashMap::with_capacity(self.link_delays.len());
        for (k, d) in self.link_delays.iter().enumerate() {
            let path = format!("link_delays[{k}]");
            check_agent(format!("{path}.from"), d.from, n)?;
            check_agent(format!("{path}.to"), d.to, n)?;
            if links.binary_search_by_key(&(d.to, d.from), |e| (e.to, e.from)).is_err() {
                return Err(ConfigError::new(
                    path,
                    format!("there is no link {} -> {} in the topology: fix the indices or add the link", d.from, d.to),
                ));
            }
            if let Some(first) = overrides.insert((d.from, d.to), k) {
                return Err(ConfigError::new(
                    path,
                    format!("link {} -> {} already has a delay (link_delays[{first}]): keep one", d.from, d.to),
                ));
            }
            d.delay.validate().map_err(|e| e.within(&format!("{path}.delay")))?;
        }
        if !(self.loss_probability.is_finite() && (0.0..1.0).contains(&self.loss_probability)) {
            return Err(ConfigError::new(
                "loss_probability",
                format!("must be in [0, 1) (0 = no loss), got {}", self.loss_probability),
            ));
        }
        if !(self.message_period.is_finite() && self.message_period > 0.0) {
            return Err(ConfigError::new(
                "message_period",
                format!("the broadcast period must be finite and > 0 s, got {}", self.message_period),
            ));
        }
        if !(self.history.is_finite() && self.history > 0.0) {
            return Err(ConfigError::new(
                "history",
                format!("the history kept must be finite and > 0 s, got {}", self.history),
            ));
        }
        Ok(links
            .into_iter()
            .map(|e| {
                let delay = overrides.get(&(e.from, e.to)).map_or(&self.delay, |&k| &self.link_delays[k].delay);
                let delay = delay.clone();
                (e, delay)
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::super::topology::TopologyConfig;
    use super::*;

    fn ring_config() -> NetworkConfig {
        NetworkConfig {
            topology: TopologyConfig::Ring { weight: 1.0, bidirectional: false },
            delay: DelayProfile::None,
            link_delays: vec![],
            loss_probability: 0.0,
            message_period: 0.01,
            history: 30.0,
        }
    }

    fn err(c: &NetworkConfig, n: usize, duration: f64) -> ConfigError {
        c.validate(n, duration).expect_err("should be refused")
    }

    #[test]
    fn toml_fills_defaults() {
        let c: NetworkConfig = toml::from_str(
            r#"
            topology = { kind = "ring", weight = 2.0 }
            "#,
        )
        .expect("parses");
        assert_eq!(
            c,
            NetworkConfig { topology: TopologyConfig::Ring { weight: 2.0, bidirectional: false }, ..ring_config() }
        );
    }

    #[test]
    fn toml_reads_every_kind() {
        let c: NetworkConfig = toml::from_str(
            r#"
            loss_probability = 0.1
            message_period = 0.02
            history = 10.0
            delay = { kind = "decaying", a = 0.2, b = 0.4 }
            [topology]
            kind = "directed"
            edges = [{ from = 0, to = 1, weight = 1.0 }, { from = 1, to = 0, weight = 2.0 }]
            [[link_delays]]
            from = 0
            to = 1
            delay = { kind = "piecewise", points = [[0.0, 1.0], [5.0, 0.0]] }
            "#,
        )
        .expect("parses");
        assert_eq!(c.delay, DelayProfile::Decaying { a: 0.2, b: 0.4 });
        assert_eq!(c.delay_of(0, 1), &DelayProfile::Piecewise { points: vec![[0.0, 1.0], [5.0, 0.0]] });
        assert_eq!(c.delay_of(1, 0), &c.delay);
        assert_eq!(c.validate(2, 100.0), Ok(()));
    }

    #[test]
    fn toml_refuses_unknown_keys() {
        let bad_field = toml::from_str::<NetworkConfig>("topology = { kind = \"ring\", weight = 1.0, wieght = 2.0 }");
        assert!(bad_field.is_err());
        let bad_top = toml::from_str::<NetworkConfig>("topology = { kind = \"ring\", weight = 1.0 }\nperiod = 0.1");
        assert!(bad_top.is_err());
        let bad_delay = toml::from_str::<NetworkConfig>(
            "topology = { kind = \"ring\", weight = 1.0 }\ndelay = { kind = \"constant\", value = 1.0, b = 2.0 }",
        );
        assert!(bad_delay.is_err());
        let growing_without_cap = toml::from_str::<NetworkConfig>(
            "topology = { kind = \"ring\", weight = 1.0 }\ndelay = { kind = \"growing\", a = 2.0, b = 0.01 }",
        );
        assert!(growing_without_cap.is_err());
    }

    #[test]
    fn validation_paths_name_the_key() {
        let mut c = ring_config();
        c.topology = TopologyConfig::Directed {
            edges: (0..3).map(|k| Edge { from: k, to: if k == 2 { 12 } else { k + 1 }, weight: 1.0 }).collect(),
        };
        let e = err(&c, 10, 10.0);
        assert_eq!(e.path, "topology.edges[2].to");
        assert_eq!(e.message, "agent index 12 out of range: the scenario has 10 agents (indices 0 to 9)");

        let mut c = ring_config();
        c.delay = DelayProfile::Decaying { a: 0.2, b: -0.4 };
        assert_eq!(err(&c, 4, 10.0).path, "delay.b");

        let mut c = ring_config();
        c.link_delays = vec![
            LinkDelay { from: 0, to: 1, delay: DelayProfile::Constant { value: 1.0 } },
            LinkDelay { from: 1, to: 2, delay: DelayProfile::Growing { a: 2.0, b: 0.01, cap: 1.0 } },
        ];
        assert_eq!(err(&c, 4, 10.0).path, "link_delays[1].delay.cap");

        let mut c = ring_config();
        c.link_delays = vec![LinkDelay { from: 1, to: 0, delay: DelayProfile::None }];
        let e = err(&c, 4, 10.0);
        assert_eq!(e.path, "link_delays[0]");
        assert!(e.message.contains("no link 1 -> 0"), "{}", e.message);

        let mut c = ring_config();
        c.link_delays = vec![LinkDelay { from: 0, to: 7, delay: DelayProfile::None }];
        assert_eq!(err(&c, 4, 10.0).path, "link_delays[0].to");

        let mut c = ring_config();
        c.link_delays = vec![
            LinkDelay { from: 0, to: 1, delay: DelayProfile::None },
            LinkDelay { from: 0, to: 1, delay: DelayProfile::None },
        ];
        assert_eq!(err(&c, 4, 10.0).path, "link_delays[1]");

        for p in [1.0, -0.1, f64::NAN] {
            let c = NetworkConfig { loss_probability: p, ..ring_config() };
            assert_eq!(err(&c, 4, 10.0).path, "loss_probability");
        }
        for p in [0.0, -1.0, f64::INFINITY] {
            let c = NetworkConfig { message_period: p, ..ring_config() };
            assert_eq!(err(&c, 4, 10.0).path, "message_period");
        }
        let c = NetworkConfig { history: f64::NAN, ..ring_config() };
        assert_eq!(err(&c, 4, 10.0).path, "history");
    }

    #[test]
    fn delay_longer_than_history_is_refused() {
        let mut c = ring_config();
        c.history = 10.0;
        c.delay = DelayProfile::Constant { value: 2.0 };
        c.link_delays = vec![LinkDelay { from: 3, to: 4, delay: DelayProfile::Constant { value: 14.8 } }];
        let e = err(&c, 10, 100.0);
        assert_eq!(e.path, "history");
        assert_eq!(
            e.message,
            "the longest delay over the run, 14.8 s on link 3 -> 4, exceeds the history kept (10 s): raise `history`"
        );
        // a growing delay counts only up to the end of the run
        let c = NetworkConfig {
            delay: DelayProfile::Growing { a: 2.0, b: 0.01, cap: 50.0 },
            history: 10.0,
            ..ring_config()
        };
        assert_eq!(c.validate(4, 100.0), Ok(())); // 2 e^1 = 5.4 s
        assert_eq!(err(&c, 4, 200.0).path, "history"); // 2 e^2 = 14.8 s
    }
}
