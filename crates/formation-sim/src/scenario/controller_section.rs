//! How `[controller.<name>]` reads and writes: a shipped kind's table into its typed
//! section (errors located by the TOML parser), any other name kept as a table for the
//! kinds registry.

use std::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::controller_config::{ControllerConfig, RegisteredSection};

/// The names of the shipped kinds, in the order `formation list` and errors show them.
pub const SHIPPED_CONTROLLERS: [&str; 9] = [
    "collision_free_formation",
    "cascade_pid",
    "delay_synchronization",
    "pbsmc",
    "consensus_formation",
    "improved_smc",
    "dmpc",
    "slung_load_transport",
    "target_fencing",
];

impl Serialize for ControllerConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(1))?;
        match self {
            ControllerConfig::CollisionFreeFormation(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::CascadePid(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::DelaySynchronization(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::Pbsmc(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::ConsensusFormation(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::ImprovedSmc(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::Dmpc(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::SlungLoadTransport(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::TargetFencing(c) => map.serialize_entry(self.name(), c)?,
            ControllerConfig::Registered(r) => map.serialize_entry(&r.name, &r.table)?,
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for ControllerConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(SectionVisitor)
    }
}

/// Reads the one table under `[controller]`.
struct SectionVisitor;

impl<'de> Visitor<'de> for SectionVisitor {
    type Value = ControllerConfig;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "one controller table, e.g. `[controller.{}]`", SHIPPED_CONTROLLERS[0])
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let Some(name) = map.next_key::<String>()? else {
            return Err(de::Error::custom(format!(
                "no controller: add one table, e.g. `[controller.{}]`",
                SHIPPED_CONTROLLERS[0]
            )));
        };
        let config = match name.as_str() {
            "collision_free_formation" => ControllerConfig::CollisionFreeFormation(map.next_value()?),
            "cascade_pid" => ControllerConfig::CascadePid(map.next_value()?),
            "delay_synchronization" => ControllerConfig::DelaySynchronization(map.next_value()?),
            "pbsmc" => ControllerConfig::Pbsmc(map.next_value()?),
            "consensus_formation" => ControllerConfig::ConsensusFormation(map.next_value()?),
            "improved_smc" => ControllerConfig::ImprovedSmc(map.next_value()?),
            "dmpc" => ControllerConfig::Dmpc(map.next_value()?),
            "slung_load_transport" => ControllerConfig::SlungLoadTransport(map.next_value()?),
            "target_fencing" => ControllerConfig::TargetFencing(map.next_value()?),
            _ => ControllerConfig::Registered(RegisteredSection { name, table: map.next_value()? }),
        };
        if let Some(second) = map.next_key::<String>()? {
            return Err(de::Error::custom(format!(
                "one controller per scenario: `{}` and `{second}` both given",
                config.name()
            )));
        }
        Ok(config)
    }
}
