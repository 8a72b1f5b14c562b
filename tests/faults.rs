//! Faults as scenario features (`[[faults]]`, docs/faults.md): each kind changes what it
//! should and nothing else, draws from its own seeded stream, is refused with its key when
//! malformed, leaves events in the summary, and runs the same on one and two threads.

mod common;

use formation_core::{Actuation, Message, OwnState, Received, Vec3};
use formation_sim::faults::ReadingFaults;
use formation_sim::network::{DelayProfile, LinkFaults, Network, NetworkConfig, NetworkStats, TopologyConfig};
use formation_sim::scenario::fault_config::FaultConfig;
use formation_sim::world::FencingScene;
use formation_sim::{RunOptions, RunState, Scenario, ScenarioError, Simulation, Summary};

/// The faults of a `[[faults]]` TOML fragment (read as part of P0, and checked against it).
fn faults(text: &str) -> Vec<FaultConfig> {
    let p0 = std::fs::read_to_string(common::scenario_path("p0_collision_free_formation")).expect("p0");
    Scenario::from_toml(&format!("{p0}\n{text}"), "p0.toml").unwrap_or_else(|e| panic!("{e}")).faults
}

/// The shipped scenario `name` cut to `duration` [s] with the faults of `text`.
fn with_faults(name: &str, duration: f64, text: &str) -> Scenario {
    let mut s = common::load(name);
    s.simulation.duration = duration;
    s.compare = None;
    s.faults = faults(text);
    s.validated("", "<test>").unwrap_or_else(|e| panic!("{e}"))
}

fn sim(s: Scenario) -> Simulation {
    Simulation::new(s, "<test>", RunOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// The message from `sender` that drone `receiver` would read now.
fn heard(sim: &mut Simulation, receiver: usize, sender: u16) -> Message<f64> {
    let seen = sim.observation(receiver).expect("drone exists");
    seen.received.iter().find(|r| r.message.sender == sender).expect("an in-link from the sender").message
}

#[test]
fn a_fault_outside_the_run_changes_nothing() {
    let plain = common::load("p0_collision_free_formation");
    let mut cut = plain.clone();
    (cut.simulation.duration, cut.faults) = (8.0, faults(ALL_KINDS_LATE));
    let mut plain = plain;
    plain.simulation.duration = 8.0;
    // the run id hashes the scenario, faults included: compare the rest
    let summary = |s: Scenario| Summary { run_id: String::new(), ..common::run(s, None) }.to_json();
    let (a, b) = (summary(plain), summary(cut));
    assert!(a == b, "faults whose windows and times lie after the run's end changed the run");
    assert!(!a.contains("\"events\""), "a run without events leaves the list out");
}

/// One fault of each kind, every one after the 8 s the test above runs.
const ALL_KINDS_LATE: &str = "
[[faults]]
kind = \"dropout\"
agent = 0
mode = \"silent\"
from = 9.0
[[faults]]
kind = \"dropout\"
agent = 1
mode = \"controller\"
from = 9.0
[[faults]]
kind = \"link_cut\"
link = [1, 2]
from = 9.0
[[faults]]
kind = \"burst_loss\"
enter_bad = 0.1
leave_bad = 0.3
from = 9.0
[[faults]]
kind = \"link_loss\"
probability = 0.3
from = 9.0
[[faults]]
kind = \"sensor_noise\"
on = \"both\"
position_sigma = 1.0
velocity_sigma = 0.1
from = 9.0
[[faults]]
kind = \"outliers\"
on = \"both\"
probability = 0.05
position_magnitude = 50.0
from = 9.0
[[faults]]
kind = \"non_finite\"
on = \"both\"
times = [9.0]
";

#[test]
fn a_silent_drone_is_heard_no_more_in_its_window_and_again_after() {
    // P0: 0 -> 1 is a ring link with a vanishing delay (0.2 e^{-0.4 t} s)
    let s = with_faults("p0_collision_free_formation", 8.0, FAULT_SILENT_0);
    let mut sim = sim(s);
    let (mut held, mut fresh_other) = (0, 0);
    while !sim.is_finished() {
        let t = sim.time();
        let from_0 = heard(&mut sim, 1, 0);
        let from_1 = heard(&mut sim, 2, 1);
        if (2.5..5.0).contains(&t) {
            assert!(from_0.stamp < 2.0, "t = {t}: drone 1 still hears drone 0 at {}", from_0.stamp);
            held += 1;
        }
        if t > 5.5 {
            assert!(from_0.stamp > 5.0, "t = {t}: drone 0 heard again");
        }
        // other senders are not touched
        if t > 1.0 && (t - from_1.stamp) < 0.2 {
            fresh_other += 1;
        }
        sim.step().expect("steps");
    }
    assert!(held > 200 && fresh_other > 600, "{held} {fresh_other}");
    let summary = sim.finish().expect("finishes");
    // drone 0 has two out-links (0 -> 1, 0 -> 5): 300 broadcasts lost on each
    assert_eq!(summary.network.lost, 600);
    let ends: Vec<_> = summary.events.iter().filter(|e| e.event == "fault_ends").collect();
    assert_eq!(ends.len(), 1);
    assert_eq!((ends[0].agent, ends[0].count, ends[0].kind), (Some(0), Some(600), Some("dropout")));
    assert!((ends[0].time - 5.0).abs() < 1e-9);
    let starts = summary.events.iter().find(|e| e.event == "fault_starts").expect("start event");
    assert!((starts.time - 2.0).abs() < 1e-9);
}

const FAULT_SILENT_0: &str = "[[faults]]\nkind = \"dropout\"\nagent = 0\nmode = \"silent\"\nfrom = 2.0\nuntil = 5.0\n";

#[test]
fn a_cut_link_carries_nothing_in_its_window_and_the_others_all() {
    let s = with_faults(
        "p0_collision_free_formation",
        6.0,
        "[[faults]]\nkind = \"link_cut\"\nlink = [1, 2]\nfrom = 1.0\nuntil = 4.0\n",
    );
    let mut sim = sim(s);
    while !sim.is_finished() {
        let t = sim.time();
        let cut = heard(&mut sim, 2, 1);
        let other = heard(&mut sim, 3, 2);
        if (1.5..4.0).contains(&t) {
            assert!(cut.stamp < 1.0, "t = {t}: 1 -> 2 is cut");
        }
        if t > 4.5 {
            assert!(cut.stamp > 4.0, "t = {t}: 1 -> 2 back");
        }
        if t > 1.0 {
            assert!(t - other.stamp < 0.2, "t = {t}: 2 -> 3 is not cut ({})", other.stamp);
        }
        sim.step().expect("steps");
    }
    let summary = sim.finish().expect("finishes");
    assert_eq!(summary.network.lost, 300, "one link, 3 s at 100 Hz");
}

#[test]
fn a_lost_controller_applies_zero_or_holds_the_last_command() {
    let s = with_faults(
        "p0_collision_free_formation",
        4.0,
        "[[faults]]\nkind = \"dropout\"\nagent = 3\nmode = \"controller\"\nfrom = 1.0\nuntil = 2.0\n\
         [[faults]]\nkind = \"dropout\"\nagent = 4\nmode = \"controller\"\ncommand = \"hold\"\nfrom = 1.0\nuntil = 2.0\n",
    );
    let mut sim = sim(s);
    let mut before = None;
    while !sim.is_finished() {
        let t = sim.time();
        sim.step().expect("steps");
        let (zeroed, held, free) = (sim.commands()[3], sim.commands()[4], sim.commands()[5]);
        if (1.0..1.995).contains(&t) {
            assert_eq!(zeroed, Actuation::WindAxisForce(Vec3::zeros()), "t = {t}");
            assert_eq!(Some(held), before, "t = {t}: drone 4 holds its command of t = 0.99 s");
            assert_ne!(free, Actuation::WindAxisForce(Vec3::zeros()));
        } else {
            assert_ne!(zeroed, Actuation::WindAxisForce(Vec3::zeros()), "t = {t}");
            before = Some(held);
        }
    }
}

/// The loss of every link of a complete graph of `n` drones under `text`, message by message
/// over `steps` broadcasts: `lost[k][link]`.
fn losses(text: &str, n: usize, steps: usize) -> Vec<Vec<bool>> {
    let config = NetworkConfig {
        topology: TopologyConfig::Complete { weight: 1.0 },
        delay: DelayProfile::None,
        link_delays: vec![],
        loss_probability: 0.0,
        message_period: 0.01,
        history: 1.0,
    };
    let initial: Vec<Message<f64>> =
        (0..n).map(|j| Message::new(j as u16, 0.0, Vec3::zeros(), Vec3::zeros())).collect();
    let mut net = Network::new(&config, n, 7, &initial).expect("network");
    net.set_faults(LinkFaults::new(&faults(text), &net.link_pairs(), 7));
    let mut lost = Vec::with_capacity(steps);
    let mut before: Vec<u64> = net.links().map(|l| l.lost).collect();
    for k in 0..steps {
        let t = k as f64 * 0.01;
        let msgs: Vec<_> = (0..n).map(|j| Message::new(j as u16, t, Vec3::zeros(), Vec3::zeros())).collect();
        net.broadcast(t, &msgs);
        let now: Vec<u64> = net.links().map(|l| l.lost).collect();
        lost.push(now.iter().zip(&before).map(|(a, b)| a > b).collect());
        before = now;
    }
    lost
}

#[test]
fn bursts_have_the_gilbert_elliott_loss_rate_and_burst_length() {
    // stationary bad share enter / (enter + leave) = 1/6, bursts of mean length 1 / leave = 4
    let lost = losses("[[faults]]\nkind = \"burst_loss\"\nenter_bad = 0.05\nleave_bad = 0.25\n", 4, 20_000);
    let links = lost[0].len();
    let total: usize = lost.iter().map(|l| l.iter().filter(|x| **x).count()).sum();
    let rate = total as f64 / (links * lost.len()) as f64;
    assert!((rate - 1.0 / 6.0).abs() < 0.01, "loss rate {rate}");
    let (mut bursts, mut in_burst) = (0usize, 0usize);
    for link in 0..links {
        let mut previous = false;
        for step in &lost {
            if step[link] && !previous {
                bursts += 1;
            }
            in_burst += usize::from(step[link]);
            previous = step[link];
        }
    }
    let mean = in_burst as f64 / bursts as f64;
    assert!((mean - 4.0).abs() < 0.25, "mean burst length {mean}");
}

#[test]
fn per_link_loss_falls_on_the_listed_link_only() {
    let lost = losses("[[faults]]\nkind = \"link_loss\"\nlinks = [[0, 1]]\nprobability = 0.3\n", 3, 20_000);
    // links sorted by receiver then sender: (1 -> 0), (2 -> 0), (0 -> 1), ...
    for link in 0..lost[0].len() {
        let rate = lost.iter().filter(|l| l[link]).count() as f64 / lost.len() as f64;
        if link == 2 {
            assert!((rate - 0.3).abs() < 0.015, "link 0 -> 1 loses {rate}");
        } else {
            assert_eq!(rate, 0.0, "link {link}");
        }
    }
}

/// Drone 0's own state and one received message, as a reading fault leaves them.
type Reading = (OwnState<f64>, Message<f64>);

/// Drone 0's own state and one received message after `text`'s reading faults at every
/// step of `steps` (all readings zero before).
fn corrupted(text: &str, steps: u64) -> Vec<Reading> {
    let readings = ReadingFaults::new(&faults(text), 3, 0.01);
    (0..steps)
        .map(|k| {
            let mut own = OwnState::new(Vec3::zeros(), Vec3::zeros());
            let mut received = [Received { weight: 1.0, message: Message::new(1, 0.0, Vec3::zeros(), Vec3::zeros()) }];
            readings.corrupt(0, k as f64 * 0.01, k, &mut own, &mut received);
            (own, received[0].message)
        })
        .collect()
}

#[test]
fn sensor_noise_has_the_asked_standard_deviation_where_asked() {
    let text = "[[faults]]\nkind = \"sensor_noise\"\nposition_sigma = 2.0\nvelocity_sigma = 0.5\n";
    let samples = corrupted(text, 20_000);
    let n = (3 * samples.len()) as f64;
    let moments = |pick: &dyn Fn(&Reading) -> Vec3<f64>| {
        let (sum, sq) = samples.iter().map(pick).fold((0.0, 0.0), |(s, q), v| (s + v.sum(), q + v.norm_squared()));
        (sum / n, (sq / n).sqrt())
    };
    let (mean, sigma) = moments(&|s| s.0.position);
    // 60,000 draws: the standard error of the mean is 0.008 m, of sigma 0.006 m
    assert!(mean.abs() < 0.05 && (sigma - 2.0).abs() < 0.04, "position mean {mean}, sigma {sigma}");
    let (mean, sigma) = moments(&|s| s.0.velocity);
    assert!(mean.abs() < 0.0125 && (sigma - 0.5).abs() < 0.01, "velocity mean {mean}, sigma {sigma}");
    // `on = "own"` (the default) leaves the messages alone
    assert!(samples.iter().all(|s| s.1.position == Vec3::zeros() && s.1.velocity == Vec3::zeros()));
}

#[test]
fn outliers_come_at_their_probability_with_their_size() {
    let text = "[[faults]]\nkind = \"outliers\"\non = \"received\"\nprobability = 0.02\nposition_magnitude = 50.0\n";
    let samples = corrupted(text, 50_000);
    let jumps: Vec<f64> = samples.iter().map(|s| s.1.position.norm()).filter(|r| *r > 0.0).collect();
    let share = jumps.len() as f64 / samples.len() as f64;
    // 1000 expected, standard deviation 31: a bound of 5 of them
    assert!((share - 0.02).abs() < 0.0031, "outlier share {share}");
    assert!(jumps.iter().all(|r| (r - 50.0).abs() < 1e-9));
    assert!(samples.iter().all(|s| s.0.position == Vec3::zeros() && s.1.velocity == Vec3::zeros()));
}

/// Whether every number of `a` is finite.
fn finite(a: &Actuation<f64>) -> bool {
    let thrust = match a {
        Actuation::ThrustTorque { thrust, .. } => *thrust,
        _ => 0.0,
    };
    thrust.is_finite() && a.as_vec3().iter().all(|x| x.is_finite())
}

#[test]
fn non_finite_readings_never_give_a_non_finite_command() {
    for (name, duration) in [("p0_collision_free_formation", 6.0), ("p3_fencing_manoeuvring_target", 6.0)] {
        for value in ["nan", "inf"] {
            let text = format!(
                "[[faults]]\nkind = \"non_finite\"\non = \"both\"\nvalue = \"{value}\"\ntimes = [1.0, 1.01, 3.0]\n"
            );
            let mut sim = sim(with_faults(name, duration, &text));
            while !sim.is_finished() {
                sim.step().unwrap_or_else(|e| panic!("{name} {value}: {e}"));
                for (i, c) in sim.commands().iter().enumerate() {
                    assert!(finite(c), "{name} {value}: drone {i} at t = {}: {c:?}", sim.time());
                }
            }
            let summary = sim.finish().expect("finishes");
            assert_eq!(summary.status.state, RunState::Completed, "{name} {value}");
            let n = summary.agents;
            let injected = summary.events.iter().filter(|e| e.event == "non_finite_reading").count();
            assert_eq!(injected, 3 * n, "{name} {value}: one event per drone and time");
            assert!(summary.metrics.non_finite_input_ticks > 0, "{name} {value}: the controllers saw them");
        }
    }
}

/// P0 with one fault of every kind, inside a 6 s run.
const ALL_KINDS: &str = "
[[faults]]
kind = \"dropout\"
agent = 0
mode = \"silent\"
from = 1.0
until = 3.0
[[faults]]
kind = \"dropout\"
agent = 1
mode = \"controller\"
from = 2.0
until = 2.5
[[faults]]
kind = \"link_cut\"
link = [2, 3]
from = 1.0
until = 4.0
[[faults]]
kind = \"burst_loss\"
enter_bad = 0.05
leave_bad = 0.3
[[faults]]
kind = \"link_loss\"
links = [[4, 5]]
probability = 0.2
[[faults]]
kind = \"sensor_noise\"
on = \"both\"
position_sigma = 0.5
velocity_sigma = 0.05
[[faults]]
kind = \"outliers\"
agents = [2, 7]
on = \"both\"
probability = 0.01
position_magnitude = 30.0
velocity_magnitude = 3.0
[[faults]]
kind = \"non_finite\"
agents = [6]
times = [2.0]
";

/// Every state bit after every step and the summary of `s` on the parallel step in a pool
/// of `threads`, or on the sequential step.
fn run_on(s: Scenario, threads: Option<usize>) -> (Vec<Vec<u64>>, String) {
    let go = || {
        let mut sim = sim(s.clone());
        sim.use_parallel_step(threads.is_some());
        let mut states = Vec::new();
        while !sim.is_finished() {
            sim.step().expect("steps");
            states.push(sim.state().iter().map(|x| x.to_bits()).collect());
        }
        (states, sim.finish().expect("finishes").to_json())
    };
    match threads {
        Some(n) => rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("pool").install(go),
        None => go(),
    }
}

#[test]
fn every_kind_runs_the_same_on_one_and_two_threads_and_in_order() {
    let s = with_faults("p0_collision_free_formation", 6.0, ALL_KINDS);
    let (one, one_summary) = run_on(s.clone(), Some(1));
    let (two, two_summary) = run_on(s.clone(), Some(2));
    let (seq, seq_summary) = run_on(s, None);
    assert!(one == two && one == seq, "the states differ");
    assert_eq!(one_summary, two_summary);
    assert_eq!(one_summary, seq_summary);
    let summary: serde_json::Value = serde_json::from_str(&one_summary).expect("json");
    let events = summary["events"].as_array().expect("events");
    let kinds: Vec<&str> = events.iter().filter_map(|e| e["kind"].as_str()).collect();
    for kind in ["dropout", "link_cut", "burst_loss", "link_loss", "sensor_noise", "outliers", "non_finite"] {
        assert!(kinds.contains(&kind), "{kind} leaves an event: {kinds:?}");
    }
    let times: Vec<f64> = events.iter().map(|e| e["time"].as_f64().expect("time")).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "events in time order");
}

#[test]
fn adding_a_fault_leaves_the_other_faults_draws_alone() {
    // the noise on drone 3's own state is the same with or without a loss fault before it
    let noise = "[[faults]]\nkind = \"sensor_noise\"\nagents = [3]\nposition_sigma = 1.0\n";
    let loss = "[[faults]]\nkind = \"link_loss\"\nprobability = 0.5\n";
    let a = ReadingFaults::new(&faults(noise), 1, 0.01);
    let b = ReadingFaults::new(&faults(&format!("{noise}{loss}")), 1, 0.01);
    let c = ReadingFaults::new(&faults(&format!("{loss}{noise}")), 1, 0.01);
    let read = |r: &ReadingFaults, k: u64| {
        let mut own = OwnState::new(Vec3::zeros(), Vec3::zeros());
        r.corrupt(3, k as f64 * 0.01, k, &mut own, &mut []);
        own.position
    };
    for k in 0..100 {
        assert_eq!(read(&a, k), read(&b, k));
        // a fault's stream is its index's: moved to index 1, it draws anew
        assert_ne!(read(&a, k), read(&c, k));
    }
}

/// The error of P0 with `fragment` appended.
fn refused(fragment: &str) -> (String, usize, String) {
    let text = std::fs::read_to_string(common::scenario_path("p0_collision_free_formation")).expect("p0");
    let text = format!("{text}\n{fragment}");
    match Scenario::from_toml(&text, "p0.toml") {
        Err(ScenarioError::Invalid { key, line, message, .. }) => (key, line, message),
        other => panic!("expected a refusal of {fragment}: {other:?}"),
    }
}

#[test]
fn malformed_faults_are_refused_with_their_key_and_line() {
    let base = std::fs::read_to_string(common::scenario_path("p0_collision_free_formation")).expect("p0");
    let first = base.lines().count() + 2;
    let cases = [
        ("[[faults]]\nkind = \"dropout\"\nagent = 10\nmode = \"silent\"\n", "faults[0].agent", 2, "out of range"),
        (
            "[[faults]]\nkind = \"dropout\"\nagent = 1\nmode = \"silent\"\nfrom = 5.0\nuntil = 3.0\n",
            "faults[0].until",
            5,
            "after `from`",
        ),
        ("[[faults]]\nkind = \"link_cut\"\nlink = [1, 0]\n", "faults[0].link", 2, "no link 1 -> 0"),
        ("[[faults]]\nkind = \"burst_loss\"\nenter_bad = 0.1\nleave_bad = 1.2\n", "faults[0].leave_bad", 3, "[0, 1]"),
        ("[[faults]]\nkind = \"outliers\"\nprobability = 0.1\n", "faults[0].position_magnitude", 0, "do nothing"),
        (
            "[[faults]]\nkind = \"non_finite\"\nagents = [0, 12]\ntimes = [1.0]\n",
            "faults[0].agents[1]",
            2,
            "out of range",
        ),
    ];
    for (fragment, key, offset, words) in cases {
        let (k, line, message) = refused(fragment);
        assert_eq!(k, key, "{fragment}");
        assert!(message.contains(words), "{key}: {message}");
        assert_eq!(line, first + offset, "{key}: the line of the key (or of its fault)");
    }
}

#[test]
fn a_drone_inside_an_obstacle_is_one_event_per_entry_with_its_depth() {
    let s = common::load("p3_fencing_manoeuvring_target");
    let target = s.target.clone().expect("target");
    let bounds = formation_sim::metrics::FencingBounds {
        collision_distance: 20.0,
        sensing_range: 100.0,
        body_radius: 10.0,
        inputs: None,
        envelope: None,
    };
    let mut scene = FencingScene::new(target, &s.obstacles[..1], 1, bounds).expect("scene");
    // obstacle 0: a ball of radius 30 m at (1300, 70, 1000); drone 0 flies through it twice
    let centre = Vec3::new(1300.0, 70.0, 1000.0);
    let ticks = [formation_sim::agent::TickRecord::default()];
    let inputs = [Actuation::Force(Vec3::zeros())];
    for (k, x) in [-50.0, -20.0, -5.0, 10.0, 40.0, 60.0, 25.0, 100.0].into_iter().enumerate() {
        let p = [centre + Vec3::new(x, 0.0, 0.0)];
        scene.sample(k as f64, &p, &[Vec3::zeros()], &ticks, &inputs);
    }
    let entries = scene.obstacle_entries();
    assert_eq!(entries.len(), 2, "{entries:?}");
    assert_eq!((entries[0].time, entries[0].agent, entries[0].obstacle), (1.0, Some(0), Some(0)));
    assert_eq!(entries[0].depth, Some(25.0), "the deepest point of the stay, 5 m from the centre");
    assert_eq!((entries[1].time, entries[1].depth), (6.0, Some(5.0)));
    // the summary lists them and the obstacle claim names them
    let summary = Summary::new(
        &s,
        "<test>",
        &formation_sim::metrics::RunMetrics::new(1, 0.01),
        NetworkStats { broadcasts: 0, sent: 0, delivered: 0, lost: 0, max_age: 0.0 },
        Default::default(),
        60.0,
    );
    let summary = formation_sim::world::WorldExtension::summarise(&scene, &s, summary);
    assert_eq!(summary.events.len(), 2);
    let claim = summary.claims.iter().find(|c| c.id == "P3-C4-obstacles").expect("C4");
    assert!(claim.note.as_deref().is_some_and(|n| n.starts_with("2 entries")), "{:?}", claim.note);
    assert!(!claim.pass);
}
