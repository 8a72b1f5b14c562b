//! Runs the grid swarm of the throughput benchmark for a few control steps, for
//! deterministic profiling (`valgrind --tool=callgrind`, `perf stat -e instructions`):
//! `grid_swarm_steps N STEPS [THREADS] [no-delay]` builds the swarm of N drones, takes one
//! warm-up step, then STEPS steps, on THREADS rayon threads (default 1), and prints the
//! final closest pair so that nothing is optimised away; `no-delay` removes the links'
//! delays (every read is then of the latest broadcast, for cache comparisons).

use formation_sim::{RunOptions, Simulation};
use grid_swarm::GridSwarm;

#[path = "../../../tests/common/grid_swarm.rs"]
mod grid_swarm;

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (n, steps, threads) =
        (args.first().copied().unwrap_or(1_000), args.get(1).copied().unwrap_or(10), args.get(2).copied().unwrap_or(1));
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("no thread pool: {e}");
            std::process::exit(1);
        }
    };
    pool.install(|| {
        let scenario = match (GridSwarm { duration: 1.0e5, ..GridSwarm::of(n) }).scenario() {
            Ok(mut s) => {
                if std::env::args().any(|a| a == "no-delay") {
                    s.network.delay = formation_sim::network::DelayProfile::None;
                }
                s
            }
            Err(e) => {
                eprintln!("grid swarm of {n}: {e}");
                std::process::exit(1);
            }
        };
        let mut sim = match Simulation::new(scenario, "grid swarm", RunOptions::default()) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("grid swarm of {n}: {e}");
                std::process::exit(1);
            }
        };
        for _ in 0..=steps {
            if let Err(e) = sim.step() {
                eprintln!("grid swarm of {n}: {e}");
                std::process::exit(1);
            }
        }
        let closest = sim.metrics().series().last().map_or(f64::NAN, |p| p.min_distance);
        println!("n = {n}, steps = {steps}, threads = {threads}, closest pair {closest:.6} m");
    });
}
