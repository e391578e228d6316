//! A figure as the student hands it in: title, two axes with quantity and unit, 1-2-5 ticks,
//! named series (the live run solid, baselines dashed, references dotted), shaded time spans and
//! a legend; [`Figure::to_svg`] draws it as one self-contained SVG whose texts are `<text>`
//! elements (the axis labels can be searched, copied and printed sharply).
//!
//! The app builds a figure from what a plot shows (its channels, baselines and visible range),
//! the CLI from a configured run: both through [`channel_figure`].

use super::ticks::{self, Tick};
use crate::signals::with_unit;
use std::fmt::Write;

/// An sRGB colour.
pub type Rgb = [u8; 3];

/// Colour of the live trace (the app's plots use it too).
pub const LIVE_RGB: Rgb = [60, 130, 220];

/// Colours of the baselines, by pin order (the same baseline has the same colour everywhere).
pub const BASELINE_RGB: &[Rgb] = &[[230, 140, 30], [50, 170, 90], [190, 80, 190], [150, 110, 70], [220, 70, 90]];

/// Colour of a compared reference (the workbench's built-in scenario).
pub const REFERENCE_RGB: Rgb = [200, 60, 60];

/// Colour of data-sheet limit lines.
pub const LIMIT_RGB: Rgb = [210, 60, 50];

/// Colour of baseline `i` (cycling through [`BASELINE_RGB`]).
pub fn baseline_rgb(i: usize) -> Rgb {
    BASELINE_RGB[i % BASELINE_RGB.len()]
}

/// How a series' line is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dash {
    /// Solid (the live run).
    Solid,
    /// Long dashes (baselines).
    Dashed,
    /// Short dashes (data-sheet limits).
    DenseDashed,
    /// Dots (a compared reference).
    Dotted,
}

impl Dash {
    fn svg(self) -> &'static str {
        match self {
            Dash::Solid => "",
            Dash::Dashed => " stroke-dasharray=\"7 4\"",
            Dash::DenseDashed => " stroke-dasharray=\"3 2\"",
            Dash::Dotted => " stroke-dasharray=\"1.5 2.5\"",
        }
    }
}

/// Linear or logarithmic axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Values drawn as they are.
    Linear,
    /// Values drawn by their log₁₀ (must be > 0; others are left out of the path).
    Log10,
}

/// One axis: the quantity, its unit, the scale and (optionally) a fixed range.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// What is plotted (`time`, `arm.position`, `|G|`).
    pub quantity: String,
    /// Its unit (`s`, `m`, `dB`; empty for none).
    pub unit: String,
    /// Linear or log₁₀.
    pub scale: Scale,
    /// The range shown (in the axis' unit); `None`: the data's range.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis over the data's range.
    pub fn new(quantity: &str, unit: &str) -> Self {
        Axis {
            quantity: quantity.into(),
            unit: unit.into(),
            scale: Scale::Linear,
            range: None,
        }
    }

    /// The label under or beside the axis: `quantity [unit]`.
    pub fn label(&self) -> String {
        with_unit(&self.quantity, &self.unit)
    }
}

/// One named line.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text (`arm.position (live)`, `baseline 1: arm.mass=6`).
    pub name: String,
    /// Unit of its y values.
    pub unit: String,
    /// (x, y) points in drawing order; a non-finite point breaks the line.
    pub points: Vec<[f64; 2]>,
    /// Line colour.
    pub colour: Rgb,
    /// Line pattern.
    pub dash: Dash,
    /// Line width [px].
    pub width: f64,
}

impl Series {
    /// A solid line.
    pub fn new(name: &str, unit: &str, points: Vec<[f64; 2]>, colour: Rgb) -> Self {
        Series {
            name: name.into(),
            unit: unit.into(),
            points,
            colour,
            dash: Dash::Solid,
            width: 1.5,
        }
    }

    /// A baseline: dashed, in baseline `i`'s colour.
    pub fn baseline(name: &str, unit: &str, points: Vec<[f64; 2]>, i: usize) -> Self {
        Series {
            dash: Dash::Dashed,
            width: 2.0,
            ..Series::new(name, unit, points, baseline_rgb(i))
        }
    }
}

/// A shaded span of x (the time before the input step, where the arm drops).
#[derive(Clone, Debug, PartialEq)]
pub struct Span {
    /// Label written inside it.
    pub label: String,
    /// Start and end on the x axis.
    pub from: f64,
    /// End on the x axis.
    pub to: f64,
}

/// A figure: title, axes, series, spans.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title above the plot.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The lines, drawn in order (the last on top).
    pub series: Vec<Series>,
    /// Shaded spans of x.
    pub spans: Vec<Span>,
    /// Size of the drawing [px] (width, height).
    pub size: (f64, f64),
}

/// The samples of (t, y) inside `t_range` (plus one on either side, so lines reach the edges),
/// reduced to `columns` equal time columns: in each, the minimum and the maximum in time order,
/// so no peak is lost at any zoom. Unreduced when there are at most two samples per column.
/// `t` must be ascending.
pub fn envelope(t: &[f64], y: &[f64], t_range: (f64, f64), columns: usize) -> Vec<[f64; 2]> {
    let n = t.len().min(y.len());
    let (t, y) = (&t[..n], &y[..n]);
    let (t0, t1) = if t_range.0 <= t_range.1 { t_range } else { (t_range.1, t_range.0) };
    let first = t.partition_point(|&s| s < t0).saturating_sub(1);
    let last = (t.partition_point(|&s| s <= t1) + 1).min(n);
    if first >= last {
        return Vec::new();
    }
    let columns = columns.max(1);
    if last - first <= 2 * columns {
        return (first..last).map(|k| [t[k], y[k]]).collect();
    }
    let (a, b) = (t[first], t[last - 1]);
    let width = (b - a).max(f64::MIN_POSITIVE);
    let column_of = |s: f64| (((s - a) / width * columns as f64) as usize).min(columns - 1);
    let mut out = Vec::with_capacity(2 * columns + 2);
    let mut k = first;
    while k < last {
        let c = column_of(t[k]);
        let (mut imin, mut imax) = (k, k);
        let mut j = k;
        while j < last && column_of(t[j]) == c {
            if y[j] < y[imin] {
                imin = j;
            }
            if y[j] > y[imax] {
                imax = j;
            }
            j += 1;
        }
        let (p, q) = if imin <= imax { (imin, imax) } else { (imax, imin) };
        out.push([t[p], y[p]]);
        if q != p {
            out.push([t[q], y[q]]);
        }
        k = j;
    }
    out
}

/// Columns of the exported plots' reduction ([`envelope`]): twice the plot's pixel width.
pub const EXPORT_COLUMNS: usize = 1400;

/// A baseline as the figure builders take it: its label, its sample times and the channel's values.
#[derive(Clone, Copy, Debug)]
pub struct BaselineRef<'a> {
    /// What differs from the defaults (`arm.mass=6`).
    pub label: &'a str,
    /// Sample times [s].
    pub times: &'a [f64],
    /// The channel's values.
    pub values: &'a [f64],
}

/// The figure of one time channel: the live run solid, the baselines dashed, the data-sheet
/// limits that the data come near (within 110 % of its peak) as dense dashes, the time before
/// the input step shaded; over `t_range` [s] (the plot's visible range).
pub fn channel_figure(
    title: &str,
    (name, unit): (&str, &str),
    (times, values): (&[f64], &[f64]),
    baselines: &[BaselineRef],
    limits: &[crate::analysis::LimitCheck],
    before_step: Option<f64>,
    t_range: (f64, f64),
) -> Figure {
    let mut series = Vec::new();
    for (i, b) in baselines.iter().enumerate() {
        series.push(Series::baseline(
            &format!("baseline {}: {}", i + 1, b.label),
            unit,
            envelope(b.times, b.values, t_range, EXPORT_COLUMNS),
            i,
        ));
    }
    for l in limits_drawn(limits, name, values) {
        // +limit and −limit as one series (one legend entry), the NaN lifting the pen between them
        let (a, b, v) = (t_range.0, t_range.1, l.channel_limit);
        series.push(Series {
            dash: Dash::DenseDashed,
            width: 1.0,
            ..Series::new(
                &format!("limit: {}", l.description),
                unit,
                vec![[a, v], [b, v], [f64::NAN, f64::NAN], [a, -v], [b, -v]],
                LIMIT_RGB,
            )
        });
    }
    series.push(Series::new(
        &format!("{name} (live)"),
        unit,
        envelope(times, values, t_range, EXPORT_COLUMNS),
        LIVE_RGB,
    ));
    let spans = before_step
        .filter(|&t| t > t_range.0)
        .map(|t| Span {
            label: "arm drops".into(),
            from: t_range.0.max(0.0),
            to: t.min(t_range.1),
        })
        .into_iter()
        .collect();
    Figure {
        title: title.into(),
        x: Axis {
            range: Some(t_range),
            ..Axis::new("time", "s")
        },
        y: Axis::new(name, unit),
        series,
        spans,
        size: (800.0, 420.0),
    }
}

/// The data-sheet limits of `channel` worth a line in its plot: those the data come near
/// (within 110 % of the peak |value|); a line far above the data would flatten the trace.
pub fn limits_drawn<'a>(limits: &'a [crate::analysis::LimitCheck], channel: &str, values: &[f64]) -> Vec<&'a crate::analysis::LimitCheck> {
    let peak = values.iter().fold(0.0f64, |m, v| if v.is_finite() { m.max(v.abs()) } else { m });
    limits
        .iter()
        .filter(|l| l.channel == channel && l.channel_limit.is_finite() && l.channel_limit <= 1.1 * peak)
        .collect()
}

/// XML-escapes text for an element or an attribute.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => {}
            c => out.push(c),
        }
    }
    out
}

/// The font the SVG asks for: the app's own (DejaVu Sans), else the system's sans-serif.
pub const FONT_FAMILY: &str = "DejaVu Sans, Verdana, Arial, sans-serif";

/// A rough width of `text` at `size` px in DejaVu Sans [px] (for laying out the legend).
fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * size * 0.6
}

fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

impl Figure {
    fn to_axis(scale: Scale, v: f64) -> f64 {
        match scale {
            Scale::Linear => v,
            Scale::Log10 if v > 0.0 => v.log10(),
            Scale::Log10 => f64::NAN,
        }
    }

    /// The drawn range of one axis (in axis coordinates: log₁₀ for a log axis): the fixed
    /// range, else the finite data with 5 % margin; never empty or non-finite.
    fn axis_range(&self, axis: &Axis, pick: impl Fn(&[f64; 2]) -> f64) -> (f64, f64) {
        let fixed = axis
            .range
            .map(|(a, b)| (Self::to_axis(axis.scale, a), Self::to_axis(axis.scale, b)));
        if let Some((a, b)) = fixed {
            if a.is_finite() && b.is_finite() && a < b {
                return (a, b);
            }
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for p in &s.points {
                let v = Self::to_axis(axis.scale, pick(p));
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return (0.0, 1.0);
        }
        if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
            let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            return (lo - d, hi + d);
        }
        let m = 0.05 * (hi - lo);
        (lo - m, hi + m)
    }

    /// The x range drawn (the axis' unit; log₁₀ of it on a log axis).
    pub fn x_range(&self) -> (f64, f64) {
        self.axis_range(&self.x, |p| p[0])
    }

    /// The y range drawn (the axis' unit; log₁₀ of it on a log axis).
    pub fn y_range(&self) -> (f64, f64) {
        // a fixed x range: only the points inside it (and their neighbours, which the
        // envelope keeps) set the y range
        self.axis_range(&self.y, |p| p[1])
    }

    fn ticks(axis: &Axis, (lo, hi): (f64, f64), max: usize) -> Vec<(f64, String)> {
        match axis.scale {
            Scale::Linear => {
                let t: Vec<Tick> = ticks::ticks_at_most(lo, hi, max);
                // the step actually used: the spacing of consecutive ticks
                let step = if t.len() >= 2 { t[1].value - t[0].value } else { hi - lo };
                t.iter().map(|k| (k.value, ticks::label(k.value, step))).collect()
            }
            Scale::Log10 => {
                let (a, b) = (lo.ceil() as i64, hi.floor() as i64);
                let decades = (b - a).max(0);
                let mut out = Vec::new();
                for e in (lo.floor() as i64)..=(hi.ceil() as i64) {
                    let mantissas: &[f64] = if decades <= 2 { &[1.0, 2.0, 5.0] } else { &[1.0] };
                    for &m in mantissas {
                        let v = m * 10f64.powi(e as i32);
                        let lv = v.log10();
                        if lv >= lo - 1e-9 && lv <= hi + 1e-9 {
                            out.push((lv, crate::params::fmt_num(v)));
                        }
                    }
                }
                out
            }
        }
    }

    /// The figure as a self-contained SVG document (white background, the texts as `<text>`,
    /// every coordinate finite).
    pub fn to_svg(&self) -> String {
        self.to_svg_with_id("plot-area")
    }

    /// [`Figure::to_svg`] with `id` for the plot area's clip path: the SVGs inlined in one
    /// HTML page need distinct ids (`fig3-area`).
    pub fn to_svg_with_id(&self, clip_id: &str) -> String {
        let clip_id = xml_escape(clip_id);
        let (w, h) = self.size;
        let (title_size, tick_size, label_size, legend_size) = (15.0, 11.0, 12.0, 11.0);
        // legend entries wrapped into rows under the title
        let entry_w = |s: &Series| 28.0 + text_width(&s.name, legend_size) + 14.0;
        let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
        let mut used = 0.0;
        let legend_width = w - 90.0;
        for (i, s) in self.series.iter().enumerate() {
            let ew = entry_w(s);
            if used + ew > legend_width && !rows.last().is_none_or(|r| r.is_empty()) {
                rows.push(Vec::new());
                used = 0.0;
            }
            if let Some(r) = rows.last_mut() {
                r.push(i);
            }
            used += ew;
        }
        let legend_top = 30.0;
        let legend_h = rows.iter().filter(|r| !r.is_empty()).count() as f64 * 16.0;
        let (xr, yr) = (self.x_range(), self.y_range());
        let y_ticks = Self::ticks(&self.y, yr, 6);
        let tick_w = y_ticks.iter().map(|(_, l)| text_width(l, tick_size)).fold(0.0, f64::max);
        let left = (tick_w + 34.0).max(60.0);
        let (right, top, bottom) = (w - 18.0, legend_top + legend_h + 10.0, h - 46.0);
        let (pw, ph) = ((right - left).max(10.0), (bottom - top).max(10.0));
        let sx = |v: f64| left + (v - xr.0) / (xr.1 - xr.0) * pw;
        let sy = |v: f64| bottom - (v - yr.0) / (yr.1 - yr.0) * ph;
        let mut svg = String::new();
        let _ = write!(
            svg,
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="{FONT_FAMILY}" role="img">"##
        );
        let _ = write!(svg, "<title>{}</title>", xml_escape(&self.title));
        let _ = write!(
            svg,
            r##"<rect width="{w}" height="{h}" fill="#ffffff"/><text x="{left}" y="20" font-size="{title_size}" font-weight="bold" fill="#111111">{}</text>"##,
            xml_escape(&self.title)
        );
        // legend
        for (r, row) in rows.iter().enumerate() {
            let mut x = left;
            let y = legend_top + r as f64 * 16.0 + 8.0;
            for &i in row {
                let s = &self.series[i];
                let _ = write!(
                    svg,
                    r##"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="{}"{}/><text x="{:.1}" y="{:.1}" font-size="{legend_size}" fill="#222222">{}</text>"##,
                    x + 22.0,
                    hex(s.colour),
                    s.width.max(1.5),
                    s.dash.svg(),
                    x + 28.0,
                    y + 4.0,
                    xml_escape(&s.name)
                );
                x += entry_w(s);
            }
        }
        let _ = write!(
            svg,
            r##"<defs><clipPath id="{clip_id}"><rect x="{left:.1}" y="{top:.1}" width="{pw:.1}" height="{ph:.1}"/></clipPath></defs>"##
        );
        // spans
        for sp in &self.spans {
            let (a, b) = (
                Self::to_axis(self.x.scale, sp.from).clamp(xr.0, xr.1),
                Self::to_axis(self.x.scale, sp.to).clamp(xr.0, xr.1),
            );
            if a.is_finite() && b.is_finite() && b > a {
                let _ = write!(
                    svg,
                    r##"<rect x="{:.1}" y="{top:.1}" width="{:.1}" height="{ph:.1}" fill="#808080" fill-opacity="0.12"/><text x="{:.1}" y="{:.1}" font-size="{tick_size}" fill="#666666">{}</text>"##,
                    sx(a),
                    sx(b) - sx(a),
                    sx(a) + 4.0,
                    top + 14.0,
                    xml_escape(&sp.label)
                );
            }
        }
        // grid and ticks
        let x_ticks = Self::ticks(&self.x, xr, ((pw / 90.0) as usize).clamp(2, 10));
        for (v, l) in &x_ticks {
            let x = sx(*v);
            let _ = write!(
                svg,
                r##"<line x1="{x:.1}" y1="{top:.1}" x2="{x:.1}" y2="{bottom:.1}" stroke="#e4e4e4"/><line x1="{x:.1}" y1="{bottom:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444444"/><text x="{x:.1}" y="{:.1}" font-size="{tick_size}" text-anchor="middle" fill="#333333">{}</text>"##,
                bottom + 4.0,
                bottom + 16.0,
                xml_escape(l)
            );
        }
        for (v, l) in &y_ticks {
            let y = sy(*v);
            let _ = write!(
                svg,
                r##"<line x1="{left:.1}" y1="{y:.1}" x2="{right:.1}" y2="{y:.1}" stroke="#e4e4e4"/><line x1="{:.1}" y1="{y:.1}" x2="{left:.1}" y2="{y:.1}" stroke="#444444"/><text x="{:.1}" y="{:.1}" font-size="{tick_size}" text-anchor="end" fill="#333333">{}</text>"##,
                left - 4.0,
                left - 6.0,
                y + 4.0,
                xml_escape(l)
            );
        }
        let _ = write!(
            svg,
            r##"<rect x="{left:.1}" y="{top:.1}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="#444444"/>"##
        );
        // axis labels
        let _ = write!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" font-size="{label_size}" text-anchor="middle" fill="#111111">{}</text>"##,
            left + pw / 2.0,
            h - 12.0,
            xml_escape(&self.x.label())
        );
        let (lx, ly) = (14.0, top + ph / 2.0);
        let _ = write!(
            svg,
            r##"<text x="{lx:.1}" y="{ly:.1}" font-size="{label_size}" text-anchor="middle" fill="#111111" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"##,
            xml_escape(&self.y.label())
        );
        // series
        let _ = write!(svg, r##"<g clip-path="url(#{clip_id})" fill="none" stroke-linejoin="round">"##);
        for s in &self.series {
            let mut d = String::new();
            let mut pen_down = false;
            for p in &s.points {
                let (x, y) = (Self::to_axis(self.x.scale, p[0]), Self::to_axis(self.y.scale, p[1]));
                if !(x.is_finite() && y.is_finite()) {
                    pen_down = false;
                    continue;
                }
                // far outside: clamp so that the coordinates stay finite and short
                let (px, py) = (sx(x).clamp(-1e5, 1e5), sy(y).clamp(-1e5, 1e5));
                let _ = write!(d, "{}{px:.2},{py:.2}", if pen_down { " L" } else { " M" });
                pen_down = true;
            }
            if d.is_empty() {
                continue;
            }
            let _ = write!(
                svg,
                r##"<path d="{}" stroke="{}" stroke-width="{}"{}><title>{}</title></path>"##,
                d.trim_start(),
                hex(s.colour),
                s.width,
                s.dash.svg(),
                xml_escape(&s.name)
            );
        }
        svg.push_str("</g></svg>");
        svg
    }
}

/// Figures stacked top to bottom in one SVG document (each keeps its own size and clip id).
pub fn stack_svg(figures: &[Figure]) -> String {
    let w = figures.iter().map(|f| f.size.0).fold(0.0, f64::max);
    let h: f64 = figures.iter().map(|f| f.size.1).sum();
    let mut svg = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><rect width="{w}" height="{h}" fill="#ffffff"/>"##
    );
    let mut y = 0.0;
    for (k, f) in figures.iter().enumerate() {
        let inner = f.to_svg_with_id(&format!("figure-{}-area", k + 1));
        // the nested <svg> is placed by its x/y attributes
        let _ = write!(svg, "<g transform=\"translate(0 {y})\">{inner}</g>");
        y += f.size.1;
    }
    svg.push_str("</svg>");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers_in_paths(svg: &str) -> Vec<f64> {
        let mut out = Vec::new();
        for part in svg.split("<path d=\"").skip(1) {
            let d = &part[..part.find('"').unwrap()];
            for tok in d.split([' ', ',', 'M', 'L']) {
                if !tok.is_empty() {
                    out.push(tok.parse::<f64>().unwrap_or(f64::NAN));
                }
            }
        }
        out
    }

    #[test]
    fn a_figure_carries_its_labels_units_and_finite_paths() {
        // y = sin(2π·2·t) on 0…1 s, with a NaN in the middle and a baseline
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
        let mut y: Vec<f64> = t.iter().map(|t| (std::f64::consts::TAU * 2.0 * t).sin()).collect();
        y[500] = f64::NAN;
        let b: Vec<f64> = y.iter().map(|v| 0.5 * v).collect();
        let f = channel_figure(
            "Task 8 & the <arm>",
            ("spring.force", "N"),
            (&t, &y),
            &[BaselineRef {
                label: "arm.mass=6",
                times: &t,
                values: &b,
            }],
            &[],
            Some(0.2),
            (0.0, 1.0),
        );
        let svg = f.to_svg();
        assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(svg.contains(">time [s]</text>"), "x label with unit");
        assert!(svg.contains(">spring.force [N]</text>"), "y label with unit");
        assert!(svg.contains("Task 8 &amp; the &lt;arm&gt;"), "the title, escaped");
        assert!(svg.contains(">baseline 1: arm.mass=6</text>") && svg.contains("stroke-dasharray=\"7 4\""));
        assert!(svg.contains(">arm drops</text>"));
        // x ticks 0, 0.2, …, 1 and y ticks around ±1 on a 0.5 step
        for l in [">0.0<", ">0.2<", ">1.0<", ">−1.0<", ">0.5<"] {
            assert!(svg.contains(l), "tick {l}");
        }
        let nums = numbers_in_paths(&svg);
        assert!(nums.len() > 2000, "both series drawn ({} numbers)", nums.len());
        assert!(nums.iter().all(|v| v.is_finite()), "finite coordinates only");
        // the NaN breaks the live line into two pieces
        let live = svg.split("<path d=\"").last().unwrap();
        assert_eq!(live[..live.find('"').unwrap()].matches('M').count(), 2);
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }

    #[test]
    fn the_y_range_comes_from_the_data_with_a_margin_and_a_flat_line_gets_a_range() {
        let f = Figure {
            title: "flat".into(),
            x: Axis::new("time", "s"),
            y: Axis::new("u", "V"),
            series: vec![Series::new("u", "V", vec![[0.0, 12.0], [1.0, 12.0]], LIVE_RGB)],
            spans: vec![],
            size: (600.0, 300.0),
        };
        let (lo, hi) = f.y_range();
        assert!(lo < 12.0 && hi > 12.0 && (hi - lo - 2.4).abs() < 1e-12, "{lo} {hi}");
        let g = Figure {
            series: vec![Series::new("u", "V", vec![[0.0, -2.0], [1.0, 8.0]], LIVE_RGB)],
            ..f.clone()
        };
        assert_eq!(g.y_range(), (-2.5, 8.5));
        let empty = Figure { series: vec![], ..f };
        assert_eq!(empty.y_range(), (0.0, 1.0));
        assert!(!empty.to_svg().contains("NaN"));
    }

    #[test]
    fn a_log_axis_ticks_at_decades_and_leaves_out_non_positive_values() {
        let pts: Vec<[f64; 2]> = [-1.0, 0.0, 0.1, 1.0, 10.0, 100.0, 1000.0]
            .iter()
            .map(|&f| [f, 1.0 / (1.0 + f)])
            .collect();
        let f = Figure {
            title: "Bode".into(),
            x: Axis {
                scale: Scale::Log10,
                ..Axis::new("frequency", "Hz")
            },
            y: Axis::new("|G|", "dB"),
            series: vec![Series::new("|G|", "dB", pts, LIVE_RGB)],
            spans: vec![],
            size: (600.0, 300.0),
        };
        let (a, b) = f.x_range();
        assert!((a - (-1.0 - 0.2)).abs() < 1e-9 && (b - (3.0 + 0.2)).abs() < 1e-9, "{a} {b}");
        let svg = f.to_svg();
        for l in [">0.1<", ">1<", ">10<", ">100<", ">1000<"] {
            assert!(svg.contains(l), "decade tick {l}");
        }
        assert!(numbers_in_paths(&svg).len() == 10, "the five positive frequencies only");
    }

    #[test]
    fn the_envelope_keeps_every_column_extreme() {
        let t: Vec<f64> = (0..10_001).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t.iter().map(|t| (std::f64::consts::TAU * 19.5 * t).sin()).collect();
        let d = envelope(&t, &y, (0.0, 10.0), 500);
        assert!(d.len() <= 1002, "{}", d.len());
        let width = 10.0 / 500.0;
        for (s, v) in t.iter().zip(&y) {
            let near: Vec<f64> = d.iter().filter(|p| (p[0] - s).abs() < width).map(|p| p[1]).collect();
            assert!(near.iter().any(|u| u >= v) && near.iter().any(|u| u <= v), "sample at t = {s}");
        }
    }
}
