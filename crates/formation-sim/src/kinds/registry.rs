//! The one place that lists the controller kinds: the shipped ones (one line each) and the
//! kinds users register from their own crates.

use std::ops::Deref;
use std::sync::{Arc, PoisonError, RwLock};

use serde::de::DeserializeOwned;

use super::controller_kind::ControllerKind;
use crate::ConfigError;
use crate::scenario::controller_config::SHIPPED_CONTROLLERS;
use crate::scenario::{ControllerConfig, RegisteredSection};

/// Reads a registered kind's `[controller.<name>]` table into the kind.
pub type ParseController = dyn Fn(&toml::Table) -> Result<Box<dyn ControllerKind>, ConfigError> + Send + Sync;

/// The kinds registered from outside, by name.
static REGISTERED: RwLock<Vec<(String, Arc<ParseController>)>> = RwLock::new(Vec::new());

/// A controller's kind: borrowed from a shipped section, or parsed from a registered table.
pub enum KindRef<'a> {
    /// a shipped kind (the section is its kind)
    Shipped(&'a dyn ControllerKind),
    /// a registered kind, parsed from its table
    Registered(Box<dyn ControllerKind>),
}

impl<'a> Deref for KindRef<'a> {
    type Target = dyn ControllerKind + 'a;

    fn deref(&self) -> &Self::Target {
        match self {
            KindRef::Shipped(k) => *k,
            KindRef::Registered(k) => k.as_ref(),
        }
    }
}

/// The kind of `config`; a registered table is parsed (errors at `controller.<name>.<key>`).
pub fn controller_kind(config: &ControllerConfig) -> Result<KindRef<'_>, ConfigError> {
    let kind: &dyn ControllerKind = match config {
        ControllerConfig::CollisionFreeFormation(k) => k,
        ControllerConfig::CascadePid(k) => k,
        ControllerConfig::DelaySynchronization(k) => k,
        ControllerConfig::Pbsmc(k) => k,
        ControllerConfig::ConsensusFormation(k) => k,
        ControllerConfig::ImprovedSmc(k) => k,
        ControllerConfig::Dmpc(k) => k,
        ControllerConfig::SlungLoadTransport(k) => k,
        ControllerConfig::TargetFencing(k) => k,
        ControllerConfig::Registered(r) => return registered_kind(r).map(KindRef::Registered),
    };
    Ok(KindRef::Shipped(kind))
}

/// Registers a controller kind under `name`: scenarios with `[controller.<name>]` are then
/// read by `parse` and run like the shipped kinds (run, compare, the safety filter).
/// Registering a name again replaces the earlier parser; a shipped kind's name is refused.
pub fn register_controller(
    name: &str,
    parse: impl Fn(&toml::Table) -> Result<Box<dyn ControllerKind>, ConfigError> + Send + Sync + 'static,
) -> Result<(), ConfigError> {
    if SHIPPED_CONTROLLERS.contains(&name) {
        return Err(ConfigError::new(format!("controller.{name}"), "a shipped controller kind has this name"));
    }
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(ConfigError::new("controller", format!("`{name}`: a kind's name is letters, digits and `_`")));
    }
    let mut kinds = REGISTERED.write().unwrap_or_else(PoisonError::into_inner);
    kinds.retain(|(n, _)| n != name);
    kinds.push((name.to_string(), Arc::new(parse)));
    Ok(())
}

/// The names of the registered kinds, in registration order.
pub fn registered_controllers() -> Vec<String> {
    REGISTERED.read().unwrap_or_else(PoisonError::into_inner).iter().map(|(n, _)| n.clone()).collect()
}

/// A registered kind's table deserialised into its section type `T`, errors at `controller.<name>`.
pub fn section<T: DeserializeOwned>(name: &str, table: &toml::Table) -> Result<T, ConfigError> {
    table.clone().try_into::<T>().map_err(|e| ConfigError::new(format!("controller.{name}"), e.message().trim()))
}

fn registered_kind(r: &RegisteredSection) -> Result<Box<dyn ControllerKind>, ConfigError> {
    let parse = REGISTERED
        .read()
        .unwrap_or_else(PoisonError::into_inner)
        .iter()
        .find(|(n, _)| *n == r.name)
        .map(|(_, p)| Arc::clone(p));
    let Some(parse) = parse else {
        let registered = registered_controllers();
        let others =
            if registered.is_empty() { String::new() } else { format!("; registered: {}", registered.join(", ")) };
        return Err(ConfigError::new(
            format!("controller.{}", r.name),
            format!("no controller kind of this name (shipped: {}{others})", SHIPPED_CONTROLLERS.join(", ")),
        ));
    };
    parse(&r.table)
}
