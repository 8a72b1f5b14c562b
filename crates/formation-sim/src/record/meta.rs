//! `/meta`: `formation.Meta`, what a recording is of, and the MCAP metadata record `formation`.

use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::{Value, json};

use super::protobuf::{ProtoMessage, ProtoWriter};
use super::schema::{array, integer, number, object, string};

/// Schema name of the `/meta` channel.
pub const META: &str = "formation.Meta";

/// Name of the MCAP metadata record that carries the same fields as text.
pub const METADATA_NAME: &str = "formation";

/// What a recording is of: written once as the metadata record [`METADATA_NAME`] and as the
/// `/meta` message at t = 0.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RecordMeta {
    /// scenario name
    pub scenario: String,
    /// path of the scenario file
    pub source: String,
    /// the run's random seed
    pub seed: u64,
    /// the run's id, the same as its `summary.json`'s (see [`crate::run_id`])
    pub run_id: String,
    /// number of agents; every frame has exactly this many
    pub agent_count: usize,
    /// safety distance [m], finite and non-negative, 0 when the controller has none; drawn as
    /// translucent spheres of diameter `safety_distance` (two touch exactly at that distance)
    pub safety_distance: f64,
    /// controller name
    pub controller: String,
    /// bound on the control effort (P0: `F_max` [N]), 0 when the controller has none
    pub command_limit: f64,
    /// plant name
    pub plant: String,
    /// names of the command breakdown terms, in the order of every [`AgentFrame::terms`](super::AgentFrame::terms); distinct
    pub term_names: Vec<String>,
}

impl RecordMeta {
    /// Why this metadata cannot describe a recording, if it cannot.
    pub(crate) fn problem(&self) -> Option<String> {
        if !(self.safety_distance.is_finite() && self.safety_distance >= 0.0) {
            return Some(format!("safety_distance must be finite and non-negative, got {}", self.safety_distance));
        }
        if !(self.command_limit.is_finite() && self.command_limit >= 0.0) {
            return Some(format!("command_limit must be finite and non-negative, got {}", self.command_limit));
        }
        if self.agent_count == 0 {
            return Some("agent_count must be at least 1".to_string());
        }
        for (k, name) in self.term_names.iter().enumerate() {
            if self.term_names[..k].contains(name) {
                return Some(format!("term name `{name}` appears twice in term_names"));
            }
        }
        None
    }

    /// The fields as text, for the MCAP metadata record (`term_names` as a JSON array).
    pub(crate) fn metadata(&self) -> BTreeMap<String, String> {
        let term_names = serde_json::to_string(&self.term_names).unwrap_or_default();
        [
            ("scenario", self.scenario.clone()),
            ("source", self.source.clone()),
            ("seed", self.seed.to_string()),
            ("run_id", self.run_id.clone()),
            ("agent_count", self.agent_count.to_string()),
            ("safety_distance", self.safety_distance.to_string()),
            ("controller", self.controller.clone()),
            ("command_limit", self.command_limit.to_string()),
            ("plant", self.plant.clone()),
            ("term_names", term_names),
        ]
        .into_iter()
        .map(|(key, value)| (key.to_string(), value))
        .collect()
    }
}

impl ProtoMessage for RecordMeta {
    /// `formation.Meta` (`proto/formation.proto`).
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.string(1, &self.scenario);
        w.string(2, &self.source);
        w.uint(3, self.seed);
        w.string(4, &self.run_id);
        w.uint(5, self.agent_count as u64);
        w.double(6, self.safety_distance);
        w.string(7, &self.controller);
        w.double(8, self.command_limit);
        w.string(9, &self.plant);
        for name in &self.term_names {
            w.string(10, name);
        }
    }
}

/// The JSON Schema of `formation.Meta`.
pub(crate) fn meta_schema() -> Value {
    let safety_distance =
        json!({ "type": "number", "minimum": 0, "description": "safety distance [m]; 0 when the controller has none" });
    object(
        META,
        "What the recording is of",
        vec![
            ("scenario", string("scenario name")),
            ("source", string("path of the scenario file")),
            ("seed", integer("random seed")),
            ("run_id", string("the run's id, the same as its summary.json's")),
            ("agent_count", integer("number of agents")),
            ("safety_distance", safety_distance),
            ("controller", string("controller name")),
            ("command_limit", number("bound on the control effort; 0 when the controller has none")),
            ("plant", string("plant name")),
            ("term_names", array(string("term name"), "command breakdown terms, in order")),
        ],
        vec![],
    )
}

#[cfg(test)]
mod tests {
    use super::super::schema::check::{foxglove_parsable, validate};
    use super::*;

    fn meta() -> RecordMeta {
        RecordMeta {
            scenario: "p0".into(),
            source: "scenarios/p0.toml".into(),
            seed: 7,
            run_id: "0123456789abcdef".into(),
            agent_count: 3,
            safety_distance: 8.0,
            controller: "collision_free_formation".into(),
            command_limit: 50.0,
            plant: "fixed_wing".into(),
            term_names: vec!["consensus".into(), "repulsion".into()],
        }
    }

    #[test]
    fn schema_is_parsable_by_foxglove_and_messages_match_it() {
        let schema = meta_schema();
        assert_eq!(foxglove_parsable(&schema), Ok(()));
        let message = serde_json::to_value(meta()).expect("serialisable");
        assert_eq!(validate(&message, &schema, ""), Ok(()));
    }

    #[test]
    fn metadata_record_holds_every_field_as_text() {
        let m = meta().metadata();
        assert_eq!(m.len(), 10);
        assert_eq!(m["seed"], "7");
        assert_eq!(m["safety_distance"], "8");
        assert_eq!(m["term_names"], r#"["consensus","repulsion"]"#);
    }

    #[test]
    fn bad_safety_distance_no_agents_and_duplicate_terms_are_refused() {
        assert_eq!(meta().problem(), None);
        assert_eq!(RecordMeta { safety_distance: 0.0, ..meta() }.problem(), None);
        assert!(RecordMeta { agent_count: 0, ..meta() }.problem().is_some());
        for d in [-1.0, f64::NAN, f64::INFINITY] {
            assert!(RecordMeta { safety_distance: d, ..meta() }.problem().is_some());
        }
        let twice = RecordMeta { term_names: vec!["a".into(), "a".into()], ..meta() };
        assert!(twice.problem().is_some_and(|p| p.contains("`a`")));
    }
}
