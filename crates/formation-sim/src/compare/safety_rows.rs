//! The safety columns of `formation compare`: separation kept, deviation from the nominal
//! command, infeasible events and the filter's time per call, for every row of a scenario
//! with a `[safety]` section (rows with `filter = "none"` show what the controller does alone).

use serde::Serialize;

use crate::Simulation;
use crate::compare::Comparison;
use crate::safety::safety_summary::{SafetySummary, filter_time_percentiles};

/// One row's safety figures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SafetyRow {
    /// the separation judged [m]
    pub safety_distance: f64,
    /// pairs that came closer than `safety_distance` (separation violations)
    pub violating_pairs: usize,
    /// closest approach of any pair [m]
    pub min_distance: f64,
    /// mean `|F - F_nom|` over the filter's calls [N] (0 without filter)
    pub mean_deviation: f64,
    /// filter calls with infeasible constraints
    pub infeasible_events: usize,
    /// median wall-clock time of a filter call [us] (NaN without filter; machine-dependent)
    pub filter_time_median_us: f64,
    /// 99th percentile of the same [us]
    pub filter_time_p99_us: f64,
}

impl SafetyRow {
    /// The figures of a finished run (`None` when its scenario has no `[safety]` section).
    pub fn of(sim: &Simulation) -> Option<Self> {
        let s = sim.scenario();
        let section = s.safety.as_ref()?;
        let kind_distance = crate::kinds::controller_kind(&s.controller).ok().and_then(|k| k.safety_distance());
        let d = section.safety_distance.or(kind_distance).unwrap_or(0.0);
        let m = sim.metrics().summary();
        let stats = sim.safety_stats();
        let summary = SafetySummary::of(stats.iter().copied());
        let (median, p99) = filter_time_percentiles(stats.iter().copied());
        Some(Self {
            safety_distance: d,
            violating_pairs: m.pair_min_distance.iter().filter(|p| p.distance < d).count(),
            min_distance: m.min_pairwise_distance.map_or(f64::INFINITY, |p| p.distance),
            mean_deviation: summary.as_ref().map_or(0.0, |s| s.mean_deviation),
            infeasible_events: summary.as_ref().map_or(0, |s| s.infeasible_events),
            filter_time_median_us: median,
            filter_time_p99_us: p99,
        })
    }
}

const HEADER: [&str; 8] = [
    "controller",
    "pairs closer than D",
    "min distance [m]",
    "D [m]",
    "mean |F - F_nom| [N]",
    "infeasible events",
    "filter median [us]",
    "filter p99 [us]",
];

/// The safety table's rows: label and figures of each run that has them.
fn safety_cells<'a>(rows: impl Iterator<Item = (&'a str, &'a SafetyRow)>) -> Vec<[String; 8]> {
    let us = |x: f64| if x.is_nan() { "-".to_string() } else { format!("{x:.2}") };
    rows.map(|(label, s)| {
        [
            label.to_string(),
            s.violating_pairs.to_string(),
            format!("{:.2}", s.min_distance),
            format!("{:.1}", s.safety_distance),
            format!("{:.3}", s.mean_deviation),
            s.infeasible_events.to_string(),
            us(s.filter_time_median_us),
            us(s.filter_time_p99_us),
        ]
    })
    .collect()
}

/// The safety table of `rows` as Markdown (`None` when no row has safety figures).
pub fn safety_markdown<'a>(rows: impl Iterator<Item = (&'a str, &'a SafetyRow)>) -> Option<String> {
    let cells = safety_cells(rows);
    if cells.is_empty() {
        return None;
    }
    let mut out = format!("| {} |\n|{}\n", HEADER.join(" | "), "---|".repeat(HEADER.len()));
    for c in cells {
        out.push_str(&format!("| {} |\n", c.join(" | ")));
    }
    out.push_str(
        "\npairs closer than D: pairs whose distance fell below the safety distance D at some control instant \
         (the separation violations); filter times are wall-clock per call on this machine\n",
    );
    Some(out)
}

/// The safety table of `rows` for the terminal (`None` when no row has safety figures).
pub fn safety_text<'a>(rows: impl Iterator<Item = (&'a str, &'a SafetyRow)>) -> Option<String> {
    let cells = safety_cells(rows);
    if cells.is_empty() {
        return None;
    }
    Some(crate::compare::text_table(&HEADER, &cells))
}

impl Comparison {
    fn safety_rows(&self) -> impl Iterator<Item = (&str, &SafetyRow)> {
        self.rows.iter().filter_map(|r| r.safety.as_ref().map(|s| (r.label.as_str(), s)))
    }

    /// The safety table as Markdown (`None` when no row has safety figures).
    pub fn safety_markdown(&self) -> Option<String> {
        safety_markdown(self.safety_rows())
    }

    /// The safety table for the terminal (`None` when no row has safety figures).
    pub fn safety_text(&self) -> Option<String> {
        safety_text(self.safety_rows())
    }
}
