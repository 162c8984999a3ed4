//! The `tolerance` command's documents (docs/json.md, `tolerance --json`): JSON, text, and the
//! report with its figures: a histogram of the sampled peak slip, a tornado chart of the
//! sensitivities × tolerances, and the worst-case layout drawn over the nominal one.

use std::fmt::Write as _;

use serde::Serialize;

use super::document::{Block, Document, text_table};
use super::figures::sphere_view;
use super::json::{LayoutJson, ModelJson};
use super::svg::{Figure, PALETTE, Panel, Series, Style};
use crate::geometry::{Layout, reported_degrees};
use crate::metrics::Summary;
use crate::model::Model;
use crate::names::Keyword;
use crate::problem::{NamedLayout, NoLayouts, Problem};
use crate::tolerance::{
    Analysis, AnalysisError, Axis, Quantity, Sensitivity, Settings, Spread, SummarySpread, Tolerances, analyze,
    deviate, deviations,
};

/// One contact's bounds or deviations as written in JSON: angles in degrees, the weight
/// relative (0.2 = 20 %).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ContactJson {
    pub azimuth: f64,
    pub elevation: f64,
    pub tilt: f64,
    pub weight: f64,
}

/// The tolerance box as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct BoxJson {
    pub distribution: &'static str,
    pub common: bool,
    /// Relative.
    pub radius: f64,
    pub rollers: Vec<ContactJson>,
}

impl From<&Tolerances> for BoxJson {
    fn from(t: &Tolerances) -> Self {
        let rollers = (0..t.len())
            .map(|i| {
                let b = t.roller(i);
                ContactJson {
                    azimuth: reported_degrees(b.get(Quantity::Azimuth)),
                    elevation: reported_degrees(b.get(Quantity::Elevation)),
                    tilt: reported_degrees(b.get(Quantity::Tilt)),
                    weight: b.get(Quantity::Weight),
                }
            })
            .collect();
        BoxJson { distribution: t.distribution().name(), common: t.common(), radius: t.radius(), rollers }
    }
}

/// The worst case as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct WorstJson {
    /// The largest peak slip found (m/s).
    pub peak_slip: f64,
    /// Its peak slip ratio; `null` for explicit roller speeds.
    pub peak_slip_ratio: Option<f64>,
    /// The deviation of each contact that gives it.
    pub deviations: Vec<ContactJson>,
    /// The relative radius deviation.
    pub radius: f64,
    /// The deviated layout.
    pub layout: LayoutJson,
    /// Its summary.
    pub summary: Summary,
    /// Evaluations of the local search.
    pub evaluations: usize,
}

/// One sensitivity as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct SensitivityJson {
    /// 0-based contact; `null` for every contact at once (common mode) or the radius.
    pub roller: Option<usize>,
    pub quantity: &'static str,
    /// ∂(peak slip)/∂x: m/s per degree for angles, m/s per unit relative deviation.
    pub value: f64,
    /// The ± tolerance (degrees or relative).
    pub tolerance: f64,
    /// |value| × tolerance (m/s).
    pub effect: f64,
}

impl From<&Sensitivity> for SensitivityJson {
    fn from(s: &Sensitivity) -> Self {
        let per = if s.axis.quantity.is_angle() { 1f64.to_radians() } else { 1.0 };
        let tolerance = if s.axis.quantity.is_angle() { reported_degrees(s.axis.bound) } else { s.axis.bound };
        SensitivityJson {
            roller: s.axis.roller,
            quantity: s.axis.quantity.name(),
            value: s.value * per,
            tolerance,
            effect: s.effect,
        }
    }
}

/// One layout's analysis as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct CandidateJson {
    pub name: String,
    pub layout: LayoutJson,
    pub tolerances: BoxJson,
    pub nominal: Summary,
    pub distribution: SummarySpread,
    /// Samples evaluated (drawn less failed).
    pub samples: usize,
    pub failed_samples: usize,
    /// Vertices of the box visited.
    pub vertices: usize,
    pub worst_case: WorstJson,
    pub sensitivities: Vec<SensitivityJson>,
    /// What to know before trusting the sensitivities ([`Analysed::warnings`]).
    pub warnings: Vec<String>,
}

/// The `tolerance --json` document.
#[derive(Debug, Clone, Serialize)]
pub struct ToleranceJson {
    pub name: String,
    pub model: ModelJson,
    /// Samples drawn per layout.
    pub samples: usize,
    pub seed: u64,
    pub candidates: Vec<CandidateJson>,
    pub elapsed_s: f64,
}

/// One analysed layout: its name, nominal layout, box and analysis.
#[derive(Debug, Clone, Copy)]
pub struct Analysed<'a> {
    pub name: &'a str,
    pub layout: &'a Layout,
    pub tolerances: &'a Tolerances,
    pub analysis: &'a Analysis,
}

impl Analysed<'_> {
    /// What to know before trusting the analysis: the worst case far beyond the sensitivities'
    /// first-order bound ([`crate::tolerance::FirstOrderMiss`]). Empty when nothing.
    pub fn warnings(&self) -> Vec<String> {
        self.analysis.first_order_miss().map(|m| m.to_string()).into_iter().collect()
    }
}

fn contact_json(d: &crate::tolerance::RollerDeviation) -> ContactJson {
    ContactJson {
        azimuth: reported_degrees(d.azimuth),
        elevation: reported_degrees(d.elevation),
        tilt: reported_degrees(d.tilt),
        weight: d.weight,
    }
}

/// One layout's analysis as JSON.
pub fn candidate_json(a: &Analysed) -> CandidateJson {
    let w = &a.analysis.worst;
    let (devs, radius) = deviations(&a.analysis.axes, &w.point, a.layout.len());
    CandidateJson {
        name: a.name.to_string(),
        layout: a.layout.into(),
        tolerances: a.tolerances.into(),
        nominal: a.analysis.nominal.clone(),
        distribution: a.analysis.spread.clone(),
        samples: a.analysis.peaks.len(),
        failed_samples: a.analysis.failed,
        vertices: a.analysis.vertices,
        worst_case: WorstJson {
            peak_slip: w.summary.peak_slip,
            peak_slip_ratio: w.summary.peak_slip_ratio,
            deviations: devs.iter().map(contact_json).collect(),
            radius,
            layout: (&w.layout).into(),
            summary: w.summary.clone(),
            evaluations: w.evaluations,
        },
        sensitivities: a.analysis.sensitivities.iter().map(SensitivityJson::from).collect(),
        warnings: a.warnings(),
    }
}

/// The `tolerance --json` document of every analysed layout.
pub fn tolerance_json(
    name: &str,
    model: &Model,
    samples: usize,
    seed: u64,
    analysed: &[Analysed],
    elapsed_s: f64,
) -> ToleranceJson {
    ToleranceJson {
        name: name.to_string(),
        model: model.into(),
        samples,
        seed,
        candidates: analysed.iter().map(candidate_json).collect(),
        elapsed_s,
    }
}

/// A short name of an axis: `#2 elevation`, `all tilt` (common mode), `radius`.
pub fn axis_label(axis: &Axis) -> String {
    match (axis.quantity, axis.roller) {
        (Quantity::Radius, _) => "radius".into(),
        (q, Some(i)) => format!("#{} {}", i + 1, q.name()),
        (q, None) => format!("all {}", q.name()),
    }
}

/// A tolerance as written: `±1°` or `±20 %`.
fn tolerance_text(axis: &Axis) -> String {
    if axis.quantity.is_angle() {
        format!("±{}°", fmt_g(axis.bound.to_degrees()))
    } else {
        format!("±{} %", fmt_g(100.0 * axis.bound))
    }
}

/// Up to 6 significant digits, no trailing zeros.
fn fmt_g(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// One line on the box: `elevation ±1°, tilt ±2°, weight ±20 %; uniform, independent`.
pub fn box_text(t: &Tolerances) -> String {
    let axes = t.free_axes();
    let mut parts: Vec<String> = Vec::new();
    for q in [Quantity::Azimuth, Quantity::Elevation, Quantity::Tilt, Quantity::Weight, Quantity::Radius] {
        let mut bounds: Vec<&Axis> = axes.iter().filter(|a| a.quantity == q).collect();
        bounds.dedup_by(|a, b| a.bound == b.bound);
        if bounds.len() == 1 {
            parts.push(format!("{} {}", q.name(), tolerance_text(bounds[0])));
        } else if !bounds.is_empty() {
            parts.push(format!("{} per contact", q.name()));
        }
    }
    let what = if parts.is_empty() { "no tolerance".to_string() } else { parts.join(", ") };
    let mode = if t.common() { "common mode (one deviation for every contact)" } else { "independent per contact" };
    format!("{what}; {}, {mode}", t.distribution().name())
}

const SPREAD_COLUMNS: [&str; 8] = ["metric", "nominal", "mean", "p50", "p95", "p99", "max", "min"];

fn spread_rows(nominal: &Summary, s: &SummarySpread) -> Vec<Vec<String>> {
    let rows: [(&str, Option<f64>, &Option<Spread>); 7] = [
        ("peak slip (m/s)", Some(nominal.peak_slip), &s.peak_slip),
        ("mean slip (m/s)", Some(nominal.mean_slip), &s.mean_slip),
        ("rms slip (m/s)", Some(nominal.rms_slip), &s.rms_slip),
        ("peak ratio", nominal.peak_slip_ratio, &s.peak_slip_ratio),
        ("mean ratio", nominal.mean_slip_ratio, &s.mean_slip_ratio),
        ("rms ratio", nominal.rms_slip_ratio, &s.rms_slip_ratio),
        ("min speed (m/s)", Some(nominal.min_speed), &s.min_speed),
    ];
    rows.iter()
        .filter_map(|(name, nominal, spread)| {
            let sp = spread.as_ref()?;
            let f = |x: f64| format!("{x:.5}");
            Some(vec![
                name.to_string(),
                nominal.map_or("—".into(), f),
                f(sp.mean),
                f(sp.p50),
                f(sp.p95),
                f(sp.p99),
                f(sp.max),
                f(sp.min),
            ])
        })
        .collect()
}

const WORST_COLUMNS: [&str; 5] = ["contact", "δ azimuth (°)", "δ elevation (°)", "δ tilt (°)", "δ weight (%)"];

fn worst_rows(a: &Analysed) -> Vec<Vec<String>> {
    let (devs, _) = deviations(&a.analysis.axes, &a.analysis.worst.point, a.layout.len());
    devs.iter()
        .enumerate()
        .map(|(i, d)| {
            let deg = |x: f64| format!("{:+.4}", x.to_degrees());
            vec![
                (i + 1).to_string(),
                deg(d.azimuth),
                deg(d.elevation),
                deg(d.tilt),
                format!("{:+.2}", 100.0 * d.weight),
            ]
        })
        .collect()
}

const SENSITIVITY_COLUMNS: [&str; 5] = ["rank", "deviation", "∂ peak slip", "tolerance", "effect (m/s)"];

/// The ranked sensitivities (at most `max` rows).
fn sensitivity_rows(a: &Analysed, max: usize) -> Vec<Vec<String>> {
    a.analysis
        .sensitivities
        .iter()
        .take(max)
        .enumerate()
        .map(|(k, s)| {
            let j = SensitivityJson::from(s);
            let unit = if s.axis.quantity.is_angle() { "m/s per °" } else { "m/s per 1" };
            vec![
                (k + 1).to_string(),
                axis_label(&s.axis),
                format!("{:+.3e} {unit}", j.value),
                tolerance_text(&s.axis),
                format!("{:.3e}", s.effect),
            ]
        })
        .collect()
}

fn worst_line(a: &Analysed) -> String {
    let (nominal, worst) = (a.analysis.nominal.peak_slip, a.analysis.worst.summary.peak_slip);
    // A nominal slip at round-off level (a layout that does not slip) has no growth to speak of.
    let scale = worst.max(a.analysis.nominal.max_speed);
    let growth = if nominal > 1e-9 * scale {
        format!(" ({:+.2} % over nominal)", 100.0 * (worst / nominal - 1.0))
    } else {
        String::new()
    };
    let radius = deviations(&a.analysis.axes, &a.analysis.worst.point, a.layout.len()).1;
    let radius = if radius != 0.0 { format!(", radius {:+.3} %", 100.0 * radius) } else { String::new() };
    format!(
        "worst case: peak slip {worst:.5} m/s{growth}{radius}; {} samples, {} vertices, {} local-search evaluations",
        a.analysis.peaks.len(),
        a.analysis.vertices,
        a.analysis.worst.evaluations
    )
}

/// The text `tolerance` prints.
pub fn tolerance_text_report(name: &str, model: &Model, analysed: &[Analysed], elapsed_s: f64) -> String {
    let mut out = String::new();
    for a in analysed {
        let _ = writeln!(
            out,
            "== {} ({name}): tolerance analysis under {} / {}",
            a.name,
            model.slip.name(),
            model.drive.name()
        );
        let _ = writeln!(out, "   box: {}", box_text(a.tolerances));
        if a.analysis.failed > 0 {
            let _ = writeln!(out, "   {} samples failed to evaluate and are left out", a.analysis.failed);
        }
        let head: Vec<String> = SPREAD_COLUMNS.iter().map(|s| s.to_string()).collect();
        out.push_str(&indent(&text_table(&head, &spread_rows(&a.analysis.nominal, &a.analysis.spread))));
        let _ = writeln!(out, "   {}", worst_line(a));
        for w in a.warnings() {
            let _ = writeln!(out, "   warning: {w}");
        }
        let head: Vec<String> = WORST_COLUMNS.iter().map(|s| s.to_string()).collect();
        out.push_str(&indent(&text_table(&head, &worst_rows(a))));
        let _ = writeln!(out, "   sensitivities of the peak slip at the nominal layout, largest effect first:");
        let head: Vec<String> = SENSITIVITY_COLUMNS.iter().map(|s| s.to_string()).collect();
        out.push_str(&indent(&text_table(&head, &sensitivity_rows(a, 10))));
    }
    let _ = writeln!(out, "({} layouts in {elapsed_s:.3} s)", analysed.len());
    out
}

fn indent(text: &str) -> String {
    text.lines().map(|l| format!("   {l}\n")).collect()
}

/// The samples span more than this ratio (max / min): the histogram bins log10 of the peak.
pub const LOG_SPAN: f64 = 100.0;

/// A histogram of the sampled peak slip with the nominal, p95 and worst case marked; over
/// log10 of the peak slip when the samples span more than [`LOG_SPAN`].
pub fn histogram_figure(a: &Analysed) -> Figure {
    let nominal = a.analysis.nominal.peak_slip;
    let worst = a.analysis.worst.summary.peak_slip;
    let p95 = a.analysis.spread.peak_slip.map_or(nominal, |s| s.p95);
    let smallest = a.analysis.peaks.iter().copied().fold(nominal, f64::min);
    let largest = a.analysis.peaks.iter().copied().fold(worst, f64::max);
    let log = smallest > 0.0 && largest / smallest > LOG_SPAN;
    let x = |v: f64| if log { v.log10() } else { v };
    let values: Vec<f64> = a.analysis.peaks.iter().map(|p| x(*p)).collect();
    let (lo, hi) = (x(smallest), x(largest));
    let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(5, 60);
    let width = if hi > lo { (hi - lo) / bins as f64 } else { lo.abs().max(1e-9) * 0.01 };
    let mut counts = vec![0usize; bins];
    for v in &values {
        counts[(((v - lo) / width).floor() as usize).min(bins - 1)] += 1;
    }
    let mut outline = vec![[lo, 0.0]];
    for (k, c) in counts.iter().enumerate() {
        let (x0, x1) = (lo + width * k as f64, lo + width * (k + 1) as f64);
        outline.extend([[x0, *c as f64], [x1, *c as f64]]);
    }
    let end = lo + width * bins as f64;
    outline.push([end, 0.0]);
    let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
    let mark = |name: &str, color: &str, v: f64| {
        Series::line(name, color, vec![[x(v), 0.0], [x(v), top]]).styled(Style::Segments)
    };
    let pad = 0.05 * (end - lo);
    let panel = Panel {
        title: format!("{} samples", values.len()),
        x_label: if log { "log10 of the peak slip (m/s)".into() } else { "peak slip (m/s)".into() },
        y_label: "samples per bin".into(),
        series: vec![
            Series::line("samples", PALETTE[2], outline),
            mark("nominal", PALETTE[0], nominal),
            mark("p95", PALETTE[4], p95),
            mark("worst", PALETTE[1], worst),
        ],
        x_range: Some([lo - pad, end + pad]),
        ..Panel::default()
    };
    Figure { title: "Peak slip over the box".into(), panels: vec![panel] }
}

/// Bars of the tornado chart, at most this many.
pub const TORNADO_BARS: usize = 12;

/// A tornado chart: for each deviation (largest effect on top) a bar from nominal − effect
/// (at least 0) to nominal + effect, the first-order range of the peak slip across its
/// tolerance alone.
pub fn tornado_figure(a: &Analysed) -> Figure {
    let nominal = a.analysis.nominal.peak_slip;
    let shown: Vec<&Sensitivity> =
        a.analysis.sensitivities.iter().filter(|s| s.effect > 0.0).take(TORNADO_BARS).collect();
    let n = shown.len();
    let mut bars = Vec::new();
    let mut ticks = Vec::new();
    for (k, s) in shown.iter().enumerate() {
        let y = (n - k) as f64;
        // A slip speed is never negative: the bar stops at 0.
        bars.extend([[(nominal - s.effect).max(0.0), y], [nominal + s.effect, y]]);
        ticks.push((y, axis_label(&s.axis)));
    }
    let centre = vec![[nominal, 0.4], [nominal, n as f64 + 0.6]];
    let reach = shown.first().map_or(0.0, |s| s.effect).max(1e-12 * nominal.abs()).max(1e-300);
    let panel = Panel {
        title: "peak slip ± |∂P/∂x| × tolerance".into(),
        x_label: "peak slip (m/s)".into(),
        series: vec![
            Series::line("± effect", PALETTE[2], bars).styled(Style::Bars),
            Series::line("nominal", PALETTE[0], centre).styled(Style::Segments),
        ],
        x_range: Some([(nominal - 1.15 * reach).max(-0.15 * reach), nominal + 1.15 * reach]),
        y_ticks: Some(ticks),
        ..Panel::default()
    };
    Figure { title: "Sensitivity × tolerance".into(), panels: vec![panel] }
}

/// Magnifications a drawing may use: the smallest that draws the largest angular deviation
/// at 5° or more.
const MAGNIFICATIONS: [f64; 7] = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0];

/// The magnification of the worst-case drawing.
pub fn magnification(a: &Analysed) -> f64 {
    let (devs, _) = deviations(&a.analysis.axes, &a.analysis.worst.point, a.layout.len());
    let largest = devs.iter().flat_map(|d| [d.azimuth, d.elevation, d.tilt]).fold(0.0f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return 1.0;
    }
    MAGNIFICATIONS.into_iter().find(|m| m * largest >= 5f64.to_radians()).unwrap_or(100.0)
}

/// The worst-case layout (angular deviations × `magnification`) over the nominal one: top
/// and side views, contact points and roller axes.
pub fn worst_layout_figure(a: &Analysed) -> Figure {
    let m = magnification(a);
    let point: Vec<f64> = a.analysis.worst.point.iter().map(|x| x * m).collect();
    let angles_only: Vec<Axis> = a
        .analysis
        .axes
        .iter()
        .map(|ax| if ax.quantity.is_angle() { *ax } else { Axis { bound: 0.0, ..*ax } })
        .collect();
    let point: Vec<f64> = point.iter().zip(&angles_only).map(|(x, ax)| if ax.bound > 0.0 { *x } else { 0.0 }).collect();
    let worst = deviate(a.layout, &angles_only, &point);
    let r = a.layout.radius;
    let view = |title: &str, i: usize, j: usize, names: (&str, &str)| {
        let mut series = Vec::new();
        for (name, color, layout) in [("nominal", "#999999", a.layout), ("worst case", PALETTE[1], &worst)] {
            let mut axes = Vec::new();
            let mut points = Vec::new();
            for ro in &layout.rollers {
                let f = ro.frame();
                let (q, half) = (f.normal * r, f.axis * (0.25 * r));
                axes.extend([[q[i] - half[i], q[j] - half[j]], [q[i] + half[i], q[j] + half[j]]]);
                points.push([q[i], q[j]]);
            }
            series.push(Series::line(name, color, axes).styled(Style::Segments));
            series.push(Series::line(name, color, points).styled(Style::Markers));
        }
        sphere_view(title, names, r, series)
    };
    let scale = if m > 1.0 { format!(" (angular deviations ×{m})") } else { String::new() };
    Figure {
        title: format!("Worst case over nominal{scale}"),
        panels: vec![view("top view", 0, 1, ("x", "y")), view("side view", 0, 2, ("x", "z"))],
    }
}

/// The `tolerance --out` report: per layout the spread table, the worst case, the ranked
/// sensitivities and the three figures.
pub fn tolerance_document(title: &str, model: &Model, samples: usize, seed: u64, analysed: &[Analysed]) -> Document {
    let mut doc = Document::new(title);
    doc.push(Block::Text(format!(
        "Slip model {}, drive {}; {samples} deviation samples per layout (seed {seed}). Each deviated layout is scored as a layout of its own over the same commands.",
        model.slip.name(),
        model.drive.name()
    )));
    for (k, a) in analysed.iter().enumerate() {
        doc.push(Block::Heading(a.name.to_string()));
        doc.push(Block::Text(format!("Tolerance box: {}.", box_text(a.tolerances))));
        let head = |cols: &[&str]| cols.iter().map(|s| s.to_string()).collect();
        doc.push(Block::Table {
            head: head(&SPREAD_COLUMNS),
            rows: spread_rows(&a.analysis.nominal, &a.analysis.spread),
        });
        doc.push(Block::Text(format!("{}.", capitalised(&worst_line(a)))));
        doc.push(Block::Table { head: head(&WORST_COLUMNS), rows: worst_rows(a) });
        let sensitivities = match a.warnings().first() {
            Some(w) => format!("Sensitivities of the peak slip at the nominal layout (central differences), largest effect (|∂P/∂x| × tolerance) first. Warning: {w}."),
            None => "Sensitivities of the peak slip at the nominal layout (central differences), largest effect (|∂P/∂x| × tolerance) first: the error to control first is on top.".into(),
        };
        doc.push(Block::Text(sensitivities));
        doc.push(Block::Table { head: head(&SENSITIVITY_COLUMNS), rows: sensitivity_rows(a, usize::MAX) });
        let n = k + 1;
        doc.figure(
            &format!("histogram-{n}"),
            &format!(
                "{}: peak slip of each sample, with the nominal layout, the 95th percentile and the worst case found",
                a.name
            ),
            histogram_figure(a).to_svg(),
        );
        doc.figure(
            &format!("tornado-{n}"),
            &format!("{}: the first-order range of the peak slip across each tolerance alone, largest on top", a.name),
            tornado_figure(a).to_svg(),
        );
        let m = magnification(a);
        let scale = if m > 1.0 { format!(" (angular deviations drawn ×{m} to be visible)") } else { String::new() };
        doc.figure(
            &format!("worst-layout-{n}"),
            &format!("{}: the worst-case layout (red) over the nominal one (grey){scale}", a.name),
            worst_layout_figure(a).to_svg(),
        );
    }
    doc
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// Every layout of a problem analysed under its tolerance box (the layouts without a box of
/// their own under a zero box), in file order: what `spheredrive tolerance` reports.
#[derive(Debug, Clone)]
pub struct ProblemAnalysis {
    /// The layouts, in file order.
    pub layouts: Vec<NamedLayout>,
    /// Each layout's box.
    pub boxes: Vec<Tolerances>,
    /// Each layout's analysis.
    pub analyses: Vec<Analysis>,
}

/// Why a problem's tolerance analysis could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProblemAnalysisError {
    /// A design-only file.
    #[error(transparent)]
    NoLayouts(#[from] NoLayouts),
    /// No layout has a tolerance box.
    #[error(
        "no `tolerances:` section and no contact with its own `tolerances:`; add one, e.g. `tolerances: {{elevation: 1, tilt: 2, weight: 0.2}}` (± degrees, ± relative)"
    )]
    NoTolerances,
    /// The analysis of one layout failed.
    #[error("{layout}: {error}")]
    Failed {
        /// The layout's name.
        layout: String,
        /// What failed.
        error: AnalysisError,
    },
}

impl ProblemAnalysis {
    /// Analyses every layout of `problem`; `progress` is told the layout's name and the
    /// evaluation count now and then.
    pub fn run(
        problem: &Problem,
        settings: Settings,
        progress: &(dyn Fn(&str, usize) + Sync),
    ) -> Result<Self, ProblemAnalysisError> {
        let layouts: Vec<NamedLayout> = problem.layouts()?.iter().cloned().collect();
        if layouts.iter().all(|l| l.tolerances.is_none()) {
            return Err(ProblemAnalysisError::NoTolerances);
        }
        let boxes: Vec<Tolerances> =
            layouts.iter().map(|l| l.tolerances.clone().unwrap_or_else(|| Tolerances::zero(l.layout.len()))).collect();
        let mut analyses = Vec::with_capacity(layouts.len());
        for (named, tolerances) in layouts.iter().zip(&boxes) {
            let tick = |n: usize| progress(&named.name, n);
            let analysis = analyze(&named.layout, tolerances, &problem.commands, problem.model, settings, &tick)
                .map_err(|error| ProblemAnalysisError::Failed { layout: named.name.clone(), error })?;
            analyses.push(analysis);
        }
        Ok(ProblemAnalysis { layouts, boxes, analyses })
    }

    /// The layouts with their boxes and analyses, for the documents of this module.
    pub fn analysed(&self) -> Vec<Analysed<'_>> {
        self.layouts
            .iter()
            .zip(&self.boxes)
            .zip(&self.analyses)
            .map(|((n, t), a)| Analysed { name: &n.name, layout: &n.layout, tolerances: t, analysis: a })
            .collect()
    }
}
