//! `/payload`: `formation.Payload`, P2's load and cables at one frame (written only for the
//! slung-load plant; other runs' logs have no such channel).
//!
//! ```json
//! { "time": 1.5, "slack": [false, ...], "slack_count": 0,
//!   "load_position": [x, y, z], "load_velocity": [...], "load_reference": [...],
//!   "tensions": [T_1, ...], "cable_lengths": [L_1, ...],
//!   "cable_forces": [[x, y, z], ...], "wind": [...], "fault_forces": [[...], ...], "downwash": [...] }
//! ```
//!
//! `load_reference` is there only when the controller has one (P2's `zeta_l^d`). A tension
//! below zero is a cable the rigid model makes push: `slack` flags it. The true unmodelled
//! force on drone `i` (`/swarm/state` `disturbances`, the EDO's target) is
//! `cable_forces[i] + wind + fault_forces[i]` plus the scenario's `[disturbance]` forces.
//! Non-finite numbers are `null`; those fields sit under `patternProperties` (see `schema`).

use serde::Serialize;
use serde_json::Value;

use super::protobuf::{ProtoMessage, ProtoWriter};
use super::schema::{array_of_len, boolean, integer, number, object_with_optional, vec3, vec3_rows};

/// Schema name of the `/payload` channel.
pub const PAYLOAD: &str = "formation.Payload";

/// The load and its cables at one recorded step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PayloadFrame {
    /// simulation time [s]
    pub time: f64,
    /// per cable: the tension is negative (the cable would be slack)
    pub slack: Vec<bool>,
    /// cables slack at this step
    pub slack_count: usize,
    /// load position [m]
    pub load_position: [f64; 3],
    /// load velocity [m/s]
    pub load_velocity: [f64; 3],
    /// the controller's load reference `zeta_l^d` [m], where it has one
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_reference: Option<[f64; 3]>,
    /// per cable: tension [N]
    pub tensions: Vec<f64>,
    /// per cable: length [m]
    pub cable_lengths: Vec<f64>,
    /// per drone: the cable's force on it [N]
    pub cable_forces: Vec<[f64; 3]>,
    /// the wind gust force on each drone [N]
    pub wind: [f64; 3],
    /// per drone: the force the actuator fault adds [N]
    pub fault_forces: Vec<[f64; 3]>,
    /// the downwash force on the load [N]
    pub downwash: [f64; 3],
}

impl ProtoMessage for PayloadFrame {
    /// `formation.Payload` (`proto/formation.proto`); no `load_reference` without one.
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.double(1, self.time);
        w.booleans(2, self.slack.iter().copied());
        w.uint(3, self.slack_count as u64);
        w.vec3(4, &self.load_position);
        w.vec3(5, &self.load_velocity);
        if let Some(reference) = &self.load_reference {
            w.vec3(6, reference);
        }
        w.doubles(7, self.tensions.iter().copied());
        w.doubles(8, self.cable_lengths.iter().copied());
        for force in &self.cable_forces {
            w.vec3(9, force);
        }
        w.vec3(10, &self.wind);
        for force in &self.fault_forces {
            w.vec3(11, force);
        }
        w.vec3(12, &self.downwash);
    }
}

/// The JSON Schema of `formation.Payload` for `cables` cables.
pub(crate) fn payload_schema(cables: usize) -> Value {
    let n = cables;
    let numbers = |d: &str| serde_json::json!({ "type": "array", "items": { "type": ["number", "null"] }, "minItems": n, "maxItems": n, "description": d });
    object_with_optional(
        PAYLOAD,
        "P2: the slung load, its cables and the parts of each drone's true disturbance at one time",
        vec![
            ("time", number("simulation time [s]")),
            ("slack", array_of_len(boolean("slack"), n, "per cable: the tension is negative (slack)")),
            ("slack_count", integer("cables slack at this time")),
        ],
        vec![
            ("load_position", vec3("load position [m]")),
            ("load_velocity", vec3("load velocity [m/s]")),
            ("load_reference", vec3("the controller's load reference zeta_l^d [m]; absent without one")),
            ("tensions", numbers("per cable: tension [N]; negative: slack")),
            ("cable_lengths", numbers("per cable: |zeta_i - zeta_l| [m]")),
            ("cable_forces", vec3_rows(n, "per drone: the cable's force on it [N]")),
            ("wind", vec3("the wind gust force on each drone [N]")),
            ("fault_forces", vec3_rows(n, "per drone: what the actuator fault adds to the nominal thrust [N]")),
            ("downwash", vec3("the downwash force on the load [N]")),
        ],
        vec![
            "time",
            "slack",
            "slack_count",
            "load_position",
            "load_velocity",
            "tensions",
            "cable_lengths",
            "cable_forces",
            "wind",
            "fault_forces",
            "downwash",
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::super::schema::check::{foxglove_parsable, validate};
    use super::*;

    fn frame(reference: Option<[f64; 3]>) -> PayloadFrame {
        PayloadFrame {
            time: 0.5,
            slack: vec![false, true],
            slack_count: 1,
            load_position: [0.0, 0.0, 2.0],
            load_velocity: [0.1, f64::NAN, 0.0],
            load_reference: reference,
            tensions: vec![4.0, -0.2],
            cable_lengths: vec![3.0, 3.0],
            cable_forces: vec![[0.0, 0.0, -4.0], [0.0, 0.0, 0.2]],
            wind: [0.5, 0.0, 0.0],
            fault_forces: vec![[0.0; 3], [0.0, 0.0, -0.5]],
            downwash: [0.0, 0.0, -1.0],
        }
    }

    #[test]
    fn schema_is_parsable_by_foxglove_and_messages_match_it() {
        let schema = payload_schema(2);
        assert_eq!(foxglove_parsable(&schema), Ok(()));
        for f in [frame(None), frame(Some([0.0, 0.0, 2.5]))] {
            let message = serde_json::to_value(&f).expect("serialisable");
            assert_eq!(validate(&message, &schema, ""), Ok(()), "{message}");
            assert!(validate(&message, &payload_schema(3), "").is_err());
        }
    }

    #[test]
    fn non_finite_numbers_are_null_and_a_missing_reference_is_left_out() {
        let text = serde_json::to_string(&frame(None)).expect("serialisable");
        assert!(text.contains(r#""load_velocity":[0.1,null,0.0]"#), "{text}");
        assert!(!text.contains("load_reference"), "{text}");
        assert!(text.starts_with(r#"{"time":0.5,"slack":[false,true],"slack_count":1,"#), "{text}");
    }
}
