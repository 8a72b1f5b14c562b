//! A small, dependency-free SVG line chart: axes with units and round ticks, linear or
//! logarithmic y, several series, shaded envelopes, reference lines, a legend and a title.

use std::fmt::Write;

/// Colours of successive series (colour-blind-safe Tableau 10).
pub const PALETTE: [&str; 10] =
    ["#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"];

/// One line of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// legend entry (empty: not in the legend)
    pub name: String,
    /// `(x, y)` points; non-finite ones break the line
    pub points: Vec<(f64, f64)>,
    /// stroke colour
    pub color: String,
    /// dashed stroke
    pub dashed: bool,
    /// stroke width [px]
    pub width: f64,
}

impl Series {
    /// A solid line.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, color: &str) -> Self {
        Self { name: name.into(), points, color: color.to_string(), dashed: false, width: 1.5 }
    }

    /// The same line, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// The same line, thinner or thicker.
    pub fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

/// A shaded band between two curves sharing their x values.
#[derive(Clone, Debug)]
pub struct Band {
    /// legend entry
    pub name: String,
    /// x values
    pub x: Vec<f64>,
    /// lower curve
    pub lower: Vec<f64>,
    /// upper curve
    pub upper: Vec<f64>,
    /// fill colour
    pub color: String,
}

/// A horizontal reference line (a bound, a safety distance).
#[derive(Clone, Debug)]
pub struct Reference {
    /// its value on the y axis
    pub y: f64,
    /// its label
    pub label: String,
}

/// A chart.
#[derive(Clone, Debug)]
pub struct Chart {
    /// title above the plot
    pub title: String,
    /// x axis label, with its unit
    pub x_label: String,
    /// y axis label, with its unit
    pub y_label: String,
    /// logarithmic y axis (non-positive values are not drawn)
    pub log_y: bool,
    /// same scale on both axes (maps, trajectories)
    pub equal_aspect: bool,
    /// the lines
    pub series: Vec<Series>,
    /// the bands, drawn below the lines
    pub bands: Vec<Band>,
    /// horizontal reference lines
    pub references: Vec<Reference>,
    /// a note under the title (what was aggregated, what was left out)
    pub note: String,
    /// what the chart is of, right-aligned above the plot (the report sets scenario and seed)
    pub caption: String,
}

const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 360.0;
const LEFT: f64 = 78.0;
const RIGHT: f64 = 170.0;
const TOP: f64 = 46.0;
const BOTTOM: f64 = 52.0;

impl Chart {
    /// An empty chart.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_y: false,
            equal_aspect: false,
            series: Vec::new(),
            bands: Vec::new(),
            references: Vec::new(),
            note: String::new(),
            caption: String::new(),
        }
    }

    fn y_value(&self, y: f64) -> Option<f64> {
        if !y.is_finite() {
            None
        } else if self.log_y {
            (y > 0.0).then(|| y.log10())
        } else {
            Some(y)
        }
    }

    /// Data range `(x0, x1, y0, y1)` in plot coordinates (log10 for a log axis).
    fn range(&self) -> (f64, f64, f64, f64) {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        let mut take = |x: f64, y: f64| {
            if let (true, Some(y)) = (x.is_finite(), self.y_value(y)) {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        };
        for s in &self.series {
            for &(x, y) in &s.points {
                take(x, y);
            }
        }
        for b in &self.bands {
            for (k, &x) in b.x.iter().enumerate() {
                take(x, b.lower[k]);
                take(x, b.upper[k]);
            }
        }
        for r in &self.references {
            if let Some(y) = self.y_value(r.y) {
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        if !x0.is_finite() {
            return (0.0, 1.0, 0.0, 1.0);
        }
        if x1 - x0 <= 0.0 {
            x0 -= 0.5;
            x1 += 0.5;
        }
        if y1 - y0 <= 0.0 {
            let pad = if y0 == 0.0 { 1.0 } else { y0.abs() * 0.1 };
            y0 -= pad;
            y1 += pad;
        }
        let pad = (y1 - y0) * 0.05;
        (x0, x1, y0 - pad, y1 + pad)
    }

    /// The chart as an `<svg>` element (with `id`).
    pub fn to_svg(&self, id: &str) -> String {
        let frame = self.frame();
        let mut s = String::new();
        self.write_header(&mut s, id);
        self.write_axes(&mut s, &frame);
        let (pw, ph) = (frame.pw, frame.ph);
        let _ =
            write!(s, r#"<clipPath id="{id}-clip"><rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}"/></clipPath>"#);
        let _ = write!(s, r#"<g clip-path="url(#{id}-clip)">"#);
        self.write_bands(&mut s, &frame);
        self.write_references(&mut s, &frame);
        self.write_series(&mut s, &frame);
        let _ = write!(s, "</g>");
        self.write_legend(&mut s, &frame);
        s.push_str("</svg>");
        s
    }

    /// The plot's data window and size, widened on one axis for `equal_aspect`.
    fn frame(&self) -> Frame {
        let (mut x0, mut x1, mut y0, mut y1) = self.range();
        let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        if self.equal_aspect {
            let (sx, sy) = ((x1 - x0) / pw, (y1 - y0) / ph);
            if sx > sy {
                let c = (y0 + y1) / 2.0;
                (y0, y1) = (c - sx * ph / 2.0, c + sx * ph / 2.0);
            } else {
                let c = (x0 + x1) / 2.0;
                (x0, x1) = (c - sy * pw / 2.0, c + sy * pw / 2.0);
            }
        }
        Frame { x0, x1, y0, y1, pw, ph }
    }

    /// The `<svg>` opening, the background, the title, the caption and the note.
    fn write_header(&self, s: &mut String, id: &str) {
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" id="{id}" class="figure" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
        );
        let _ = write!(s, r#"<rect x="0" y="0" width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#);
        let _ =
            write!(s, r#"<text x="{}" y="20" font-size="15" font-weight="bold">{}</text>"#, LEFT, escape(&self.title));
        if !self.caption.is_empty() {
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="20" font-size="11" fill="#555" text-anchor="end">{}</text>"##,
                WIDTH - 8.0,
                escape(&self.caption)
            );
        }
        if !self.note.is_empty() {
            let _ =
                write!(s, r##"<text x="{}" y="36" font-size="11" fill="#555">{}</text>"##, LEFT, escape(&self.note));
        }
    }

    /// The grid, the tick labels, the plot's border and the axis labels.
    fn write_axes(&self, s: &mut String, f: &Frame) {
        let (pw, ph) = (f.pw, f.ph);
        for t in ticks(f.x0, f.x1, 6) {
            let x = f.px(t);
            let _ = write!(s, r##"<line x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}" stroke="#e5e5e5"/>"##, TOP + ph);
            let _ = write!(
                s,
                r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                TOP + ph + 16.0,
                format_tick(t)
            );
        }
        let y_ticks = if self.log_y { log_ticks(f.y0, f.y1) } else { ticks(f.y0, f.y1, 6) };
        for t in y_ticks {
            let y = f.py(t);
            let _ =
                write!(s, r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e5e5e5"/>"##, LEFT + pw);
            let label = if self.log_y { format_tick(10f64.powf(t)) } else { format_tick(t) };
            let _ = write!(s, r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"#, LEFT - 6.0, y + 4.0);
        }
        let _ = write!(s, r##"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##);
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            HEIGHT - 12.0,
            escape(&self.x_label)
        );
        let _ = write!(
            s,
            r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
            TOP + ph / 2.0,
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
    }

    /// The bands, each a closed path along its upper curve and back along its lower one.
    fn write_bands(&self, s: &mut String, f: &Frame) {
        for b in &self.bands {
            let mut d = String::new();
            let upper: Vec<(f64, f64)> =
                b.x.iter().zip(&b.upper).filter_map(|(&x, &y)| Some((f.px(x), f.py(self.y_value(y)?)))).collect();
            let lower: Vec<(f64, f64)> =
                b.x.iter().zip(&b.lower).filter_map(|(&x, &y)| Some((f.px(x), f.py(self.y_value(y)?)))).collect();
            for (k, (x, y)) in upper.iter().chain(lower.iter().rev()).enumerate() {
                let _ = write!(d, "{}{x:.1},{y:.1}", if k == 0 { "M" } else { "L" });
            }
            if !d.is_empty() {
                let _ = write!(s, r#"<path d="{d}Z" fill="{}" fill-opacity="0.25" stroke="none"/>"#, b.color);
            }
        }
    }

    /// The horizontal reference lines, dashed black.
    fn write_references(&self, s: &mut String, f: &Frame) {
        for r in &self.references {
            if let Some(v) = self.y_value(r.y) {
                let y = f.py(v);
                let _ = write!(
                    s,
                    r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#000" stroke-width="1.2" stroke-dasharray="6 3"/>"##,
                    LEFT + f.pw
                );
            }
        }
    }

    /// The lines.
    fn write_series(&self, s: &mut String, f: &Frame) {
        for series in &self.series {
            let d = path(&series.points, |x, y| Some((f.px(x), f.py(self.y_value(y)?))));
            if !d.is_empty() {
                let dash = if series.dashed { r#" stroke-dasharray="5 3""# } else { "" };
                let _ = write!(
                    s,
                    r#"<path d="{d}" fill="none" stroke="{}" stroke-width="{}"{dash}/>"#,
                    series.color, series.width
                );
            }
        }
    }

    /// The legend right of the plot: bands, named lines, then references, at most
    /// `LEGEND_ENTRIES` of them and a count of the rest.
    fn write_legend(&self, s: &mut String, f: &Frame) {
        let mut ly = TOP + 8.0;
        let lx = LEFT + f.pw + 12.0;
        let mut entries: Vec<LegendEntry> = Vec::new();
        for b in self.bands.iter().filter(|b| !b.name.is_empty()) {
            entries.push(LegendEntry { name: b.name.clone(), color: b.color.clone(), dashed: false, band: true });
        }
        for series in self.series.iter().filter(|s| !s.name.is_empty()) {
            entries.push(LegendEntry {
                name: series.name.clone(),
                color: series.color.clone(),
                dashed: series.dashed,
                band: false,
            });
        }
        for r in &self.references {
            entries.push(LegendEntry { name: r.label.clone(), color: "#000".into(), dashed: true, band: false });
        }
        for LegendEntry { name, color, dashed, band } in entries.iter().take(LEGEND_ENTRIES) {
            if *band {
                let _ = write!(
                    s,
                    r#"<rect x="{lx}" y="{:.1}" width="18" height="8" fill="{color}" fill-opacity="0.35"/>"#,
                    ly - 4.0
                );
            } else {
                let dash = if *dashed { r#" stroke-dasharray="5 3""# } else { "" };
                let _ = write!(
                    s,
                    r#"<line x1="{lx}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{color}" stroke-width="2"{dash}/>"#,
                    lx + 18.0
                );
            }
            let _ =
                write!(s, r#"<text x="{:.1}" y="{:.1}" font-size="11">{}</text>"#, lx + 24.0, ly + 4.0, escape(name));
            ly += LEGEND_LINE;
        }
        if entries.len() > LEGEND_ENTRIES {
            let _ = write!(
                s,
                r#"<text x="{lx}" y="{:.1}" font-size="11">… {} more</text>"#,
                ly + 4.0,
                entries.len() - LEGEND_ENTRIES
            );
        }
    }
}

/// Most legend entries drawn (the rest are counted).
const LEGEND_ENTRIES: usize = 16;

/// Height of one legend entry [px].
const LEGEND_LINE: f64 = 16.0;

/// The data window `[x0, x1] x [y0, y1]` (log10 on a log axis) and the plot's size `pw x ph` [px].
struct Frame {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    pw: f64,
    ph: f64,
}

impl Frame {
    /// The pixel column of `x`.
    fn px(&self, x: f64) -> f64 {
        LEFT + (x - self.x0) / (self.x1 - self.x0) * self.pw
    }

    /// The pixel row of `y` (in plot coordinates).
    fn py(&self, y: f64) -> f64 {
        TOP + self.ph - (y - self.y0) / (self.y1 - self.y0) * self.ph
    }
}

/// One legend line: a band's swatch or a line's stroke, with its name.
struct LegendEntry {
    name: String,
    color: String,
    dashed: bool,
    band: bool,
}

/// An SVG path through the finite points; a non-finite point starts a new piece.
fn path(points: &[(f64, f64)], map: impl Fn(f64, f64) -> Option<(f64, f64)>) -> String {
    let mut d = String::new();
    let mut pen_down = false;
    // at most ~800 vertices per line (a figure is 470 px wide): thin long series evenly
    let stride = points.len().div_ceil(800).max(1);
    for (k, &(x, y)) in points.iter().enumerate() {
        if k % stride != 0 && k + 1 != points.len() {
            continue;
        }
        match map(x, y).filter(|_| x.is_finite()) {
            Some((sx, sy)) => {
                let _ = write!(d, "{}{sx:.1},{sy:.1}", if pen_down { "L" } else { "M" });
                pen_down = true;
            }
            None => pen_down = false,
        }
    }
    d
}

/// Round tick values (1, 2, 5 times a power of ten) covering `[lo, hi]`.
pub fn ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return vec![lo];
    }
    let raw = span / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).take(50).map(|k| k as f64 * step).collect()
}

/// Whole decades within `[lo, hi]` (in log10 units); with fewer than three decades, also
/// 2 and 5 times each decade, so that a narrow log axis still has several labels.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (a, b) = (lo.ceil() as i64, hi.floor() as i64);
    if b - a < 2 {
        let (first, last) = (lo.floor() as i64, hi.ceil() as i64);
        return (first..=last)
            .flat_map(|k| [1.0f64, 2.0, 5.0].map(|m| k as f64 + m.log10()))
            .filter(|t| (lo..=hi).contains(t))
            .take(20)
            .collect();
    }
    let every = ((b - a) / 8 + 1).max(1) as usize;
    (a..=b).step_by(every).map(|k| k as f64).collect()
}

fn format_tick(t: f64) -> String {
    let a = t.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{t:.0e}")
    } else if a < 0.1 {
        let s = format!("{t:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let s = format!("{t:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Text safe inside SVG/HTML.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(0.013, 0.087, 4);
        assert!(t.iter().all(|v| (v * 50.0).fract().abs() < 1e-9 || ((v * 50.0).fract() - 1.0).abs() < 1e-9), "{t:?}");
    }

    #[test]
    fn non_finite_points_break_the_line_and_never_reach_the_svg() {
        let mut c = Chart::new("t", "x [s]", "y [m]");
        c.series.push(Series::new(
            "a",
            vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0), (3.0, f64::INFINITY)],
            PALETTE[0],
        ));
        c.log_y = true;
        c.series.push(Series::new("b", vec![(0.0, -1.0), (1.0, 0.0), (2.0, 10.0)], PALETTE[1]));
        let svg = c.to_svg("f");
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
        assert_eq!(svg.matches("<path").count(), 2);
    }

    #[test]
    fn a_narrow_log_axis_gets_labels_at_1_2_and_5_times_a_decade() {
        let t: Vec<f64> = log_ticks(0.1f64.log10(), 3.0f64.log10()).iter().map(|t| 10f64.powf(*t)).collect();
        let expected = [0.1, 0.2, 0.5, 1.0, 2.0];
        assert_eq!(t.len(), expected.len(), "{t:?}");
        assert!(t.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-12), "{t:?}");
        assert_eq!(log_ticks(-3.0, 3.0), vec![-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn titles_and_labels_are_escaped() {
        let c = Chart::new("E_ij < d & more", "t [s]", "\"y\"");
        let svg = c.to_svg("x");
        assert!(svg.contains("E_ij &lt; d &amp; more") && svg.contains("&quot;y&quot;"));
    }
}
