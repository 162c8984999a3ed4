//! Plots as self-contained SVG text: line charts in panels (with equal-aspect axes for
//! trajectories and drawings) and polar charts. Deterministic output, labelled axes, a legend;
//! text is `<text>`, rendered by the viewer's fonts, so no font is needed to write a plot.
//!
//! Every panel's `<g class="panel">` carries its data ranges and plot box (`data-x`,
//! `data-y`, `data-box`), and every series is a `<g class="series" data-name=…>`, so a reader
//! (or a test) can map the drawn points back to data.

use std::fmt::Write as _;

use super::csv::number;

/// Series colours in order; the paper's Patterns I-IV are green, red, blue, violet (§3).
pub const PALETTE: [&str; 10] =
    ["#2ca02c", "#d62728", "#1f77b4", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A polyline through the points (breaks at non-finite points).
    Line,
    /// A dot at every point.
    Markers,
    /// A ring at every point (a point hidden behind something, drawn through it).
    Hollow,
    /// A segment between each consecutive pair of points (0-1, 2-3, …).
    Segments,
    /// As `Segments`, dashed (a hidden segment).
    Dashed,
    /// As `Segments`, drawn as thick bars (bar charts).
    Bars,
    /// A shaded band over the full height between the x values of each pair of points (their
    /// y values are ignored; give NaN so that they do not widen the y range).
    Band,
}

/// One named data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// (x, y) in data units.
    pub points: Vec<[f64; 2]>,
    /// CSS colour.
    pub color: String,
    /// Drawing style.
    pub style: Style,
}

impl Series {
    /// A series drawn as a line.
    pub fn line(name: &str, color: &str, points: Vec<[f64; 2]>) -> Self {
        Series { name: name.into(), points, color: color.into(), style: Style::Line }
    }

    /// The same series with another style.
    pub fn styled(self, style: Style) -> Self {
        Series { style, ..self }
    }
}

/// A text label at a point of the data (drawings: the names of angles and vectors).
#[derive(Debug, Clone, PartialEq)]
pub struct Note {
    /// Where, in data units (the text's middle).
    pub at: [f64; 2],
    /// The text.
    pub text: String,
}

/// One set of axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Panel title (above the axes).
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The data.
    pub series: Vec<Series>,
    /// Same scale on both axes (trajectories, drawings).
    pub equal_aspect: bool,
    /// A reference circle of this radius about the origin (the sphere in a drawing).
    pub circle: Option<f64>,
    /// Fixed x range, instead of the data's.
    pub x_range: Option<[f64; 2]>,
    /// Named y ticks (value, label), instead of numbered ones (categories of a bar chart).
    pub y_ticks: Option<Vec<(f64, String)>>,
    /// Text labels drawn over the data.
    pub notes: Vec<Note>,
}

/// A figure: a title, panels side by side and one legend (none for a single series: the
/// title names it).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Figure title.
    pub title: String,
    /// Panels, left to right.
    pub panels: Vec<Panel>,
}

const PANEL_W: f64 = 340.0;
const PANEL_H: f64 = 300.0;
const MARGIN_L: f64 = 62.0;
const MARGIN_R: f64 = 14.0;
const MARGIN_T: f64 = 28.0;
const MARGIN_B: f64 = 44.0;
const TITLE_H: f64 = 30.0;
const LEGEND_ROW: f64 = 18.0;

impl Figure {
    /// The figure as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let names = legend_names(self.panels.iter().flat_map(|p| &p.series));
        let width = PANEL_W * self.panels.len().max(1) as f64;
        let legend_h = legend_height(&names, width);
        let height = TITLE_H + PANEL_H + legend_h;
        let mut out = header(width, height, &self.title);
        for (k, panel) in self.panels.iter().enumerate() {
            draw_panel(&mut out, panel, PANEL_W * k as f64, TITLE_H);
        }
        draw_legend(&mut out, &names, TITLE_H + PANEL_H + 4.0, width);
        out.push_str("</svg>\n");
        out
    }
}

/// A polar chart of r against an angle in degrees (0° along +x, counter-clockwise).
#[derive(Debug, Clone, PartialEq)]
pub struct Polar {
    /// Figure title.
    pub title: String,
    /// What the radius is, with unit.
    pub r_label: String,
    /// Series of (angle in degrees, radius).
    pub series: Vec<Series>,
}

/// Directions (degrees) of the rays along which a polar chart's radial labels may be written,
/// in order of preference: each midway between two angle labels, beside the vertical axis.
/// The labels go on the first ray whose labels no curve crosses (else the one fewest cross).
const POLAR_LABEL_RAYS: [f64; 4] = [75.0, 105.0, 285.0, 255.0];

/// A radial label on the ray at `ray` degrees, at `pr` px from the centre: its anchor point,
/// text anchor and (estimated) box [x0, y0, x1, y1]. Beside the ring's point on the side of the
/// vertical axis, outside the ring (above it on an upper ray, below on a lower one).
fn radial_label(centre: [f64; 2], ray: f64, pr: f64, text: &str) -> ([f64; 2], &'static str, [f64; 4]) {
    let (s, c) = ray.to_radians().sin_cos();
    let (px, py) = (centre[0] + pr * c, centre[1] - pr * s);
    let w = 0.6 * 10.0 * text.chars().count() as f64;
    let (x, anchor, x0) = if c > 0.0 { (px - 2.0, "end", px - 2.0 - w) } else { (px + 2.0, "start", px + 2.0) };
    let y = if s > 0.0 { py - 2.0 } else { py + 8.0 };
    ([x, y], anchor, [x0, y - 8.0, x0 + w, y + 2.0])
}

/// True when the segment a-b meets the box [x0, y0, x1, y1] (Liang-Barsky clipping).
fn segment_meets_box(a: [f64; 2], b: [f64; 2], r: [f64; 4]) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-d[0], a[0] - r[0]), (d[0], r[2] - a[0]), (-d[1], a[1] - r[1]), (d[1], r[3] - a[1])] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    t0 <= t1
}

impl Polar {
    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let names = legend_names(&self.series);
        let (size, rad) = (460.0, 180.0);
        let legend_h = legend_height(&names, size);
        let (cx, cy) = (size / 2.0, TITLE_H + 20.0 + rad);
        let height = TITLE_H + 2.0 * rad + 72.0 + legend_h;
        let mut out = header(size, height, &self.title);
        let r_max =
            self.series.iter().flat_map(|s| &s.points).map(|p| p[1]).filter(|v| v.is_finite()).fold(0.0, f64::max);
        let ticks = nice_ticks(0.0, if r_max > ROUND_OFF { r_max } else { 1.0 });
        let top = *ticks.last().unwrap_or(&1.0);
        let _ = writeln!(
            out,
            r#"<g class="panel" data-polar="1" data-r="0 {}" data-center="{cx:.2} {cy:.2}" data-radius="{rad:.2}">"#,
            number(top)
        );
        let rings: Vec<(f64, String)> = ticks.iter().filter(|t| **t > 0.0).map(|t| (rad * t / top, num(*t))).collect();
        for (pr, _) in &rings {
            let _ = writeln!(out, r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{pr:.2}" fill="none" stroke="#ddd"/>"##);
        }
        for deg in (0..360).step_by(30) {
            let (s, c) = f64::to_radians(deg as f64).sin_cos();
            let (x, y) = (cx + rad * c, cy - rad * s);
            let _ = writeln!(out, r##"<line x1="{cx:.2}" y1="{cy:.2}" x2="{x:.2}" y2="{y:.2}" stroke="#ddd"/>"##);
            let (lx, ly) = (cx + (rad + 14.0) * c, cy - (rad + 14.0) * s + 4.0);
            let _ = writeln!(out, r#"<text x="{lx:.2}" y="{ly:.2}" font-size="11" text-anchor="middle">{deg}°</text>"#);
        }
        let _ = writeln!(
            out,
            r#"<text x="{cx:.2}" y="{:.2}" font-size="12" text-anchor="middle">radius: {}, angle: heading φ (°)</text>"#,
            cy + rad + 36.0,
            esc(&self.r_label)
        );
        let curves: Vec<Vec<[f64; 2]>> = self
            .series
            .iter()
            .map(|s| {
                let finite = s.points.iter().filter(|p| p[0].is_finite() && p[1].is_finite());
                finite
                    .map(|p| {
                        let (sn, cs) = p[0].to_radians().sin_cos();
                        [cx + rad * p[1] / top * cs, cy - rad * p[1] / top * sn]
                    })
                    .collect()
            })
            .collect();
        for (s, pts) in self.series.iter().zip(&curves) {
            draw_series(&mut out, s, std::slice::from_ref(pts));
        }
        // Radial labels, over the curves, on the ray whose labels the fewest curves cross. On
        // each ray a label sits 15° from the nearest angle label's direction and inside the
        // angle labels' circle, whatever its length; successive labels are a ring spacing
        // apart (≥ 18 px) vertically.
        let crossings = |ray: f64| {
            let boxes: Vec<[f64; 4]> = rings.iter().map(|(pr, t)| radial_label([cx, cy], ray, *pr, t).2).collect();
            let segments =
                curves.iter().flat_map(|c| c.windows(2).map(|w| (w[0], w[1])).chain(c.iter().map(|p| (*p, *p))));
            segments.filter(|(a, b)| boxes.iter().any(|r| segment_meets_box(*a, *b, *r))).count()
        };
        let ray = POLAR_LABEL_RAYS.into_iter().min_by_key(|r| crossings(*r)).unwrap_or(POLAR_LABEL_RAYS[0]);
        for (pr, text) in &rings {
            let (at, anchor, _) = radial_label([cx, cy], ray, *pr, text);
            let _ = writeln!(
                out,
                r##"<text x="{:.2}" y="{:.2}" font-size="10" fill="#555" text-anchor="{anchor}" stroke="white" stroke-width="3" paint-order="stroke">{text}</text>"##,
                at[0], at[1],
            );
        }
        out.push_str("</g>\n");
        draw_legend(&mut out, &names, height - legend_h, size);
        out.push_str("</svg>\n");
        out
    }
}

pub(super) fn header(width: f64, height: f64, title: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(out, "<title>{}</title>", esc(title));
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="20" font-size="15" text-anchor="middle" font-weight="bold">{}</text>"#,
        width / 2.0,
        esc(title)
    );
    out
}

/// One legend entry: a series' name, colour and style.
type LegendEntry = (String, String, Style);

/// Distinct series names with their colours and styles, in first-seen order (bands, which
/// carry no data, count as names); empty when there is only one name (nothing to tell apart).
fn legend_names<'a>(series: impl IntoIterator<Item = &'a Series>) -> Vec<LegendEntry> {
    let mut names: Vec<LegendEntry> = Vec::new();
    for s in series {
        if !names.iter().any(|(n, ..)| *n == s.name) {
            names.push((s.name.clone(), s.color.clone(), s.style));
        }
    }
    if names.len() < 2 { Vec::new() } else { names }
}

/// The legend's height: its rows, and a margin (none without a legend).
fn legend_height(names: &[LegendEntry], width: f64) -> f64 {
    if names.is_empty() { 0.0 } else { LEGEND_ROW * names.len().div_ceil(legend_columns(names, width)) as f64 + 8.0 }
}

/// Legend entries per row: at most four, fewer when the longest name would not fit (about
/// 7 px per character at 12 px, after a 28 px sample line).
fn legend_columns(names: &[LegendEntry], width: f64) -> usize {
    let longest = names.iter().map(|(n, ..)| n.chars().count()).max().unwrap_or(0) as f64;
    ((width - 10.0) / (longest * 7.0 + 40.0)).floor().clamp(1.0, 4.0) as usize
}

fn draw_legend(out: &mut String, names: &[LegendEntry], top: f64, width: f64) {
    if names.is_empty() {
        return;
    }
    out.push_str("<g class=\"legend\">\n");
    let cols = legend_columns(names, width);
    let col = width / cols as f64;
    for (k, (name, color, style)) in names.iter().enumerate() {
        let (x, y) = (10.0 + col * (k % cols) as f64, top + LEGEND_ROW * (k / cols) as f64 + 12.0);
        // The sample looks like the series: a dot, a ring, a dashed or a solid line.
        let sample = match style {
            Style::Markers => format!(r#"<circle cx="{:.1}" cy="{:.1}" r="3.2" fill="{color}"/>"#, x + 11.0, y - 4.0),
            Style::Hollow => format!(
                r#"<circle cx="{:.1}" cy="{:.1}" r="4.5" fill="white" stroke="{color}" stroke-width="1.6"/>"#,
                x + 11.0,
                y - 4.0
            ),
            _ => format!(
                r#"<line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{color}" stroke-width="3"{}/>"#,
                y - 4.0,
                x + 22.0,
                y - 4.0,
                if *style == Style::Dashed { r#" stroke-dasharray="4 3""# } else { "" }
            ),
        };
        let _ = writeln!(out, r#"{sample}<text x="{:.1}" y="{:.1}" font-size="12">{}</text>"#, x + 28.0, y, esc(name));
    }
    out.push_str("</g>\n");
}

/// Data of magnitude below this are round-off (a slip of 1e-16 m/s where there is none): an
/// axis over such data spans [-1, 1] about zero rather than magnifying the noise.
pub const ROUND_OFF: f64 = 1e-12;

/// Data range of one axis with 5 % padding; a flat, empty or round-off range gets a unit width.
fn range(values: impl Iterator<Item = f64>) -> [f64; 2] {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    if lo > hi || lo.abs().max(hi.abs()) < ROUND_OFF {
        return [-1.0, 1.0];
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        return [lo - pad, hi + pad];
    }
    [lo - 0.05 * span, hi + 0.05 * span]
}

fn draw_panel(out: &mut String, panel: &Panel, left: f64, top: f64) {
    let (bx, by) = (left + MARGIN_L, top + MARGIN_T);
    let (bw, bh) = (PANEL_W - MARGIN_L - MARGIN_R, PANEL_H - MARGIN_T - MARGIN_B);
    let pts = || panel.series.iter().flat_map(|s| &s.points);
    let circle = panel.circle.unwrap_or(0.0);
    let noted = |axis: usize| panel.notes.iter().map(move |n| n.at[axis]);
    let mut xr = panel.x_range.unwrap_or_else(|| range(pts().map(|p| p[0]).chain([-circle, circle]).chain(noted(0))));
    let mut yr = range(pts().map(|p| p[1]).chain([-circle, circle]).chain(noted(1)));
    if panel.equal_aspect {
        // Same data units per pixel on both axes: widen the tighter one about its centre.
        let scale = ((xr[1] - xr[0]) / bw).max((yr[1] - yr[0]) / bh);
        let widen = |r: [f64; 2], px: f64| {
            let c = 0.5 * (r[0] + r[1]);
            [c - 0.5 * scale * px, c + 0.5 * scale * px]
        };
        (xr, yr) = (widen(xr, bw), widen(yr, bh));
    }
    let non_negative = |axis: usize| pts().all(|p| !p[axis].is_finite() || p[axis] >= 0.0);
    // Headings get ticks every 60°.
    let xt = if panel.x_range == Some([0.0, 360.0]) {
        (0..=6).map(|k| 60.0 * k as f64).collect()
    } else {
        nice_ticks(xr[0], xr[1])
    };
    let yt = nice_ticks(yr[0], yr[1]);
    if !panel.equal_aspect {
        // Snap the axes to the outer ticks, so the ticks frame the data; non-negative data
        // (evaluation counts, slip speeds, costs) start at 0.
        if panel.x_range.is_none() {
            xr = [xt[0].min(xr[0]), xt[xt.len() - 1].max(xr[1])];
            if non_negative(0) {
                xr[0] = xr[0].max(0.0);
            }
        }
        yr = [yt[0].min(yr[0]), yt[yt.len() - 1].max(yr[1])];
        if non_negative(1) {
            yr[0] = yr[0].max(0.0);
        }
    }
    let map =
        |p: &[f64; 2]| [bx + (p[0] - xr[0]) / (xr[1] - xr[0]) * bw, by + bh - (p[1] - yr[0]) / (yr[1] - yr[0]) * bh];
    let _ = writeln!(
        out,
        r#"<g class="panel" data-x="{} {}" data-y="{} {}" data-box="{bx:.2} {by:.2} {bw:.2} {bh:.2}">"#,
        number(xr[0]),
        number(xr[1]),
        number(yr[0]),
        number(yr[1])
    );
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">{}</text>"#,
        bx + bw / 2.0,
        by - 8.0,
        esc(&panel.title)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{bx:.2}" y="{by:.2}" width="{bw:.2}" height="{bh:.2}" fill="none" stroke="#444"/>"##
    );
    for t in xt.iter().filter(|t| **t >= xr[0] && **t <= xr[1]) {
        let x = map(&[*t, yr[0]])[0];
        let _ = writeln!(
            out,
            r##"<line x1="{x:.2}" y1="{by:.2}" x2="{x:.2}" y2="{:.2}" stroke="#eee"/><text x="{x:.2}" y="{:.2}" font-size="10" text-anchor="middle">{}</text>"##,
            by + bh,
            by + bh + 13.0,
            num(*t)
        );
    }
    let named: Vec<(f64, String)> = match &panel.y_ticks {
        Some(ticks) => ticks.clone(),
        None => yt.iter().map(|t| (*t, num(*t))).collect(),
    };
    for (t, label) in named.iter().filter(|(t, _)| *t >= yr[0] && *t <= yr[1]) {
        let y = map(&[xr[0], *t])[1];
        let _ = writeln!(
            out,
            r##"<line x1="{bx:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#eee"/><text x="{:.2}" y="{:.2}" font-size="10" text-anchor="end">{}</text>"##,
            bx + bw,
            bx - 4.0,
            y + 3.0,
            esc(label)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
        bx + bw / 2.0,
        by + bh + 32.0,
        esc(&panel.x_label)
    );
    let (lx, ly) = (left + 14.0, by + bh / 2.0);
    let _ = writeln!(
        out,
        r#"<text x="{lx:.1}" y="{ly:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"#,
        esc(&panel.y_label)
    );
    if let Some(r) = panel.circle {
        let c = map(&[0.0, 0.0]);
        let pr = r / (xr[1] - xr[0]) * bw;
        let _ =
            writeln!(out, r##"<circle cx="{:.2}" cy="{:.2}" r="{pr:.2}" fill="#f4f4f4" stroke="#888"/>"##, c[0], c[1]);
    }
    for s in panel.series.iter().filter(|s| s.style == Style::Band) {
        let _ = writeln!(out, r#"<g class="series" data-name="{}" data-style="Band">"#, esc(&s.name));
        for pair in s.points.chunks_exact(2) {
            let (x0, x1) = (map(&[pair[0][0], yr[0]])[0], map(&[pair[1][0], yr[0]])[0]);
            let _ = writeln!(
                out,
                r#"<rect x="{:.2}" y="{by:.2}" width="{:.2}" height="{bh:.2}" fill="{}" opacity="0.35"/>"#,
                x0.min(x1),
                (x1 - x0).abs(),
                s.color
            );
        }
        out.push_str("</g>\n");
    }
    for s in panel.series.iter().filter(|s| s.style != Style::Band) {
        // Split lines at non-finite points; keep every finite point.
        let mut runs: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
        for p in &s.points {
            if p[0].is_finite() && p[1].is_finite() {
                runs.last_mut().unwrap().push(map(p));
            } else if !runs.last().unwrap().is_empty() {
                runs.push(Vec::new());
            }
        }
        draw_series(out, s, &runs);
    }
    for n in &panel.notes {
        let p = map(&n.at);
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{:.2}" font-size="12" text-anchor="middle">{}</text>"#,
            p[0],
            p[1] + 4.0,
            esc(&n.text)
        );
    }
    out.push_str("</g>\n");
}

fn draw_series(out: &mut String, s: &Series, runs: &[Vec<[f64; 2]>]) {
    let _ = writeln!(out, r#"<g class="series" data-name="{}" data-style="{:?}">"#, esc(&s.name), s.style);
    for run in runs.iter().filter(|r| !r.is_empty()) {
        match s.style {
            Style::Line => {
                let pts: Vec<String> = run.iter().map(|p| format!("{:.2},{:.2}", p[0], p[1])).collect();
                let _ = writeln!(
                    out,
                    r#"<polyline fill="none" stroke="{}" stroke-width="1.6" points="{}"/>"#,
                    s.color,
                    pts.join(" ")
                );
            }
            Style::Markers => {
                for p in run {
                    let _ = writeln!(out, r#"<circle cx="{:.2}" cy="{:.2}" r="3.2" fill="{}"/>"#, p[0], p[1], s.color);
                }
            }
            Style::Hollow => {
                for p in run {
                    let _ = writeln!(
                        out,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="4.5" fill="none" stroke="{}" stroke-width="1.6"/>"#,
                        p[0], p[1], s.color
                    );
                }
            }
            Style::Band => {}
            Style::Segments | Style::Dashed | Style::Bars => {
                let width = if s.style == Style::Bars { 10.0 } else { 2.4 };
                let dash = if s.style == Style::Dashed { r#" stroke-dasharray="4 3""# } else { "" };
                for pair in run.chunks_exact(2) {
                    let _ = writeln!(
                        out,
                        r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="{width}"{dash}/>"#,
                        pair[0][0], pair[0][1], pair[1][0], pair[1][1], s.color
                    );
                }
            }
        }
    }
    out.push_str("</g>\n");
}

/// Tick values 1, 2 or 5 × 10^k apart covering [lo, hi] (about five of them).
pub fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).abs().max(1e-300);
    let raw = span / 5.0;
    let e = raw.log10().floor() as i32;
    let mag = 10f64.powi(e);
    let mult = [1.0, 2.0, 5.0, 10.0].into_iter().find(|m| m * mag >= raw).unwrap_or(10.0);
    let step = mult * mag;
    let first = (lo / step).floor() as i64;
    let last = (hi / step).ceil() as i64;
    // k·mult·10^e, dividing by 10^−e for e < 0 so that e.g. 0.6 is the nearest double.
    let value = |k: i64| if e >= 0 { k as f64 * mult * mag } else { k as f64 * mult / 10f64.powi(-e) };
    (first..=last).take(50).map(value).map(|v| v + 0.0).collect()
}

/// A number for a label: up to 4 significant digits, no trailing zeros, no −0.
pub(super) fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" { "0".into() } else { s }
}

/// Escapes text for XML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(nice_ticks(0.0, 360.0), vec![0.0, 100.0, 200.0, 300.0, 400.0]);
        assert_eq!(nice_ticks(-0.42, 0.42), vec![-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6]);
        let t = nice_ticks(0.0293, 0.1686);
        assert!(t[0] <= 0.0293 && *t.last().unwrap() >= 0.1686 && t.len() <= 12, "{t:?}");
    }

    #[test]
    fn labels_have_no_trailing_zeros_or_negative_zero() {
        assert_eq!(num(0.2), "0.2");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(100.0), "100");
        assert_eq!(num(0.000125), "0.000125");
    }

    /// The `<text>` elements of an SVG: (x, y, font size, anchor, text).
    fn texts(svg: &str) -> Vec<(f64, f64, f64, String, String)> {
        let attr = |tag: &str, name: &str| -> Option<String> {
            let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
            Some(tag[start..start + tag[start..].find('"')?].to_string())
        };
        svg.split("<text")
            .skip(1)
            .map(|t| {
                let (tag, rest) = t.split_once('>').unwrap();
                let f = |n: &str| attr(tag, n).map_or(0.0, |v| v.parse().unwrap());
                let anchor = attr(tag, "text-anchor").unwrap_or_else(|| "start".into());
                (f("x"), f("y"), f("font-size"), anchor, rest.split('<').next().unwrap().to_string())
            })
            .collect()
    }

    /// A generous box of a label: 0.6 em a character, from 0.8 em above the baseline to 0.2 em
    /// below (digits and `°` are narrower than 0.6 em in any sans-serif font).
    fn label_box(x: f64, y: f64, size: f64, anchor: &str, text: &str) -> [f64; 4] {
        let w = 0.6 * size * text.chars().count() as f64;
        let x0 = match anchor {
            "end" => x - w,
            "middle" => x - w / 2.0,
            _ => x,
        };
        [x0, y - 0.8 * size, x0 + w, y + 0.2 * size]
    }

    /// The polylines of an SVG, in pixels.
    fn polylines(svg: &str) -> Vec<Vec<[f64; 2]>> {
        svg.split("<polyline")
            .skip(1)
            .map(|t| {
                let pts = t.split("points=\"").nth(1).unwrap().split('"').next().unwrap();
                pts.split(' ')
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        [x.parse().unwrap(), y.parse().unwrap()]
                    })
                    .collect()
            })
            .collect()
    }

    /// Three-lobed curves turned by every 10°: the labels cross the curves in at most a few of
    /// the cases, far fewer than on the fixed 75° ray of before, and go on both sides.
    #[test]
    fn polar_radial_labels_stay_clear_of_the_curves() {
        let mut rays = std::collections::BTreeSet::new();
        let (mut crossed, mut crossed_at_75, mut cases) = (0, 0, 0);
        for r_max in [0.0125, 0.3420, 0.5, 7.7] {
            for phase in (0..120).step_by(10) {
                let f = |d: f64| r_max * (0.75 + 0.25 * (3.0 * (d - phase as f64)).to_radians().cos());
                let points = (0..=360).map(|d| [d as f64, f(d as f64)]).collect();
                let polar = Polar {
                    title: "t".into(),
                    r_label: "r".into(),
                    series: vec![Series::line("a", PALETTE[0], points)],
                };
                let svg = polar.to_svg();
                let labels: Vec<_> = texts(&svg).into_iter().filter(|t| t.2 == 10.0).collect();
                let boxes: Vec<[f64; 4]> =
                    labels.iter().map(|(x, y, s, a, text)| label_box(*x, *y, *s, a, text)).collect();
                rays.insert(labels[0].3.clone());
                let centre: Vec<f64> = svg
                    .split("data-center=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .split(' ')
                    .map(|v| v.parse().unwrap())
                    .collect();
                let rings: Vec<(f64, String)> = svg
                    .split("<circle")
                    .skip(1)
                    .filter(|c| c.contains("stroke=\"#ddd\""))
                    .map(|c| c.split("r=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap())
                    .zip(labels.iter().map(|l| l.4.clone()))
                    .collect();
                let at_75: Vec<[f64; 4]> =
                    rings.iter().map(|(pr, t)| radial_label([centre[0], centre[1]], 75.0, *pr, t).2).collect();
                let line = &polylines(&svg)[0];
                let meets =
                    |b: &[[f64; 4]]| line.windows(2).any(|w| b.iter().any(|r| segment_meets_box(w[0], w[1], *r)));
                crossed += usize::from(meets(&boxes));
                crossed_at_75 += usize::from(meets(&at_75));
                cases += 1;
            }
        }
        assert!(
            crossed * 4 <= cases && crossed * 3 <= crossed_at_75,
            "{crossed} of {cases} crossed ({crossed_at_75} at 75°)"
        );
        assert_eq!(rays.len(), 2, "labels on the right and on the left of the vertical axis: {rays:?}");
    }

    #[test]
    fn polar_radial_labels_never_touch_the_angle_labels_or_each_other() {
        for r_max in [1e-6, 3.3e-5, 0.0125, 0.3420, 0.42, 0.5, 1.0, 7.7, 123.4, 98_765.4, 1.23e7] {
            let points = (0..360).map(|d| [d as f64, r_max * (0.75 + 0.25 * (3.0 * (d as f64).to_radians()).cos())]);
            let polar = Polar {
                title: "t".into(),
                r_label: "r".into(),
                series: vec![Series::line("a", PALETTE[0], points.collect())],
            };
            let svg = polar.to_svg();
            // The outer ring covers the data.
            let top: f64 = svg.split("data-r=\"0 ").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
            assert!(top >= r_max, "{r_max}: outer ring {top}");
            let all = texts(&svg);
            let boxes = |size: f64| -> Vec<([f64; 4], String)> {
                all.iter()
                    .filter(|t| t.2 == size)
                    .map(|(x, y, s, a, text)| (label_box(*x, *y, *s, a, text), text.clone()))
                    .collect()
            };
            let (radial, angles) = (boxes(10.0), boxes(11.0));
            assert!(
                radial.len() >= 2 && angles.len() == 12,
                "{r_max}: {} radial, {} angle labels",
                radial.len(),
                angles.len()
            );
            let apart = |a: &[f64; 4], b: &[f64; 4]| a[2] <= b[0] || b[2] <= a[0] || a[3] <= b[1] || b[3] <= a[1];
            for (k, (r, rt)) in radial.iter().enumerate() {
                assert!(r[0] >= 0.0 && r[1] >= 0.0, "{r_max}: {rt} inside the figure");
                for (a, at) in &angles {
                    assert!(apart(r, a), "{r_max}: radial label {rt} {r:?} touches angle label {at} {a:?}");
                }
                for (q, qt) in &radial[k + 1..] {
                    assert!(apart(r, q), "{r_max}: radial labels {rt} and {qt} touch");
                }
            }
        }
    }
}
