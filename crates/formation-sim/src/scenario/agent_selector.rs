//! Which agents a disturbance acts on.

use core::fmt;

use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::ConfigError;

/// The agents an entry applies to. TOML: `agents = "all"` (the default when the key is
/// left out) or `agents = [0, 3]` (zero-based agent indices, each listed once).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum AgentSelector {
    /// every agent of the scenario
    #[default]
    All,
    /// these agents only (zero-based indices)
    List(Vec<usize>),
}

impl AgentSelector {
    /// True if agent `agent` is selected (no range check: see [`AgentSelector::validate`]).
    pub fn contains(&self, agent: usize) -> bool {
        match self {
            Self::All => true,
            Self::List(list) => list.contains(&agent),
        }
    }

    /// Refuses an empty list, an index `>= n_agents` and an index listed twice; error
    /// paths are relative to the selector (`[2]` for its third index, empty for itself).
    pub fn validate(&self, n_agents: usize) -> Result<(), ConfigError> {
        let Self::List(list) = self else {
            return Ok(());
        };
        if list.is_empty() {
            return Err(ConfigError::new("", "the empty list selects no agent: list agent indices or use \"all\""));
        }
        let mut seen = vec![false; n_agents];
        for (k, &agent) in list.iter().enumerate() {
            let Some(seen_before) = seen.get_mut(agent) else {
                return Err(ConfigError::new(
                    format!("[{k}]"),
                    format!("agent index {agent} out of range: the scenario has {n_agents} agents"),
                ));
            };
            if *seen_before {
                return Err(ConfigError::new(format!("[{k}]"), format!("agent {agent} is listed twice")));
            }
            *seen_before = true;
        }
        Ok(())
    }
}

impl Serialize for AgentSelector {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::All => serializer.serialize_str("all"),
            Self::List(list) => list.serialize(serializer),
        }
    }
}

impl<'de> Deserialize<'de> for AgentSelector {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(SelectorVisitor)
    }
}

/// Reads `"all"` or a sequence of indices, with a clear message for anything else.
struct SelectorVisitor;

impl<'de> Visitor<'de> for SelectorVisitor {
    type Value = AgentSelector;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("\"all\" or a list of agent indices such as [0, 3]")
    }

    fn visit_str<E: de::Error>(self, s: &str) -> Result<AgentSelector, E> {
        if s == "all" { Ok(AgentSelector::All) } else { Err(E::invalid_value(de::Unexpected::Str(s), &self)) }
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<AgentSelector, A::Error> {
        let mut list = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1024));
        while let Some(agent) = seq.next_element::<usize>()? {
            list.push(agent);
        }
        Ok(AgentSelector::List(list))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize, Serialize, PartialEq)]
    struct Holder {
        #[serde(default)]
        agents: AgentSelector,
    }

    #[test]
    fn reads_all_a_list_or_the_default() {
        assert_eq!(toml::from_str::<Holder>("agents = \"all\"").unwrap().agents, AgentSelector::All);
        assert_eq!(toml::from_str::<Holder>("").unwrap().agents, AgentSelector::All);
        assert_eq!(toml::from_str::<Holder>("agents = [0, 3]").unwrap().agents, AgentSelector::List(vec![0, 3]));
    }

    #[test]
    fn refuses_other_words_and_negative_indices() {
        let e = toml::from_str::<Holder>("agents = \"everyone\"").unwrap_err().to_string();
        assert!(e.contains("\"all\" or a list of agent indices"), "{e}");
        assert!(toml::from_str::<Holder>("agents = [-1]").is_err());
        assert!(toml::from_str::<Holder>("agents = 3").is_err());
    }

    #[test]
    fn round_trips_through_toml() {
        for agents in [AgentSelector::All, AgentSelector::List(vec![2, 5])] {
            let h = Holder { agents };
            let text = toml::to_string(&h).unwrap();
            assert_eq!(toml::from_str::<Holder>(&text).unwrap(), h);
        }
    }

    #[test]
    fn contains_the_selected_agents() {
        assert!(AgentSelector::All.contains(7));
        let list = AgentSelector::List(vec![0, 3]);
        assert!(list.contains(3) && !list.contains(1));
    }

    #[test]
    fn validation_names_the_offending_index() {
        let e = AgentSelector::List(vec![0, 12]).validate(10).unwrap_err();
        assert_eq!(e.path, "[1]");
        assert_eq!(e.message, "agent index 12 out of range: the scenario has 10 agents");
        assert_eq!(AgentSelector::List(vec![3, 1, 3]).validate(10).unwrap_err().path, "[2]");
        assert_eq!(AgentSelector::List(vec![]).validate(10).unwrap_err().path, "");
        assert!(AgentSelector::List(vec![0, 9]).validate(10).is_ok());
        assert!(AgentSelector::All.validate(0).is_ok());
    }
}
