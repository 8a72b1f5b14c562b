//! Shared helpers of the integration tests: load a shipped scenario, change it, run it.

#![allow(dead_code)]

pub mod grid_swarm;
pub mod xml;

use std::path::{Path, PathBuf};

use formation_sim::{RunOptions, Scenario, Simulation, Summary};

/// Path of a shipped scenario.
pub fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(format!("{name}.toml"))
}

/// A shipped scenario, parsed and validated.
pub fn load(name: &str) -> Scenario {
    Scenario::from_file(scenario_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs `scenario` to its end (logging to `log` when given) and returns its summary.
pub fn run(scenario: Scenario, log: Option<PathBuf>) -> Summary {
    let scenario = scenario.validated("", "<test>").unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(scenario, "<test>", RunOptions { log }).unwrap_or_else(|e| panic!("{e}"));
    sim.run(&mut |_, _| {}).unwrap_or_else(|e| panic!("{e}"));
    sim.finish().unwrap_or_else(|e| panic!("{e}"))
}

/// Closest distance between any two of the first `n` drones right now [m].
pub fn closest_pair(sim: &Simulation, n: usize) -> f64 {
    let mut d = f64::INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            d = d.min((sim.own_state(i).position - sim.own_state(j).position).norm());
        }
    }
    d
}

/// Drone `i`'s breakdown term `name` of the last tick, if it logged one.
pub fn tick_term(sim: &Simulation, i: usize, name: &str) -> Option<formation_core::Vec3<f64>> {
    let r = sim.tick_record(i);
    r.names.iter().position(|n| *n == name).map(|k| formation_core::Vec3::from(r.terms[k]))
}

/// P2's own report figures, in the order of the page.
pub const P2_FIGURES: [&str; 12] = [
    "p2-load-3d",
    "p2-load-top",
    "p2-load-side",
    "p2-load-error",
    "p2-cable-tensions",
    "p2-edo-x",
    "p2-edo-y",
    "p2-edo-z",
    "p2-disturbance-parts",
    "p2-position-envelope",
    "p2-attitude-envelope",
    "p2-inputs",
];

/// A fresh temporary folder for one test.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("formation-test-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The measured value of claim `id`.
pub fn claim(summary: &Summary, id: &str) -> f64 {
    summary.claims.iter().find(|c| c.id == id).unwrap_or_else(|| panic!("no claim {id}")).measured
}
