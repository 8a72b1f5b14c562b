//! Large swarms: the cell grid and the parallel step give the run of the plain
//! sequential all-pairs loops, bit for bit, whatever the number of threads.

mod common;

use common::grid_swarm::GridSwarm;
use formation_sim::metrics::closest_pair;
use formation_sim::{RunOptions, Simulation};

/// A grid swarm of `n` run for `steps` control periods on `threads` threads, with or
/// without the spatial index: the final state and the summary.
fn run(n: usize, steps: usize, threads: usize, index: bool) -> (Vec<f64>, String) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
    pool.install(|| {
        let scenario = GridSwarm { duration: 1.0, ..GridSwarm::of(n) }.scenario().unwrap_or_else(|e| panic!("{e}"));
        let mut sim = Simulation::new(scenario, "grid", RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        sim.use_spatial_index(index);
        for _ in 0..steps {
            sim.step().unwrap_or_else(|e| panic!("{e}"));
        }
        let state = sim.state().to_vec();
        let summary = sim.finish().unwrap_or_else(|e| panic!("{e}"));
        (state, serde_json::to_string(&summary).expect("serialises"))
    })
}

#[test]
fn same_seed_same_run_on_one_or_two_threads() {
    let one = run(400, 40, 1, true);
    let two = run(400, 40, 2, true);
    assert_eq!(one.0, two.0);
    assert_eq!(one.1, two.1);
}

#[test]
fn the_spatial_index_does_not_change_the_run() {
    let grid = run(300, 40, 2, true);
    let all_pairs = run(300, 40, 2, false);
    assert_eq!(grid.0, all_pairs.0);
    assert_eq!(grid.1, all_pairs.1);
}

#[test]
fn a_grid_swarm_senses_its_eight_lattice_neighbours() {
    let scenario = GridSwarm::of(100).scenario().unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(scenario, "grid", RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    // an inner drone of the 10 x 10 grid: 4 lattice and 4 diagonal neighbours
    let seen = sim.observation(55).expect("drone 55 exists");
    assert_eq!(seen.sensed.len(), 8);
    assert_eq!(seen.received.len(), 4);
}

#[test]
fn the_closest_pair_of_every_step_is_the_all_pairs_one() {
    // 300 drones: the parallel step, whose metrics take the closest pair from the sensing
    let scenario = GridSwarm { duration: 1.0, ..GridSwarm::of(300) }.scenario().unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(scenario, "grid", RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let mut closest_ever = f64::INFINITY;
    for step in 0..60 {
        let positions: Vec<_> = (0..300).map(|i| sim.own_state(i).position).collect();
        let expected = closest_pair(&positions, None).expect("300 drones have a closest pair");
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        let point = sim.metrics().series().last().copied().expect("a sample per step");
        assert_eq!(point.min_distance, expected.distance, "step {step}");
        closest_ever = closest_ever.min(expected.distance);
    }
    let summary = sim.finish().unwrap_or_else(|e| panic!("{e}"));
    let min = summary.metrics.min_pairwise_distance.expect("a closest approach");
    assert_eq!(min.distance, closest_ever);
    // the drones converge: the closest pair moved off the initial 15 m grid
    assert!(closest_ever < 15.0, "closest approach {closest_ever} m");
}

#[test]
fn the_cut_off_is_where_the_barrier_gradient_meets_the_tolerance() {
    let g = GridSwarm::default();
    let r = g.sensing_range();
    let magnitude = |r: f64| 4.0 * r / (r * r - 100.0).powi(3);
    assert!(magnitude(r) <= 1e-6 && magnitude(r * 0.999) > 1e-6, "r = {r}");
    // 15 m grid: the 4 lattice and 4 diagonal neighbours (21.2 m) are sensed, the next ring (30 m) not
    assert!(r > 15.0 * 2f64.sqrt() && r < 30.0);
}

#[test]
fn the_grid_swarm_is_a_valid_sparse_scenario() {
    let s = GridSwarm::of(50).scenario().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.agents.len(), 50);
    let links = s.network.topology.links(50).expect("valid");
    // 8 columns: 7 rows of 8 minus 6 = 50 drones; 2 links per lattice edge
    assert!(links.len() < 4 * 50 && links.len() > 2 * 50);
    assert!(GridSwarm::of(1).scenario().is_ok());
}
