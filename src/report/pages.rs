//! The `--out DIR` reports of `simulate`, `paper`, `compare` and `optimize` as documents:
//! a summary table per candidate and the figures of [`super::figures`].

use super::document::{Block, Document};
use super::figures::{self, Run};
use crate::compare::Comparison;
use crate::geometry::{Layout, reported_degrees};
use crate::metrics::Summary;
use crate::model::Model;
use crate::names::Keyword;
use crate::paper::PatternResult;

/// Columns of the candidate table (compare and simulate reports).
pub const CANDIDATE_COLUMNS: [&str; 15] = [
    "rank",
    "candidate",
    "peak slip (m/s)",
    "mean slip (m/s)",
    "rms slip (m/s)",
    "peak ratio",
    "mean ratio",
    "rms ratio",
    "speed (m/s)",
    "transmission",
    "holding angles (°)",
    "min separation (°)",
    "rank K",
    "condition",
    "constraints",
];

fn opt(x: Option<f64>, digits: usize) -> String {
    x.filter(|v| v.is_finite()).map_or("—".into(), |v| format!("{v:.digits$}"))
}

/// One row of the candidate table; `rank` and `violation` as known.
pub fn candidate_row(
    rank: Option<usize>,
    name: &str,
    layout: &Layout,
    s: &Summary,
    violation: Option<f64>,
) -> Vec<String> {
    let holding: Vec<String> = layout.rollers.iter().map(|r| format!("{:.1}", reported_degrees(r.elevation))).collect();
    let constraints = match violation {
        None => "—".to_string(),
        Some(v) if v <= 0.0 => "met".to_string(),
        Some(v) => format!("violated by {v:.3}"),
    };
    vec![
        rank.map_or("—".into(), |r| r.to_string()),
        name.to_string(),
        format!("{:.4}", s.peak_slip),
        format!("{:.4}", s.mean_slip),
        format!("{:.4}", s.rms_slip),
        opt(s.peak_slip_ratio, 4),
        opt(s.mean_slip_ratio, 4),
        opt(s.rms_slip_ratio, 4),
        format!("{:.4}..{:.4}", s.min_speed, s.max_speed),
        format!("{}..{}", opt(s.min_transmission, 4), opt(s.max_transmission, 4)),
        holding.join(", "),
        opt(layout.min_separation().map(reported_degrees), 1),
        s.rank.to_string(),
        opt(s.condition, 3),
        constraints,
    ]
}

fn model_text(model: &Model, commands: usize) -> String {
    format!("Slip model {}, drive {}; {} commands per candidate.", model.slip.name(), model.drive.name(), commands)
}

/// The figures of a set of runs, with captions, appended to `doc`.
fn push_figures(doc: &mut Document, runs: &[Run]) {
    for (stem, svg) in figures::simulation_figures(runs) {
        let caption = caption(&stem, runs);
        doc.figure(&stem, &caption, svg);
    }
}

fn caption(stem: &str, runs: &[Run]) -> String {
    match stem {
        "omega" => {
            "Trajectory of the end point of the sphere's angular velocity ω over the commands (paper Fig. 4)".into()
        }
        "velocity" => "Trajectory of the end point of the travel velocity V (paper Fig. 5)".into(),
        "slip-speed" => "Slip speed ‖ζ_i‖ of each contact against the heading (paper Fig. 9)".into(),
        "peak-slip-polar" => "Peak slip speed over the contacts against the heading, one curve per candidate".into(),
        s if s.starts_with("slip-") => format!("Trajectory of the slip vector ζ{} (paper Figs. 6-8)", &s[5..]),
        s if s.starts_with("layout-") => {
            let k: usize = s[7..].parse().unwrap_or(1);
            format!(
                "Layout {}: top and side view, contact points and roller axes",
                runs.get(k - 1).map_or("", |r| r.name)
            )
        }
        s => s.to_string(),
    }
}

/// The `simulate --out` report: the model, one table row per layout, the figures.
pub fn simulation_document(title: &str, model: &Model, runs: &[Run]) -> Document {
    let mut doc = Document::new(title);
    doc.push(Block::Text(model_text(model, runs.first().map_or(0, |r| r.sim.len()))));
    let rows = runs
        .iter()
        .map(|r| {
            let mut row = candidate_row(None, r.name, r.layout, &r.sim.summary, None);
            row.remove(0);
            row
        })
        .collect();
    doc.push(Block::Table { head: CANDIDATE_COLUMNS[1..].iter().map(|s| s.to_string()).collect(), rows });
    push_figures(&mut doc, runs);
    doc
}

/// The `paper --out` report: the slip table of §3 and Figures 4-9 for Patterns I-IV.
pub fn paper_document(patterns: &[PatternResult], runs: &[Run]) -> Document {
    let mut doc = Document::new("Paper §3: three constraint rollers, Patterns I-IV");
    doc.push(Block::Text(
        "Symmetric three-roller layouts (azimuths 30°, 150°, 270°, ψ = 0) at holding angles 0°, 10°, 20°, 30°, driven by the paper's roller speeds for 1 m/s over 360 headings (least squares)."
            .into(),
    ));
    let mut head = vec!["pattern".to_string(), "θ2 (°)".into(), "speed (m/s)".into()];
    let n = patterns.iter().map(|p| p.rollers.len()).max().unwrap_or(0);
    head.extend((1..=n).map(|i| format!("‖ζ{i}‖ min..max (m/s)")));
    let rows = patterns
        .iter()
        .map(|p| {
            let mut row =
                vec![p.name.clone(), format!("{:.0}", p.elevation), format!("{:.4}..{:.4}", p.speed.min, p.speed.max)];
            row.extend(p.rollers.iter().map(|r| format!("{:.4}..{:.4}", r.min_slip, r.max_slip)));
            row
        })
        .collect();
    doc.push(Block::Table { head, rows });
    push_figures(&mut doc, runs);
    doc
}

/// The `compare --out` report: the ranked table and the figures of every candidate.
pub fn comparison_document(title: &str, model: &Model, cmp: &Comparison) -> Document {
    let mut doc = Document::new(title);
    let n = cmp.entries.first().map_or(0, |e| e.sim.len());
    doc.push(Block::Text(format!(
        "{} Ranked by {} (lower is better; constraint violations last).",
        model_text(model, n),
        cmp.ranked_by
    )));
    doc.push(Block::Table {
        head: CANDIDATE_COLUMNS.iter().map(|s| s.to_string()).collect(),
        rows: comparison_rows(cmp),
    });
    let runs: Vec<Run> = cmp.entries.iter().map(|e| Run { name: &e.name, layout: &e.layout, sim: &e.sim }).collect();
    push_figures(&mut doc, &runs);
    doc
}

/// The ranked rows of a comparison.
pub fn comparison_rows(cmp: &Comparison) -> Vec<Vec<String>> {
    cmp.entries
        .iter()
        .enumerate()
        .map(|(k, e)| candidate_row(Some(k + 1), &e.name, &e.layout, &e.sim.summary, e.violation))
        .collect()
}

/// What an `optimize --out` report shows besides the best layout's simulation.
#[derive(Debug, Clone, Default)]
pub struct SearchFigures<'a> {
    /// Best objective against evaluations.
    pub history: &'a [(usize, f64)],
    /// With `--sweep`: the swept setting and (value, best objective) points.
    pub sweep: Option<(&'a str, Vec<[f64; 2]>)>,
}

/// The `optimize --out` report: the best layouts, convergence, trade-off, and the best
/// layout's figures.
pub fn optimize_document(title: &str, objective: &str, runs: &[Run], search: &SearchFigures) -> Document {
    let mut doc = Document::new(title);
    doc.push(Block::Text(format!("Objective {objective}. The best layout first, then the runners-up.")));
    let rows = runs
        .iter()
        .enumerate()
        .map(|(k, r)| candidate_row(Some(k + 1), r.name, r.layout, &r.sim.summary, None))
        .collect();
    doc.push(Block::Table { head: CANDIDATE_COLUMNS.iter().map(|s| s.to_string()).collect(), rows });
    if !search.history.is_empty() {
        let fig = figures::convergence_figure(search.history, objective);
        doc.figure("convergence", "Best objective found against the number of evaluations", fig.to_svg());
    }
    if let Some((setting, points)) = &search.sweep {
        let fig = figures::tradeoff_figure(setting, objective, points);
        doc.figure("tradeoff", &format!("Best objective against {setting} (trade-off)"), fig.to_svg());
    }
    push_figures(&mut doc, &runs[..runs.len().min(1)]);
    doc
}
