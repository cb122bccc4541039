//! The SVG the figures are drawn with: horizontal bar panels and a line chart, written by hand.
//!
//! Every number printed in a figure is a [`Printed`]: its `<text>` carries `data-value` (the
//! printed number, plain ASCII), `data-source` (the JSON pointers into the embedded result
//! document whose sum it is), `data-scale` (the factor applied) and `data-precision` (decimals),
//! so a reader — or a test — can trace every printed number to the document and check it.

use std::fmt::Write;

/// Okabe & Ito (2008), the colour-blind-safe palette.
pub mod colour {
    pub const BLACK: &str = "#000000";
    pub const ORANGE: &str = "#E69F00";
    pub const SKY_BLUE: &str = "#56B4E9";
    pub const GREEN: &str = "#009E73";
    pub const BLUE: &str = "#0072B2";
    pub const VERMILLION: &str = "#D55E00";
    pub const PURPLE: &str = "#CC79A7";
    /// Not in the palette: axes and grid lines (neutral).
    pub const GREY: &str = "#999999";
    pub const LIGHT_GREY: &str = "#DDDDDD";
}

/// The drawing's width in SVG units (scaled to the page's width).
pub const WIDTH: f64 = 760.0;
const FONT: f64 = 11.0;

/// `&`, `<`, `>`, `"` escaped (text and attribute values).
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            _ => o.push(c),
        }
    }
    o
}

/// One segment of a JSON pointer (RFC 6901: `~` → `~0`, `/` → `~1`).
pub fn seg(s: &str) -> String {
    s.replace('~', "~0").replace('/', "~1")
}

/// `v` with `precision` decimals, plain ASCII, and no "-0.00": what `data-value` holds.
pub fn fixed(v: f64, precision: usize) -> String {
    let s = format!("{v:.precision$}");
    // a value that rounds to zero prints without a sign
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// The same for reading: an explicit sign (+, or the typographic minus).
pub fn signed(v: f64, precision: usize) -> String {
    let s = fixed(v, precision);
    if let Some(rest) = s.strip_prefix('-') {
        format!("\u{2212}{rest}")
    } else if s.chars().any(|c| c.is_ascii_digit() && c != '0') {
        format!("+{s}")
    } else {
        s
    }
}

/// Decimals that show `v` to two significant digits, at least `min`, at most 9: residuals of
/// 1e-6° print as such, not as 0.00.
pub fn decimals_for(v: f64, min: usize) -> usize {
    if !v.is_finite() || v == 0.0 {
        return min;
    }
    let d = 1 - v.abs().log10().floor() as i64;
    (d.max(min as i64)).min(9) as usize
}

/// A number printed in a figure, with where it comes from.
#[derive(Debug, Clone)]
pub struct Printed {
    /// The value printed (after `scale`).
    pub value: f64,
    /// JSON pointers into the embedded document; the printed value is their sum × `scale`.
    pub sources: Vec<String>,
    pub scale: f64,
    pub precision: usize,
    /// Shown after the number (e.g. "°").
    pub unit: &'static str,
    /// Print a "+" on positive values (contributions) or not (angles, forces).
    pub signed: bool,
    /// Printed before the number (e.g. "mean force ").
    pub prefix: &'static str,
}

impl Printed {
    /// The printed value of the sum of `values` at `sources` (one value per source).
    pub fn sum(values: &[f64], sources: Vec<String>, scale: f64, precision: usize) -> Printed {
        Printed {
            value: values.iter().sum::<f64>() * scale,
            sources,
            scale,
            precision,
            unit: "",
            signed: true,
            prefix: "",
        }
    }

    pub fn one(value: f64, source: String, precision: usize) -> Printed {
        Printed::sum(&[value], vec![source], 1.0, precision)
    }

    pub fn unit(mut self, unit: &'static str) -> Printed {
        self.unit = unit;
        self
    }

    pub fn prefix(mut self, prefix: &'static str) -> Printed {
        self.prefix = prefix;
        self
    }

    pub fn unsigned(mut self) -> Printed {
        self.signed = false;
        self
    }

    pub fn text(&self) -> String {
        if !self.value.is_finite() {
            return format!("{}n/a", self.prefix);
        }
        let n = if self.signed {
            signed(self.value, self.precision)
        } else {
            fixed(self.value, self.precision).replacen('-', "\u{2212}", 1)
        };
        format!("{}{n}{}", self.prefix, self.unit)
    }

    /// The `data-*` attributes.
    pub fn attrs(&self) -> String {
        format!(
            r#" data-value="{}" data-source="{}" data-scale="{}" data-precision="{}""#,
            if self.value.is_finite() {
                fixed(self.value, self.precision)
            } else {
                "null".into()
            },
            esc(&self.sources.join(" ")),
            self.scale,
            self.precision
        )
    }

    /// A `<text>` element.
    pub fn svg(&self, x: f64, y: f64, anchor: &str, extra: &str) -> String {
        format!(
            r#"<text x="{x:.1}" y="{y:.1}" text-anchor="{anchor}" class="num"{}{extra}>{}</text>"#,
            self.attrs(),
            esc(&self.text())
        )
    }

    /// A `<span>` for the page's text.
    pub fn html(&self) -> String {
        format!(
            r#"<span class="num"{}>{}</span>"#,
            self.attrs(),
            esc(&self.text())
        )
    }
}

/// Tick positions and their labels' decimals for the range `[lo, hi]` (about `n` ticks).
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 2);
    }
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last).map(|i| i as f64 * step).collect();
    // as many decimals as the step has (2.5 needs one, 250 none)
    let decimals = (0..9)
        .find(|d| {
            let x = step * 10f64.powi(*d);
            x >= 1.0 - 1e-9 && (x - x.round()).abs() < 1e-6 * x
        })
        .unwrap_or(9) as usize;
    (ticks, decimals)
}

/// A tick's label: "0" for zero (not "0.0000000"), the typographic minus.
fn tick_label(t: f64, decimals: usize) -> String {
    let s = fixed(t, decimals);
    if s.chars().all(|c| c == '0' || c == '.') {
        "0".into()
    } else {
        s.replacen('-', "\u{2212}", 1)
    }
}

/// A range that holds every value and 0, widened where it is empty.
fn range_with_zero(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if hi - lo <= 0.0 {
        (-1.0, 1.0)
    } else {
        (lo, hi)
    }
}

/// One bar of a bar panel.
#[derive(Debug, Clone)]
pub struct Bar {
    pub colour: &'static str,
    pub printed: Printed,
    /// A word after the value (e.g. the series: "swing").
    pub note: Option<String>,
}

/// One row of a bar panel: its label and one or more bars (paired series).
#[derive(Debug, Clone)]
pub struct BarRow {
    pub label: String,
    /// Smaller text under the label.
    pub sublabel: Option<Sub>,
    pub bars: Vec<Bar>,
    /// A rule above the row (a new block of rows).
    pub rule_above: bool,
}

/// A row's sublabel: words, or a number from the document.
#[derive(Debug, Clone)]
pub enum Sub {
    Text(String),
    Number(Printed),
}

/// The axis of a bar panel: its title and what each direction means.
#[derive(Debug, Clone)]
pub struct Axis {
    pub title: String,
    /// Words for the negative and the positive direction (e.g. "flexion", "extension").
    pub negative: String,
    pub positive: String,
}

/// A horizontal bar panel starting at `y`; returns the SVG and the panel's height.
pub fn bar_panel(
    title: &str,
    rows: &[BarRow],
    axis: &Axis,
    legend: &[(&str, &str)],
    y: f64,
) -> (String, f64) {
    let (label_w, right_pad) = (230.0, 20.0);
    let (x0, x1) = (label_w, WIDTH - right_pad);
    let (bar_h, gap) = (13.0, 7.0);
    let mut s = String::new();
    let mut cy = y;
    let _ = write!(
        s,
        r#"<text x="0" y="{:.1}" class="panel-title">{}</text>"#,
        cy + 12.0,
        esc(title)
    );
    cy += 20.0;
    if !legend.is_empty() {
        let mut lx = x0;
        for (c, name) in legend {
            let _ = write!(
                s,
                r#"<rect x="{lx:.1}" y="{:.1}" width="10" height="10" fill="{c}"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                cy,
                lx + 14.0,
                cy + 9.0,
                esc(name)
            );
            lx += 24.0 + 6.5 * name.chars().count() as f64;
        }
        cy += 18.0;
    }
    let (lo, hi) = range_with_zero(
        rows.iter()
            .flat_map(|r| r.bars.iter().map(|b| b.printed.value)),
    );
    // room for the value labels beyond the longest bars
    let span = hi - lo;
    let lo_p = if lo < 0.0 { lo - 0.22 * span } else { lo };
    let hi_p = if hi > 0.0 { hi + 0.22 * span } else { hi };
    let sx = |v: f64| x0 + (v - lo_p) / (hi_p - lo_p) * (x1 - x0);
    let top = cy;
    let mut body = String::new();
    for row in rows {
        if row.rule_above {
            let _ = write!(
                body,
                r#"<line x1="0" x2="{WIDTH}" y1="{:.1}" y2="{:.1}" stroke="{}" stroke-width="0.6"/>"#,
                cy - gap / 2.0,
                cy - gap / 2.0,
                colour::GREY
            );
        }
        let n = row.bars.len().max(1) as f64;
        // a label with a sublabel needs two lines of text
        let row_h = if row.sublabel.is_some() {
            (bar_h * n).max(24.0)
        } else {
            bar_h * n
        };
        let bars_top = cy + (row_h - bar_h * n) / 2.0;
        let _ = write!(
            body,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end" class="label">{}</text>"#,
            x0 - 8.0,
            cy + if row.sublabel.is_some() {
                row_h / 2.0 - 1.0
            } else {
                row_h / 2.0 + 4.0
            },
            esc(&row.label)
        );
        match &row.sublabel {
            Some(Sub::Text(sub)) => {
                let _ = write!(
                    body,
                    r#"<text x="{:.1}" y="{:.1}" text-anchor="end" class="sublabel">{}</text>"#,
                    x0 - 8.0,
                    cy + row_h / 2.0 + 10.0,
                    esc(sub)
                );
            }
            Some(Sub::Number(p)) => {
                body.push_str(&p.svg(
                    x0 - 8.0,
                    cy + row_h / 2.0 + 10.0,
                    "end",
                    r#" font-size="9.5""#,
                ));
            }
            None => {}
        }
        for (i, b) in row.bars.iter().enumerate() {
            let by = bars_top + i as f64 * bar_h;
            let v = if b.printed.value.is_finite() {
                b.printed.value
            } else {
                0.0
            };
            let (a, z) = (sx(v.min(0.0)), sx(v.max(0.0)));
            let _ = write!(
                body,
                r#"<rect x="{a:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{}"/>"#,
                by + 1.0,
                (z - a).max(0.0),
                bar_h - 2.0,
                b.colour
            );
            let (tx, anchor) = if v < 0.0 {
                (a - 3.0, "end")
            } else {
                (z + 3.0, "start")
            };
            body.push_str(&b.printed.svg(tx, by + bar_h - 3.0, anchor, ""));
            // The series in words on the other side of the zero line (where this bar's line
            // is empty): the colour alone does not say it on a grey-scale print.
            if let Some(note) = &b.note {
                let zx = sx(0.0);
                let (nx, nanchor) = if v < 0.0 {
                    (zx + 3.0, "start")
                } else {
                    (zx - 3.0, "end")
                };
                let _ = write!(
                    body,
                    r#"<text x="{nx:.1}" y="{:.1}" text-anchor="{nanchor}" class="note">{}</text>"#,
                    by + bar_h - 3.0,
                    esc(note)
                );
            }
        }
        cy += row_h + gap;
    }
    // grid and ticks under the bars
    let (tk, dec) = ticks(lo_p, hi_p, 6);
    let mut grid = String::new();
    for t in &tk {
        let x = sx(*t);
        let _ = write!(
            grid,
            r#"<line x1="{x:.2}" x2="{x:.2}" y1="{top:.1}" y2="{:.1}" stroke="{}" stroke-width="0.6"/><text x="{x:.2}" y="{:.1}" text-anchor="middle" class="tick">{}</text>"#,
            cy,
            colour::LIGHT_GREY,
            cy + 12.0,
            esc(&tick_label(*t, dec))
        );
    }
    let zx = sx(0.0);
    let _ = write!(
        grid,
        r#"<line x1="{zx:.2}" x2="{zx:.2}" y1="{top:.1}" y2="{cy:.1}" stroke="{}" stroke-width="1"/>"#,
        colour::BLACK
    );
    s.push_str(&grid);
    s.push_str(&body);
    cy += 14.0;
    let _ = write!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" class="axis-title">{}</text>"#,
        (x0 + x1) / 2.0,
        cy + 12.0,
        esc(&axis.title)
    );
    cy += 16.0;
    let _ = write!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="end" class="direction">← {}</text><text x="{:.1}" y="{:.1}" text-anchor="start" class="direction">{} →</text>"#,
        zx - 4.0,
        cy + 12.0,
        esc(&axis.negative),
        zx + 4.0,
        cy + 12.0,
        esc(&axis.positive)
    );
    cy += 22.0;
    (s, cy - y)
}

/// A series of a line chart.
#[derive(Debug, Clone)]
pub struct Line {
    pub label: String,
    pub colour: &'static str,
    /// `stroke-dasharray` ("" for solid).
    pub dash: &'static str,
    pub width: f64,
    pub points: Vec<(f64, f64)>,
    /// The value printed at the line's end.
    pub end: Option<Printed>,
}

/// A line chart panel starting at `y`, `h` high; returns the SVG and its height.
#[allow(clippy::too_many_arguments)]
pub fn line_panel(
    title: &str,
    lines: &[Line],
    x_title: &str,
    y_title: &str,
    y_words: (&str, &str),
    start: Option<Printed>,
    y: f64,
    h: f64,
) -> (String, f64) {
    // room left of the plot for tick labels of up to nine decimals
    let (x0, x1) = (88.0, WIDTH - 170.0);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<text x="0" y="{:.1}" class="panel-title">{}</text>"#,
        y + 12.0,
        esc(title)
    );
    let top = y + 24.0;
    let bottom = top + h;
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let pts = || lines.iter().flat_map(|l| l.points.iter().filter(finite));
    let (mut tlo, mut thi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut vlo, mut vhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in pts() {
        tlo = tlo.min(p.0);
        thi = thi.max(p.0);
        vlo = vlo.min(p.1);
        vhi = vhi.max(p.1);
    }
    // (NaN-safe: an empty or degenerate span is replaced)
    if thi.partial_cmp(&tlo) != Some(std::cmp::Ordering::Greater) {
        (tlo, thi) = (0.0, 1.0);
    }
    if vhi.partial_cmp(&vlo) != Some(std::cmp::Ordering::Greater) {
        let c = if vlo.is_finite() { vlo } else { 0.0 };
        let d = (c.abs() * 0.1).max(1e-9);
        (vlo, vhi) = (c - d, c + d);
    }
    let pad = 0.06 * (vhi - vlo);
    let (vlo, vhi) = (vlo - pad, vhi + pad);
    let sx = |t: f64| x0 + (t - tlo) / (thi - tlo) * (x1 - x0);
    let sy = |v: f64| bottom - (v - vlo) / (vhi - vlo) * h;
    let (yt, ydec) = ticks(vlo, vhi, 5);
    for t in &yt {
        let yy = sy(*t);
        let _ = write!(
            s,
            r#"<line x1="{x0}" x2="{x1}" y1="{yy:.2}" y2="{yy:.2}" stroke="{}" stroke-width="0.6"/><text x="{:.1}" y="{:.2}" text-anchor="end" class="tick">{}</text>"#,
            colour::LIGHT_GREY,
            x0 - 5.0,
            yy + 4.0,
            esc(&tick_label(*t, ydec))
        );
    }
    let (xt, xdec) = ticks(tlo, thi, 6);
    for t in &xt {
        let xx = sx(*t);
        let _ = write!(
            s,
            r#"<line x1="{xx:.2}" x2="{xx:.2}" y1="{bottom:.1}" y2="{:.1}" stroke="{}"/><text x="{xx:.2}" y="{:.1}" text-anchor="middle" class="tick">{}</text>"#,
            bottom + 4.0,
            colour::BLACK,
            bottom + 15.0,
            fixed(*t, xdec)
        );
    }
    let _ = write!(
        s,
        r#"<rect x="{x0}" y="{top:.1}" width="{:.1}" height="{h:.1}" fill="none" stroke="{}"/>"#,
        x1 - x0,
        colour::BLACK
    );
    for l in lines {
        let mut d = String::new();
        for (i, p) in l.points.iter().filter(finite).enumerate() {
            let _ = write!(
                d,
                "{}{:.2},{:.2}",
                if i == 0 { "M" } else { " L" },
                sx(p.0),
                sy(p.1)
            );
        }
        let dash = if l.dash.is_empty() {
            String::new()
        } else {
            format!(r#" stroke-dasharray="{}""#, l.dash)
        };
        let _ = write!(
            s,
            r#"<path d="{d}" fill="none" stroke="{}" stroke-width="{}"{dash}/>"#,
            l.colour, l.width
        );
    }
    // end labels at t1, pushed apart so that they do not overlap
    let mut ends: Vec<(f64, &Line)> = lines
        .iter()
        .filter(|l| l.end.is_some())
        .filter_map(|l| {
            l.points
                .iter()
                .rev()
                .find(|p| finite(p))
                .map(|p| (sy(p.1), l))
        })
        .collect();
    ends.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut last = f64::NEG_INFINITY;
    for (yy, _) in &mut ends {
        *yy = yy.max(last + 13.0);
        last = *yy;
    }
    for (yy, l) in &ends {
        if let Some(p) = &l.end {
            let _ = write!(
                s,
                r#"<line x1="{x1}" x2="{:.1}" y1="{:.2}" y2="{:.2}" stroke="{}" stroke-width="{}"{}/>"#,
                x1 + 14.0,
                yy - 4.0,
                yy - 4.0,
                l.colour,
                l.width,
                if l.dash.is_empty() {
                    String::new()
                } else {
                    format!(r#" stroke-dasharray="{}""#, l.dash)
                }
            );
            s.push_str(&p.svg(x1 + 18.0, *yy, "start", ""));
            let _ = write!(
                s,
                r#"<text x="{:.1}" y="{:.2}" class="note">{}</text>"#,
                x1 + 18.0 + 7.0 * p.text().chars().count() as f64,
                yy,
                esc(&l.label)
            );
        }
    }
    if let (Some(p), Some(first)) = (
        &start,
        lines
            .first()
            .and_then(|l| l.points.iter().find(|p| finite(p))),
    ) {
        // q0, at the lines' start
        // above the start when the lines go down from it, below when they go up
        let down = lines
            .first()
            .and_then(|l| l.points.iter().rev().find(|p| finite(p)))
            .is_some_and(|end| end.1 < first.1);
        let ly = if down {
            sy(first.1) - 7.0
        } else {
            sy(first.1) + 15.0
        };
        s.push_str(&p.svg(x0 + 4.0, ly, "start", ""));
    }
    // the y axis: title (rotated) and what up and down mean
    let _ = write!(
        s,
        r#"<text transform="translate(14,{:.1}) rotate(-90)" text-anchor="middle" class="axis-title">{}</text>"#,
        (top + bottom) / 2.0,
        esc(y_title)
    );
    // what up and down mean, above the plot (inside it they would cover the lines)
    let _ = write!(
        s,
        r#"<text x="{x1:.1}" y="{:.1}" text-anchor="end" class="direction">↑ {}   ↓ {}</text>"#,
        top - 5.0,
        esc(y_words.0),
        esc(y_words.1)
    );
    let _ = write!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" class="axis-title">{}</text>"#,
        (x0 + x1) / 2.0,
        bottom + 30.0,
        esc(x_title)
    );
    (s, bottom + 40.0 - y)
}

/// A whole `<svg>` of `height`, with the figures' text styles.
pub fn svg(id: &str, label: &str, body: &str, height: f64) -> String {
    format!(
        r#"<svg id="{id}" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {WIDTH} {height:.0}" width="100%" role="img" aria-label="{}" font-family="Helvetica, Arial, sans-serif" font-size="{FONT}">{body}</svg>"#,
        esc(label)
    )
}

/// An `<svg>` with a sentence in it, where a figure cannot be drawn.
pub fn message_svg(id: &str, text: &str) -> String {
    let body = format!(
        r#"<rect x="0.5" y="0.5" width="{}" height="59" fill="none" stroke="{}" stroke-dasharray="4 3"/><text x="{}" y="34" text-anchor="middle" class="missing">{}</text>"#,
        WIDTH - 1.0,
        colour::GREY,
        WIDTH / 2.0,
        esc(text)
    );
    svg(id, text, &body, 60.0)
}
