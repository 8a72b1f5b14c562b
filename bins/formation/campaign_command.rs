//! `formation campaign`: the command line of the campaign runner (formation_sim::campaign).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Result, anyhow};
use formation_sim::campaign::{Axis, Campaign, CampaignOptions, Perturbation, RunEnd, is_campaign_file, run_campaign};
use indicatif::{ProgressBar, ProgressStyle};

/// What the `campaign` subcommand was given.
pub struct CampaignArgs {
    /// a scenario or a campaign file
    pub file: PathBuf,
    /// `KEY=VALUES`, one per varied key
    pub vary: Vec<String>,
    /// seeds per grid point
    pub seeds: Option<u64>,
    /// worker threads (0: every core)
    pub jobs: usize,
    /// output folder
    pub out: Option<PathBuf>,
    /// record every run
    pub log: bool,
    /// keep the finished rows of an earlier run of the campaign
    pub resume: bool,
    /// `simulation.duration` override
    pub duration: Option<f64>,
    /// `position=..,heading_deg=..,speed=..,altitude=..`: each run's start moved by draws from its seed
    pub perturb: Option<String>,
}

/// The campaign of the arguments, its starts moved by `--perturb` when given.
fn plan(a: &CampaignArgs) -> Result<Campaign> {
    let c = plan_grid(a)?;
    match &a.perturb {
        Some(p) => Ok(c.with_perturbation(Perturbation::parse(p).map_err(|e| anyhow!(e))?)),
        None => Ok(c),
    }
}

/// The campaign of a campaign file, or of a scenario file with the command-line axes.
fn plan_grid(a: &CampaignArgs) -> Result<Campaign> {
    let text = std::fs::read_to_string(&a.file).map_err(|e| anyhow!("{}: {e}", a.file.display()))?;
    if is_campaign_file(&text) {
        if !a.vary.is_empty() {
            return Err(anyhow!("{}: a campaign file lists its own keys: drop --vary", a.file.display()));
        }
        let mut c = Campaign::from_file(&a.file).map_err(|e| anyhow!(e))?;
        if let Some(k) = a.seeds {
            let perturb = c.perturb;
            c = Campaign::new(&c.file, c.text, c.axes, k, a.duration.or(c.duration)).map_err(|e| anyhow!(e))?;
            c = c.with_perturbation(perturb);
        } else if a.duration.is_some() {
            c.duration = a.duration;
        }
        return Ok(c);
    }
    let axes = a.vary.iter().map(|v| Axis::parse(v).map_err(|e| anyhow!("--vary {e}"))).collect::<Result<Vec<_>>>()?;
    Campaign::new(&a.file.display().to_string(), text, axes, a.seeds.unwrap_or(1), a.duration).map_err(|e| anyhow!(e))
}

/// Runs the campaign and prints where its tables are.
pub fn campaign(a: CampaignArgs) -> Result<ExitCode> {
    if a.duration.is_some_and(|d| !(d.is_finite() && d > 0.0)) {
        return Err(anyhow!("--duration: must be a positive number of seconds"));
    }
    let c = plan(&a)?;
    let stem = Path::new(&c.file).file_stem().map_or("campaign".into(), |s| s.to_string_lossy().to_string());
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}-campaign")));
    let runs = c.runs().len();
    println!("{}: {} runs ({} keys varied, {} seeds each)", c.file, runs, c.axes.len(), c.seeds.len());
    let bar = ProgressBar::new(runs as u64);
    bar.set_style(
        ProgressStyle::with_template("[{bar:30}] {pos}/{len} runs, {elapsed} elapsed, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let options = CampaignOptions { jobs: a.jobs, out, log: a.log, resume: a.resume };
    let result = run_campaign(&c, &options, &|done, _| bar.set_position(done as u64)).map_err(|e| anyhow!(e))?;
    bar.finish_and_clear();
    let diverged = result.rows.iter().filter(|r| matches!(r.end, RunEnd::Diverged { .. })).count();
    let failed = result.rows.iter().filter(|r| matches!(r.end, RunEnd::Failed(_))).count();
    println!(
        "{} runs: {} completed, {diverged} diverged, {failed} failed ({} kept from an earlier campaign.csv)",
        result.rows.len(),
        result.rows.len() - diverged - failed,
        result.resumed
    );
    for f in &result.files {
        println!("  {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
