//! P3's figures (the target-fencing run of its section 4): the trajectories with the target
//! and the obstacles, the fencing error `H(p)`, the pairwise distances against `2 r_in` and
//! `mu`, the distances to the target, the speeds, headings and path angles, and the real inputs
//! `T, n, phi` against their bounds. The log holds the drones; the target (closed form), the
//! obstacles and the bounds come from the scenario, and a chart says what it cannot draw.

use super::figures::{Figure, per_agent_lines};
use super::svg_chart::{Chart, Reference, Series};
use crate::kinds::{controller_kind, plant_kind};
use crate::metrics::fencing_error;
use crate::record::RunLog;
use crate::scenario::Scenario;
use crate::world::{Obstacles, TargetConfig};
use formation_core::Vec3;

const NO_SCENARIO: &str = "the scenario file of this log could not be read";
const TARGET_COLOR: &str = "#000";
const OBSTACLE_COLOR: &str = "#8c564b";

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `f(v)` of drone `i`'s logged velocity at frame `k` (NaN where not logged).
fn velocity_value(log: &RunLog, f: impl Fn([f64; 3]) -> f64) -> impl Fn(usize, usize) -> f64 {
    move |k, i| log.velocities.get(k).and_then(|r| r.get(i)).map_or(f64::NAN, |v| f(*v))
}

/// The target's position at every frame of the log.
fn target_positions(log: &RunLog, target: &TargetConfig) -> Vec<Vec3<f64>> {
    log.times.iter().map(|&t| target.at(t).position).collect()
}

/// The horizontal cross-section of obstacle `k` through its centre, as a closed polygon
/// (72 rays from the centre, each boundary point found by bisection on the clearance);
/// `None` when the centre is not inside the shape.
fn footprint(obstacles: &Obstacles, k: usize, center: [f64; 3]) -> Option<Vec<(f64, f64)>> {
    let at = |r: f64, a: f64| Vec3::new(center[0] + r * a.cos(), center[1] + r * a.sin(), center[2]);
    let outside = |r: f64, a: f64| obstacles.reading(k, &at(r, a)).distance > 0.0;
    if outside(0.0, 0.0) {
        return None;
    }
    let mut points = Vec::with_capacity(73);
    for step in 0..=72 {
        let a = step as f64 * std::f64::consts::TAU / 72.0;
        let mut hi = 1.0;
        while !outside(hi, a) {
            hi *= 2.0;
            if hi > 1e7 {
                return None;
            }
        }
        let mut lo = 0.0;
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if outside(mid, a) { hi = mid } else { lo = mid }
        }
        let p = at(0.5 * (lo + hi), a);
        points.push((p.x, p.y));
    }
    Some(points)
}

/// Top or side view of the drones, with the target's path and (top view) the obstacle footprints.
fn trajectories(log: &RunLog, scenario: Option<&Scenario>, top: bool) -> Figure {
    let (id, title, y_label) = if top {
        ("p3-trajectories-top", "P3: trajectories, target and obstacles (top view)", "y [m]")
    } else {
        ("p3-trajectories-side", "P3: trajectories and target (side view)", "z [m]")
    };
    let project = |p: [f64; 3]| (p[0], if top { p[1] } else { p[2] });
    let mut chart = Chart::new(title, "x [m]", y_label);
    chart.equal_aspect = top;
    for i in 0..log.agent_count() {
        let points = log.positions.iter().map(|row| row.get(i).map_or((f64::NAN, f64::NAN), |p| project(*p))).collect();
        chart.series.push(Series::new(format!("drone {i}"), points, super::figures::color(i)).width(1.2));
    }
    let mut notes = Vec::new();
    match scenario.and_then(|s| s.target.as_ref()) {
        Some(target) => {
            let points = target_positions(log, target).iter().map(|p| project([p.x, p.y, p.z])).collect();
            chart.series.push(Series::new("target", points, TARGET_COLOR).width(2.0).dashed());
        }
        None => {
            notes.push(format!("target not drawn: {}", if scenario.is_none() { NO_SCENARIO } else { "no [target]" }))
        }
    }
    if top {
        match scenario {
            Some(s) if !s.obstacles.is_empty() => match Obstacles::new(&s.obstacles) {
                Ok(obstacles) => {
                    let mut missing = 0;
                    for (k, o) in s.obstacles.iter().enumerate() {
                        match footprint(&obstacles, k, o.center) {
                            Some(points) => {
                                let name = if k == 0 { "obstacles (section at centre height)" } else { "" };
                                chart.series.push(Series::new(name, points, OBSTACLE_COLOR).width(2.0));
                            }
                            None => missing += 1,
                        }
                    }
                    if missing > 0 {
                        notes.push(format!("{missing} obstacle(s) not drawn: centre outside the shape"));
                    }
                }
                Err(e) => notes.push(format!("obstacles not drawn: {e}")),
            },
            Some(_) => notes.push("no obstacles in the scenario".into()),
            None => notes.push(format!("obstacles not drawn: {NO_SCENARIO}")),
        }
    }
    chart.note = notes.join("; ");
    Figure { id, chart }
}

/// `H(p)`, the distance from the target to the swarm's convex hull.
fn fencing(log: &RunLog, target: Option<&TargetConfig>, why: &str) -> Figure {
    let mut chart = Chart::new("P3: fencing error H(p) = dist(p_T, co(p))", "time [s]", "H(p) [m]");
    match target {
        Some(target) => {
            let points = log
                .times
                .iter()
                .zip(&log.positions)
                .zip(target_positions(log, target))
                .map(|((&t, row), p_t)| {
                    let p: Vec<Vec3<f64>> = row.iter().map(|p| Vec3::from(*p)).collect();
                    (t, fencing_error(&p, &p_t).unwrap_or(f64::NAN))
                })
                .collect();
            chart.series.push(Series::new("H(p)", points, super::figures::color(0)).width(2.0));
        }
        None => chart.note = format!("H(p) not drawn: {why}"),
    }
    Figure { id: "p3-fencing-error", chart }
}

/// Every pair's distance with the collision bound `2 r_in` and the sensing range `mu`.
fn pair_distances(log: &RunLog, scenario: Option<&Scenario>) -> Figure {
    let n = log.agent_count();
    let mut chart = Chart::new("P3: pairwise distances |p_ij| against 2 r_in and mu", "time [s]", "distance [m]");
    let mut c = 0;
    for i in 0..n {
        for j in i + 1..n {
            let points = log
                .times
                .iter()
                .zip(&log.positions)
                .map(|(&t, row)| {
                    let (a, b) = (row[i], row[j]);
                    (t, norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]]))
                })
                .collect();
            chart.series.push(Series::new(format!("{i}-{j}"), points, super::figures::color(c)).width(0.9));
            c += 1;
        }
    }
    let kind = scenario.map(|s| controller_kind(&s.controller));
    match kind.as_ref().map(|k| k.as_ref().map(|k| (k.body_radius(), k.sensing_range()))) {
        Some(Ok((body, Some(range)))) => {
            let (lo, hi) = (2.0 * body, range);
            chart.references.push(Reference { y: lo, label: format!("2 r_in {lo} m") });
            chart.references.push(Reference { y: hi, label: format!("mu {hi} m") });
        }
        Some(_) => chart.note = "bounds not drawn: the scenario's controller sets no sensing range".into(),
        None => chart.note = format!("bounds not drawn: {NO_SCENARIO}"),
    }
    Figure { id: "p3-pair-distances", chart }
}

/// Each drone's distance to the target.
fn target_distances(log: &RunLog, target: Option<&TargetConfig>, why: &str) -> Figure {
    let mut chart = Chart::new("P3: distances to the target |p_i - p_T|", "time [s]", "distance [m]");
    match target {
        Some(target) => {
            let p_t = target_positions(log, target);
            per_agent_lines(
                &mut chart,
                log,
                log.agent_count(),
                |k, i| {
                    log.positions.get(k).and_then(|r| r.get(i)).map_or(f64::NAN, |p| {
                        let t = p_t[k];
                        norm([p[0] - t.x, p[1] - t.y, p[2] - t.z])
                    })
                },
                "drone",
            );
        }
        None => chart.note = format!("distances not drawn: {why}"),
    }
    Figure { id: "p3-target-distances", chart }
}

/// One kinematic quantity per drone (from the logged velocity) with the target's and the bounds.
#[allow(clippy::too_many_arguments)]
fn kinematic(
    log: &RunLog,
    id: &'static str,
    title: &str,
    y_label: &str,
    f: fn([f64; 3]) -> f64,
    target: Option<&TargetConfig>,
    why: &str,
    bounds: Result<([f64; 2], &str), String>,
) -> Figure {
    let mut chart = Chart::new(title, "time [s]", y_label);
    per_agent_lines(&mut chart, log, log.agent_count(), velocity_value(log, f), "drone");
    let mut notes = Vec::new();
    match target {
        Some(target) => {
            let points = log
                .times
                .iter()
                .map(|&t| {
                    let v = target.at(t).velocity;
                    (t, f([v.x, v.y, v.z]))
                })
                .collect();
            chart.series.push(Series::new("target", points, TARGET_COLOR).width(2.0).dashed());
        }
        None => notes.push(format!("target not drawn: {why}")),
    }
    match bounds {
        Ok((b, name)) => {
            chart.references.push(Reference { y: b[0], label: format!("{name}_min {}", b[0]) });
            chart.references.push(Reference { y: b[1], label: format!("{name}_max {}", b[1]) });
        }
        Err(reason) if !reason.is_empty() => notes.push(format!("limits not drawn: {reason}")),
        Err(_) => {}
    }
    chart.note = notes.join("; ");
    Figure { id, chart }
}

/// The scale an angle is rounded at on its way from the plant's radians back to the degrees
/// it was written in (`-30.0` stays `-30`, not `-29.999999999999996`).
const DISPLAY_SCALE: f64 = 1e9;

/// `rad` in degrees, rounded to [`DISPLAY_SCALE`] for a bound's label.
fn degrees_for_display(rad: f64) -> f64 {
    (rad.to_degrees() * DISPLAY_SCALE).round() / DISPLAY_SCALE
}

fn speed(v: [f64; 3]) -> f64 {
    norm(v)
}
fn heading_deg(v: [f64; 3]) -> f64 {
    v[1].atan2(v[0]).to_degrees()
}
fn path_angle_deg(v: [f64; 3]) -> f64 {
    let s = norm(v);
    if s > 0.0 { (v[2] / s).clamp(-1.0, 1.0).asin().to_degrees() } else { f64::NAN }
}

/// Figure id, title, y label and the scale from the logged value to the drawn one.
type InputSpec = (&'static str, &'static str, &'static str, fn(f64) -> f64);

/// The commanded `T`, `n` and `phi` of every drone against the bounds of section 4 (the
/// plant clamps to them); on another plant the command is not P3's input and is not drawn.
fn inputs(log: &RunLog, scenario: Option<&Scenario>) -> Vec<Figure> {
    let plant = log.meta.as_ref().map_or("", |m| m.plant.as_str());
    let specs: [InputSpec; 3] = [
        ("p3-thrust", "P3: thrust T against its bounds", "T [N]", |x| x),
        ("p3-load-factor", "P3: load factor n against its bounds", "n [-]", |x| x),
        ("p3-bank", "P3: bank angle phi against its bound", "phi [deg]", f64::to_degrees),
    ];
    let bounds = scenario
        .and_then(|s| plant_kind(&s.plant).input_bounds())
        .map(|(thrust, load_factor, bank)| [thrust, load_factor, [-bank, bank]]);
    let names = ["T", "n", "phi"];
    specs
        .iter()
        .enumerate()
        .map(|(k, &(id, title, y_label, scale))| {
            let mut chart = Chart::new(title, "time [s]", y_label);
            if plant == "fixed_wing_load_factor" {
                let value =
                    |f: usize, i: usize| log.commands.get(f).and_then(|r| r.get(i)).map_or(f64::NAN, |c| scale(c[k]));
                per_agent_lines(&mut chart, log, log.agent_count(), value, "drone");
                match bounds {
                    Some(b) => {
                        let (lo, hi) = (scale(b[k][0]), scale(b[k][1]));
                        chart.references.push(Reference { y: lo, label: format!("{}_min {lo}", names[k]) });
                        chart.references.push(Reference { y: hi, label: format!("{}_max {hi}", names[k]) });
                        chart.note = "commanded values; the airframe clamps them to the bounds".into();
                    }
                    None => chart.note = format!("limits not drawn: {NO_SCENARIO}"),
                }
            } else {
                chart.note = format!(
                    "not drawn: the plant `{plant}` takes no T, n, phi (its command is in the generic effort figure)"
                );
            }
            Figure { id, chart }
        })
        .collect()
}

/// A plant's speed and path-angle envelope `([V_min, V_max], [gamma_min, gamma_max])`.
type Envelope = ([f64; 2], [f64; 2]);

/// Every P3 figure of a run.
pub fn figures(log: &RunLog, scenario: Option<&Scenario>) -> Vec<Figure> {
    if log.agent_count() == 0 {
        return Vec::new();
    }
    let target = scenario.and_then(|s| s.target.as_ref());
    let why = match (scenario, target) {
        (None, _) => NO_SCENARIO,
        (Some(_), None) => "the scenario has no [target]",
        (Some(_), Some(_)) => "",
    };
    let envelope = scenario.and_then(|s| plant_kind(&s.plant).speed_envelope());
    let bound = |b: fn(Envelope) -> [f64; 2], name| match (scenario, envelope) {
        (_, Some(e)) => Ok((b(e), name)),
        (None, _) => Err(NO_SCENARIO.to_string()),
        (Some(s), None) => Err(format!("the plant `{}` has no such bound", s.plant.name())),
    };
    let mut out = vec![
        trajectories(log, scenario, true),
        trajectories(log, scenario, false),
        fencing(log, target, why),
        pair_distances(log, scenario),
        target_distances(log, target, why),
        kinematic(
            log,
            "p3-speed",
            "P3: speeds |v_i| and the target's",
            "speed [m/s]",
            speed,
            target,
            why,
            bound(|(speed, _)| speed, "V"),
        ),
        kinematic(
            log,
            "p3-heading",
            "P3: headings psi_i and the target's",
            "psi [deg]",
            heading_deg,
            target,
            why,
            Err(String::new()),
        ),
        kinematic(
            log,
            "p3-path-angle",
            "P3: flight-path angles gamma_i and the target's",
            "gamma [deg]",
            path_angle_deg,
            target,
            why,
            bound(|(_, gamma)| gamma.map(degrees_for_display), "gamma"),
        ),
    ];
    out.extend(inputs(log, scenario));
    out
}
