//! `/swarm/state`: `formation.SwarmState`, every agent of one frame in one message.
//!
//! Each per-agent quantity is an `(N, 3)` array of rows in agent order, so a reader gets
//! `numpy.array(msg["positions"])` of shape `(N, 3)`:
//!
//! ```json
//! { "time": 1.5,
//!   "positions": [[x, y, z], ...], "velocities": [...], "attitudes": [...], "commands": [...],
//!   "efforts": [e, ...],
//!   "terms": { "<term name>": [[x, y, z], ...], ... },
//!   "disturbances": [[...], ...], "disturbance_estimates": [[...] or null, ...],
//!   "saturated": [false, ...], "non_finite_input": [false, ...], "barrier_breached": [false, ...] }
//! ```
//!
//! `terms` has one key per [`RecordMeta::term_names`](super::RecordMeta::term_names), written
//! in that order. A non-finite number is written as `null`; the schema allows it there.

use serde::ser::{Serialize, SerializeMap, Serializer};
use serde_json::Value;

use super::protobuf::{ProtoMessage, ProtoWriter};
use super::schema::{array_of_len, boolean, number, object, optional_vec3_rows, vec3_rows};
use super::{AgentFrame, Frame};

/// Schema name of the `/swarm/state` channel.
pub const SWARM_STATE: &str = "formation.SwarmState";

/// The `/swarm/state` message of one frame.
#[derive(serde::Serialize)]
pub(crate) struct SwarmState<'a> {
    time: f64,
    positions: Rows<'a>,
    velocities: Rows<'a>,
    attitudes: Rows<'a>,
    commands: Rows<'a>,
    efforts: Vec<f64>,
    terms: Terms<'a>,
    disturbances: Rows<'a>,
    disturbance_estimates: Vec<Option<[f64; 3]>>,
    saturated: Vec<bool>,
    non_finite_input: Vec<bool>,
    barrier_breached: Vec<bool>,
}

impl<'a> SwarmState<'a> {
    /// The message of `frame`, whose agents carry one term per name in `term_names`.
    pub(crate) fn new(frame: &'a Frame, term_names: &'a [String]) -> Self {
        let agents = frame.agents.as_slice();
        let rows = |field: fn(&AgentFrame) -> &[f64; 3]| Rows { agents, field };
        Self {
            time: frame.time,
            positions: rows(|a| &a.position),
            velocities: rows(|a| &a.velocity),
            attitudes: rows(|a| &a.attitude),
            commands: rows(|a| &a.command),
            efforts: agents.iter().map(|a| a.effort).collect(),
            terms: Terms { agents, names: term_names },
            disturbances: rows(|a| &a.disturbance),
            disturbance_estimates: agents.iter().map(|a| a.disturbance_estimate).collect(),
            saturated: agents.iter().map(|a| a.saturated).collect(),
            non_finite_input: agents.iter().map(|a| a.non_finite_input).collect(),
            barrier_breached: agents.iter().map(|a| a.barrier_breached).collect(),
        }
    }
}

/// One `[x, y, z]` field of every agent, serialised as rows without copying.
struct Rows<'a> {
    agents: &'a [AgentFrame],
    field: fn(&AgentFrame) -> &[f64; 3],
}

impl Serialize for Rows<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.agents.iter().map(self.field))
    }
}

/// The command breakdown: `{ name: rows }` in the order of the term names.
struct Terms<'a> {
    agents: &'a [AgentFrame],
    names: &'a [String],
}

impl Serialize for Terms<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.names.len()))?;
        for (k, name) in self.names.iter().enumerate() {
            map.serialize_entry(name, &TermRows { agents: self.agents, k })?;
        }
        map.end()
    }
}

/// Term `k` of every agent.
struct TermRows<'a> {
    agents: &'a [AgentFrame],
    k: usize,
}

impl Serialize for TermRows<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        // the recorder checked that every agent has every term
        serializer.collect_seq(self.agents.iter().map(|a| a.terms.get(self.k)))
    }
}

/// Row of NaNs, written for an agent without a disturbance estimate (or a term).
const NAN_ROW: [f64; 3] = [f64::NAN; 3];

impl ProtoMessage for SwarmState<'_> {
    /// `formation.SwarmState` (`proto/formation.proto`).
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.double(1, self.time);
        for (field, rows) in [(2, &self.positions), (3, &self.velocities), (4, &self.attitudes), (5, &self.commands)] {
            rows.write(field, w);
        }
        w.doubles(6, self.efforts.iter().copied());
        for (k, name) in self.terms.names.iter().enumerate() {
            w.nested(7, |w| {
                w.string(1, name);
                for agent in self.terms.agents {
                    // the recorder checked that every agent has every term
                    w.vec3(2, agent.terms.get(k).unwrap_or(&NAN_ROW));
                }
            });
        }
        self.disturbances.write(8, w);
        for estimate in &self.disturbance_estimates {
            w.vec3(9, estimate.as_ref().unwrap_or(&NAN_ROW));
        }
        w.booleans(10, self.disturbance_estimates.iter().map(Option::is_some));
        w.booleans(11, self.saturated.iter().copied());
        w.booleans(12, self.non_finite_input.iter().copied());
        w.booleans(13, self.barrier_breached.iter().copied());
    }
}

impl Rows<'_> {
    /// One `Vec3` message per agent on `field`.
    fn write(&self, field: u32, w: &mut ProtoWriter<'_>) {
        for agent in self.agents {
            w.vec3(field, (self.field)(agent));
        }
    }
}

/// The JSON Schema of `formation.SwarmState` for `agent_count` agents and these terms.
pub(crate) fn swarm_state_schema(agent_count: usize, term_names: &[String]) -> Value {
    let n = agent_count;
    let flags = |description: &str| array_of_len(boolean(description), n, description);
    let term_rows: Vec<(&str, Value)> =
        term_names.iter().map(|name| (name.as_str(), vec3_rows(n, "this term of each agent"))).collect();
    let terms =
        object("formation.CommandTerms", "The command breakdown of each agent, one key per term", term_rows, vec![]);
    object(
        SWARM_STATE,
        "The state, command and flags of every agent at one time; rows in agent order",
        vec![
            ("time", number("simulation time [s]")),
            (
                "efforts",
                array_of_len(
                    number("control effort"),
                    n,
                    "control effort of each agent, in the controller's measure (P0: manoeuvring force [N])",
                ),
            ),
            ("saturated", flags("the command hit its saturation limit")),
            ("non_finite_input", flags("the controller received a non-finite input")),
            ("barrier_breached", flags("the agent is inside a barrier")),
        ],
        vec![
            ("positions", vec3_rows(n, "position in the world frame [m]; null where not finite")),
            ("velocities", vec3_rows(n, "velocity in the world frame [m/s]")),
            ("attitudes", vec3_rows(n, "attitude angles [rad]")),
            ("commands", vec3_rows(n, "the applied command, in the plant's units")),
            ("terms", terms),
            ("disturbances", vec3_rows(n, "true disturbance force [N]")),
            (
                "disturbance_estimates",
                optional_vec3_rows(n, "observer estimate of the disturbance [N]; null without one"),
            ),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::super::MetricsFrame;
    use super::super::schema::check::{foxglove_parsable, validate};
    use super::*;

    fn frame() -> Frame {
        let agent = |i: f64| AgentFrame {
            position: [i, 2.0 * i, 3.0 * i],
            velocity: [1.0, 0.0, f64::NAN],
            attitude: [0.0, 0.1, 0.2],
            orientation: [0.0, 0.0, 0.0, 1.0],
            command: [4.0, 5.0, 6.0],
            effort: 2.5,
            terms: vec![[1.0, 1.0, 1.0], [i, -i, 0.5]],
            disturbance: [0.0, 0.0, -1.0],
            disturbance_estimate: if i > 0.0 { Some([0.0, 0.0, -0.9]) } else { None },
            saturated: i > 0.0,
            non_finite_input: false,
            barrier_breached: false,
        };
        Frame {
            time: 0.25,
            agents: vec![agent(0.0), agent(1.0)],
            metrics: MetricsFrame {
                min_distance: 1.0,
                min_pair: [0, 1],
                sync_error: 0.0,
                formation_error: None,
                disturbance_error: vec![],
                link_count: 1,
            },
        }
    }

    #[test]
    fn rows_are_agent_major_and_terms_keep_their_order() {
        let names = vec!["consensus".to_string(), "anti_windup".to_string()];
        let f = frame();
        let text = serde_json::to_string(&SwarmState::new(&f, &names)).expect("serialisable");
        assert!(text.starts_with(r#"{"time":0.25,"positions":[[0.0,0.0,0.0],[1.0,2.0,3.0]]"#), "{text}");
        assert!(text.contains(r#""terms":{"consensus":[[1.0,1.0,1.0],[1.0,1.0,1.0]],"anti_windup":"#), "{text}");
        assert!(text.contains(r#""velocities":[[1.0,0.0,null],[1.0,0.0,null]]"#), "{text}");
        assert!(text.contains(r#""disturbance_estimates":[null,[0.0,0.0,-0.9]]"#), "{text}");
        assert!(text.contains(r#""saturated":[false,true]"#), "{text}");
    }

    #[test]
    fn schema_is_parsable_by_foxglove_and_messages_match_it() {
        let names = vec!["consensus".to_string(), "anti_windup".to_string()];
        let schema = swarm_state_schema(2, &names);
        assert_eq!(foxglove_parsable(&schema), Ok(()));
        let f = frame();
        let message = serde_json::to_value(SwarmState::new(&f, &names)).expect("serialisable");
        assert_eq!(validate(&message, &schema, ""), Ok(()));
        assert!(validate(&message, &swarm_state_schema(3, &names), "").is_err());
        assert!(validate(&message, &swarm_state_schema(2, &names[..1]), "").is_err());
    }
}
