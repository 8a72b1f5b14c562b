//! The self-contained HTML page: the run's status and claims table first, then every figure
//! as inline SVG.

use std::fmt::Write;

use serde_json::Value;

use super::figures::Figure;
use super::svg_chart::escape;

/// The page for a run: `title`, the status and claims of `summary` (if given), the figures.
pub fn page(title: &str, subtitle: &str, summary: Option<&Value>, figures: &[Figure]) -> String {
    let mut s = head(title, subtitle);
    if let Some(status) = summary.and_then(|v| v.get("status")) {
        status_line(&mut s, status);
    }
    if let Some(claims) = summary.and_then(|v| v.get("claims")).and_then(Value::as_array) {
        claims_table(&mut s, claims);
    }
    figures_and_end(&mut s, figures);
    s
}

/// `html` with each of `warnings` in a red box under its title.
pub fn with_warnings(html: String, warnings: &[String]) -> String {
    let Some(at) = html.find("</h1>").map(|k| k + "</h1>".len()) else { return html };
    let boxes: String = warnings
        .iter()
        .map(|w| {
            format!(
                r#"<p class="warning" style="border: 2px solid #c62828; color: #c62828; padding: 8px; font-weight: bold">warning: {}</p>"#,
                escape(w)
            )
        })
        .collect();
    format!("{}{boxes}{}", &html[..at], &html[at..])
}

/// The page's start: document head, style, title and subtitle.
pub fn head(title: &str, subtitle: &str) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{t}</title><style>
body {{ font-family: sans-serif; margin: 24px; color: #222; max-width: 1000px; }}
table {{ border-collapse: collapse; margin: 12px 0 24px; }}
th, td {{ border: 1px solid #ccc; padding: 4px 8px; text-align: left; font-size: 13px; }}
td.pass {{ color: #1a7f37; font-weight: bold; }} td.fail {{ color: #c62828; font-weight: bold; }}
td.not_evaluated {{ color: #8a6d00; font-weight: bold; }}
p.status {{ font-weight: bold; }} p.completed {{ color: #1a7f37; }} p.diverged, p.interrupted {{ color: #c62828; }}
section {{ margin: 18px 0; }} svg.figure {{ border: 1px solid #eee; }}
</style></head><body><h1>{t}</h1><p>{st}</p>"#,
        t = escape(title),
        st = escape(subtitle)
    );
    s
}

/// The run's status (`summary.json`'s `status`): completed, diverged or interrupted, when, why.
fn status_line(s: &mut String, status: &Value) {
    let state = status.get("state").and_then(Value::as_str).unwrap_or("unknown");
    let time = status.get("time").and_then(Value::as_f64).map_or(String::new(), |t| format!(" at t = {t:.3} s"));
    let reason = status.get("reason").and_then(Value::as_str).map_or(String::new(), |r| format!(": {r}"));
    let _ = write!(
        s,
        r#"<p id="status" class="status {}">status: {}{time}{}</p>"#,
        escape(state),
        escape(state),
        escape(&reason)
    );
}

fn claims_table(s: &mut String, claims: &[Value]) {
    s.push_str(r#"<h2>Claims</h2><table id="claims"><tr><th>claim</th><th>statement</th><th>measured</th><th>bound</th><th>result</th><th>note</th></tr>"#);
    for c in claims {
        let text = |key: &str| c.get(key).and_then(Value::as_str).unwrap_or("");
        let measured =
            c.get("measured").and_then(Value::as_f64).map_or("not measured".to_string(), |v| format!("{v:.6}"));
        // summaries written before verdicts existed carry only `pass`
        let pass = c.get("pass").and_then(Value::as_bool).unwrap_or(false);
        let verdict = c.get("verdict").and_then(Value::as_str).unwrap_or(if pass { "holds" } else { "fails" });
        let (class, result) = match verdict {
            "holds" => ("pass", "pass"),
            "not_evaluated" => ("not_evaluated", "not evaluated"),
            _ => ("fail", "FAIL"),
        };
        let _ = write!(
            s,
            r#"<tr><td>{}</td><td>{}</td><td>{measured}</td><td>{} {}</td><td class="{class}">{result}</td><td>{}</td></tr>"#,
            escape(text("id")),
            escape(text("statement")),
            escape(text("comparison")),
            c.get("bound").and_then(Value::as_f64).map_or(String::new(), |b| format!("{b}")),
            escape(&claim_note(c)),
        );
    }
    s.push_str("</table>");
}

/// Why a claim was not evaluated, what its scenario expects when that is a failure, and
/// whether its verdict is a regression.
fn claim_note(c: &Value) -> String {
    let mut notes = Vec::new();
    if let Some(r) = c.get("reason").and_then(Value::as_str) {
        notes.push(r.to_string());
    }
    if let Some(r) = c.get("expected_reason").and_then(Value::as_str) {
        notes.push(format!("expected failure: {r}"));
    }
    if c.get("regression").and_then(Value::as_bool).unwrap_or(false) {
        notes.push("regression".to_string());
    }
    notes.join("; ")
}

/// The list of figures, each figure, and the end of the page.
pub fn figures_and_end(s: &mut String, figures: &[Figure]) {
    s.push_str("<h2>Figures</h2><ul>");
    for f in figures {
        let _ = write!(s, r##"<li><a href="#{}">{}</a></li>"##, f.id, escape(&f.chart.title));
    }
    s.push_str("</ul>");
    for f in figures {
        // the SVG carries its own title: no heading repeating it
        let _ = write!(s, r#"<section>{}</section>"#, f.chart.to_svg(f.id));
    }
    s.push_str("</body></html>\n");
}
