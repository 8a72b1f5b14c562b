//! The `formation compare` page: the comparison table, then each controller's curves
//! overlaid (formation error, closest pair, effort, each command), one colour per controller.

use std::fmt::Write;

use super::figures::{Figure, color};
use super::page::{figures_and_end, head};
use super::svg_chart::{Band, Chart, Reference, Series, escape};
use crate::compare::Comparison;
use crate::compare_slung_load::{self as slung, SlungLoadRow};
use crate::record::RunLog;

/// The `q`-quantile of the finite `values` (NaN when none).
fn quantile(values: &mut Vec<f64>, q: f64) -> f64 {
    values.retain(|v| v.is_finite());
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * q).round() as usize]
}

/// The page comparing the runs in `logs` (label, log), in the order of `table`'s rows.
pub fn compare_page(table: &Comparison, logs: &[(String, RunLog)], seed: u64) -> String {
    let header = table.header();
    let cells: Vec<Vec<String>> = table.cells().into_iter().map(Vec::from).collect();
    let figures = compare_figures(table, logs);
    table_page(&table.scenario, seed, logs, (&header, &cells, &table.legend()), figures)
}

/// A compare page: title, the table (`header`, `cells`, `legend`), then `figures`.
fn table_page(
    scenario: &str,
    seed: u64,
    logs: &[(String, RunLog)],
    (header, cells, legend): (&[&str], &[Vec<String>], &str),
    mut figures: Vec<Figure>,
) -> String {
    let title = format!("{scenario} — compare, seed {seed}");
    let labels: Vec<&str> = logs.iter().map(|(l, _)| l.as_str()).collect();
    let mut s = head(&title, &format!("controllers: {}", labels.join(", ")));
    s.push_str(r#"<h2>Comparison</h2><table id="compare"><tr>"#);
    for h in header {
        let _ = write!(s, "<th>{}</th>", escape(h));
    }
    s.push_str("</tr>");
    for row in cells {
        s.push_str("<tr>");
        for c in row {
            let _ = write!(s, "<td>{}</td>", escape(c));
        }
        s.push_str("</tr>");
    }
    let _ = write!(s, "</table><p>{}</p>", escape(legend));
    for f in &mut figures {
        f.chart.caption = title.clone();
    }
    figures_and_end(&mut s, &figures);
    s
}

/// P2's compare page: Table 4's indices per controller, then each controller's curves
/// overlaid: position error to the formation slot `zeta_l^d + delta_i` (drone `i` at formation
/// offset `offsets[i]`), attitude error, the load's error, the smallest cable tension and the inputs.
pub fn slung_load_compare_page(
    scenario: &str,
    rows: &[SlungLoadRow],
    logs: &[(String, RunLog)],
    offsets: &[[f64; 3]],
    seed: u64,
) -> String {
    let header: Vec<&str> = slung::COLUMNS.iter().map(|c| c.0).collect();
    let figures = slung_load_figures(logs, offsets);
    table_page(scenario, seed, logs, (&header, &slung::cells(rows), slung::LEGEND), figures)
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The overlaid figures of P2's compare page.
pub fn slung_load_figures(logs: &[(String, RunLog)], offsets: &[[f64; 3]]) -> Vec<Figure> {
    let mut out = Vec::new();
    let slot_error = move |log: &RunLog, k: usize, i: usize| {
        let (Some(p), Some(o)) = (log.positions.get(k).and_then(|r| r.get(i)), offsets.get(i)) else { return f64::NAN };
        let Some(r) = log.payload.get(k).and_then(|f| f.load_reference) else { return f64::NAN };
        norm([r[0] + o[0] - p[0], r[1] + o[1] - p[1], r[2] + o[2] - p[2]])
    };
    let mut position = per_controller(
        logs,
        "Position error |zeta_l^d + delta_i - zeta_i|, per controller",
        "position error [m] (log)",
        slot_error,
    );
    position.log_y = true;
    out.push(Figure { id: "compare-p2-position-error", chart: position });
    let term = |name: &'static str, f: fn([f64; 3]) -> f64| {
        move |log: &RunLog, k: usize, i: usize| {
            log.terms.get(name).and_then(|rows| rows.get(k)).and_then(|r| r.get(i)).map_or(f64::NAN, |v| f(*v))
        }
    };
    let mut attitude = per_controller(
        logs,
        "Attitude error |e_Theta|, per controller",
        "attitude error [rad] (log)",
        term("attitude_error", norm),
    );
    attitude.log_y = true;
    out.push(Figure { id: "compare-p2-attitude-error", chart: attitude });
    let mut load = Chart::new("Load error |zeta_l - zeta_l^d|, per controller", "time [s]", "load error [m] (log)");
    load.log_y = true;
    let mut tension = Chart::new("Smallest cable tension, per controller", "time [s]", "tension [N]");
    for (c, (label, log)) in logs.iter().enumerate() {
        let error = |p: &crate::record::PayloadFrame| {
            p.load_reference.map_or(f64::NAN, |r| {
                norm([p.load_position[0] - r[0], p.load_position[1] - r[1], p.load_position[2] - r[2]])
            })
        };
        load.series.push(Series::new(
            label.clone(),
            log.payload.iter().map(|p| (p.time, error(p))).collect(),
            color(c),
        ));
        let min = |p: &crate::record::PayloadFrame| p.tensions.iter().copied().fold(f64::INFINITY, f64::min);
        tension.series.push(Series::new(
            label.clone(),
            log.payload.iter().map(|p| (p.time, min(p))).collect(),
            color(c),
        ));
    }
    tension.references.push(Reference { y: 0.0, label: "0 N: slack below".into() });
    out.push(Figure { id: "compare-p2-load-error", chart: load });
    out.push(Figure { id: "compare-p2-min-tension", chart: tension });
    let inputs: [(&'static str, &str, &'static str, usize); 4] = [
        ("compare-p2-u1", "thrust U1 [N]", "inputs_u1_u2_u3", 0),
        ("compare-p2-u2", "roll input U2 [N]", "inputs_u1_u2_u3", 1),
        ("compare-p2-u3", "pitch input U3 [N]", "inputs_u1_u2_u3", 2),
        ("compare-p2-u4", "yaw input U4 [N m]", "input_u4", 0),
    ];
    for (id, name, term_name, axis) in inputs {
        let value = move |log: &RunLog, k: usize, i: usize| {
            log.terms.get(term_name).and_then(|rows| rows.get(k)).and_then(|r| r.get(i)).map_or(f64::NAN, |v| v[axis])
        };
        let chart = per_controller(logs, &format!("{}, per controller", capitalise(name)), name, value);
        out.push(Figure { id, chart });
    }
    out
}

/// The overlaid figures: one line (or median and band) per controller.
pub fn compare_figures(table: &Comparison, logs: &[(String, RunLog)]) -> Vec<Figure> {
    let mut out = Vec::new();
    let mut error = Chart::new(
        "Formation error max_i |p_i - p_L - delta_i|, per controller",
        "time [s]",
        "formation error [m] (log)",
    );
    error.log_y = true;
    let mut distance = Chart::new("Closest pair distance, per controller", "time [s]", "min distance [m]");
    let mut sync = Chart::new("Synchronisation error mu(t), per controller", "time [s]", "mu [m²/s²] (log)");
    sync.log_y = true;
    for (k, (label, log)) in logs.iter().enumerate() {
        let metric = |f: fn(&crate::record::MetricsRow) -> f64| log.metrics.iter().map(|m| (m.time, f(m))).collect();
        error.series.push(Series::new(label.clone(), metric(|m| m.formation_error), color(k)).width(1.6));
        distance.series.push(Series::new(label.clone(), metric(|m| m.min_distance), color(k)).width(1.6));
        sync.series.push(Series::new(label.clone(), metric(|m| m.sync_error), color(k)).width(1.6));
    }
    error.references.push(Reference { y: table.band, label: format!("convergence band {} m", table.band) });
    out.push(Figure { id: "compare-formation-error", chart: error });
    out.push(Figure { id: "compare-min-distance", chart: distance });
    out.push(Figure { id: "compare-sync-error", chart: sync });
    out.push(Figure {
        id: "compare-effort",
        chart: per_controller(logs, "Control effort, per controller", "effort (controller's measure)", |log, k, i| {
            log.efforts.get(k).and_then(|r| r.get(i)).copied().unwrap_or(f64::NAN)
        }),
    });
    let plant = logs.first().and_then(|(_, l)| l.meta.as_ref()).map_or("", |m| m.plant.as_str());
    let names: [(&'static str, &str, f64); 3] = if plant == "kinematic_fixed_wing" {
        let deg = 180.0 / std::f64::consts::PI;
        [
            ("compare-command-0", "speed command V^c [m/s]", 1.0),
            ("compare-command-1", "heading command chi^c [deg]", deg),
            ("compare-command-2", "flight-path command gamma^c [deg]", deg),
        ]
    } else {
        [
            ("compare-command-0", "command x (plant units)", 1.0),
            ("compare-command-1", "command y (plant units)", 1.0),
            ("compare-command-2", "command z (plant units)", 1.0),
        ]
    };
    for (axis, (id, name, scale)) in names.into_iter().enumerate() {
        let chart = per_controller(logs, &format!("{}, per controller", capitalise(name)), name, move |log, k, i| {
            log.commands.get(k).and_then(|r| r.get(i)).map_or(f64::NAN, |c| c[axis] * scale)
        });
        out.push(Figure { id, chart });
    }
    out
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

/// Per controller: the median over drones of `value(log, frame, drone)` and its 5th-95th
/// percentile band (a single drone: its line).
fn per_controller(
    logs: &[(String, RunLog)],
    title: &str,
    y_label: &str,
    value: impl Fn(&RunLog, usize, usize) -> f64,
) -> Chart {
    let mut chart = Chart::new(title, "time [s]", y_label);
    let mut buf = Vec::new();
    let mut many = false;
    for (c, (label, log)) in logs.iter().enumerate() {
        let n = log.agent_count();
        let (mut lower, mut upper, mut median) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..log.times.len() {
            buf.clear();
            buf.extend((0..n).map(|i| value(log, k, i)));
            lower.push(quantile(&mut buf, 0.05));
            upper.push(quantile(&mut buf, 0.95));
            median.push(quantile(&mut buf, 0.5));
        }
        if n > 1 {
            many = true;
            chart.bands.push(Band { name: String::new(), x: log.times.clone(), lower, upper, color: color(c).into() });
        }
        chart.series.push(Series::new(label.clone(), log.times.iter().copied().zip(median).collect(), color(c)));
    }
    if many {
        chart.note = "lines: median over the drones; shaded: 5th to 95th percentile".into();
    }
    chart
}
