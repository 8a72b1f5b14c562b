//! P1's figures (Figs. 5 to 8 of the paper): formation errors, sliding variables, and the
//! commands `V^c, chi^c, gamma^c` against the Table 1 limits of the kinematic fixed-wing.

use super::figures::{Figure, per_agent_lines};
use super::svg_chart::{Chart, Reference, Series};
use crate::kinds::plant_kind;
use crate::record::RunLog;
use crate::scenario::Scenario;

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `f(term[k][i])` of term `name` at frame `k`, agent `i` (NaN where not logged).
fn term_value<'a>(log: &'a RunLog, name: &str, f: impl Fn([f64; 3]) -> f64 + 'a) -> impl Fn(usize, usize) -> f64 + 'a {
    let rows = log.terms.get(name);
    move |k, i| rows.and_then(|r| r.get(k)).and_then(|r| r.get(i)).map_or(f64::NAN, |v| f(*v))
}

/// Every P1 figure the log has the data for.
pub fn figures(log: &RunLog, scenario: Option<&Scenario>) -> Vec<Figure> {
    let limits = scenario.and_then(|s| plant_kind(&s.plant).kinematic_limits());
    let n = log.agent_count();
    let mut out = Vec::new();
    if log.terms.contains_key("position_error") {
        let mut chart =
            Chart::new("P1: formation errors |p_i - p_L^est - delta_i|", "time [s]", "formation error [m] (log)");
        chart.log_y = true;
        per_agent_lines(&mut chart, log, n, term_value(log, "position_error", norm), "drone");
        let truth: Vec<(f64, f64)> = log.metrics.iter().map(|m| (m.time, m.formation_error)).collect();
        if truth.iter().any(|p| p.1.is_finite()) {
            chart.series.push(Series::new("max_i |p_i - p_L - delta_i| (true leader)", truth, "#000").width(2.0));
        }
        out.push(Figure { id: "p1-formation-error", chart });
    }
    if log.terms.contains_key("sliding_variable") {
        let mut chart = Chart::new("P1: sliding variables |sigma_i|", "time [s]", "|sigma| [m] (log)");
        chart.log_y = true;
        per_agent_lines(&mut chart, log, n, term_value(log, "sliding_variable", norm), "drone");
        out.push(Figure { id: "p1-sliding-variable", chart });
    }
    if log.terms.contains_key("command") {
        let deg = 180.0 / std::f64::consts::PI;
        let mut speed = Chart::new("P1: speed command V^c against its limits", "time [s]", "V^c [m/s]");
        per_agent_lines(&mut speed, log, n, term_value(log, "command", |c| c[0]), "drone");
        let mut heading = Chart::new("P1: heading command chi^c", "time [s]", "chi^c [deg]");
        per_agent_lines(&mut heading, log, n, term_value(log, "command", |c| c[1] * deg), "drone");
        let mut path = Chart::new("P1: flight-path command gamma^c against its limits", "time [s]", "gamma^c [deg]");
        per_agent_lines(&mut path, log, n, term_value(log, "command", |c| c[2] * deg), "drone");
        let mut rate = Chart::new("P1: heading rate d chi / dt against omega_max", "time [s]", "d chi/dt [deg/s]");
        per_agent_lines(&mut rate, log, n, |k, i| heading_rate(log, k, i) * deg, "drone");
        match limits {
            Some(l) => {
                speed.references.push(Reference { y: l.min_speed, label: format!("V_min {} m/s", l.min_speed) });
                speed.references.push(Reference { y: l.max_speed, label: format!("V_max {} m/s", l.max_speed) });
                let (lo, hi) = (l.min_path_angle * deg, l.max_path_angle * deg);
                path.references.push(Reference { y: lo, label: format!("gamma_min {lo:.1} deg") });
                path.references.push(Reference { y: hi, label: format!("gamma_max {hi:.1} deg") });
                let w = l.max_rate * deg;
                rate.references.push(Reference { y: w, label: format!("+omega_max {w:.1} deg/s") });
                rate.references.push(Reference { y: -w, label: format!("-omega_max {w:.1} deg/s") });
            }
            None => {
                for c in [&mut speed, &mut path, &mut rate] {
                    c.note = "limits not drawn: the scenario file of this log could not be read".into();
                }
            }
        }
        out.push(Figure { id: "p1-speed-command", chart: speed });
        out.push(Figure { id: "p1-heading-command", chart: heading });
        out.push(Figure { id: "p1-path-command", chart: path });
        if log.attitudes.iter().any(|r| !r.is_empty()) {
            out.push(Figure { id: "p1-heading-rate", chart: rate });
        }
    }
    out
}

/// The realised heading rate of drone `i` at frame `k` (backward difference of the logged
/// heading, unwrapped) [rad/s]; NaN at the first frame.
fn heading_rate(log: &RunLog, k: usize, i: usize) -> f64 {
    if k == 0 {
        return f64::NAN;
    }
    let chi = |k: usize| log.attitudes.get(k).and_then(|r| r.get(i)).map_or(f64::NAN, |a| a[2]);
    let tau = std::f64::consts::TAU;
    let d = (chi(k) - chi(k - 1) + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI;
    d / (log.times[k] - log.times[k - 1])
}
