//! Simulator throughput in agent-steps per second: a P0-like swarm of N = 10, 100, 1,000
//! and 10,000 fixed-wing drones on a 15 m grid (`GridSwarm`), one iteration = one control
//! step of 0.01 s for every drone (receive, sense through the cell grid, P0 tick, one RK4
//! step, metrics with the closest pair), across all cores.
//! `cargo bench --bench sim_throughput`; `scripts/bench-table` turns it into agent-steps/s
//! and the real-time factor.
//!
//! Every timed step lies in the swarm's first second ([`WINDOW_STEPS`]): a fresh swarm is
//! built, untimed, whenever the current one has run that long. The swarm does not stay a
//! grid (its headings differ by up to 4°, and velocity consensus over a 100 × 100 lattice
//! is slow, so drones close in on each other and sense more neighbours as the run goes on),
//! so without the window the cost of a step would depend on how many steps criterion
//! happened to run before it.
//!
//! The group `sim_run` times whole runs as users start them, MCAP log included (written to
//! the temp directory): the shipped P0 scenario over its first [`P0_SECONDS`], and P4's
//! delay-synchronisation scenario with [`P4_QUADROTORS`] quadrotors on a ring over
//! [`P4_SECONDS`]. One iteration is one run, built untimed.

use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::path::{Path, PathBuf};

use formation_sim::{RunOptions, Scenario, Simulation};
use grid_swarm::GridSwarm;

#[path = "../tests/common/grid_swarm.rs"]
mod grid_swarm;

/// Swarm sizes measured.
const SIZES: [usize; 4] = [10, 100, 1_000, 10_000];

/// Control steps timed per swarm before a fresh one is built: the first second.
const WINDOW_STEPS: u64 = 100;

/// Simulated time of one P0 run [s] (the shipped scenario flies 200 s).
const P0_SECONDS: f64 = 20.0;
/// Quadrotors of the P4 row.
const P4_QUADROTORS: usize = 80;
/// Simulated time of one P4 run [s].
const P4_SECONDS: f64 = 2.0;
/// Radius of the P4 row's formation circle [m]: slots about 12.6 m apart.
const P4_RADIUS: f64 = 160.0;

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(format!("{name}.toml"))
}

/// The shipped P0 scenario over its first `P0_SECONDS`.
fn p0() -> Scenario {
    let mut s = Scenario::from_file(shipped("p0_collision_free_formation")).unwrap_or_else(|e| panic!("P0: {e}"));
    s.simulation.duration = P0_SECONDS;
    s.validated("", "P0").unwrap_or_else(|e| panic!("P0: {e}"))
}

/// P4's delay-synchronisation scenario with `P4_QUADROTORS` drones, each starting at its
/// slot of a circle of `P4_RADIUS` about the reference centre, over `P4_SECONDS`.
fn p4_ring() -> Scenario {
    let text = std::fs::read_to_string(shipped("p4_delay_synchronization")).unwrap_or_else(|e| panic!("P4: {e}"));
    let (head, rest) = text.split_once("[[agents]]").unwrap_or_else(|| panic!("P4 has agents"));
    let controller = &rest[rest.find("[controller.").unwrap_or_else(|| panic!("P4 has a controller"))..];
    let n = P4_QUADROTORS;
    let phases: Vec<f64> = (0..n).map(|i| 360.0 * i as f64 / n as f64).collect();
    let mut toml = head.replace("duration = 500.0", &format!("duration = {P4_SECONDS:?}"));
    for phase in &phases {
        let (sin, cos) = phase.to_radians().sin_cos();
        let (x, y) = (1035.67 + P4_RADIUS * cos, 4194.67 + P4_RADIUS * sin);
        toml += &format!(
            "[[agents]]\nmass = 0.25\nposition = [{x:?}, {y:?}, 480.0]\nspeed = 36.0\nheading_deg = 43.0\npath_angle_deg = 0.0\n\n"
        );
    }
    let phases = phases.iter().map(|p| format!("{p:?}")).collect::<Vec<_>>().join(", ");
    toml += &controller
        .replace("a = [[0.0, 20.0]]", &format!("a = [[0.0, {P4_RADIUS:?}]]"))
        .replace("b = [[0.0, 20.0]]", &format!("b = [[0.0, {P4_RADIUS:?}]]"))
        .replace("phases_deg = [90.0, 210.0, 330.0]", &format!("phases_deg = [{phases}]"));
    Scenario::from_toml(&toml, "P4 ring").unwrap_or_else(|e| panic!("P4 ring of {n}: {e}"))
}

/// Times whole runs of `scenario` with its log, one run per iteration.
fn whole_runs(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: &str,
    scenario: &Scenario,
) {
    let log = std::env::temp_dir().join(format!("formation-bench-{}-{id}.mcap", std::process::id()));
    group.throughput(Throughput::Elements(1));
    group.bench_function(id, |b| {
        b.iter_custom(|iters| {
            let mut timed = Duration::ZERO;
            for _ in 0..iters {
                let options = RunOptions { log: Some(log.clone()) };
                let mut sim = Simulation::new(scenario.clone(), id, options).unwrap_or_else(|e| panic!("{id}: {e}"));
                let started = Instant::now();
                sim.run(&mut |_, _| {}).unwrap_or_else(|e| panic!("{id}: {e}"));
                sim.finish().unwrap_or_else(|e| panic!("{id}: {e}"));
                timed += started.elapsed();
            }
            timed
        })
    });
    let _ = std::fs::remove_file(&log);
}

fn runs(crit: &mut Criterion) {
    let mut group = crit.benchmark_group("sim_run");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(8));
    whole_runs(&mut group, "p0_shipped_log", &p0());
    whole_runs(&mut group, "p4_80_quadrotors_log", &p4_ring());
    group.finish();
}

fn swarm(n: usize) -> Simulation {
    let scenario = GridSwarm { duration: 1.0e5, ..GridSwarm::of(n) }
        .scenario()
        .unwrap_or_else(|e| panic!("grid swarm of {n}: {e}"));
    Simulation::new(scenario, "grid swarm", RunOptions::default()).unwrap_or_else(|e| panic!("grid swarm of {n}: {e}"))
}

fn throughput(crit: &mut Criterion) {
    let mut group = crit.benchmark_group("sim_throughput");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    for n in SIZES {
        let mut sim = swarm(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_custom(|iters| {
                let (mut timed, mut left) = (Duration::ZERO, iters);
                while left > 0 {
                    if sim.progress().0 >= WINDOW_STEPS {
                        sim = swarm(n);
                    }
                    let k = left.min(WINDOW_STEPS - sim.progress().0);
                    let started = Instant::now();
                    for _ in 0..k {
                        sim.step().unwrap_or_else(|e| panic!("grid swarm of {n}: {e}"));
                    }
                    timed += started.elapsed();
                    left -= k;
                }
                timed
            })
        });
    }
    group.finish();
}

criterion_group!(benches, throughput, runs);
criterion_main!(benches);
