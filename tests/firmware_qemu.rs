//! The firmware image on an emulated Cortex-M4F (QEMU `netduinoplus2`): it boots and runs
//! the size example's tick, serves P0 ticks bit for bit equal to the host's `f32` ticks,
//! and closes the loop of a short P0 run with the same summary as the host's `f32` run.
//! Skipped, with a message, when `qemu-system-arm` is not installed (`scripts/test`
//! installs it); fails when the image was not built.

use std::process::Command;

use formation_core::control::{CollisionFreeFormation, CollisionFreeFormationParams, FormationCommand};
use formation_core::model::{FixedWingParams, OnboardModel};
use formation_core::{Controller, Message, Observation, OwnState, Received, SensedNeighbour, Vec3};
use formation_sim::firmware_link::{self, Link};
use formation_sim::{RunOptions, Scenario};
use formation_wire::{Configure, Kind, MAX_FRAME, decode_command, encode_configure, encode_tick};

/// Simulated time of the closed-loop P0 run [s] (10 drones at 100 Hz: 500 round trips).
const CLOSED_LOOP_DURATION: f64 = 0.5;
/// Ticks compared one by one.
const TICKS: usize = 40;

/// The booted image, or `None` (with the reason printed) when QEMU is not installed.
fn boot() -> Option<Link> {
    if Command::new(firmware_link::link::QEMU).arg("--version").output().is_err() {
        eprintln!("SKIPPED: {} is not installed (apt-get install -y qemu-system-arm)", firmware_link::link::QEMU);
        return None;
    }
    let image = firmware_link::default_image();
    Some(Link::qemu(&image).unwrap_or_else(|e| panic!("{e}")))
}

#[test]
fn the_image_boots_and_runs_the_size_examples_tick() {
    let Some(Link::Qemu(q)) = boot() else { return };
    let host = formation_firmware_example::run_one_tick();
    assert_eq!(q.self_test.map(f32::to_bits), Some(host.to_bits()), "image {:?}, host {host}", q.self_test);
}

/// Tick `k`'s observation: the drone and three neighbours drifting, one of them close.
fn observation_parts(k: usize) -> (OwnState<f32>, [Received<f32>; 3], [SensedNeighbour<f32>; 3]) {
    let t = k as f32 * 0.01;
    let own = OwnState::new(Vec3::new(50.0 * t, 1.0, 1000.0), Vec3::new(50.0, 0.5 * t, 0.1));
    let received = core::array::from_fn(|j| {
        let v = Vec3::new(48.0 + j as f32, 1.0 - t, 0.0);
        Received { weight: 10.0, message: Message::new(j as u16 + 1, t, own.position, v) }
    });
    let sensed = core::array::from_fn(|j| SensedNeighbour {
        id: j as u16 + 1,
        relative_position: Vec3::new(8.0 + 20.0 * j as f32 - t, 3.0, -1.0),
        relative_velocity: Vec3::new(-0.5, 0.1 * j as f32, 0.0),
    });
    (own, received, sensed)
}

fn bits(c: &FormationCommand<f32>) -> Vec<u32> {
    [
        c.applied,
        c.feedback_linearisation,
        c.trim,
        c.consensus,
        c.repulsion,
        c.anti_windup,
        c.disturbance_compensation,
        c.deficiency,
    ]
    .iter()
    .flat_map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
    .collect()
}

#[test]
fn served_ticks_equal_the_hosts_f32_ticks_bit_for_bit() {
    let Some(mut link) = boot() else { return };
    let params = CollisionFreeFormationParams::p0(OnboardModel::FixedWing(FixedWingParams::default()));
    let start = observation_parts(0).0;
    let mut host = CollisionFreeFormation::new(params).expect("P0's parameters");
    host.warm_start(&start);
    let mut frame = vec![0; MAX_FRAME];
    let n = encode_configure(&Configure { drone: 3, params, warm_start: Some(start) }, &mut frame).expect("fits");
    assert_eq!(link.exchange(&frame[..n]).expect("configured"), (Kind::Configured as u8, vec![3, 0]));
    for k in 0..TICKS {
        let (own, received, sensed) = observation_parts(k);
        let obs = Observation {
            time: k as f32 * 0.01,
            own,
            received: &received,
            sensed: &sensed,
            obstacles: &[],
            target: None,
            leader: None,
        };
        let expected = host.tick(&obs, 0.01);
        let n = encode_tick(3, 0.01, &obs, &mut frame).expect("fits");
        let (kind, payload) = link.exchange(&frame[..n]).expect("a reply");
        assert_eq!(kind, Kind::Command as u8);
        let (drone, served, d_hat) = decode_command(&payload).expect("a command");
        assert_eq!(drone, 3);
        assert_eq!(bits(&served), bits(&expected), "tick {k}: image {served:?}, host {expected:?}");
        assert_eq!(served.flags, expected.flags, "tick {k}");
        assert_eq!(Some(d_hat), host.disturbance_estimate(), "tick {k}");
    }
}

/// The shipped P0 scenario, shortened.
fn p0() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/p0_collision_free_formation.toml");
    let mut s = Scenario::from_file(std::path::Path::new(path)).expect("P0 loads");
    s.simulation.duration = CLOSED_LOOP_DURATION;
    s
}

/// The summary of the shortened P0 run with its ticks served by `firmware`.
fn summary(firmware: Option<Link>) -> String {
    let s = p0();
    let mut sim = match firmware {
        Some(link) => {
            let controllers = firmware_link::firmware_controllers(&s, link).unwrap_or_else(|e| panic!("{e}"));
            formation_sim::Simulation::with_controllers(s, "p0", RunOptions::default(), controllers)
        }
        None => formation_sim::Simulation::new(s, "p0", RunOptions::default()),
    }
    .expect("builds");
    sim.run(&mut |_, _| {}).expect("runs");
    sim.finish().expect("finishes").to_json()
}

#[test]
fn p0_closed_through_the_image_gives_the_hosts_f32_summary() {
    let Some(link) = boot() else { return };
    let qemu = summary(Some(link));
    let host_f32 = summary(Some(Link::in_process()));
    // the same f32 code on the Cortex-M4F and on the host: identical summaries, not close ones
    assert_eq!(qemu, host_f32);
}
