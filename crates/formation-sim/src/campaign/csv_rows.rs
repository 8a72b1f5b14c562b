//! `campaign.csv`: one row per finished run, appended as runs finish (so a killed campaign
//! keeps what finished), and read back to resume or to tabulate.

use super::plan::Campaign;
use super::run_row::{METRICS, RunEnd, RunRow};

/// The CSV header of campaign `c` whose scenario has the claims `claim_ids`.
pub fn header(c: &Campaign, claim_ids: &[String]) -> String {
    let mut cols: Vec<String> = vec!["run".into(), "point".into()];
    cols.extend(c.axes.iter().map(|a| a.key.clone()));
    cols.extend(["seed", "status", "status_time", "reason"].map(String::from));
    for id in claim_ids {
        cols.push(format!("{id}.measured"));
        cols.push(format!("{id}.holds"));
    }
    cols.extend(METRICS.iter().map(|(name, _)| name.to_string()));
    cols.push("wall_time_s".into());
    cols.join(",")
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break.
fn cell(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_string() }
}

/// A number as a cell: empty for NaN (the summary's null).
fn number(x: f64) -> String {
    if x.is_finite() { format!("{x}") } else { String::new() }
}

/// The CSV line of `r` (without the line break), in the order of [`header`].
pub fn line(r: &RunRow, claim_ids: &[String]) -> String {
    let mut cells = vec![r.index.to_string(), r.point.to_string()];
    cells.extend(r.values.iter().map(|v| cell(v)));
    let (time, reason) = match &r.end {
        RunEnd::Completed => (String::new(), String::new()),
        RunEnd::Diverged { time, reason } => (number(*time), cell(reason)),
        RunEnd::Failed(why) => (String::new(), cell(why)),
    };
    cells.extend([r.seed.to_string(), r.end.name().to_string(), time, reason]);
    for id in claim_ids {
        match r.claims.iter().find(|(c, _, _)| c == id) {
            Some((_, measured, holds)) => cells.extend([number(*measured), holds.to_string()]),
            None => cells.extend([String::new(), "false".into()]),
        }
    }
    cells.extend(r.metrics.iter().map(|x| number(*x)));
    cells.push(format!("{:.3}", r.wall_time));
    cells.join(",")
}

/// Splits one CSV line into its cells (quoted cells may hold commas and doubled quotes).
pub fn split(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(ch) = chars.next() {
        match (ch, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            _ => cur.push(ch),
        }
    }
    out.push(cur);
    out
}

/// The rows of a `campaign.csv` written with `header_line`: the runs it holds, parsed back
/// (lines cut short by a kill, or from another header, are skipped).
pub fn read(text: &str, header_line: &str, claim_ids: &[String], axes: usize) -> Vec<RunRow> {
    let mut lines = text.lines();
    if lines.next() != Some(header_line) {
        return Vec::new();
    }
    let width = split(header_line).len();
    lines.filter_map(|l| parse(&split(l), width, claim_ids.len(), axes, claim_ids)).collect()
}

/// One row from its cells.
fn parse(c: &[String], width: usize, claims: usize, axes: usize, ids: &[String]) -> Option<RunRow> {
    if c.len() != width {
        return None;
    }
    let num = |s: &String| if s.is_empty() { Some(f64::NAN) } else { s.parse::<f64>().ok() };
    let base = 2 + axes;
    let end = match c[base + 1].as_str() {
        "completed" => RunEnd::Completed,
        "diverged" => RunEnd::Diverged { time: num(&c[base + 2])?, reason: c[base + 3].clone() },
        "failed" => RunEnd::Failed(c[base + 3].clone()),
        _ => return None,
    };
    let claim_at = base + 4;
    let metrics_at = claim_at + 2 * claims;
    Some(RunRow {
        index: c[0].parse().ok()?,
        point: c[1].parse().ok()?,
        values: c[2..base].to_vec(),
        seed: c[base].parse().ok()?,
        end,
        claims: (0..claims)
            .map(|k| Some((ids[k].clone(), num(&c[claim_at + 2 * k])?, c[claim_at + 2 * k + 1] == "true")))
            .collect::<Option<_>>()?,
        metrics: (0..METRICS.len()).map(|k| num(&c[metrics_at + k])).collect::<Option<_>>()?,
        wall_time: num(&c[metrics_at + METRICS.len()])?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_with_commas_and_quotes_survive_a_round_trip() {
        let cells = ["1", "a,b", "say \"hi\"", ""];
        let line = cells.iter().map(|c| cell(c)).collect::<Vec<_>>().join(",");
        assert_eq!(split(&line), cells);
    }
}
