//! `formation campaign`: any scenario key swept over seeds on every core. A campaign is the
//! product of its varied keys' values times its seeds ([`Campaign`]); every varied scenario
//! is validated before the first run; each run is one row of `campaign.csv`, appended as it
//! finishes (so `--resume` skips what a killed campaign finished), and `campaign.md` /
//! `campaign.html` give per grid point each claim's pass rate with its 95 % Wilson interval
//! and each metric's median and 5 % / 95 % quantiles. Runs are independent and each is
//! deterministic, so the rows do not depend on the number of threads (only the wall time
//! and the order in which rows are appended do).

pub mod axis;
pub mod csv_rows;
pub use crate::scenario::key_path;
pub mod perturbation;
pub mod plan;
pub mod run_row;
pub mod stats;
pub mod tables;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub use axis::Axis;
pub use perturbation::Perturbation;
pub use plan::{Campaign, RunPoint, is_campaign_file};
use rayon::prelude::*;
pub use run_row::{RunEnd, RunRow};

/// How a campaign runs.
#[derive(Clone, Debug, Default)]
pub struct CampaignOptions {
    /// worker threads (0: every core)
    pub jobs: usize,
    /// the output folder
    pub out: PathBuf,
    /// also record each run to `out/runs/run-<index>.mcap`
    pub log: bool,
    /// keep the rows of an earlier `campaign.csv` with the same header and run only the rest
    pub resume: bool,
}

/// A finished campaign's rows (in grid order) and the files written.
#[derive(Clone, Debug)]
pub struct CampaignResult {
    /// every run, in grid order
    pub rows: Vec<RunRow>,
    /// how many rows came from an earlier `campaign.csv`
    pub resumed: usize,
    /// the files written
    pub files: Vec<PathBuf>,
}

/// Validates every run's scenario (the first error, naming its run and key, stops the
/// campaign before anything runs) and returns the claim ids of the campaign's scenario.
pub fn validate(c: &Campaign) -> Result<Vec<String>, String> {
    let runs = c.runs();
    let mut ids = None;
    for r in &runs {
        let s = c.scenario(r)?;
        ids.get_or_insert_with(|| s.claims.iter().map(|k| k.id.clone()).collect::<Vec<_>>());
    }
    Ok(ids.unwrap_or_default())
}

/// Runs campaign `c`: rows appended to `out/campaign.csv` as runs finish, `progress(done,
/// total)` after each, then `campaign.md` and `campaign.html`.
pub fn run_campaign(
    c: &Campaign,
    options: &CampaignOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<CampaignResult, String> {
    let ids = validate(c)?;
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    std::fs::create_dir_all(&options.out).map_err(|e| io(&options.out, e))?;
    let csv = options.out.join("campaign.csv");
    let header = csv_rows::header(c, &ids);
    let earlier = match (options.resume, std::fs::read_to_string(&csv)) {
        (true, Ok(text)) => csv_rows::read(&text, &header, &ids, c.axes.len()),
        _ => Vec::new(),
    };
    let runs: Vec<RunPoint> = c.runs().into_iter().filter(|r| !earlier.iter().any(|e| e.index == r.index)).collect();
    let mut file = std::fs::File::create(&csv).map_err(|e| io(&csv, e))?;
    let mut text = format!("{header}\n");
    earlier.iter().for_each(|r| text.push_str(&format!("{}\n", csv_rows::line(r, &ids))));
    file.write_all(text.as_bytes()).map_err(|e| io(&csv, e))?;
    let log_dir = options.log.then(|| options.out.join("runs"));
    if let Some(d) = &log_dir {
        std::fs::create_dir_all(d).map_err(|e| io(d, e))?;
    }
    let total = runs.len() + earlier.len();
    let sink = Mutex::new((file, earlier.len(), None::<String>));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(options.jobs).build().map_err(|e| e.to_string())?;
    let mut rows: Vec<RunRow> = pool.install(|| {
        runs.par_iter()
            .map(|r| {
                let row = run_row::run_point(c, r, log_dir.as_deref());
                let mut s = sink.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                if let Err(e) = writeln!(s.0, "{}", csv_rows::line(&row, &ids)) {
                    s.2.get_or_insert(io(&csv, e));
                }
                s.1 += 1;
                progress(s.1, total);
                row
            })
            .collect()
    });
    if let Some(e) = sink.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner).2 {
        return Err(e);
    }
    let resumed = earlier.len();
    rows.extend(earlier);
    rows.sort_by_key(|r| r.index);
    let files = write_tables(c, &ids, &rows, &options.out)?;
    Ok(CampaignResult { rows, resumed, files: std::iter::once(csv).chain(files).collect() })
}

/// Runs the runs of `c` whose grid indices lie in `indices` on `jobs` threads (0: every
/// core) and returns their rows in grid order, without writing a file: the rows of any
/// split of the grid, put together, are those of the whole campaign (each run's seed and
/// values come from its index alone), which is what lets callers farm chunks out to other
/// processes or machines. Once `stop()` is true no run starts and running ones give up
/// between two steps (rows [`run_row::STOPPED`]), so a caller interrupted can return at once.
pub fn run_rows(
    c: &Campaign,
    indices: std::ops::Range<usize>,
    jobs: usize,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<RunRow>, String> {
    let runs: Vec<RunPoint> = c.runs().into_iter().filter(|r| indices.contains(&r.index)).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build().map_err(|e| e.to_string())?;
    let mut rows: Vec<RunRow> =
        pool.install(|| runs.par_iter().map(|r| run_row::run_point_until(c, r, None, stop)).collect());
    rows.sort_by_key(|r| r.index);
    Ok(rows)
}

/// Writes `campaign.md` and `campaign.html` into `out`.
fn write_tables(c: &Campaign, ids: &[String], rows: &[RunRow], out: &Path) -> Result<Vec<PathBuf>, String> {
    let md = out.join("campaign.md");
    let page = out.join("campaign.html");
    for (path, text) in [(&md, tables::markdown(c, ids, rows)), (&page, tables::html(c, ids, rows))] {
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(vec![md, page])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// P0 over two loss values x two seeds of half a second.
    fn p0() -> Campaign {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/p0_collision_free_formation.toml");
        let text = std::fs::read_to_string(&path).expect("scenario");
        let axes = vec![Axis::parse("network.loss_probability=0,0.3").expect("axis")];
        Campaign::new("p0", text, axes, 2, Some(0.5)).expect("campaign")
    }

    /// A row without its wall time (the one machine-dependent cell), as text so that the
    /// NaN of a metric the run lacks compares equal to itself.
    fn timeless(mut r: RunRow) -> String {
        r.wall_time = 0.0;
        format!("{r:?}")
    }

    #[test]
    fn any_split_of_the_grid_gives_the_rows_of_the_whole() {
        let c = p0();
        let never = || false;
        let rows = run_rows(&c, 0..4, 2, &never).expect("rows");
        assert_eq!(rows.iter().map(|r| r.index).collect::<Vec<_>>(), [0, 1, 2, 3]);
        assert!(rows.iter().all(|r| r.end == RunEnd::Completed));
        let whole: Vec<String> = rows.into_iter().map(timeless).collect();
        let mut parts = run_rows(&c, 0..1, 1, &never).expect("rows");
        parts.extend(run_rows(&c, 1..4, 1, &never).expect("rows"));
        assert_eq!(parts.into_iter().map(timeless).collect::<Vec<_>>(), whole);
    }

    #[test]
    fn a_stop_ends_the_runs_as_stopped() {
        let rows = run_rows(&p0(), 0..2, 1, &|| true).expect("rows");
        assert!(rows.iter().all(|r| r.end == RunEnd::Failed(run_row::STOPPED.into())));
    }
}
