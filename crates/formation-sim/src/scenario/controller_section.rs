//! How `[controller.<name>]` reads and writes: a shipped kind's table into its typed
//! section (errors located by the TOML parser), any other name kept as a table for the
//! kinds registry.

use std::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use super::controller_config::{ControllerConfig, SHIPPED_CONTROLLERS};

/// Declares the shipped controller sections once, as `Variant(Type) = "name"`: the
/// `ControllerConfig` enum (with the `Registered` variant for every other name), the list of
/// names, `name()`, and how each section is written and read.
macro_rules! controller_sections {
    ($($(#[doc = $doc:literal])* $variant:ident($ty:ty) = $name:literal,)*) => {
        /// The controller, as `[controller.<kind>]`: one of the shipped kinds, or a kind a user
        /// registered (`formation_sim::kinds::register_controller`), kept as its TOML table.
        #[derive(Clone, Debug, PartialEq)]
        pub enum ControllerConfig {
            $($(#[doc = $doc])* $variant($ty),)*
            /// a kind registered from outside the simulator, resolved by the kinds registry
            Registered(RegisteredSection),
        }

        /// The names of the shipped kinds, in the order `formation list` and errors show them.
        pub const SHIPPED_CONTROLLERS: &[&str] = &[$($name),*];

        impl ControllerConfig {
            /// The controller's name in logs and messages.
            pub fn name(&self) -> &str {
                match self {
                    $(ControllerConfig::$variant(_) => $name,)*
                    ControllerConfig::Registered(r) => &r.name,
                }
            }

            /// The section named `name`, read from the next value of `map`.
            pub(super) fn read_section<'de, A: serde::de::MapAccess<'de>>(
                name: String,
                map: &mut A,
            ) -> Result<Self, A::Error> {
                Ok(match name.as_str() {
                    $($name => ControllerConfig::$variant(map.next_value()?),)*
                    _ => ControllerConfig::Registered(RegisteredSection { name, table: map.next_value()? }),
                })
            }
        }

        impl serde::Serialize for ControllerConfig {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                use serde::ser::SerializeMap;
                let mut map = serializer.serialize_map(Some(1))?;
                match self {
                    $(ControllerConfig::$variant(c) => map.serialize_entry($name, c)?,)*
                    ControllerConfig::Registered(r) => map.serialize_entry(&r.name, &r.table)?,
                }
                map.end()
            }
        }
    };
}
pub(crate) use controller_sections;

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
        let config = ControllerConfig::read_section(name, &mut map)?;
        if let Some(second) = map.next_key::<String>()? {
            return Err(de::Error::custom(format!(
                "one controller per scenario: `{}` and `{second}` both given",
                config.name()
            )));
        }
        Ok(config)
    }
}
