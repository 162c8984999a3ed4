//! Landscape maps as documents (docs/json.md, "map"): `map.json`, `map.csv`, and `map.svg`, a
//! heat map of the objective with contour lines, a colour scale, the infeasible cells hatched
//! and named by the constraint they violate, the best cell and the runners-up marked; and the
//! 1-D slice of one parameter as a line figure.

use crate::geometry::reported_degrees;
use std::fmt::Write as _;

use serde::Serialize;

use super::csv::number;
use super::svg::{Figure, PALETTE, Panel, Series, Style, esc, header, nice_ticks, num};
use crate::design::{Design, Objective};
use crate::landscape::{Axis, Cell, Index, Map, Slice, parameters, violated};
use crate::names::Keyword;

/// The objective's name and unit, for a colour scale or an axis: slip ratios are slip speed
/// over commanded speed (1), the condition number σ_max/σ_min (1).
pub fn objective_label(design: &Design) -> String {
    let robust = if design.robust.is_some() { "robust " } else { "" };
    let unit = match design.objective {
        Objective::Condition => "σ_max/σ_min, 1",
        _ => "slip speed / commanded speed, 1",
    };
    format!("{robust}{} ({unit})", design.objective.name())
}

/// The free parameters other than `except` (indices) at their held values: `tilt = 0°,
/// azimuth = 30°`, or `no other free parameter`.
pub fn held(design: &Design, through: &[f64], except: &[usize]) -> String {
    let list: Vec<String> = parameters(design)
        .iter()
        .filter(|p| !except.contains(&p.index))
        .map(|p| format!("{} = {}°", p.name, num(through[p.index].to_degrees())))
        .collect();
    if list.is_empty() { "no other free parameter".into() } else { list.join(", ") }
}

/// An axis in degrees.
#[derive(Debug, Clone, Serialize)]
pub struct AxisJson {
    /// The parameter's name (`elevation`, `rollers[0].tilt`).
    pub name: String,
    /// The grid values (degrees).
    pub values: Vec<f64>,
}

impl AxisJson {
    fn of(axis: &Axis) -> Self {
        AxisJson {
            name: axis.parameter.name.clone(),
            values: axis.values.iter().map(|v| reported_degrees(*v)).collect(),
        }
    }
}

/// One marked grid point.
#[derive(Debug, Clone, Serialize)]
pub struct PointJson {
    /// Column and row of the cell.
    pub i: usize,
    pub j: usize,
    /// Its parameter values (degrees).
    pub x: f64,
    pub y: f64,
    /// Its objective.
    pub objective: f64,
}

/// A held parameter.
#[derive(Debug, Clone, Serialize)]
pub struct HeldJson {
    /// Its name.
    pub name: String,
    /// Its value (degrees).
    pub value: f64,
}

/// `map.json` (docs/json.md, "map").
#[derive(Debug, Clone, Serialize)]
pub struct MapJson {
    /// Across: `objective[j][i]` is at `x.values[i]`.
    pub x: AxisJson,
    /// Up: row `j` is at `y.values[j]`.
    pub y: AxisJson,
    /// The objective's name (`peak-slip`, `condition`).
    pub objective_name: &'static str,
    /// Its name and unit as the colour scale says them.
    pub unit: String,
    /// The objective per cell (`null` where it is infinite: a failed solve, rank < 3).
    pub objective: Vec<Vec<Option<f64>>>,
    /// Every constraint holds (what `optimize` accepts).
    pub feasible: Vec<Vec<bool>>,
    /// The first constraint an infeasible cell violates (`null` where feasible).
    pub violated: Vec<Vec<Option<&'static str>>>,
    /// The feasible cell of least objective (`null`: none is feasible).
    pub best: Option<PointJson>,
    /// Up to three other feasible local minima, lowest first.
    pub runners_up: Vec<PointJson>,
    /// The other free parameters at their held values.
    pub held: Vec<HeldJson>,
}

/// How many runners-up a map marks.
pub const RUNNERS_UP: usize = 3;

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn point(map: &Map, k: Index) -> PointJson {
    let (i, j) = k;
    PointJson {
        i,
        j,
        x: reported_degrees(map.x.values[i]),
        y: reported_degrees(map.y.values[j]),
        objective: map.at(k).objective,
    }
}

/// The parameters held at `through`, except `except`.
fn held_json(design: &Design, through: &[f64], except: &[usize]) -> Vec<HeldJson> {
    parameters(design)
        .into_iter()
        .filter(|p| !except.contains(&p.index))
        .map(|p| HeldJson { value: reported_degrees(through[p.index]), name: p.name })
        .collect()
}

/// The map's JSON document.
pub fn map_json(design: &Design, map: &Map) -> MapJson {
    let rows = |f: &dyn Fn(&Cell) -> _| map.cells.iter().map(|r| r.iter().map(f).collect()).collect();
    MapJson {
        x: AxisJson::of(&map.x),
        y: AxisJson::of(&map.y),
        objective_name: design.objective.name(),
        unit: objective_label(design),
        objective: map.cells.iter().map(|r| r.iter().map(|c| finite(c.objective)).collect()).collect(),
        feasible: rows(&|c| c.feasible),
        violated: map.cells.iter().map(|r| r.iter().map(|c| c.violated.map(|v| v.name())).collect()).collect(),
        best: map.best().map(|k| point(map, k)),
        runners_up: map.runners_up(RUNNERS_UP).into_iter().map(|k| point(map, k)).collect(),
        held: held_json(design, &map.through, &[map.x.parameter.index, map.y.parameter.index]),
    }
}

/// `map.csv`: one row per cell (x, y in degrees, objective, feasible, violated constraint).
pub fn map_csv(map: &Map) -> String {
    let mut out = format!("{},{},objective,feasible,violated\n", map.x.parameter.name, map.y.parameter.name);
    for k in map.indices() {
        let c = map.at(k);
        let value = finite(c.objective).map_or(String::new(), number);
        let _ = writeln!(
            out,
            "{},{},{value},{},{}",
            number(reported_degrees(map.x.values[k.0])),
            number(reported_degrees(map.y.values[k.1])),
            c.feasible,
            c.violated.map_or("", |v| v.name())
        );
    }
    out
}

/// `slice.csv`: one row per value (degrees, objective, feasible, violated constraint).
pub fn slice_csv(slice: &Slice) -> String {
    let mut out = format!("{},objective,feasible,violated\n", slice.axis.parameter.name);
    for (v, c) in slice.axis.values.iter().zip(&slice.cells) {
        let value = finite(c.objective).map_or(String::new(), number);
        let _ = writeln!(
            out,
            "{},{value},{},{}",
            number(reported_degrees(*v)),
            c.feasible,
            c.violated.map_or("", |v| v.name())
        );
    }
    out
}

/// The 1-D slice: the objective of the feasible values against the parameter (degrees), the
/// infeasible stretches shaded and named.
pub fn slice_figure(design: &Design, slice: &Slice) -> Figure {
    let xs: Vec<f64> = slice.axis.values.iter().map(|v| reported_degrees(*v)).collect();
    let line: Vec<[f64; 2]> = xs
        .iter()
        .zip(&slice.cells)
        .map(|(x, c)| [*x, if c.feasible && c.objective.is_finite() { c.objective } else { f64::NAN }])
        .collect();
    let mut series = vec![Series::line(design.objective.name(), PALETTE[2], line)];
    let names: Vec<&str> = violated(slice.cells.iter()).iter().map(|c| c.name()).collect();
    let mut band = Vec::new();
    for (k, c) in slice.cells.iter().enumerate() {
        if !c.feasible {
            let half = |a: usize, b: usize| 0.5 * (xs[a] + xs[b]);
            let lo = if k == 0 { xs[0] } else { half(k - 1, k) };
            let hi = if k + 1 == xs.len() { xs[k] } else { half(k, k + 1) };
            band.extend([[lo, f64::NAN], [hi, f64::NAN]]);
        }
    }
    if !band.is_empty() {
        let label = format!("infeasible: {}", if names.is_empty() { "tolerance box".into() } else { names.join(", ") });
        series.push(Series::line(&label, "#bbbbbb", band).styled(Style::Band));
    }
    let name = &slice.axis.parameter.name;
    let panel = Panel {
        title: held(design, &slice.through, &[slice.axis.parameter.index]),
        x_label: format!("{name} (°)"),
        y_label: objective_label(design),
        series,
        x_range: Some([xs[0], xs[xs.len() - 1]]).filter(|r| r[1] > r[0]),
        ..Panel::default()
    };
    Figure { title: format!("{} along {name}", design.objective.name()), panels: vec![panel] }
}

/// Viridis at five stops, low (dark) to high (yellow).
const RAMP: [[f64; 3]; 5] =
    [[68.0, 1.0, 84.0], [59.0, 82.0, 139.0], [33.0, 145.0, 140.0], [94.0, 201.0, 98.0], [253.0, 231.0, 37.0]];

/// Colour levels of the heat map (cells of one level in a row are drawn as one rectangle).
const LEVELS: usize = 64;

/// The colour of level `k` of [`LEVELS`].
fn colour(k: usize) -> String {
    let t = k as f64 / (LEVELS - 1) as f64 * (RAMP.len() - 1) as f64;
    let (a, f) = ((t.floor() as usize).min(RAMP.len() - 2), t - t.floor().min((RAMP.len() - 2) as f64));
    let c: Vec<u8> = (0..3).map(|m| (RAMP[a][m] + f * (RAMP[a + 1][m] - RAMP[a][m])).round() as u8).collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// Pixel geometry of the plot box: data (degrees) → pixels, cells centred on their values.
struct Frame {
    bx: f64,
    by: f64,
    bw: f64,
    bh: f64,
    xr: [f64; 2],
    yr: [f64; 2],
}

/// An axis's drawn range (degrees): its values widened by half a step at each end.
fn drawn_range(axis: &Axis) -> [f64; 2] {
    let v: Vec<f64> = axis.values.iter().map(|x| x.to_degrees()).collect();
    let half = if v.len() > 1 { 0.5 * (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64 } else { 0.5 };
    [v[0] - half, v[v.len() - 1] + half]
}

impl Frame {
    fn px(&self, x: f64) -> f64 {
        self.bx + (x - self.xr[0]) / (self.xr[1] - self.xr[0]) * self.bw
    }
    fn py(&self, y: f64) -> f64 {
        self.by + self.bh - (y - self.yr[0]) / (self.yr[1] - self.yr[0]) * self.bh
    }
    /// The pixel centre of cell (i, j).
    fn centre(&self, map: &Map, (i, j): Index) -> (f64, f64) {
        (self.px(map.x.values[i].to_degrees()), self.py(map.y.values[j].to_degrees()))
    }
}

/// The colour scale's range: the finite objectives of the feasible cells (of every cell when
/// none is feasible).
fn scale(map: &Map) -> Option<[f64; 2]> {
    let over = |feasible_only: bool| {
        let values = map.cells.iter().flatten().filter(|c| c.feasible || !feasible_only).map(|c| c.objective);
        let (lo, hi) =
            values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        (lo <= hi).then_some([lo, hi])
    };
    over(true).or_else(|| over(false)).map(|[lo, hi]| if hi > lo { [lo, hi] } else { [lo - 0.5, hi + 0.5] })
}

/// The colour level of a value (`None`: infinite).
fn level(v: f64, [lo, hi]: [f64; 2]) -> Option<usize> {
    v.is_finite().then(|| (((v - lo) / (hi - lo)).clamp(0.0, 1.0) * (LEVELS - 1) as f64).round() as usize)
}

/// The cells, row by row, as runs of one colour (infeasible: grey and hatched).
fn draw_cells(out: &mut String, map: &Map, f: &Frame, range: [f64; 2]) {
    let nx = map.x.values.len();
    let (cw, ch) = (f.bw / nx as f64, f.bh / map.y.values.len() as f64);
    out.push_str("<g class=\"cells\" shape-rendering=\"crispEdges\">\n");
    for (j, row) in map.cells.iter().enumerate() {
        let fill = |c: &Cell| match (c.feasible, level(c.objective, range)) {
            (true, Some(k)) => colour(k),
            _ => "url(#infeasible)".to_string(),
        };
        let mut i = 0;
        while i < nx {
            let this = fill(&row[i]);
            let start = i;
            while i < nx && fill(&row[i]) == this {
                i += 1;
            }
            let y = f.by + f.bh - ch * (j + 1) as f64;
            let _ = writeln!(
                out,
                r#"<rect x="{:.2}" y="{y:.2}" width="{:.2}" height="{:.2}" fill="{this}"/>"#,
                f.bx + cw * start as f64,
                cw * (i - start) as f64 + 0.01,
                ch + 0.01
            );
        }
    }
    out.push_str("</g>\n");
}

/// Contour lines of the feasible, finite objective at the colour scale's ticks (marching
/// squares over the cell centres, linear along each edge).
fn draw_contours(out: &mut String, map: &Map, f: &Frame, ticks: &[f64]) {
    let value = |i: usize, j: usize| {
        let c = &map.cells[j][i];
        if c.feasible && c.objective.is_finite() { c.objective } else { f64::NAN }
    };
    let (nx, ny) = (map.x.values.len(), map.y.values.len());
    out.push_str("<g class=\"contours\" fill=\"none\" stroke=\"white\" stroke-opacity=\"0.8\" stroke-width=\"0.8\">\n");
    for &level in ticks {
        let mut d = String::new();
        for j in 0..ny.saturating_sub(1) {
            for i in 0..nx.saturating_sub(1) {
                let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                let v: Vec<f64> = corners.iter().map(|&(a, b)| value(a, b)).collect();
                if v.iter().any(|x| x.is_nan()) {
                    continue;
                }
                let mut cross = Vec::new();
                for e in 0..4 {
                    let (a, b) = (e, (e + 1) % 4);
                    if (v[a] < level) != (v[b] < level) {
                        let t = (level - v[a]) / (v[b] - v[a]);
                        let (pa, pb) = (f.centre(map, corners[a]), f.centre(map, corners[b]));
                        cross.push((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)));
                    }
                }
                for pair in cross.chunks_exact(2) {
                    let _ = write!(d, "M{:.1} {:.1}L{:.1} {:.1}", pair[0].0, pair[0].1, pair[1].0, pair[1].1);
                }
            }
        }
        if !d.is_empty() {
            let _ = writeln!(out, r#"<path data-level="{}" d="{d}"/>"#, number(level));
        }
    }
    out.push_str("</g>\n");
}

/// The contour levels: the colour scale's ticks and the values halfway between them, inside
/// the range.
fn contour_levels(range: [f64; 2]) -> Vec<f64> {
    let ticks = nice_ticks(range[0], range[1]);
    let halves = ticks.windows(2).map(|w| 0.5 * (w[0] + w[1]));
    let mut levels: Vec<f64> = ticks.iter().copied().chain(halves).filter(|t| *t > range[0] && *t < range[1]).collect();
    levels.sort_by(f64::total_cmp);
    levels
}

/// Ticks and labels of both axes, and the frame.
fn draw_axes(out: &mut String, map: &Map, f: &Frame) {
    let _ = writeln!(
        out,
        r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="#333"/>"##,
        f.bx, f.by, f.bw, f.bh
    );
    for t in nice_ticks(f.xr[0], f.xr[1]).into_iter().filter(|t| (f.xr[0]..=f.xr[1]).contains(t)) {
        let x = f.px(t);
        let _ = writeln!(
            out,
            r##"<line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" stroke="#333"/><text x="{x:.2}" y="{:.2}" font-size="11" text-anchor="middle">{}</text>"##,
            f.by + f.bh,
            f.by + f.bh + 5.0,
            f.by + f.bh + 17.0,
            num(t)
        );
    }
    for t in nice_ticks(f.yr[0], f.yr[1]).into_iter().filter(|t| (f.yr[0]..=f.yr[1]).contains(t)) {
        let y = f.py(t);
        let _ = writeln!(
            out,
            r##"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#333"/><text x="{:.2}" y="{:.2}" font-size="11" text-anchor="end">{}</text>"##,
            f.bx - 5.0,
            f.bx,
            f.bx - 8.0,
            y + 4.0,
            num(t)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.2}" y="{:.2}" font-size="12" text-anchor="middle">{} (°)</text>"#,
        f.bx + 0.5 * f.bw,
        f.by + f.bh + 34.0,
        esc(&map.x.parameter.name)
    );
    let (lx, ly) = (f.bx - 44.0, f.by + 0.5 * f.bh);
    let _ = writeln!(
        out,
        r#"<text x="{lx:.2}" y="{ly:.2}" font-size="12" text-anchor="middle" transform="rotate(-90 {lx:.2} {ly:.2})">{} (°)</text>"#,
        esc(&map.y.parameter.name)
    );
}

/// The colour scale right of the map: the ramp, its ticks with values, and the unit.
fn draw_scale(out: &mut String, f: &Frame, range: [f64; 2], ticks: &[f64], label: &str) {
    let (x, w) = (f.bx + f.bw + 18.0, 16.0);
    let _ = writeln!(out, r#"<g class="scale" data-range="{} {}">"#, number(range[0]), number(range[1]));
    for k in 0..LEVELS {
        let h = f.bh / LEVELS as f64;
        let y = f.by + f.bh - h * (k + 1) as f64;
        let _ =
            writeln!(out, r#"<rect x="{x:.2}" y="{y:.2}" width="{w}" height="{:.2}" fill="{}"/>"#, h + 0.3, colour(k));
    }
    for &t in ticks {
        let y = f.by + f.bh - (t - range[0]) / (range[1] - range[0]) * f.bh;
        let _ = writeln!(
            out,
            r##"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#333"/><text x="{:.2}" y="{:.2}" font-size="11">{}</text>"##,
            x + w,
            x + w + 4.0,
            x + w + 6.0,
            y + 4.0,
            num(t)
        );
    }
    let (lx, ly) = (x + w + 58.0, f.by + 0.5 * f.bh);
    let _ = writeln!(
        out,
        r#"<text x="{lx:.2}" y="{ly:.2}" font-size="12" text-anchor="middle" transform="rotate(90 {lx:.2} {ly:.2})">{}</text>"#,
        esc(label)
    );
    out.push_str("</g>\n");
}

/// A star (best), a ring (runner-up) or a diamond (the point the map passes through) at (x, y).
fn marker(out: &mut String, kind: &str, (x, y): (f64, f64)) {
    let _ = match kind {
        "best" => writeln!(
            out,
            r##"<path class="best" d="M{x:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}Z" fill="#ff3030" stroke="white" stroke-width="1.2"/>"##,
            y - 8.0,
            x + 4.7,
            y + 6.5,
            x - 7.6,
            y - 2.5,
            x + 7.6,
            y - 2.5,
            x - 4.7,
            y + 6.5
        ),
        "runner-up" => writeln!(
            out,
            r##"<circle class="runner-up" cx="{x:.1}" cy="{y:.1}" r="5" fill="none" stroke="#ff3030" stroke-width="2"/>"##
        ),
        _ => writeln!(
            out,
            r##"<path class="held" d="M{x:.1} {:.1}L{:.1} {y:.1}L{x:.1} {:.1}L{:.1} {y:.1}Z" fill="white" stroke="black" stroke-width="1.2"/>"##,
            y - 6.0,
            x + 6.0,
            y + 6.0,
            x - 6.0
        ),
    };
}

/// The legend below the map: the infeasible hatch with the constraints it stands for, the
/// markers.
fn draw_legend(out: &mut String, map: &Map, top: f64, best: Option<Index>) {
    let names: Vec<&str> = map.violated().iter().map(|c| c.name()).collect();
    let any_infeasible = map.cells.iter().flatten().any(|c| !c.feasible);
    let mut x = 16.0;
    out.push_str("<g class=\"legend\">\n");
    if any_infeasible {
        let what = if names.is_empty() { "tolerance box".to_string() } else { names.join(", ") };
        let _ = writeln!(
            out,
            r##"<rect x="{x}" y="{:.1}" width="14" height="14" fill="url(#infeasible)" stroke="#333"/><text x="{:.1}" y="{:.1}" font-size="12">infeasible: {}</text>"##,
            top,
            x + 20.0,
            top + 11.5,
            esc(&what)
        );
        x += 110.0 + 7.0 * what.chars().count() as f64;
    }
    if let Some(k) = best {
        marker(out, "best", (x + 7.0, top + 7.0));
        let text = format!("best on the grid: {}", num(map.at(k).objective));
        let _ =
            writeln!(out, r#"<text x="{:.1}" y="{:.1}" font-size="12">{}</text>"#, x + 18.0, top + 11.5, esc(&text));
        x += 40.0 + 7.0 * text.chars().count() as f64;
    }
    marker(out, "runner-up", (x + 7.0, top + 7.0));
    let _ = writeln!(out, r#"<text x="{:.1}" y="{:.1}" font-size="12">runner-up</text>"#, x + 18.0, top + 11.5);
    x += 100.0;
    marker(out, "held", (x + 7.0, top + 7.0));
    let _ = writeln!(out, r#"<text x="{:.1}" y="{:.1}" font-size="12">through point</text>"#, x + 18.0, top + 11.5);
    out.push_str("</g>\n");
}

/// `map.svg`: the heat map. Its `<g class="panel">` carries the data ranges (degrees) and the
/// plot box as the report's other figures do (`data-x`, `data-y`, `data-box`), so that a page
/// can place a point on it.
pub fn map_svg(design: &Design, map: &Map) -> String {
    let (width, height) = (660.0, 590.0);
    let title = format!("{} over {} and {}", design.objective.name(), map.x.parameter.name, map.y.parameter.name);
    let f = Frame { bx: 70.0, by: 56.0, bw: 440.0, bh: 440.0, xr: drawn_range(&map.x), yr: drawn_range(&map.y) };
    let mut out = header(width, height, &title);
    let held_text = held(design, &map.through, &[map.x.parameter.index, map.y.parameter.index]);
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="40" font-size="12" text-anchor="middle">held: {}</text>"#,
        width / 2.0,
        esc(&held_text)
    );
    out.push_str(
        "<defs><pattern id=\"infeasible\" patternUnits=\"userSpaceOnUse\" width=\"6\" height=\"6\">\
<rect width=\"6\" height=\"6\" fill=\"#d0d0d0\"/><path d=\"M0 6L6 0\" stroke=\"#888\" stroke-width=\"1\"/></pattern></defs>\n",
    );
    let _ = writeln!(
        out,
        r#"<g class="panel" data-x="{} {}" data-y="{} {}" data-box="{:.2} {:.2} {:.2} {:.2}">"#,
        number(f.xr[0]),
        number(f.xr[1]),
        number(f.yr[0]),
        number(f.yr[1]),
        f.bx,
        f.by,
        f.bw,
        f.bh
    );
    let range = scale(map).unwrap_or([0.0, 1.0]);
    let ticks: Vec<f64> =
        nice_ticks(range[0], range[1]).into_iter().filter(|t| *t >= range[0] && *t <= range[1]).collect();
    draw_cells(&mut out, map, &f, range);
    draw_contours(&mut out, map, &f, &contour_levels(range));
    draw_axes(&mut out, map, &f);
    let best = map.best();
    for k in map.runners_up(RUNNERS_UP) {
        marker(&mut out, "runner-up", f.centre(map, k));
    }
    if let Some(k) = best {
        marker(&mut out, "best", f.centre(map, k));
    }
    let through =
        (f.px(map.through[map.x.parameter.index].to_degrees()), f.py(map.through[map.y.parameter.index].to_degrees()));
    marker(&mut out, "held", through);
    out.push_str("</g>\n");
    draw_scale(&mut out, &f, range, &ticks, &objective_label(design));
    draw_legend(&mut out, map, f.by + f.bh + 50.0, best);
    out.push_str("</svg>\n");
    out
}

/// `slice.json` (docs/json.md, "map"): the objective along one parameter.
#[derive(Debug, Clone, Serialize)]
pub struct SliceJson {
    /// The parameter and its values (degrees).
    pub x: AxisJson,
    /// The objective's name.
    pub objective_name: &'static str,
    /// Its name and unit.
    pub unit: String,
    /// The objective per value (`null` where infinite).
    pub objective: Vec<Option<f64>>,
    /// Every constraint holds.
    pub feasible: Vec<bool>,
    /// The first constraint violated (`null` where feasible).
    pub violated: Vec<Option<&'static str>>,
    /// The feasible value of least objective (`y` and `j` are 0).
    pub best: Option<PointJson>,
    /// The other free parameters at their held values.
    pub held: Vec<HeldJson>,
}

/// The slice's JSON document.
pub fn slice_json(design: &Design, slice: &Slice) -> SliceJson {
    let best = (0..slice.cells.len())
        .filter(|&k| slice.cells[k].feasible)
        .min_by(|&a, &b| slice.cells[a].cost.total_cmp(&slice.cells[b].cost))
        .map(|i| PointJson {
            i,
            j: 0,
            x: slice.axis.values[i].to_degrees(),
            y: 0.0,
            objective: slice.cells[i].objective,
        });
    SliceJson {
        x: AxisJson::of(&slice.axis),
        objective_name: design.objective.name(),
        unit: objective_label(design),
        objective: slice.cells.iter().map(|c| finite(c.objective)).collect(),
        feasible: slice.cells.iter().map(|c| c.feasible).collect(),
        violated: slice.cells.iter().map(|c| c.violated.map(|v| v.name())).collect(),
        best,
        held: held_json(design, &slice.through, &[slice.axis.parameter.index]),
    }
}

/// Grid points per axis of the maps in an `optimize` report.
pub const REPORT_RESOLUTION: usize = 101;

/// Grid points per axis of the report's maps under `design.robust`, where every point is
/// scored over the tolerance box (about 30 × a nominal point).
pub const ROBUST_REPORT_RESOLUTION: usize = 31;

/// Most parameters whose every pair gets a map in a report; with more, the pairs among the
/// this many with the largest sensitivities.
pub const MAPPED_PARAMETERS: usize = 4;

/// A parameter's sensitivity on its slice: the spread (max − min) of the finite, feasible
/// objective along it (0 when fewer than two values are feasible).
fn spread(slice: &Slice) -> f64 {
    let values = slice.cells.iter().filter(|c| c.feasible && c.objective.is_finite()).map(|c| c.objective);
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    if hi > lo { hi - lo } else { 0.0 }
}

/// The landscape section of an `optimize` report through the parameters `through` (the best
/// layout's): a 1-D slice per free parameter, and a map for every pair of free parameters when
/// there are at most [`MAPPED_PARAMETERS`], else for the pairs among the
/// [`MAPPED_PARAMETERS`] whose slices spread the most. Captions name the held values.
pub fn landscape_blocks(design: &Design, through: &[f64]) -> Vec<super::document::Block> {
    use super::document::Block;
    let list = parameters(design);
    if list.is_empty() {
        return Vec::new();
    }
    let n = if design.robust.is_some() { ROBUST_REPORT_RESOLUTION } else { REPORT_RESOLUTION };
    let slices: Vec<Slice> = list.iter().filter_map(|p| Slice::new(design, through, p.index, n).ok()).collect();
    let mut order: Vec<usize> = (0..slices.len()).collect();
    order.sort_by(|&a, &b| spread(&slices[b]).total_cmp(&spread(&slices[a])).then(a.cmp(&b)));
    order.truncate(MAPPED_PARAMETERS);
    order.sort_unstable();
    let mut blocks = vec![Block::Heading("Landscape through the best layout".into())];
    let how = if list.len() > MAPPED_PARAMETERS {
        format!("Maps of the {} free parameters whose slices spread the objective most, in pairs", MAPPED_PARAMETERS)
    } else {
        "Maps of every pair of free parameters".to_string()
    };
    blocks.push(Block::Text(format!(
        "{how}, {n} × {n} points over their ranges, and a slice along each; the other \
         free parameters are held at the best layout's values. `spheredrive map` draws finer maps."
    )));
    let figure = |stem: String, caption: String, svg: String| Block::Figure { stem, caption, svg };
    for (a, &x) in order.iter().enumerate() {
        for &y in &order[a + 1..] {
            let Ok(map) = Map::new(design, through, x, y, n, &|| {}) else { continue };
            let caption = format!(
                "{} over {} and {}; held: {}",
                design.objective.name(),
                list[x].name,
                list[y].name,
                held(design, through, &[x, y])
            );
            blocks.push(figure(
                format!("map-{}-{}", stem(&list[x].name), stem(&list[y].name)),
                caption,
                map_svg(design, &map),
            ));
        }
    }
    for s in &slices {
        let p = &s.axis.parameter;
        let caption =
            format!("{} along {}; held: {}", design.objective.name(), p.name, held(design, through, &[p.index]));
        blocks.push(figure(format!("slice-{}", stem(&p.name)), caption, slice_figure(design, s).to_svg()));
    }
    blocks
}

/// A parameter name as part of a file name: `rollers[0].tilt` → `rollers0-tilt`.
fn stem(name: &str) -> String {
    name.chars()
        .filter_map(|c| match c {
            '[' | ']' => None,
            '.' | ' ' => Some('-'),
            c => Some(c),
        })
        .collect()
}
