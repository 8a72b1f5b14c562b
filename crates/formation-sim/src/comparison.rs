//! `formation compare` whichever the plant: the scenario's `[compare]` labels run and
//! tabulated in the table its plant kind names ([`CompareTable`]: P1 Table 3's formation
//! columns, or P2 Table 4's load columns), with the safety table and the HTML page. The
//! front ends call [`run_comparison`] and print or write what it returns.

use std::path::Path;

use crate::compare::{CompareError, Comparison, compare_recorded, safety_rows};
use crate::compare_slung_load::{self as slung_load, SlungLoadRow};
use crate::kinds::{CompareTable, plant_kind};
use crate::report::{ReportError, write_compare_report, write_slung_load_compare_report};
use crate::scenario::Scenario;

/// A finished comparison in its plant's table.
#[derive(Clone, Debug)]
pub enum ComparisonTable {
    /// P1 Table 3's columns
    Formation(Comparison),
    /// P2 Table 4's columns, with the scenario (its formation offsets draw the page)
    SlungLoad(Box<Scenario>, Vec<SlungLoadRow>),
}

/// Runs `labels` (all when empty) of `s`, each recorded to `<log_dir>/<label>.mcap`, and
/// tabulates them in the table of the scenario's plant kind.
pub fn run_comparison(
    s: &Scenario,
    labels: &[String],
    source: &str,
    log_dir: &Path,
) -> Result<ComparisonTable, CompareError> {
    Ok(match plant_kind(&s.plant).compare_table() {
        CompareTable::Formation => ComparisonTable::Formation(compare_recorded(s, labels, source, Some(log_dir))?),
        CompareTable::SlungLoad => ComparisonTable::SlungLoad(
            Box::new(s.clone()),
            slung_load::compare_slung_load_recorded(s, labels, Some(log_dir))?,
        ),
    })
}

impl ComparisonTable {
    /// The table as the terminal shows it, with its legend.
    pub fn to_text(&self) -> String {
        match self {
            Self::Formation(t) => format!("{}{}\n", t.to_text(), t.legend()),
            Self::SlungLoad(_, rows) => slung_load::to_markdown(rows),
        }
    }

    /// The files of the table: `compare.csv` and `compare.md`, with their contents.
    pub fn files(&self) -> [(&'static str, String); 2] {
        match self {
            Self::Formation(t) => [("compare.csv", t.to_csv()), ("compare.md", t.to_markdown())],
            Self::SlungLoad(_, rows) => {
                [("compare.csv", slung_load::to_csv(rows)), ("compare.md", slung_load::to_markdown(rows))]
            }
        }
    }

    /// The safety table (terminal text, Markdown), when the runs have a `[safety]` section.
    pub fn safety(&self) -> (Option<String>, Option<String>) {
        match self {
            Self::Formation(t) => (t.safety_text(), t.safety_markdown()),
            Self::SlungLoad(_, rows) => {
                let safety = || rows.iter().filter_map(|r| r.safety.as_ref().map(|s| (r.label.as_str(), s)));
                (safety_rows::safety_text(safety()), safety_rows::safety_markdown(safety()))
            }
        }
    }

    /// Writes the compare page to `out`, with the curves of the runs recorded in `log_dir`.
    pub fn write_page(&self, log_dir: &Path, seed: u64, out: &Path) -> Result<(), ReportError> {
        match self {
            Self::Formation(t) => write_compare_report(t, log_dir, seed, out),
            Self::SlungLoad(s, rows) => write_slung_load_compare_report(s, rows, log_dir, out),
        }
    }
}
