//! `formation compare`: one scenario run under each of several controllers, side by side
//! (P1 Table 3; every later paper with baselines reuses it).
//!
//! A scenario lists its alternatives in `[compare]`: the label of its own `[controller]`,
//! the band that defines convergence, the start of the window of the error bound, and one
//! `[[compare.variants]]` table per alternative controller, each with a `name` and a
//! `[compare.variants.controller.<kind>]` table exactly like the scenario's own `[controller]`.
//! Everything else (plant, agents, leader, network, disturbances) is shared by every run.

pub mod safety_rows;

use std::time::Instant;

use serde::Serialize;

use crate::scenario::Scenario;
pub use crate::scenario::compare_config::{CompareConfig, ControllerVariant};
use crate::{RunOptions, SimError, Simulation};

/// One row of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareRow {
    /// label
    pub label: String,
    /// controller kind
    pub controller: String,
    /// time after which the formation error stays below the band [s] (NaN: never)
    pub convergence_time: f64,
    /// mean over agents and ticks of the controller's effort (`Controller::effort`), in `effort_unit`
    pub control_effort: f64,
    /// unit of `control_effort` (P0: force [N]; the kinematic and quadrotor laws: acceleration [m/s^2])
    pub effort_unit: &'static str,
    /// `max_{t >= bound_after}` of the formation error [m]
    pub error_bound: f64,
    /// formation error at the end [m]
    pub final_error: f64,
    /// chattering: total variation per second of `[V^c, chi^c, gamma^c]` [m/s/s, rad/s, rad/s]
    pub chattering: [f64; 3],
    /// largest fraction of agent-ticks at any one Table 1 limit [-]
    pub limit_time_fraction: f64,
    /// wall-clock time per controller tick [us] (machine-dependent)
    pub tick_wall_time_us: f64,
    /// separation and safety-filter figures (scenarios with a `[safety]` section)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub safety: Option<crate::compare::safety_rows::SafetyRow>,
}

/// The whole comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// scenario name
    pub scenario: String,
    /// convergence band [m]
    pub band: f64,
    /// start of the error-bound window [s]
    pub bound_after: f64,
    /// one row per controller
    pub rows: Vec<CompareRow>,
}

/// Why a comparison cannot run.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// the scenario has no `[compare]` section
    #[error("the scenario has no `[compare]` section listing alternative controllers")]
    NoSection,
    /// a requested label is not in the scenario
    #[error("no controller labelled `{0}` in `[compare]` (available: {1})")]
    UnknownLabel(String, String),
    /// the window of the error bound starts at or after the end of the runs
    #[error(
        "`compare.bound_after` = {bound_after} s starts at or after the end of the runs ({duration} s): lower it or run longer"
    )]
    Window {
        /// `compare.bound_after` [s]
        bound_after: f64,
        /// the runs' duration [s]
        duration: f64,
    },
    /// a run failed
    #[error("run `{0}`: {1}")]
    Run(String, SimError),
}

/// Runs `labels` (all when empty) of scenario `s` and gathers the table.
pub fn compare(s: &Scenario, labels: &[String], source: &str) -> Result<Comparison, CompareError> {
    compare_recorded(s, labels, source, None)
}

/// [`compare`], recording each run to `<log_dir>/<label>.mcap` when `log_dir` is given (for
/// the overlaid curves of the compare page).
pub fn compare_recorded(
    s: &Scenario,
    labels: &[String],
    source: &str,
    log_dir: Option<&std::path::Path>,
) -> Result<Comparison, CompareError> {
    let c = s.compare.as_ref().ok_or(CompareError::NoSection)?;
    if c.bound_after >= s.simulation.duration {
        return Err(CompareError::Window { bound_after: c.bound_after, duration: s.simulation.duration });
    }
    let mut rows = Vec::new();
    for (label, variant) in variants(s, labels)? {
        let log = log_dir.map(|d| d.join(format!("{label}.mcap")));
        rows.push(run_row(&label, variant, c, source, log).map_err(|e| CompareError::Run(label.clone(), e))?);
    }
    Ok(Comparison { scenario: s.name.clone(), band: c.band, bound_after: c.bound_after, rows })
}

/// The scenarios of comparison labels `labels` (all, the own controller first, when empty).
pub fn variants(s: &Scenario, labels: &[String]) -> Result<Vec<(String, Scenario)>, CompareError> {
    let c = s.compare.as_ref().ok_or(CompareError::NoSection)?;
    let wanted: Vec<String> =
        if labels.is_empty() { c.labels().iter().map(|l| l.to_string()).collect() } else { labels.to_vec() };
    wanted
        .into_iter()
        .map(|label| match s.variant(&label) {
            Some(v) => Ok((label, v)),
            None => Err(CompareError::UnknownLabel(label, c.labels().join(", "))),
        })
        .collect()
}

fn run_row(
    label: &str,
    s: Scenario,
    c: &CompareConfig,
    source: &str,
    log: Option<std::path::PathBuf>,
) -> Result<CompareRow, SimError> {
    let controller = s.controller.name().to_string();
    let effort_unit = crate::kinds::controller_kind(&s.controller)?.effort_unit();
    let mut sim = Simulation::new(s, source, RunOptions { log })?;
    let started = Instant::now();
    sim.run(&mut |_, _| {})?;
    let _total = started.elapsed();
    let (wall, ticks) = sim.controller_wall_time();
    let m = sim.metrics();
    let effort = {
        let e = m.summary().control_effort_mean;
        e.iter().sum::<f64>() / e.len().max(1) as f64
    };
    let f = m.formation();
    let nan = f64::NAN;
    let row = CompareRow {
        label: label.to_string(),
        controller,
        convergence_time: f.map_or(nan, |f| f.settling_time(c.band, |p| p.max_position_error)),
        control_effort: effort,
        effort_unit,
        error_bound: f.map_or(nan, |f| f.max_after(c.bound_after, |p| p.max_position_error)),
        final_error: f.map_or(nan, |f| f.summary().position_error_final),
        chattering: f.map_or([nan; 3], |f| f.command_variation_rate()),
        limit_time_fraction: f.map_or(nan, |f| f.limit_time_fraction().iter().map(|(_, x)| *x).fold(0.0, f64::max)),
        tick_wall_time_us: wall.as_secs_f64() * 1e6 / ticks.max(1) as f64,
        safety: crate::compare::safety_rows::SafetyRow::of(&sim),
    };
    sim.finish()?;
    Ok(row)
}

/// A fixed-width terminal table: right-aligned columns two spaces apart, the header first.
pub(crate) fn text_table<const K: usize>(header: &[&str; K], cells: &[[String; K]]) -> String {
    let widths: Vec<usize> =
        (0..K).map(|k| cells.iter().map(|c| c[k].len()).chain([header[k].len()]).max().unwrap_or(0)).collect();
    let line =
        |c: &[String]| c.iter().zip(&widths).map(|(s, w)| format!("{s:>w$}")).collect::<Vec<_>>().join("  ") + "\n";
    let mut out = line(&header.map(String::from));
    for c in cells {
        out.push_str(&line(c));
    }
    out
}

const HEADER: [&str; 10] = [
    "controller",
    "kind",
    "convergence time [s]",
    "mean effort",
    "error bound [m]",
    "final error [m]",
    "TV(V^c) [m/s/s]",
    "TV(chi^c) [rad/s]",
    "TV(gamma^c) [rad/s]",
    "tick wall time [us]",
];

impl Comparison {
    /// The table's cells as printed, one row per controller, in the order of [`Comparison::header`].
    pub fn cells(&self) -> Vec<[String; 10]> {
        let t = |x: f64| if x.is_nan() { "never".to_string() } else { format!("{x:.1}") };
        self.rows
            .iter()
            .map(|r| {
                [
                    r.label.clone(),
                    r.controller.clone(),
                    t(r.convergence_time),
                    format!("{:.3} {}", r.control_effort, r.effort_unit),
                    format!("{:.2}", r.error_bound),
                    format!("{:.2}", r.final_error),
                    format!("{:.4}", r.chattering[0]),
                    format!("{:.4}", r.chattering[1]),
                    format!("{:.4}", r.chattering[2]),
                    format!("{:.1}", r.tick_wall_time_us),
                ]
            })
            .collect()
    }

    /// The column names.
    pub fn header(&self) -> [&'static str; 10] {
        HEADER
    }

    /// The definitions printed under every table.
    pub fn legend(&self) -> String {
        format!(
            "convergence time: the time after which max_i |p_i - p_L - delta_i| stays below {} m (\"never\": still above at the end); \
             effort: the mean of each controller's own measure, with its unit (P0: manoeuvring force beyond trim; kinematic laws: realised acceleration; quadrotor laws: acceleration asked beyond hover); error bound: max formation error for t >= {} s; \
             TV: total variation of each command per second (chattering); tick wall time: per controller tick, this machine",
            self.band, self.bound_after
        )
    }

    /// CSV with a header line.
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "controller,kind,convergence_time_s,control_effort,control_effort_unit,error_bound_m,final_error_m,tv_speed,tv_heading,tv_path,tick_wall_time_us\n",
        );
        for r in &self.rows {
            out.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{},{}\n",
                r.label,
                r.controller,
                r.convergence_time,
                r.control_effort,
                r.effort_unit,
                r.error_bound,
                r.final_error,
                r.chattering[0],
                r.chattering[1],
                r.chattering[2],
                r.tick_wall_time_us
            ));
        }
        out
    }

    /// A Markdown table with its legend.
    pub fn to_markdown(&self) -> String {
        let mut out = format!("| {} |\n|{}\n", HEADER.join(" | "), "---|".repeat(HEADER.len()));
        for c in self.cells() {
            out.push_str(&format!("| {} |\n", c.join(" | ")));
        }
        out.push_str(&format!("\n{}\n", self.legend()));
        out
    }

    /// A fixed-width table for the terminal.
    pub fn to_text(&self) -> String {
        text_table(&HEADER, &self.cells())
    }
}
