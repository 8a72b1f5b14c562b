//! P4's figures (Figs. 6 to 11 of the paper): each drone's position against its setpoint
//! per axis, the tracking error, and the speed, pitch and yaw of the drones.

use super::figures::{Figure, color, per_agent_lines};
use super::svg_chart::{Chart, Series};
use crate::record::RunLog;
use crate::scenario::Scenario;

/// Up to this many drones get position and setpoint lines; P4 flies three.
const MAX_SETPOINT_LINES: usize = 6;

/// Every P4 figure the log has the data for.
pub fn figures(log: &RunLog, _scenario: Option<&Scenario>) -> Vec<Figure> {
    let n = log.agent_count();
    let mut out = Vec::new();
    let reference = log.terms.get("reference_position");
    if let Some(reference) = reference {
        for (axis, (id, name)) in
            [("p4-position-x", "x"), ("p4-position-y", "y"), ("p4-position-z", "z")].into_iter().enumerate()
        {
            let mut chart =
                Chart::new(format!("P4: position {name} against its setpoint"), "time [s]", format!("{name} [m]"));
            let drawn = n.min(MAX_SETPOINT_LINES);
            for i in 0..drawn {
                let at = |rows: &Vec<Vec<[f64; 3]>>| -> Vec<(f64, f64)> {
                    log.times.iter().zip(rows).map(|(&t, r)| (t, r.get(i).map_or(f64::NAN, |v| v[axis]))).collect()
                };
                chart.series.push(Series::new(format!("drone {i}"), at(&log.positions), color(i)));
                chart.series.push(Series::new(format!("drone {i} setpoint"), at(reference), color(i)).dashed());
            }
            if drawn < n {
                chart.note = format!("the first {drawn} of {n} drones");
            }
            out.push(Figure { id, chart });
        }
        let mut chart = Chart::new("P4: tracking error |p_i - p_i^ref|", "time [s]", "tracking error [m] (log)");
        chart.log_y = true;
        let error = |k: usize, i: usize| {
            let (p, r) = (log.positions[k][i], reference.get(k).and_then(|r| r.get(i)).copied());
            r.map_or(f64::NAN, |r| ((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2) + (p[2] - r[2]).powi(2)).sqrt())
        };
        per_agent_lines(&mut chart, log, n, error, "drone");
        out.push(Figure { id: "p4-tracking-error", chart });
    }
    let mut speed = Chart::new("P4: speed |v_i|", "time [s]", "speed [m/s]");
    per_agent_lines(
        &mut speed,
        log,
        n,
        |k, i| {
            let v = log.velocities[k][i];
            (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
        },
        "drone",
    );
    out.push(Figure { id: "p4-speed", chart: speed });
    if log.attitudes.iter().any(|r| !r.is_empty()) {
        let deg = 180.0 / std::f64::consts::PI;
        let angle = |axis: usize| {
            move |k: usize, i: usize| log.attitudes.get(k).and_then(|r| r.get(i)).map_or(f64::NAN, |a| a[axis] * deg)
        };
        let mut pitch = Chart::new("P4: pitch angle theta", "time [s]", "pitch [deg]");
        per_agent_lines(&mut pitch, log, n, angle(1), "drone");
        out.push(Figure { id: "p4-pitch", chart: pitch });
        let mut yaw = Chart::new("P4: yaw angle psi", "time [s]", "yaw [deg]");
        per_agent_lines(&mut yaw, log, n, angle(2), "drone");
        out.push(Figure { id: "p4-yaw", chart: yaw });
    }
    out
}
