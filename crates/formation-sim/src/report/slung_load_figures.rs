//! P2's figures, from the terms the slung-load controller logs and the `/payload` channel:
//! the load's path against its reference with the drones and their cables (3D, top, side,
//! as P2 section 3 draws it), the load's tracking error, every cable tension with zero (slack)
//! drawn, the EDO's estimate against the plant's true disturbance per drone and axis, the
//! parts of that truth (cable, wind, fault), each drone's errors inside their envelopes
//! (position, attitude) and its inputs `U1..U3`.

use super::figures::{Figure, ISOMETRIC, MAX_LINES, SIDE, TOP, View, color, envelope};
use super::svg_chart::{Band, Chart, PALETTE, Reference, Series};
use crate::record::{PayloadFrame, RunLog};

const AXES: [&str; 3] = ["x", "y", "z"];
const ANGLES: [&str; 3] = ["roll", "pitch", "yaw"];
/// Cables drawn at this many instants, evenly over the run, in the trajectory views.
const CABLE_SNAPSHOTS: usize = 5;

/// Error of component `k` of drone 0 with its envelope as a band.
fn error_in_envelope(
    log: &RunLog,
    id: &'static str,
    title: &str,
    unit: &str,
    names: [&str; 3],
    terms: [&str; 3],
) -> Option<Figure> {
    let (e, up, lo) = (log.terms.get(terms[0])?, log.terms.get(terms[1])?, log.terms.get(terms[2])?);
    let mut chart = Chart::new(title, "time [s]", format!("error [{unit}]"));
    for (k, name) in names.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let finite = |v: f64| if v.abs() < 1e6 { v } else { f64::NAN };
        chart.bands.push(Band {
            name: format!("{name} envelope"),
            x: log.times.clone(),
            lower: lo.iter().map(|r| finite(r.first().map_or(f64::NAN, |a| a[k]))).collect(),
            upper: up.iter().map(|r| finite(r.first().map_or(f64::NAN, |a| a[k]))).collect(),
            color: c.into(),
        });
        let points = log.times.iter().zip(e).map(|(t, r)| (*t, r.first().map_or(f64::NAN, |a| a[k]))).collect();
        chart.series.push(Series::new(format!("{name} error"), points, c).width(1.2));
    }
    chart.note = "drone 0; the band is -delta rho .. rho on the side of the initial error".into();
    Some(Figure { id, chart })
}

/// Every drone's `U1, U2, U3`.
fn inputs(log: &RunLog) -> Option<Figure> {
    let u = log.terms.get("inputs_u1_u2_u3")?;
    let mut chart = Chart::new("Inputs U1 (solid), U2 and U3 (dashed)", "time [s]", "[N]");
    for i in 0..log.agent_count() {
        let c = PALETTE[i % PALETTE.len()];
        for k in 0..3 {
            let points = log.times.iter().zip(u).map(|(t, r)| (*t, r.get(i).map_or(f64::NAN, |a| a[k]))).collect();
            let s = Series::new(if k == 0 { format!("drone {i}") } else { String::new() }, points, c).width(0.8);
            chart.series.push(if k == 0 { s } else { s.dashed() });
        }
    }
    Some(Figure { id: "p2-inputs", chart })
}

/// The load's path (thick), its reference (dashed), the drones' paths (thin) and the cables
/// at [`CABLE_SNAPSHOTS`] instants, in `view`.
fn load_paths(log: &RunLog, id: &'static str, view: View) -> Option<Figure> {
    let project = view.project;
    if log.payload.is_empty() {
        return None;
    }
    let mut chart = Chart::new(format!("Load and drones, {}", view.name), view.axes.0, view.axes.1);
    chart.equal_aspect = view.equal_aspect;
    let n = log.agent_count();
    let drawn = n.min(MAX_LINES);
    for i in 0..drawn {
        let points = log.positions.iter().map(|row| row.get(i).map_or((f64::NAN, f64::NAN), |p| project(*p))).collect();
        chart.series.push(Series::new(format!("drone {i}"), points, color(i)).width(0.8));
    }
    let load = log.payload.iter().map(|p| project(p.load_position)).collect();
    chart.series.push(Series::new("load", load, "#000").width(2.2));
    if log.payload.iter().any(|p| p.load_reference.is_some()) {
        let reference = log.payload.iter().map(|p| p.load_reference.map_or((f64::NAN, f64::NAN), project)).collect();
        chart.series.push(Series::new("load reference zeta_l^d", reference, PALETTE[6]).width(1.4).dashed());
    }
    // the cables at a few instants, from each drone to the load, in the drone's colour
    let frames = log.payload.len().min(log.positions.len());
    for s in 0..CABLE_SNAPSHOTS {
        let k = s * (frames - 1) / (CABLE_SNAPSHOTS - 1).max(1);
        let (Some(p), Some(row)) = (log.payload.get(k), log.positions.get(k)) else { continue };
        for (i, d) in row.iter().enumerate().take(drawn) {
            let cable = vec![project(*d), project(p.load_position)];
            chart.series.push(Series::new("", cable, color(i)).width(0.6));
        }
    }
    let times: Vec<String> = (0..CABLE_SNAPSHOTS)
        .filter_map(|s| log.payload.get(s * (frames - 1) / (CABLE_SNAPSHOTS - 1).max(1)))
        .map(|p| format!("{:.0}", p.time))
        .collect();
    chart.note = format!("thin straight lines: the cables at t = {} s", times.join(", "));
    if drawn < n {
        chart.note.push_str(&format!("; {drawn} of {n} drones drawn"));
    }
    Some(Figure { id, chart })
}

/// `|zeta_l - zeta_l^d|` and its components.
fn load_error(log: &RunLog) -> Option<Figure> {
    if !log.payload.iter().any(|p| p.load_reference.is_some()) {
        return None;
    }
    let mut chart = Chart::new("Load tracking error zeta_l - zeta_l^d", "time [s]", "error [m]");
    let error = |p: &PayloadFrame, k: usize| p.load_reference.map_or(f64::NAN, |r| p.load_position[k] - r[k]);
    for (k, name) in AXES.iter().enumerate() {
        let points = log.payload.iter().map(|p| (p.time, error(p, k))).collect();
        chart.series.push(Series::new(format!("{name} error"), points, color(k)).width(1.0));
    }
    let norm = log.payload.iter().map(|p| (p.time, (0..3).map(|k| error(p, k).powi(2)).sum::<f64>().sqrt())).collect();
    chart.series.push(Series::new("|error|", norm, "#000").width(1.8));
    chart.references.push(Reference { y: 0.0, label: "zero".into() });
    Some(Figure { id: "p2-load-error", chart })
}

/// Every cable's tension, with zero (a slack cable) drawn.
fn cable_tensions(log: &RunLog) -> Option<Figure> {
    let n = log.payload.first()?.tensions.len();
    let mut chart = Chart::new("Cable tensions", "time [s]", "tension [N]");
    let tension = |k: usize, i: usize| log.payload[k].tensions.get(i).copied().unwrap_or(f64::NAN);
    let times: Vec<f64> = log.payload.iter().map(|p| p.time).collect();
    if n <= MAX_LINES {
        for i in 0..n {
            let points = times.iter().enumerate().map(|(k, &t)| (t, tension(k, i))).collect();
            chart.series.push(Series::new(format!("cable {i}"), points, color(i)).width(1.2));
        }
    } else {
        let (band, median) = envelope(&times, n, tension, &format!("{n} cables"), PALETTE[0]);
        chart.bands.push(band);
        chart.series.push(median);
    }
    let min = log.payload.iter().map(|p| (p.time, p.tensions.iter().copied().fold(f64::INFINITY, f64::min))).collect();
    chart.series.push(Series::new("smallest tension", min, "#000").width(1.6).dashed());
    chart.references.push(Reference { y: 0.0, label: "0 N: slack below".into() });
    let slack = log.payload.iter().filter(|p| p.slack_count > 0).count();
    chart.note = format!("{slack} of {} recorded frames with a slack cable", log.payload.len());
    Some(Figure { id: "p2-cable-tensions", chart })
}

/// Axis `axis` of every drone's EDO estimate (dashed) against the plant's truth (solid);
/// many drones: the truth's and the estimate's percentile bands.
fn edo_axis(log: &RunLog, id: &'static str, axis: usize) -> Option<Figure> {
    if !log.estimates.iter().flatten().any(|e| e[axis].is_finite()) {
        return None;
    }
    let n = log.agent_count();
    let name = AXES[axis];
    let mut chart =
        Chart::new(format!("EDO estimate against the true disturbance, {name} axis"), "time [s]", "force [N]");
    let truth = |k: usize, i: usize| log.disturbances[k].get(i).map_or(f64::NAN, |d| d[axis]);
    let estimate = |k: usize, i: usize| log.estimates[k].get(i).map_or(f64::NAN, |d| d[axis]);
    if n <= MAX_LINES {
        for i in 0..n {
            let t = log.times.iter().enumerate().map(|(k, &s)| (s, truth(k, i))).collect();
            let e = log.times.iter().enumerate().map(|(k, &s)| (s, estimate(k, i))).collect();
            chart.series.push(Series::new(format!("drone {i}: d_{name}"), t, color(i)).width(1.4));
            chart.series.push(Series::new(format!("drone {i}: d_hat_{name}"), e, color(i)).width(1.0).dashed());
        }
        chart.note = "solid: the plant's truth (cable, wind, fault); dashed: the observer's estimate".into();
    } else {
        for (what, f, c) in
            [("truth", &truth as &dyn Fn(usize, usize) -> f64, PALETTE[0]), ("estimate", &estimate, PALETTE[1])]
        {
            let (band, median) = envelope(&log.times, n, f, &format!("{what} d_{name}, {n} drones"), c);
            chart.bands.push(band);
            chart.series.push(median);
        }
    }
    Some(Figure { id, chart })
}

/// One part of a drone's true disturbance, read from a `/payload` frame.
type Part = fn(&PayloadFrame) -> f64;

/// Drone 0's true disturbance and its parts from `/payload`: cable force, wind, fault.
fn disturbance_parts(log: &RunLog) -> Option<Figure> {
    if log.payload.is_empty() || log.disturbances.is_empty() {
        return None;
    }
    let mut chart = Chart::new("Drone 0's true disturbance and its parts, z axis", "time [s]", "force [N]");
    let z = 2;
    let total = log.times.iter().zip(&log.disturbances).map(|(&t, d)| (t, d.first().map_or(f64::NAN, |d| d[z])));
    chart.series.push(Series::new("total d_z", total.collect(), "#000").width(1.8));
    let parts: [(&str, Part); 3] = [
        ("cable force", |p| p.cable_forces.first().map_or(f64::NAN, |f| f[2])),
        ("wind", |p| p.wind[2]),
        ("actuator fault", |p| p.fault_forces.first().map_or(f64::NAN, |f| f[2])),
    ];
    for (k, (name, part)) in parts.into_iter().enumerate() {
        let points = log.payload.iter().map(|p| (p.time, part(p))).collect();
        chart.series.push(Series::new(name, points, color(k)).width(1.0).dashed());
    }
    let downwash = log.payload.iter().map(|p| (p.time, p.downwash[2])).collect();
    chart.series.push(Series::new("downwash (load)", downwash, color(4)).width(1.0));
    chart.note = "total: what the EDO estimates; fault: 80 % effectiveness and bias from 40 s; [disturbance] forces, if any, are the rest".into();
    Some(Figure { id: "p2-disturbance-parts", chart })
}

/// P2's figures of a run (none of a figure whose data the log does not carry).
pub fn figures(log: &RunLog) -> Vec<Figure> {
    [
        load_paths(log, "p2-load-3d", ISOMETRIC),
        load_paths(log, "p2-load-top", TOP),
        // the cables' angle reads true with one metre as long on both axes
        load_paths(log, "p2-load-side", View { equal_aspect: true, ..SIDE }),
        load_error(log),
        cable_tensions(log),
        edo_axis(log, "p2-edo-x", 0),
        edo_axis(log, "p2-edo-y", 1),
        edo_axis(log, "p2-edo-z", 2),
        disturbance_parts(log),
        error_in_envelope(
            log,
            "p2-position-envelope",
            "Position errors inside their envelopes",
            "m",
            AXES,
            ["position_error", "position_upper", "position_lower"],
        ),
        error_in_envelope(
            log,
            "p2-attitude-envelope",
            "Attitude errors inside their envelopes",
            "rad",
            ANGLES,
            ["attitude_error", "attitude_upper", "attitude_lower"],
        ),
        inputs(log),
    ]
    .into_iter()
    .flatten()
    .collect()
}
