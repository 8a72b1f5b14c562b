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

use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use formation_sim::{RunOptions, Simulation};
use grid_swarm::GridSwarm;

#[path = "../tests/common/grid_swarm.rs"]
mod grid_swarm;

/// Swarm sizes measured.
const SIZES: [usize; 4] = [10, 100, 1_000, 10_000];

/// Control steps timed per swarm before a fresh one is built: the first second.
const WINDOW_STEPS: u64 = 100;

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

criterion_group!(benches, throughput);
criterion_main!(benches);
