//! `campaign.md` and `campaign.html`: per grid point, each claim's pass rate with its 95 %
//! Wilson interval and each metric's median with its 5 % / 95 % quantiles; the page also
//! plots each claim's pass rate, with its band, against each numeric varied key.

use std::fmt::Write;

use super::plan::Campaign;
use super::run_row::{METRICS, RunEnd, RunRow};
use super::stats::{quantile, wilson_interval};
use crate::report::page::head;
use crate::report::svg_chart::{Band, Chart, PALETTE, Series, escape};

/// A pass rate as `k/n (rate, [lo, hi])`.
fn rate(k: usize, n: usize) -> String {
    let (lo, hi) = wilson_interval(k, n);
    let p = if n > 0 { k as f64 / n as f64 } else { f64::NAN };
    format!("{k}/{n} = {:.0} % [{:.0}, {:.0}]", 100.0 * p, 100.0 * lo, 100.0 * hi)
}

/// A metric's spread as `median [q05, q95]`, or `n/a` without a finite value.
fn spread(values: &[f64]) -> String {
    let m = quantile(values, 0.5);
    if m.is_nan() {
        return "n/a".into();
    }
    format!("{:.4} [{:.4}, {:.4}]", m, quantile(values, 0.05), quantile(values, 0.95))
}

/// The rows of each grid point, in grid order.
fn by_point(rows: &[RunRow]) -> Vec<Vec<&RunRow>> {
    let points = rows.iter().map(|r| r.point + 1).max().unwrap_or(0);
    let mut out = vec![Vec::new(); points];
    for r in rows {
        out[r.point].push(r);
    }
    out.retain(|g| !g.is_empty());
    out
}

/// The Markdown tables: claims, then metrics, one line per grid point.
pub fn markdown(c: &Campaign, claim_ids: &[String], rows: &[RunRow]) -> String {
    let keys: Vec<&str> = c.axes.iter().map(|a| a.key.as_str()).collect();
    let mut out = format!(
        "# Campaign over {}\n\n{} runs: {} grid points x {} seeds. Pass rates with their 95 % Wilson interval; a claim \
         on a run that did not complete does not hold.\n\n",
        c.file,
        rows.len(),
        by_point(rows).len(),
        c.seeds.len()
    );
    let head: Vec<String> = keys.iter().map(|k| format!("`{k}`")).chain(["runs".into(), "completed".into()]).collect();
    let claim_head: Vec<String> = head.iter().cloned().chain(claim_ids.iter().cloned()).collect();
    let _ = writeln!(out, "## Claims\n\n| {} |\n|{}", claim_head.join(" | "), "---|".repeat(claim_head.len()));
    for g in by_point(rows) {
        let n = g.len();
        let done = g.iter().filter(|r| r.end == RunEnd::Completed).count();
        let mut cells: Vec<String> = g[0].values.clone();
        cells.extend([n.to_string(), rate(done, n)]);
        for id in claim_ids {
            let k = g.iter().filter(|r| r.claims.iter().any(|(c, _, holds)| c == id && *holds)).count();
            cells.push(rate(k, n));
        }
        let _ = writeln!(out, "| {} |", cells.join(" | "));
    }
    // the metrics this scenario measures (a column without a finite value anywhere is left out)
    let shown: Vec<usize> = (0..METRICS.len()).filter(|&k| rows.iter().any(|r| r.metrics[k].is_finite())).collect();
    let metric_head: Vec<String> =
        head.iter().cloned().chain(shown.iter().map(|&k| METRICS[k].0.to_string())).collect();
    let _ = writeln!(
        out,
        "\n## Metrics: median [5 %, 95 %]\n\n| {} |\n|{}",
        metric_head.join(" | "),
        "---|".repeat(metric_head.len())
    );
    for g in by_point(rows) {
        let done = g.iter().filter(|r| r.end == RunEnd::Completed).count();
        let mut cells: Vec<String> = g[0].values.clone();
        cells.extend([g.len().to_string(), done.to_string()]);
        for &k in &shown {
            cells.push(spread(&g.iter().map(|r| r.metrics[k]).collect::<Vec<_>>()));
        }
        let _ = writeln!(out, "| {} |", cells.join(" | "));
    }
    out
}

/// Each claim's pass rate against axis `k`'s numeric values (every other axis pooled).
fn pass_rate_chart(c: &Campaign, k: usize, claim_ids: &[String], rows: &[RunRow]) -> Option<Chart> {
    let axis = &c.axes[k];
    let xs: Vec<f64> =
        axis.values.iter().map(|v| v.as_float().or(v.as_integer().map(|i| i as f64))).collect::<Option<_>>()?;
    if xs.len() < 2 {
        return None;
    }
    let mut chart = Chart::new(format!("pass rate against {}", axis.key), axis.key.clone(), "claims holding [-]");
    for (j, id) in claim_ids.iter().enumerate() {
        let (mut points, mut lower, mut upper) = (Vec::new(), Vec::new(), Vec::new());
        for (x, value) in xs.iter().zip(&axis.values) {
            let shown = super::axis::show(value);
            let at: Vec<&RunRow> = rows.iter().filter(|r| r.values[k] == shown).collect();
            let holds = at.iter().filter(|r| r.claims.iter().any(|(c, _, h)| c == id && *h)).count();
            let (lo, hi) = wilson_interval(holds, at.len());
            points.push((*x, if at.is_empty() { f64::NAN } else { holds as f64 / at.len() as f64 }));
            lower.push(lo);
            upper.push(hi);
        }
        let color = PALETTE[j % PALETTE.len()];
        chart.bands.push(Band { name: format!("{id} 95 %"), x: xs.clone(), lower, upper, color: color.to_string() });
        chart.series.push(Series::new(id.clone(), points, color).width(2.0));
    }
    chart.caption = "points: the fraction of runs at that value (every other varied key and seed pooled); band: \
                     95 % Wilson interval"
        .into();
    Some(chart)
}

/// The HTML page: the tables and one pass-rate figure per numeric varied key.
pub fn html(c: &Campaign, claim_ids: &[String], rows: &[RunRow]) -> String {
    let mut s = head(&format!("Campaign: {}", c.file), &format!("{} runs", rows.len()));
    let _ = write!(s, "<pre>{}</pre>", escape(&markdown(c, claim_ids, rows)));
    for k in 0..c.axes.len() {
        if let Some(chart) = pass_rate_chart(c, k, claim_ids, rows) {
            let _ = write!(s, "<section>{}</section>", chart.to_svg(&format!("pass-rate-{k}")));
        }
    }
    s.push_str("</body></html>");
    s
}
