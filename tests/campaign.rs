//! Campaigns: the grid of varied keys times seeds, validated before the first run, the same
//! rows on any number of threads, resumed after a kill, and the CLI around them.

mod common;

use std::path::PathBuf;

use formation_sim::campaign::{Axis, Campaign, CampaignOptions, RunEnd, run_campaign};

fn p0(axes: &[&str], seeds: u64, duration: f64) -> Campaign {
    let path = common::scenario_path("p0_collision_free_formation");
    let text = std::fs::read_to_string(&path).expect("shipped");
    let axes = axes.iter().map(|a| Axis::parse(a).expect("axis")).collect();
    Campaign::new(&path.display().to_string(), text, axes, seeds, Some(duration)).expect("campaign")
}

fn out(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("formation-campaign-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The CSV rows without the wall-time column, sorted by run.
fn rows_without_wall_time(dir: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("campaign.csv")).expect("csv");
    let mut rows: Vec<String> =
        text.lines().skip(1).map(|l| l.rsplit_once(',').map_or(l, |(head, _)| head).to_string()).collect();
    rows.sort_by_key(|l| l.split(',').next().and_then(|r| r.parse::<usize>().ok()));
    rows
}

#[test]
fn the_grid_is_the_product_of_the_keys_times_the_seeds() {
    let c = p0(&["network.loss_probability=0:0.5:3", "agents[*].mass=200,210"], 4, 1.0);
    let runs = c.runs();
    assert_eq!(runs.len(), 3 * 2 * 4);
    assert_eq!(runs[0].seed + 3, runs[3].seed);
    assert_eq!(runs.iter().map(|r| r.point).max(), Some(5));
    let s = c.scenario(&runs[5]).expect("valid");
    assert!(s.agents.iter().all(|a| a.mass == 210.0), "agents[*] sets every drone");
    assert_eq!(s.network.loss_probability, 0.0);
    assert_eq!(s.simulation.duration, 1.0);
}

#[test]
fn a_bad_value_is_refused_before_any_run_naming_the_key() {
    let c = p0(&["network.loss_probability=0,1.5"], 1, 1.0);
    let dir = out("bad");
    let options = CampaignOptions { jobs: 1, out: dir.clone(), ..Default::default() };
    let e = run_campaign(&c, &options, &|_, _| {}).expect_err("refused");
    assert!(e.contains("network.loss_probability") && e.contains("1.5"), "{e}");
    assert!(!dir.join("campaign.csv").exists(), "nothing ran");
}

#[test]
fn the_rows_do_not_depend_on_the_number_of_threads() {
    let c = p0(&["network.loss_probability=0:0.3:2"], 2, 3.0);
    let (one, two) = (out("threads-1"), out("threads-2"));
    let a = run_campaign(&c, &CampaignOptions { jobs: 1, out: one.clone(), ..Default::default() }, &|_, _| {});
    let b = run_campaign(&c, &CampaignOptions { jobs: 2, out: two.clone(), ..Default::default() }, &|_, _| {});
    let (a, b) = (a.expect("runs"), b.expect("runs"));
    assert_eq!((a.rows.len(), b.rows.len()), (4, 4));
    assert!(a.rows.iter().all(|r| r.end == RunEnd::Completed));
    assert_eq!(rows_without_wall_time(&one), rows_without_wall_time(&two));
    let md = std::fs::read_to_string(one.join("campaign.md")).expect("md");
    assert!(md.contains("P0-C1") && md.contains("2/2 = 100 %"), "{md}");
}

#[test]
fn a_killed_campaign_resumes_where_it_stopped() {
    let c = p0(&["network.loss_probability=0:0.3:2"], 2, 2.0);
    let dir = out("resume");
    let options = CampaignOptions { jobs: 1, out: dir.clone(), ..Default::default() };
    run_campaign(&c, &options, &|_, _| {}).expect("runs");
    let full = rows_without_wall_time(&dir);
    // as a kill leaves it: two whole rows and half of a third
    let text = std::fs::read_to_string(dir.join("campaign.csv")).expect("csv");
    let lines: Vec<&str> = text.lines().collect();
    let cut = format!("{}\n{}\n{}\n{}", lines[0], lines[1], lines[2], &lines[3][..lines[3].len() / 2]);
    std::fs::write(dir.join("campaign.csv"), cut).expect("write");
    let resumed = run_campaign(&c, &CampaignOptions { resume: true, ..options }, &|_, _| {}).expect("resumes");
    assert_eq!(resumed.resumed, 2, "the two whole rows are kept, the cut one is run again");
    assert_eq!(rows_without_wall_time(&dir), full);
}

#[test]
fn the_cli_runs_a_campaign_file() {
    let dir = out("cli");
    std::fs::create_dir_all(&dir).expect("dir");
    let scenario = common::scenario_path("p0_collision_free_formation");
    let file = dir.join("c.toml");
    let text = format!(
        "[campaign]\nscenario = {:?}\nseeds = 2\nduration = 1.0\nvary = [{{ key = \"agents[*].mass\", values = [200.0, 220.0] }}]\n",
        scenario.display().to_string()
    );
    std::fs::write(&file, text).expect("write");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["campaign", &file.display().to_string(), "--out", &dir.join("out").display().to_string()])
        .status()
        .expect("formation runs");
    assert!(status.success());
    let csv = std::fs::read_to_string(dir.join("out/campaign.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 1 + 4);
    assert!(std::fs::read_to_string(dir.join("out/campaign.html")).expect("html").contains("<svg"));
}

#[test]
fn a_neighbourhood_moves_each_run_by_its_own_seed() {
    use formation_sim::campaign::Perturbation;
    let p = Perturbation::parse("position=20,heading_deg=10,speed=2").expect("perturbation");
    let c = p0(&[], 3, 1.0).with_perturbation(p);
    let plain = p0(&[], 3, 1.0);
    let runs = c.runs();
    let start = |c: &Campaign, k: usize| c.scenario(&runs[k]).expect("valid").agents[0].clone();
    assert_ne!(start(&c, 0), start(&plain, 0), "the start moved");
    assert_ne!(start(&c, 0), start(&c, 1), "each seed moves it its own way");
    assert_eq!(start(&c, 2), start(&c, 2), "and the same way every time");
    let moved = start(&c, 0).initial_position() - start(&plain, 0).initial_position();
    assert!(moved.x.abs() <= 20.0 && moved.y.abs() <= 20.0 && moved.z == 0.0, "{moved:?}");
}
