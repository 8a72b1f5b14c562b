//! The figures every run gets, computed from its recorded log.

use super::svg_chart::{Band, Chart, PALETTE, Reference, Series};
use crate::record::RunLog;

/// Up to this many drones get a line each; beyond it, envelopes and percentiles.
pub const MAX_LINES: usize = 12;
/// Up to this many drones get their trajectory drawn; beyond it an even subset.
pub const MAX_TRAJECTORIES: usize = 30;

/// One figure of the report.
#[derive(Clone, Debug)]
pub struct Figure {
    /// stable id (HTML anchor, test handle)
    pub id: &'static str,
    /// the chart
    pub chart: Chart,
}

pub(super) fn color(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// The `q`-quantile of `values` (sorted in place; NaN dropped).
fn quantile(values: &mut Vec<f64>, q: f64) -> f64 {
    values.retain(|v| v.is_finite());
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let k = ((values.len() - 1) as f64 * q).round() as usize;
    values[k]
}

/// Per-frame percentile band (5th to 95th) and median of `value(frame, agent)`.
pub(super) fn envelope(
    times: &[f64],
    n: usize,
    value: impl Fn(usize, usize) -> f64,
    name: &str,
    c: &str,
) -> (Band, Series) {
    let mut lower = Vec::with_capacity(times.len());
    let mut upper = Vec::with_capacity(times.len());
    let mut median = Vec::with_capacity(times.len());
    let mut buf = Vec::with_capacity(n);
    for k in 0..times.len() {
        buf.clear();
        buf.extend((0..n).map(|i| value(k, i)));
        lower.push(quantile(&mut buf, 0.05));
        upper.push(quantile(&mut buf, 0.95));
        median.push(quantile(&mut buf, 0.5));
    }
    let band = Band { name: format!("{name}: 5th-95th percentile"), x: times.to_vec(), lower, upper, color: c.into() };
    let line = Series::new(format!("{name}: median"), times.iter().copied().zip(median).collect(), c);
    (band, line)
}

/// The isometric projection of the 3D views: `((x - y) cos 30°, z + (x + y) sin 30°)`.
fn isometric(p: [f64; 3]) -> (f64, f64) {
    let c = 30f64.to_radians();
    ((p[0] - p[1]) * c.cos(), p[2] + (p[0] + p[1]) * c.sin())
}

/// Agents drawn as lines: all of them, or an even subset of `max`.
fn drawn(n: usize, max: usize) -> Vec<usize> {
    if n <= max { (0..n).collect() } else { (0..max).map(|k| k * n / max).collect() }
}

/// A view of 3D positions on a chart: its name in titles, axis labels, aspect, projection.
#[derive(Clone, Copy)]
pub(super) struct View {
    /// `top view`, as in "Trajectories, top view"
    pub(super) name: &'static str,
    /// x and y axis labels with units
    pub(super) axes: (&'static str, &'static str),
    /// one metre is as long on both axes
    pub(super) equal_aspect: bool,
    /// world point to chart point
    pub(super) project: fn([f64; 3]) -> (f64, f64),
}

/// The view from above.
pub(super) const TOP: View =
    View { name: "top view", axes: ("x [m]", "y [m]"), equal_aspect: true, project: |p| (p[0], p[1]) };
/// The view from the side (along y).
pub(super) const SIDE: View =
    View { name: "side view", axes: ("x [m]", "z [m]"), equal_aspect: false, project: |p| (p[0], p[2]) };
/// The isometric 3D view.
pub(super) const ISOMETRIC: View = View {
    name: "3D (isometric projection)",
    axes: ("(x - y) cos 30° [m]", "z + (x + y) sin 30° [m]"),
    equal_aspect: true,
    project: isometric,
};

fn trajectories(log: &RunLog, id: &'static str, view: View) -> Figure {
    let n = log.agent_count();
    let mut chart = Chart::new(format!("Trajectories, {}", view.name), view.axes.0, view.axes.1);
    chart.equal_aspect = view.equal_aspect;
    let agents = drawn(n, MAX_TRAJECTORIES);
    for &i in &agents {
        let points = log.positions.iter().map(|row| (view.project)(row[i])).collect();
        let name = if agents.len() <= MAX_LINES { format!("drone {i}") } else { String::new() };
        chart.series.push(Series::new(name, points, color(i)).width(1.2));
    }
    if agents.len() < n {
        chart.note = format!("{} of {n} drones drawn (an even subset)", agents.len());
    }
    Figure { id, chart }
}

/// Every figure of a run.
pub fn run_figures(log: &RunLog) -> Vec<Figure> {
    let mut out = vec![
        trajectories(log, "trajectories-top", TOP),
        trajectories(log, "trajectories-side", SIDE),
        trajectories(log, "trajectories-3d", ISOMETRIC),
        distances(log),
        velocity_errors(log),
        sync_error(log),
    ];
    if log.estimates.iter().flatten().any(|e| e[0].is_finite()) {
        out.push(disturbance_estimate(log));
        out.push(disturbance_error(log));
    }
    out.push(effort(log));
    out.push(saturation(log));
    out.push(links(log));
    out
}

fn distances(log: &RunLog) -> Figure {
    let n = log.agent_count();
    let times = &log.times;
    let mut chart = Chart::new("Inter-agent distances E_ij(t)", "time [s]", "distance [m]");
    let dist = |k: usize, i: usize, j: usize| {
        let (a, b) = (log.positions[k][i], log.positions[k][j]);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    if n <= MAX_LINES {
        let mut c = 0;
        for i in 0..n {
            for j in i + 1..n {
                let points = times.iter().enumerate().map(|(k, &t)| (t, dist(k, i, j))).collect();
                chart.series.push(Series::new("", points, color(c)).width(0.8));
                c += 1;
            }
        }
        chart.note = format!("every pair ({} lines) and the closest pair in black", n * n.saturating_sub(1) / 2);
    } else if n <= 300 {
        let pairs = |k: usize| -> Vec<f64> {
            (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))).map(|(i, j)| dist(k, i, j)).collect()
        };
        let mut lower = Vec::new();
        let mut upper = Vec::new();
        for k in 0..times.len() {
            let mut d = pairs(k);
            lower.push(quantile(&mut d, 0.01));
            upper.push(quantile(&mut d, 0.5));
        }
        chart.bands.push(Band {
            name: "pairs: 1st percentile to median".into(),
            x: times.clone(),
            lower,
            upper,
            color: PALETTE[0].into(),
        });
        chart.note = format!("{n} drones: percentiles of all pairs instead of one line each");
    } else {
        chart.note = format!("{n} drones: only the closest pair is drawn");
    }
    let min: Vec<(f64, f64)> = log.metrics.iter().map(|m| (m.time, m.min_distance)).collect();
    chart.series.push(Series::new("closest pair", min, "#000").width(2.0));
    if let Some(d) = log.meta.as_ref().map(|m| m.safety_distance).filter(|d| *d > 0.0) {
        chart.references.push(Reference { y: d, label: format!("safety distance {d} m") });
    }
    Figure { id: "distances", chart }
}

fn velocity_errors(log: &RunLog) -> Figure {
    let n = log.agent_count();
    let times = &log.times;
    let error = |k: usize, i: usize, j: usize| {
        let (a, b) = (log.velocities[k][i], log.velocities[k][j]);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let mut chart = Chart::new("Velocity errors e_ij(t) = |v_i - v_j|", "time [s]", "velocity error [m/s] (log)");
    chart.log_y = true;
    if n <= MAX_LINES {
        let mut c = 0;
        for i in 0..n {
            for j in i + 1..n {
                let points = times.iter().enumerate().map(|(k, &t)| (t, error(k, i, j))).collect();
                chart.series.push(Series::new("", points, color(c)).width(0.8));
                c += 1;
            }
        }
        chart.note = format!("every pair ({} lines)", n * n.saturating_sub(1) / 2);
    } else {
        // each drone against the swarm's mean velocity: O(n) per frame
        let deviation = |k: usize, i: usize| {
            let rows = &log.velocities[k];
            let mean = rows.iter().fold([0.0; 3], |m, v| [m[0] + v[0], m[1] + v[1], m[2] + v[2]]).map(|c| c / n as f64);
            let v = rows[i];
            ((v[0] - mean[0]).powi(2) + (v[1] - mean[1]).powi(2) + (v[2] - mean[2]).powi(2)).sqrt()
        };
        let (band, median) = envelope(times, n, deviation, "|v_i - mean v|", PALETTE[0]);
        chart.bands.push(band);
        chart.series.push(median);
        chart.note = format!("{n} drones: each drone against the mean velocity, percentiles");
    }
    Figure { id: "velocity-errors", chart }
}

fn sync_error(log: &RunLog) -> Figure {
    let mut chart = Chart::new("Synchronisation error mu(t)", "time [s]", "mu [m²/s²] (log)");
    chart.log_y = true;
    chart.series.push(
        Series::new("mu(t)", log.metrics.iter().map(|m| (m.time, m.sync_error)).collect(), PALETTE[0]).width(2.0),
    );
    Figure { id: "sync-error", chart }
}

fn disturbance_estimate(log: &RunLog) -> Figure {
    let i = (0..log.agent_count()).find(|&i| log.estimates.iter().any(|row| row[i][0].is_finite())).unwrap_or(0);
    let mut chart = Chart::new(format!("Disturbance of drone {i}: estimate against truth"), "time [s]", "force [N]");
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let truth = log.times.iter().zip(&log.disturbances).map(|(&t, row)| (t, row[i][axis])).collect();
        let estimate = log.times.iter().zip(&log.estimates).map(|(&t, row)| (t, row[i][axis])).collect();
        chart.series.push(Series::new(format!("d_{name} (truth)"), truth, color(axis)));
        chart.series.push(Series::new(format!("d_hat_{name} (estimate)"), estimate, color(axis)).dashed());
    }
    Figure { id: "disturbance-estimate", chart }
}

fn disturbance_error(log: &RunLog) -> Figure {
    let n = log.agent_count();
    let error = |k: usize, i: usize| {
        let (d, e) = (log.disturbances[k][i], log.estimates[k][i]);
        ((d[0] - e[0]).powi(2) + (d[1] - e[1]).powi(2) + (d[2] - e[2]).powi(2)).sqrt()
    };
    let mut chart = Chart::new("Estimation error |d_i - d_hat_i|", "time [s]", "error [N] (log)");
    chart.log_y = true;
    per_agent_lines(&mut chart, log, n, error, "drone");
    Figure { id: "disturbance-error", chart }
}

/// One line per drone up to [`MAX_LINES`], else a percentile band and the median.
pub(super) fn per_agent_lines(
    chart: &mut Chart,
    log: &RunLog,
    n: usize,
    value: impl Fn(usize, usize) -> f64,
    what: &str,
) {
    if n <= MAX_LINES {
        for i in 0..n {
            let points = log.times.iter().enumerate().map(|(k, &t)| (t, value(k, i))).collect();
            chart.series.push(Series::new(format!("{what} {i}"), points, color(i)).width(1.0));
        }
    } else {
        let (band, median) = envelope(&log.times, n, &value, &format!("{n} drones"), PALETTE[0]);
        chart.bands.push(band);
        chart.series.push(median);
    }
}

fn effort(log: &RunLog) -> Figure {
    let n = log.agent_count();
    let mut chart = Chart::new("Control effort against its limit", "time [s]", "effort (P0: manoeuvring force [N])");
    per_agent_lines(
        &mut chart,
        log,
        n,
        |k, i| log.efforts.get(k).and_then(|r| r.get(i)).copied().unwrap_or(f64::NAN),
        "drone",
    );
    if let Some(limit) = log.meta.as_ref().map(|m| m.command_limit).filter(|l| *l > 0.0) {
        chart.references.push(Reference { y: limit, label: format!("limit {limit}") });
    }
    Figure { id: "effort", chart }
}

fn saturation(log: &RunLog) -> Figure {
    let mut chart = Chart::new("Drones at their input bound", "time [s]", "fraction of drones saturated [-]");
    let points = log
        .times
        .iter()
        .zip(&log.saturated)
        .map(|(&t, row)| (t, row.iter().filter(|s| **s).count() as f64 / row.len().max(1) as f64))
        .collect();
    chart.series.push(Series::new("saturated fraction", points, PALETTE[2]).width(1.5));
    Figure { id: "saturation", chart }
}

fn links(log: &RunLog) -> Figure {
    let mut chart = Chart::new("Communication graph", "time [s]", "links [-]");
    chart.series.push(
        Series::new("links", log.metrics.iter().map(|m| (m.time, m.link_count as f64)).collect(), PALETTE[4])
            .width(2.0),
    );
    Figure { id: "links", chart }
}
