//! The communication network: topology, per-link delays `T_ij(t)` and losses, and the
//! bounded history from which a receiver reads `v_j(t - T_ij(t))` (P0 section 3.3).

pub mod channel;
pub mod config;
pub mod delay;
pub mod graph;
mod history;
mod link;
pub mod link_faults;
pub mod topology;

pub use channel::{LinkInfo, Network, NetworkStats};
pub use config::{LinkDelay, NetworkConfig};
pub use delay::DelayProfile;
pub use graph::{is_strongly_connected, reaches};
pub use link_faults::LinkFaults;
pub use topology::{Edge, TopologyConfig};
