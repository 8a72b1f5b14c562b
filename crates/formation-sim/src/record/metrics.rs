//! `/metrics`: `formation.Metrics`, the swarm-wide metrics of one frame.
//!
//! ```json
//! { "time": 1.5, "min_distance": 7.2, "min_pair": [0, 3], "sync_error": 0.04,
//!   "formation_error": 0.3, "disturbance_error": [0.01, ...], "link_count": 12 }
//! ```
//!
//! The scalars are plotted by Foxglove, whose schema parser cannot take a nullable number:
//! `min_distance`, `sync_error` and `formation_error` are left out of the message when they
//! are not finite (or, for `formation_error`, not defined). `disturbance_error` has one entry
//! per agent (none without an observer), `null` where not finite.

use serde::Serialize;
use serde_json::{Value, json};

use super::MetricsFrame;
use super::protobuf::{ProtoMessage, ProtoWriter};
use super::schema::{array_of_len, integer, number, object_with_optional};

/// Schema name of the `/metrics` channel.
pub const METRICS: &str = "formation.Metrics";

/// The `/metrics` message of one frame.
#[derive(Serialize)]
pub(crate) struct Metrics<'a> {
    time: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    min_distance: Option<f64>,
    min_pair: [usize; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    sync_error: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    formation_error: Option<f64>,
    disturbance_error: &'a [f64],
    link_count: usize,
}

impl<'a> Metrics<'a> {
    /// The message of `metrics` at `time` [s].
    pub(crate) fn new(time: f64, metrics: &'a MetricsFrame) -> Self {
        let finite = |x: f64| x.is_finite().then_some(x);
        Self {
            time,
            min_distance: finite(metrics.min_distance),
            min_pair: metrics.min_pair,
            sync_error: finite(metrics.sync_error),
            formation_error: metrics.formation_error.and_then(finite),
            disturbance_error: &metrics.disturbance_error,
            link_count: metrics.link_count,
        }
    }
}

impl ProtoMessage for Metrics<'_> {
    /// `formation.Metrics` (`proto/formation.proto`): a scalar left out of the JSON is NaN.
    fn write_fields(&self, w: &mut ProtoWriter<'_>) {
        w.double(1, self.time);
        w.double(2, self.min_distance.unwrap_or(f64::NAN));
        w.uints(3, &self.min_pair.map(|i| i as u64));
        w.double(4, self.sync_error.unwrap_or(f64::NAN));
        w.double(5, self.formation_error.unwrap_or(f64::NAN));
        w.doubles(6, self.disturbance_error.iter().copied());
        w.uint(7, self.link_count as u64);
    }
}

/// The JSON Schema of `formation.Metrics`.
pub(crate) fn metrics_schema() -> Value {
    let disturbance_error = json!({
        "type": "array",
        "items": { "type": ["number", "null"] },
        "description": "|d_i - d_hat_i| per agent [N]; empty without an observer; null where not finite",
    });
    object_with_optional(
        METRICS,
        "Swarm-wide metrics at one time",
        vec![
            ("time", number("simulation time [s]")),
            ("min_distance", number("minimum pairwise distance [m]; absent when not finite")),
            ("min_pair", array_of_len(integer("agent index"), 2, "the agents at the minimum distance")),
            ("sync_error", number("synchronisation error mu(t); absent when not finite")),
            ("formation_error", number("formation error [m]; absent when undefined or not finite")),
            ("link_count", integer("communication links up")),
        ],
        vec![("disturbance_error", disturbance_error)],
        vec!["time", "min_pair", "disturbance_error", "link_count"],
    )
}

#[cfg(test)]
mod tests {
    use super::super::schema::check::{foxglove_parsable, validate};
    use super::*;

    fn metrics(min_distance: f64, formation_error: Option<f64>, disturbance_error: Vec<f64>) -> MetricsFrame {
        MetricsFrame {
            min_distance,
            min_pair: [1, 2],
            sync_error: 0.5,
            formation_error,
            disturbance_error,
            link_count: 3,
        }
    }

    #[test]
    fn schema_is_parsable_by_foxglove_and_messages_match_it() {
        let schema = metrics_schema();
        assert_eq!(foxglove_parsable(&schema), Ok(()));
        for m in [
            metrics(2.0, Some(0.1), vec![0.1, 0.2, 0.3]),
            metrics(f64::INFINITY, None, vec![]),
            metrics(f64::NAN, Some(f64::NAN), vec![f64::NAN, 0.0]),
        ] {
            let message = serde_json::to_value(Metrics::new(1.0, &m)).expect("serialisable");
            assert_eq!(validate(&message, &schema, ""), Ok(()), "{message}");
        }
    }

    #[test]
    fn undefined_and_non_finite_scalars_are_left_out() {
        let m = metrics(f64::INFINITY, None, vec![f64::NAN, 0.25]);
        let text = serde_json::to_string(&Metrics::new(2.0, &m)).expect("serialisable");
        assert_eq!(
            text,
            r#"{"time":2.0,"min_pair":[1,2],"sync_error":0.5,"disturbance_error":[null,0.25],"link_count":3}"#
        );
    }
}
