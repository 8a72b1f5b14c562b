//! `formation`: run, check and list drone-formation scenarios.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use formation_sim::claims::{ClaimResult, Expected, Verdict};
use formation_sim::record::LogEncoding;
use formation_sim::scenario::shipped;
use formation_sim::{RunOptions, Scenario, SimError, Simulation, Summary, firmware_link};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

mod campaign_command;
mod interrupt;
mod out_lock;

/// The exit codes, as `formation --help` states them.
const EXIT_CODES: &str = "Exit status:
  0  ok
  1  bad input (the scenario is refused) or a failed run (it diverged, a file could not be written)
  2  usage error (unknown command or option, a value that does not parse)
  3  `run --strict`: a claim regressed (its verdict differs from the scenario's `expected`)
  130, 143  `run` stopped by SIGINT (Ctrl-C) or SIGTERM: the log and summary.json hold the run up to there";

/// `run --strict` with a claim whose verdict differs from its scenario's expectation.
const EXIT_REGRESSION: u8 = 3;

/// Distributed drone-formation control: run a paper's scenario, check its claims.
#[derive(Parser, Debug)]
#[command(name = "formation", version, about, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario: writes `run.mcap` and `summary.json` into the output folder.
    #[command(after_help = EXIT_CODES)]
    Run {
        /// the scenario file (TOML), or the name of a shipped scenario (`formation list`)
        file: PathBuf,
        /// output folder [default: out/<scenario name>]
        #[arg(long)]
        out: Option<PathBuf>,
        /// seed of every random stream (overrides the scenario's)
        #[arg(long, allow_negative_numbers = true, value_parser = parse_seed)]
        seed: Option<u64>,
        /// simulated time in seconds (overrides the scenario's)
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// exit with status 3 when a claim regresses: a claim expected to hold that does not,
        /// or one expected to fail (`expected = "fails"`) that holds
        #[arg(long)]
        strict: bool,
        /// do not write the MCAP log
        #[arg(long)]
        no_log: bool,
        /// also write `report.html`: the claims and the run's figures on one page
        #[arg(long, conflicts_with = "no_log")]
        report: bool,
        /// how the log encodes its messages: `protobuf` (smaller, faster) or `json` (text)
        #[arg(long, value_name = "protobuf|json", default_value = "protobuf", value_parser = parse_log_encoding)]
        log_encoding: LogEncoding,
        /// serve every drone's P0 tick from the f32 firmware image: `qemu` (emulated
        /// Cortex-M4F, docs/embedded.md) or `host-f32` (the same frame server in-process)
        #[arg(long, value_name = "qemu|host-f32")]
        firmware: Option<String>,
    },
    /// Write the HTML report of a recorded run (`summary.json` beside the log is used when present).
    Report {
        /// the recorded run (`run.mcap`)
        log: PathBuf,
        /// the page to write [default: report.html beside the log]
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run one scenario under each controller of its `[compare]` section and tabulate them:
    /// prints the table, writes `compare.csv`, `compare.md` and `compare.html` (the table and
    /// each controller's curves overlaid; runs recorded in `compare/<label>.mcap`) into the output folder.
    Compare {
        /// the scenario file (TOML), or the name of a shipped scenario (`formation list`)
        file: PathBuf,
        /// comma-separated labels from `[compare]` (default: all)
        #[arg(long, value_delimiter = ',')]
        controllers: Vec<String>,
        /// output folder [default: out/<scenario name>]
        #[arg(long)]
        out: Option<PathBuf>,
        /// simulated time in seconds (overrides the scenario's)
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
    },
    /// Validate a scenario without running it.
    Check {
        /// the scenario file (TOML), or the name of a shipped scenario (`formation list`)
        file: PathBuf,
    },
    /// Run a scenario over a grid of varied keys times seeds, on every core: one row per run
    /// in `campaign.csv` (appended as runs finish), pass rates with 95 % Wilson intervals and
    /// metric quantiles per grid point in `campaign.md` and `campaign.html`. FILE is a
    /// scenario (with `--vary`) or a campaign file (a `[campaign]` table).
    Campaign {
        /// a scenario or a campaign file (TOML)
        file: PathBuf,
        /// `KEY=START:STOP:COUNT` or `KEY=a,b,c`; KEY as scenario errors print it
        /// (`network.loss_probability`, `agents[2].mass`), `agents[*].KEY` for every drone
        #[arg(long)]
        vary: Vec<String>,
        /// seeds per grid point, from the scenario's seed on [default: 1, or the campaign file's]
        #[arg(long)]
        seeds: Option<u64>,
        /// worker threads [default: every core]
        #[arg(long, default_value_t = 0)]
        jobs: usize,
        /// output folder [default: out/<scenario>-campaign]
        #[arg(long)]
        out: Option<PathBuf>,
        /// also record every run to `runs/run-<k>.mcap`
        #[arg(long)]
        log: bool,
        /// keep the rows of an earlier `campaign.csv` of the same campaign, run only the rest
        #[arg(long)]
        resume: bool,
        /// simulated time in seconds of every run (overrides the scenario's)
        #[arg(long)]
        duration: Option<f64>,
        /// move each run's drone starts by uniform draws from its seed:
        /// `position=M,altitude=M,heading_deg=DEG,speed=M/S` (half-widths)
        #[arg(long)]
        perturb: Option<String>,
    },
    /// P4: run a scenario once per loop delay and report where its controller stops settling.
    Sweep {
        /// the scenario file (TOML); its controller must have a `position_delay`
        file: PathBuf,
        /// delays `start:stop:step` [s]
        #[arg(long, default_value = "0:1:0.05")]
        delay: String,
        /// a run is stable when its largest position error over the last quarter stays below this [m]
        #[arg(long, default_value_t = 0.2)]
        tolerance: f64,
        /// output folder for `sweep.json` [default: out/<scenario name>]
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// List the shipped scenarios.
    List {
        /// folder to list [default: the scenarios shipped inside this binary]
        #[arg(long)]
        dir: Option<PathBuf>,
    },
    /// Print the shell completion script (`formation completions bash > ~/.local/share/bash-completion/completions/formation`).
    Completions {
        /// the shell
        shell: clap_complete::Shell,
    },
}

fn main() -> ExitCode {
    match run_cli(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run_cli(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run { file, out, seed, duration, strict, no_log, report, log_encoding, firmware } => {
            run(&file, out, seed, duration, RunFlags { strict, no_log, report, log_encoding, firmware })
        }
        Command::Report { log, out } => {
            let out = out.unwrap_or_else(|| log.with_file_name("report.html"));
            for warning in formation_sim::report::write_report(&log, &out)? {
                eprintln!("warning: {warning}");
            }
            println!("report: {}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Check { file } => {
            let s = load(&file, None, None)?;
            println!(
                "ok: {} — {} agents, controller `{}`, plant `{}`, {} s at {} s, {} claims",
                s.name,
                s.agents.len(),
                s.controller.name(),
                s.plant.name(),
                s.simulation.duration,
                s.simulation.control_period,
                s.claims.len()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Sweep { file, delay, tolerance, out } => sweep(&file, &delay, tolerance, out),
        Command::List { dir } => list(dir),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut <Cli as clap::CommandFactory>::command(), "formation", &mut script);
            print_lines(&[String::from_utf8_lossy(&script).into_owned()]);
            Ok(ExitCode::SUCCESS)
        }
        Command::Campaign { file, vary, seeds, jobs, out, log, resume, duration, perturb } => {
            let args = campaign_command::CampaignArgs { file, vary, seeds, jobs, out, log, resume, duration, perturb };
            campaign_command::campaign(args)
        }
        Command::Compare { file, controllers, out, duration } => {
            let scenario = load(&file, None, duration)?;
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
            let existed = out.is_dir();
            std::fs::create_dir_all(&out)
                .with_context(|| format!("{}: cannot create the output folder", out.display()))?;
            let logs = out.join("compare");
            let logs_existed = logs.is_dir();
            std::fs::create_dir_all(&logs)
                .with_context(|| format!("{}: cannot create the log folder", logs.display()))?;
            let source = file.display().to_string();
            let table = formation_sim::comparison::run_comparison(&scenario, &controllers, &source, &logs)
                .inspect_err(|_| {
                    // a refused comparison leaves no empty folder behind (remove_dir keeps a non-empty one)
                    if !logs_existed {
                        let _ = std::fs::remove_dir(&logs);
                    }
                    if !existed {
                        let _ = std::fs::remove_dir(&out);
                    }
                })?;
            print!("{}", table.to_text());
            for (name, text) in table.files() {
                let path = out.join(name);
                std::fs::write(&path, text).with_context(|| format!("{}: cannot write", path.display()))?;
                println!("  {}", path.display());
            }
            let page = out.join("compare.html");
            table.write_page(&logs, scenario.simulation.seed, &page)?;
            println!("  {}", page.display());
            let (text, markdown) = table.safety();
            write_safety_table(&out, text, markdown)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Prints the safety table and writes it to `<out>/compare_safety.md`, when the runs have one.
fn write_safety_table(out: &Path, text: Option<String>, markdown: Option<String>) -> Result<()> {
    if let (Some(text), Some(md)) = (text, markdown) {
        print!("\nsafety\n{text}");
        let path = out.join("compare_safety.md");
        std::fs::write(&path, md).with_context(|| format!("{}: cannot write", path.display()))?;
        println!("  {}", path.display());
    }
    Ok(())
}

/// `start:stop:step` [s] as the list of delays it spans (stop included).
fn parse_range(text: &str) -> Result<Vec<f64>> {
    let parts: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>().with_context(|| format!("`--delay {text}`: `{p}` is not a number")))
        .collect::<Result<_>>()?;
    let [start, stop, step] = parts[..] else { bail!("`--delay {text}`: expected start:stop:step") };
    if !(start >= 0.0 && stop >= start && step > 0.0 && step.is_finite() && stop.is_finite()) {
        bail!("`--delay {text}`: need 0 <= start <= stop and step > 0");
    }
    let count = ((stop - start) / step + 1e-9).floor() as usize;
    if count > 10_000 {
        bail!("`--delay {text}`: more than 10000 runs");
    }
    Ok((0..=count).map(|k| start + k as f64 * step).collect())
}

fn sweep(file: &Path, delay: &str, tolerance: f64, out: Option<PathBuf>) -> Result<ExitCode> {
    let delays = parse_range(delay)?;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        bail!("--tolerance {tolerance}: must be a finite number of metres > 0");
    }
    let scenario = load(file, None, None)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    let points = formation_sim::run_traces::delay_sweep(&scenario, &delays, tolerance)?;
    println!("{} ({}): loop delay sweep, stable = late |e| < {tolerance} m", scenario.name, scenario.controller.name());
    println!("  delay [s]  stable  late |e| [m]  position MSE [m^2]");
    for p in &points {
        println!("  {:>9.3}  {:>6}  {:>12.4}  {:>18.4}", p.delay, p.stable, p.late_error, p.position_mse);
    }
    match formation_sim::run_traces::first_unstable(&points) {
        Some(d) => println!("  first delay that does not settle: {d:.3} s"),
        None => println!("  settles at every delay swept"),
    }
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create the output folder", out.display()))?;
    let path = out.join("sweep.json");
    std::fs::write(&path, serde_json::to_string_pretty(&points)?)
        .with_context(|| format!("{}: cannot write", path.display()))?;
    println!("  sweep: {}", path.display());
    Ok(ExitCode::SUCCESS)
}

/// `--seed`: a non-negative integer (clap's own message for `-1` suggests `-- -1`, which fails too).
fn parse_seed(text: &str) -> Result<u64, String> {
    text.trim().parse::<u64>().map_err(|_| format!("must be a non-negative integer (0 to {}), got `{text}`", u64::MAX))
}

/// The scenario file as text; a file that is not UTF-8 is refused with the offset of its first bad byte.
fn read_scenario(file: &Path) -> Result<String> {
    if !file.exists()
        && let Some(text) = shipped::text(&file.to_string_lossy())
    {
        return Ok(text.to_string());
    }
    let bytes = std::fs::read(file).with_context(|| {
        format!("{}: cannot read the scenario (nor is it a shipped one: see `formation list`)", file.display())
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        anyhow::anyhow!(
            "{}:{line}: the scenario is not UTF-8 text: invalid byte 0x{:02x} at byte offset {at}",
            file.display(),
            e.as_bytes()[at]
        )
    })
}

/// Loads `file`, applies the command-line overrides, validates. An override that the checks
/// refuse is reported against its option, not against the file's line it replaced.
fn load(file: &Path, seed: Option<u64>, duration: Option<f64>) -> Result<Scenario> {
    let text = read_scenario(file)?;
    let name = file.display().to_string();
    let mut s = Scenario::parse(&text, &name)?;
    if let Some(seed) = seed {
        s.simulation.seed = seed;
    }
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            bail!("--duration {d}: must be a finite number of seconds > 0");
        }
        s.simulation.duration = d;
    }
    s.validated(&text, &name).map_err(|e| match (&e, duration) {
        (formation_sim::ScenarioError::Invalid { key, message, .. }, Some(d)) if key == "simulation.duration" => {
            anyhow::anyhow!("--duration {d}: {message}")
        }
        _ => e.into(),
    })
}

/// `--log-encoding`: `protobuf` or `json`.
fn parse_log_encoding(text: &str) -> Result<LogEncoding, String> {
    match text {
        "protobuf" => Ok(LogEncoding::Protobuf),
        "json" => Ok(LogEncoding::Json),
        other => Err(format!("`{other}` is not a log encoding: protobuf or json")),
    }
}

/// The switches of `formation run`.
struct RunFlags {
    strict: bool,
    no_log: bool,
    report: bool,
    log_encoding: LogEncoding,
    firmware: Option<String>,
}

fn run(
    file: &Path,
    out: Option<PathBuf>,
    seed: Option<u64>,
    duration: Option<f64>,
    flags: RunFlags,
) -> Result<ExitCode> {
    let RunFlags { strict, no_log, report, log_encoding, firmware } = flags;
    let scenario = load(file, seed, duration)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create the output folder", out.display()))?;
    let _lock = out_lock::OutLock::take(&out)?;
    let log = (!no_log).then(|| out.join("run.mcap"));
    let name = scenario.name.clone();
    let options = RunOptions { log: log.clone() };
    let mut sim = firmware_link::simulation(scenario, &file.display().to_string(), options, firmware.as_deref())?;
    sim.set_log_encoding(log_encoding);
    // the claims need only the series' folds: memory stays flat on long runs
    sim.keep_series(false);
    let stop = interrupt::Interrupt::install().context("cannot install the SIGINT/SIGTERM handlers")?;

    let started = Instant::now();
    let result = run_steps(&mut sim, &name, &stop);
    let wall = started.elapsed();
    let signal = match result {
        Ok(signal) => signal,
        Err(e) => {
            let partial = sim.finish()?;
            write_summary(&out, &partial)?;
            print_report(&partial, &out, log.as_deref(), wall);
            bail!("{e} (partial summary in {})", out.join("summary.json").display());
        }
    };
    if let Some(s) = signal {
        sim.interrupt(format!("stopped by {}", interrupt::name(s)));
    }
    let summary = sim.finish()?;
    write_summary(&out, &summary)?;
    print_report(&summary, &out, log.as_deref(), wall);
    if let Some(s) = signal {
        println!(
            "interrupted at t = {:.3} s by {}: the log and the summary hold the run up to there",
            summary.simulated_time,
            interrupt::name(s)
        );
        return Ok(ExitCode::from(interrupt::exit_status(s)));
    }
    if let (true, Some(log)) = (report, log.as_deref()) {
        let page = out.join("report.html");
        for warning in formation_sim::report::write_report(log, &page)? {
            eprintln!("warning: {warning}");
        }
        println!("  report:  {}", page.display());
    }
    let regressions = summary.claims.iter().filter(|c| c.regression).count();
    if strict && regressions > 0 {
        eprintln!("error: {regressions} of {} claims regressed (--strict)", summary.claims.len());
        return Ok(ExitCode::from(EXIT_REGRESSION));
    }
    Ok(ExitCode::SUCCESS)
}

/// Steps `sim` to its end, or until `stop` receives a signal (returned), with a progress bar
/// on stderr for runs longer than a second.
fn run_steps(sim: &mut Simulation, name: &str, stop: &interrupt::Interrupt) -> Result<Option<i32>, SimError> {
    let started = Instant::now();
    let bar = ProgressBar::with_draw_target(Some(sim.progress().1), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {percent:>3}% sim {pos}/{len} periods, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(name.to_string());
    let mut shown = false;
    let result = loop {
        if sim.is_finished() {
            break Ok(None);
        }
        if let Some(s) = stop.received() {
            break Ok(Some(s));
        }
        if let Err(e) = sim.step() {
            break Err(e);
        }
        let done = sim.progress().0;
        if done.is_multiple_of(64) {
            if !shown && started.elapsed() > Duration::from_secs(1) {
                bar.set_draw_target(ProgressDrawTarget::stderr());
                shown = true;
            }
            bar.set_position(done);
        }
    };
    bar.finish_and_clear();
    result
}

fn write_summary(out: &Path, summary: &Summary) -> Result<()> {
    let path = out.join("summary.json");
    std::fs::write(&path, summary.to_json() + "\n")
        .with_context(|| format!("{}: cannot write the summary", path.display()))
}

fn print_report(s: &Summary, out: &Path, log: Option<&Path>, wall: Duration) {
    println!("status: {}", s.status.line());
    println!(
        "{} ({} agents, {}, {}): {:.1} s simulated in {:.2} s",
        s.scenario,
        s.agents,
        s.controller,
        s.plant,
        s.simulated_time,
        wall.as_secs_f64()
    );
    if let Some(m) = &s.metrics.min_pairwise_distance {
        println!(
            "  closest approach {} m (agents {} and {}, t = {} s)",
            fixed(m.distance, 3),
            m.pair[0],
            m.pair[1],
            fixed(m.time, 2)
        );
    }
    println!("  sync error mu: {} -> {} m^2/s^2", sci(s.metrics.sync_error_initial), sci(s.metrics.sync_error_final));
    if let Some(p) = &s.payload {
        println!(
            "  load: smallest cable tension {:.3} N, {} steps with a slack cable ({} slack stretches), load error max {:.3} m",
            p.min_cable_tension, p.slack_samples, p.slack_event_count, p.max_load_error
        );
    }
    if !s.claims.is_empty() {
        println!("  claims:");
        for c in &s.claims {
            println!("    {}", claim_line(c));
        }
    }
    println!("  summary: {}", out.join("summary.json").display());
    if let Some(log) = log {
        println!("  log:     {}", log.display());
    }
}

/// One claim: its verdict, the measured value against the bound, why it was not evaluated,
/// and what its scenario expects when that is a failure or the verdict is a regression.
fn claim_line(c: &ClaimResult) -> String {
    let verdict = match c.verdict {
        Verdict::Holds => "holds",
        Verdict::Fails => "FAILS",
        Verdict::NotEvaluated => "not evaluated",
    };
    let metric = serde_json::to_value(c.metric).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default();
    let mut line = format!("[{verdict}] {}: {metric} = {} ({} {})", c.id, fixed(c.measured, 6), c.comparison, c.bound);
    if let Some(r) = &c.reason {
        line += &format!(": {r}");
    }
    if let Some(r) = &c.expected_reason {
        line += &format!("; expected failure: {r}");
    }
    if c.regression {
        line +=
            if c.expected == Expected::Fails { "; REGRESSION: expected to fail, now holds" } else { "; REGRESSION" };
    }
    line
}

/// `x` with `digits` decimals, or "n/a" where `summary.json` writes `null` (NaN, infinities).
fn fixed(x: f64, digits: usize) -> String {
    if x.is_finite() { format!("{x:.digits$}") } else { "n/a".to_string() }
}

/// `x` in scientific notation (4 decimals), or "n/a" where `summary.json` writes `null`.
fn sci(x: f64) -> String {
    if x.is_finite() { format!("{x:.4e}") } else { "n/a".to_string() }
}

fn list(dir: Option<PathBuf>) -> Result<ExitCode> {
    let line = |name: &str, s: Result<Scenario, formation_sim::ScenarioError>| match s {
        Ok(s) => format!("{name:<48} {}", s.description),
        Err(e) => format!("{name:<48} (invalid: {e})"),
    };
    let Some(dir) = dir else {
        let names = shipped::names();
        let lines: Vec<String> =
            names.iter().map(|n| line(n, Scenario::from_toml(shipped::text(n).unwrap_or_default(), n))).collect();
        print_lines(&lines);
        return Ok(ExitCode::SUCCESS);
    };
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("{}: cannot list scenarios", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    entries.sort();
    let lines: Vec<String> = entries.iter().map(|p| line(&p.display().to_string(), Scenario::from_file(p))).collect();
    print_lines(&lines);
    Ok(ExitCode::SUCCESS)
}

/// Prints `lines` to stdout, stopping quietly when the reader has gone (`formation list | head`).
fn print_lines(lines: &[String]) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    for l in lines {
        if writeln!(out, "{l}").is_err() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_ranges_include_their_end_and_refuse_nonsense() {
        let d = parse_range("0:1:0.25").unwrap();
        assert_eq!(d, [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(parse_range("0:1:0.05").unwrap().len(), 21);
        assert!(parse_range("1:0:0.1").is_err());
        assert!(parse_range("0:1").is_err());
        assert!(parse_range("0:x:0.1").is_err());
    }

    #[test]
    fn the_console_prints_na_where_the_summary_has_null() {
        assert_eq!(fixed(1.23456, 3), "1.235");
        assert_eq!(fixed(f64::NAN, 3), "n/a");
        assert_eq!(fixed(f64::INFINITY, 6), "n/a");
        assert_eq!(sci(1234.5), "1.2345e3");
        assert_eq!(sci(f64::NAN), "n/a");
    }

    #[test]
    fn seeds_are_non_negative_integers() {
        assert_eq!(parse_seed("7"), Ok(7));
        assert!(parse_seed("-1").is_err_and(|e| e.contains("non-negative integer")));
        assert!(parse_seed("1.5").is_err());
    }
}
