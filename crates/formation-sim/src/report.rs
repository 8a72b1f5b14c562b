//! Reports: one self-contained HTML page per run (inline SVG, no scripts, no network),
//! with the claims table first and the run's figures after it.

pub mod compare_page;
pub mod figures;
pub mod kinematic_formation_figures;
pub mod page;
pub mod paper_figures;
pub mod setpoint_tracking_figures;
pub mod slung_load_figures;
pub mod svg_chart;
pub mod target_fencing_figures;

use std::path::{Path, PathBuf};

use crate::record::{ReadError, RunLog};
use crate::scenario::Scenario;

/// A report that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// the log could not be read
    #[error(transparent)]
    Log(#[from] ReadError),
    /// the summary next to the log is not JSON
    #[error("`{}` is not a run summary: {reason}", path.display())]
    Summary {
        /// the file
        path: PathBuf,
        /// why
        reason: String,
    },
    /// the page could not be written
    #[error("cannot write the report `{}`: {source}", path.display())]
    Io {
        /// the file
        path: PathBuf,
        /// why
        source: std::io::Error,
    },
}

/// The HTML report of the run recorded in `log`, with the claims of `summary` when given.
pub fn render(log: &RunLog, summary: Option<&serde_json::Value>) -> String {
    render_with(log, summary, None)
}

/// [`render`], with the run's `scenario` (for the limits and settings a paper's figures draw).
pub fn render_with(log: &RunLog, summary: Option<&serde_json::Value>, scenario: Option<&Scenario>) -> String {
    let (title, subtitle) = match &log.meta {
        Some(m) => (
            format!("{} — seed {}", m.scenario, m.seed),
            format!(
                "{} drones, controller `{}`, plant `{}`, scenario file {}",
                m.agent_count, m.controller, m.plant, m.source
            ),
        ),
        None => ("formation run".to_string(), String::new()),
    };
    let mut figures = figures::run_figures(log);
    figures.extend(paper_figures::paper_figures(log, scenario));
    for f in &mut figures {
        f.chart.caption = title.clone();
    }
    page::page(&title, &subtitle, summary, &figures)
}

/// Reads `log_path` (and `summary.json` beside it, if present) and writes the page to `out`.
/// Returns the warnings also shown at the top of the page: a log that ends early, a
/// summary of another run (whose claims are then left out).
pub fn write_report(log_path: &Path, out: &Path) -> Result<Vec<String>, ReportError> {
    let log = RunLog::read(log_path)?;
    let summary_path = log_path.with_file_name("summary.json");
    let mut summary: Option<serde_json::Value> = match std::fs::read_to_string(&summary_path) {
        Ok(text) => Some(
            serde_json::from_str(&text)
                .map_err(|e| ReportError::Summary { path: summary_path.clone(), reason: e.to_string() })?,
        ),
        Err(_) => None,
    };
    let mut warnings = Vec::new();
    if let Some(t) = log.ends_early_at() {
        warnings.push(format!(
            "the log ends early at t = {t:.3} s (the run was killed or crashed while writing it: {}); the figures stop there",
            log.ends_early.as_deref().unwrap_or_default()
        ));
    }
    let log_id = log.meta.as_ref().and_then(|m| m.run_id.as_deref());
    let summary_id = summary.as_ref().and_then(|s| s.get("run_id")).and_then(serde_json::Value::as_str);
    if let (Some(log_id), Some(summary_id)) = (log_id, summary_id)
        && log_id != summary_id
    {
        warnings.push(format!(
            "`{}` is of another run (run id {summary_id}) than this log (run id {log_id}): its claims are left out",
            summary_path.display()
        ));
        summary = None;
    }
    // the scenario the log carries; for a log without it, the scenario file it names (or
    // the shipped scenario of that name), when it still reads and is the same scenario
    let scenario = log.meta.as_ref().and_then(|m| {
        let text = |t: &str| Scenario::from_toml(t, &m.source).ok();
        let attached = log.scenario_toml.as_deref().and_then(text);
        let from_file = || Scenario::from_file(&m.source).ok();
        let shipped = || crate::scenario::shipped::text(&m.source).and_then(text);
        attached.or_else(from_file).or_else(shipped).filter(|s| s.name == m.scenario)
    });
    let html = page::with_warnings(render_with(&log, summary.as_ref(), scenario.as_ref()), &warnings);
    std::fs::write(out, html).map_err(|source| ReportError::Io { path: out.to_path_buf(), source })?;
    Ok(warnings)
}

/// Writes the `formation compare` page to `out`: the table of `table` and the curves of the
/// runs recorded as `<log_dir>/<label>.mcap`, one per row.
pub fn write_compare_report(
    table: &crate::compare::Comparison,
    log_dir: &Path,
    seed: u64,
    out: &Path,
) -> Result<(), ReportError> {
    let logs = table
        .rows
        .iter()
        .map(|r| Ok((r.label.clone(), RunLog::read(&log_dir.join(format!("{}.mcap", r.label)))?)))
        .collect::<Result<Vec<_>, ReadError>>()?;
    let html = compare_page::compare_page(table, &logs, seed);
    std::fs::write(out, html).map_err(|source| ReportError::Io { path: out.to_path_buf(), source })
}

/// Writes P2's `formation compare` page to `out`: Table 4's `rows` and the curves of the runs
/// recorded as `<log_dir>/<label>.mcap`, one per row, of `scenario` (its formation offsets).
pub fn write_slung_load_compare_report(
    scenario: &Scenario,
    rows: &[crate::compare_slung_load::SlungLoadRow],
    log_dir: &Path,
    out: &Path,
) -> Result<(), ReportError> {
    let logs = rows
        .iter()
        .map(|r| Ok((r.label.clone(), RunLog::read(&log_dir.join(format!("{}.mcap", r.label)))?)))
        .collect::<Result<Vec<_>, ReadError>>()?;
    let offsets: Vec<[f64; 3]> = scenario.agents.iter().map(|a| a.offset().into()).collect();
    let html = compare_page::slung_load_compare_page(&scenario.name, rows, &logs, &offsets, scenario.simulation.seed);
    std::fs::write(out, html).map_err(|source| ReportError::Io { path: out.to_path_buf(), source })
}
