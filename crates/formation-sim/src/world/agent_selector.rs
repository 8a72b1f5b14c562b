//! Which agents a disturbance acts on.
//! (The type is scenario data: it lives in `crate::scenario::agent_selector`.)

pub use crate::scenario::agent_selector::AgentSelector;
