//! `formation compare` on a P2 scenario: every `[compare]` label run with the slung-load
//! recorder and tabulated with P2 Table 4's indices (position MSE, MAE, attitude MSE, ISE,
//! chattering of the inputs), plus the envelope violations and the smallest cable tension.

use std::path::Path;

use serde::Serialize;

use crate::RunOptions;
use crate::compare::{CompareError, variants};
use crate::metrics::TrackingIndices;
use crate::run_traces::record_slung_load_with;
use crate::scenario::Scenario;

/// One row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlungLoadRow {
    /// label in `[compare]`
    pub label: String,
    /// Table 4's indices over the whole run
    pub indices: TrackingIndices,
    /// samples with a position or attitude error outside its envelope
    pub envelope_violations: usize,
    /// smallest cable tension [N]
    pub min_tension: f64,
    /// why the run stopped early, if it did
    pub diverged: Option<String>,
    /// separation and safety-filter figures (scenarios with a `[safety]` section)
    pub safety: Option<crate::compare::safety_rows::SafetyRow>,
}

/// Runs `labels` (all when empty) and gathers the rows.
pub fn compare_slung_load(s: &Scenario, labels: &[String]) -> Result<Vec<SlungLoadRow>, CompareError> {
    compare_slung_load_recorded(s, labels, None)
}

/// [`compare_slung_load`], recording each run to `<log_dir>/<label>.mcap` when `log_dir` is
/// given (for the overlaid curves of the compare page).
pub fn compare_slung_load_recorded(
    s: &Scenario,
    labels: &[String],
    log_dir: Option<&Path>,
) -> Result<Vec<SlungLoadRow>, CompareError> {
    let mut rows = Vec::new();
    for (label, variant) in variants(s, labels)? {
        let options = RunOptions { log: log_dir.map(|d| d.join(format!("{label}.mcap"))) };
        let t = record_slung_load_with(variant, options).map_err(|e| CompareError::Run(label.clone(), e))?;
        let (p, a) = t.envelope_violations();
        rows.push(SlungLoadRow {
            indices: t.indices(0.0),
            envelope_violations: p + a,
            min_tension: t.slack().0,
            diverged: t.diverged.clone(),
            safety: t.safety,
            label,
        });
    }
    Ok(rows)
}

/// The columns: Markdown header, CSV header.
pub const COLUMNS: [(&str, &str); 12] = [
    ("controller", "controller"),
    ("position MSE [m²]", "position_mse"),
    ("MAE [m]", "position_mae"),
    ("attitude MSE [rad²]", "attitude_mse"),
    ("ISE [m² s]", "position_ise"),
    ("chattering U1 [N/s]", "chatter_u1"),
    ("U2 [N/s]", "chatter_u2"),
    ("U3 [N/s]", "chatter_u3"),
    ("U4 [N m/s]", "chatter_u4"),
    ("outside envelope", "outside_envelope"),
    ("min tension [N]", "min_tension"),
    ("diverged", "diverged"),
];

/// The definitions printed under the table.
pub const LEGEND: &str = "errors to the formation slot zeta_l^d + delta_i, averaged over the drones; MAE: max |e|; \
     chattering: total variation of each commanded input per second; outside envelope: samples with an error \
     outside its own controller's envelope (none for plain SMC)";

/// The numbers of a row, in the order of [`COLUMNS`] between the label and `diverged`.
fn numbers(r: &SlungLoadRow) -> [f64; 10] {
    let i = &r.indices;
    let c = i.chattering;
    let (mse, mae, att, ise) = (i.position_mse, i.position_mae, i.attitude_mse, i.position_ise);
    [mse, mae, att, ise, c[0], c[1], c[2], c[3], r.envelope_violations as f64, r.min_tension]
}

/// The table's cells as printed, one row per controller, in the order of [`COLUMNS`].
pub fn cells(rows: &[SlungLoadRow]) -> Vec<Vec<String>> {
    rows.iter()
        .map(|r| {
            let n = numbers(r);
            let shown = [
                format!("{:.2e}", n[0]),
                format!("{:.3}", n[1]),
                format!("{:.2e}", n[2]),
                format!("{:.3}", n[3]),
                format!("{:.1}", n[4]),
                format!("{:.1}", n[5]),
                format!("{:.1}", n[6]),
                format!("{:.2}", n[7]),
                format!("{}", r.envelope_violations),
                format!("{:.2}", n[9]),
            ];
            std::iter::once(r.label.clone())
                .chain(shown)
                .chain([r.diverged.clone().unwrap_or_else(|| "no".into())])
                .collect()
        })
        .collect()
}

/// A Markdown table of the rows with its legend.
pub fn to_markdown(rows: &[SlungLoadRow]) -> String {
    let header: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
    let mut out = format!("| {} |\n|{}\n", header.join(" | "), "---|".repeat(COLUMNS.len()));
    for c in cells(rows) {
        out.push_str(&format!("| {} |\n", c.join(" | ")));
    }
    out.push_str(&format!("\n{LEGEND}\n"));
    out
}

/// CSV with a header line.
pub fn to_csv(rows: &[SlungLoadRow]) -> String {
    let header: Vec<&str> = COLUMNS.iter().map(|c| c.1).collect();
    let mut out = format!("{}\n", header.join(","));
    for r in rows {
        let n = numbers(r).map(|x| x.to_string());
        out.push_str(&format!("{},{},{}\n", r.label, n.join(","), r.diverged.is_some()));
    }
    out
}
