//! The `--out DIR` reports of `simulate`, `paper`, `compare` and `optimize` as documents:
//! a summary table per candidate and the figures of [`super::figures`].

use super::csv::number;
use super::document::{Block, Document, text_table};
use super::figures::{self, Run};
use super::text::fixed;
use crate::compare::Comparison;
use crate::design::{Violation, ViolationUnit};
use crate::geometry::{Layout, reported_degrees};
use crate::metrics::Summary;
use crate::model::Model;
use crate::names::Keyword;
use crate::paper::PatternResult;

/// Columns of the candidate table (compare and simulate reports).
pub const CANDIDATE_COLUMNS: [&str; 17] = [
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
    "azimuths (°)",
    "tilts (°)",
    "min separation (°)",
    "rank K",
    "condition",
    "constraints",
];

fn opt(x: Option<f64>, digits: usize) -> String {
    x.filter(|v| v.is_finite()).map_or("—".into(), |v| fixed(v, digits))
}

/// One angle per contact (degrees, one decimal).
fn angles(layout: &Layout, angle: fn(&crate::geometry::Roller) -> f64) -> String {
    let list: Vec<String> = layout.rollers.iter().map(|r| fixed(reported_degrees(angle(r)), 1)).collect();
    list.join(", ")
}

/// A violation in a few words with its unit: `holding by 10.00°`.
pub fn violation_short(v: &Violation) -> String {
    let a = v.amount();
    let amount = match v.unit() {
        ViolationUnit::Degrees => format!("{}°", fixed(a, 2)),
        ViolationUnit::Commands | ViolationUnit::Ranks => format!("{a} {}", v.unit().name()),
        ViolationUnit::Unitless => return format!("{} failed", v.constraint().name()),
        ViolationUnit::Transmission | ViolationUnit::SpeedRatio => fixed(a, 4),
        ViolationUnit::Condition => format!("{a:.3e}"),
    };
    format!("{} by {amount}", v.constraint().name())
}

/// The constraint status: `—` without a design, `met`, or each violation with its unit.
fn constraint_cell(violations: Option<&[Violation]>) -> String {
    match violations {
        None => "—".to_string(),
        Some([]) => "met".to_string(),
        Some(list) => list.iter().map(violation_short).collect::<Vec<_>>().join("; "),
    }
}

/// One row of the candidate table; `rank` and the design's `violations` as known.
pub fn candidate_row(
    rank: Option<usize>,
    name: &str,
    layout: &Layout,
    s: &Summary,
    violations: Option<&[Violation]>,
) -> Vec<String> {
    vec![
        rank.map_or("—".into(), |r| r.to_string()),
        name.to_string(),
        fixed(s.peak_slip, 4),
        fixed(s.mean_slip, 4),
        fixed(s.rms_slip, 4),
        opt(s.peak_slip_ratio, 4),
        opt(s.mean_slip_ratio, 4),
        opt(s.rms_slip_ratio, 4),
        format!("{}..{}", fixed(s.min_speed, 4), fixed(s.max_speed, 4)),
        format!("{}..{}", opt(s.min_transmission, 4), opt(s.max_transmission, 4)),
        angles(layout, |r| r.elevation),
        angles(layout, |r| r.azimuth),
        angles(layout, |r| r.tilt),
        opt(layout.min_separation().map(reported_degrees), 1),
        s.rank.to_string(),
        opt(s.condition, 3),
        constraint_cell(violations),
    ]
}

fn model_text(model: &Model, commands: usize) -> String {
    format!("Slip model {}, drive {}; {} commands per candidate.", model.slip.name(), model.drive.name(), commands)
}

/// The figures of a set of runs, with captions, appended to `doc`; `shown` (when given) is
/// appended to every caption to say which layout the figures show.
fn push_figures(doc: &mut Document, runs: &[Run], shown: Option<&str>) {
    for (stem, svg) in figures::simulation_figures(runs) {
        let caption = match shown {
            Some(s) => format!("{}. {s}", caption(&stem, runs)),
            None => caption(&stem, runs),
        };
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
    push_figures(&mut doc, runs, None);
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
    push_figures(&mut doc, runs, None);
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
    push_figures(&mut doc, &runs, None);
    doc
}

/// The ranked rows of a comparison.
pub fn comparison_rows(cmp: &Comparison) -> Vec<Vec<String>> {
    cmp.entries
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let violations = e.violation.map(|_| e.violations.as_slice());
            candidate_row(Some(k + 1), &e.name, &e.layout, &e.sim.summary, violations)
        })
        .collect()
}

/// Widest line of the narrow `compare` text table.
pub const NARROW: usize = 120;

/// The `compare` text table: every column with `wide`, else the columns that fit
/// [`NARROW`] characters (candidate names shortened if need be), then the units and each
/// violated constraint in words.
pub fn comparison_table(cmp: &Comparison, wide: bool) -> String {
    let (head, rows) = if wide {
        (CANDIDATE_COLUMNS.iter().map(|s| s.to_string()).collect(), comparison_rows(cmp))
    } else {
        narrow_rows(cmp)
    };
    let mut out = text_table(&head, &rows);
    if !wide {
        out.push_str(&format!(
            "(objective: {}, the score ranked by, lower is better (a slip objective is the slip ratio, slip / commanded\n surface speed); transmission: smallest achieved / commanded speed; holding and tilt in degrees, min..max\n over the contacts; --wide or --json for every column)\n",
            cmp.ranked_by
        ));
    }
    let violated: Vec<_> = cmp.entries.iter().filter(|e| !e.violations.is_empty()).collect();
    if !violated.is_empty() {
        out.push_str("constraints violated:\n");
    }
    for e in violated {
        out.push_str(&format!("  {}:\n", shortened(&e.name, NARROW - 3)));
        e.violations.iter().for_each(|v| out.push_str(&format!("    violates {v}\n")));
    }
    out
}

/// `name` cut to `width` characters, ending in `…` when cut.
fn shortened(name: &str, width: usize) -> String {
    if name.chars().count() <= width { name.into() } else { name.chars().take(width - 1).collect::<String>() + "…" }
}

/// min..max of one angle over the contacts, or one value when they agree (degrees).
fn span(layout: &Layout, angle: fn(&crate::geometry::Roller) -> f64) -> String {
    let values: Vec<f64> = layout.rollers.iter().map(|r| reported_degrees(angle(r))).collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi - lo < 0.05 { fixed(lo, 1) } else { format!("{}..{}", fixed(lo, 1), fixed(hi, 1)) }
}

fn narrow_rows(cmp: &Comparison) -> (Vec<String>, Vec<Vec<String>>) {
    let objective = format!("objective: {}", cmp.ranked_by);
    let head: Vec<String> = [
        "rank",
        "candidate",
        "N",
        &objective,
        "peak slip (m/s)",
        "rms slip (m/s)",
        "transmission",
        "holding",
        "tilt",
        "constraints",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut rows: Vec<Vec<String>> = cmp
        .entries
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let s = &e.sim.summary;
            let constraints = match (e.violation, e.violations.len()) {
                (None, _) => "—".to_string(),
                (Some(_), 0) => "met".to_string(),
                (Some(_), n) => format!("{n} violated"),
            };
            vec![
                (k + 1).to_string(),
                e.name.clone(),
                e.layout.len().to_string(),
                opt(Some(e.score), 4),
                fixed(s.peak_slip, 4),
                fixed(s.rms_slip, 4),
                opt(s.min_transmission, 4),
                span(&e.layout, |r| r.elevation),
                span(&e.layout, |r| r.tilt),
                constraints,
            ]
        })
        .collect();
    let width = |rows: &[Vec<String>], i: usize| {
        rows.iter().map(|r| r[i].chars().count()).chain([head[i].chars().count()]).max().unwrap_or(0)
    };
    let total = (0..head.len()).map(|i| width(&rows, i)).sum::<usize>() + 2 * (head.len() - 1);
    if total > NARROW {
        let keep = width(&rows, 1).saturating_sub(total - NARROW).max(8);
        rows.iter_mut().for_each(|r| r[1] = shortened(&r[1], keep));
    }
    (head, rows)
}

/// What an `optimize --out` report shows besides the best layout's simulation.
#[derive(Debug, Clone, Default)]
pub struct SearchFigures<'a> {
    /// (evaluations so far, best cost so far) at each improvement, costs of infeasible
    /// layouts included (they are drawn as a band, not as values).
    pub history: &'a [(usize, f64)],
    /// With `--sweep`: the trade-off curve.
    pub sweep: Option<SweepCurve<'a>>,
}

/// The trade-off of `optimize --sweep`.
#[derive(Debug, Clone)]
pub struct SweepCurve<'a> {
    /// The swept setting (`holding.min`, …).
    pub setting: &'a str,
    /// The swept range [from, to].
    pub range: [f64; 2],
    /// (value, best objective) of the feasible points.
    pub points: Vec<[f64; 2]>,
    /// The swept value of each row of the table (each [`Found`]), in the order swept.
    pub values: Vec<f64>,
}

/// One row of the `optimize` table: a layout found, its free parameters in words and what it
/// violates.
#[derive(Debug, Clone)]
pub struct Found<'a> {
    /// Its name, layout and simulation.
    pub run: Run<'a>,
    /// `elevation 20.00°, tilt 0.00°`.
    pub parameters: String,
    /// The design's violated constraints (empty when feasible).
    pub violations: Vec<Violation>,
}

/// The `optimize --out` report. One search: the best layouts (best first), convergence and the
/// best layout's figures. A sweep (`search.sweep`): one row per sweep point in the order swept,
/// the swept value as the first column, the trade-off, and the figures of the sweep point with
/// the lowest objective among the feasible ones (the first point when none is feasible); every
/// figure's caption names the layout it shows.
pub fn optimize_document(title: &str, objective: &str, found: &[Found], search: &SearchFigures) -> Document {
    let mut doc = Document::new(title);
    let mut head: Vec<String> = CANDIDATE_COLUMNS.iter().map(|s| s.to_string()).collect();
    head.insert(2, "free parameters".into());
    let mut rows: Vec<Vec<String>> = found
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let mut row = candidate_row(Some(k + 1), f.run.name, f.run.layout, &f.run.sim.summary, Some(&f.violations));
            row.insert(2, f.parameters.clone());
            row
        })
        .collect();
    let (shown, note) = match &search.sweep {
        None => {
            doc.push(Block::Text(format!("Objective {objective}. The best layout first, then the runners-up.")));
            let note = found.first().map(|f| format!("Shown: {}, the best layout", f.run.name));
            (0, note)
        }
        Some(sweep) => {
            let shown = best_point(sweep).filter(|&k| k < found.len()).unwrap_or(0);
            let name = found.get(shown).map_or("", |f| f.run.name);
            let why = if sweep.points.is_empty() {
                "the first sweep point (no sweep point is feasible)".to_string()
            } else {
                format!("the feasible sweep point with the lowest {objective}")
            };
            doc.push(Block::Text(format!(
                "Objective {objective}. One row per sweep point, in the order swept ({} from {} to {}): each row is \
                 the best layout found with {} set to the value in the first column; its constraints are those of \
                 that point. The figures after the trade-off show {name}, {why}.",
                sweep.setting,
                number(sweep.range[0]),
                number(sweep.range[1]),
                sweep.setting,
            )));
            // The swept value replaces the rank and the candidate name (`holding.min=25`).
            head.splice(0..2, [sweep.setting.to_string()]);
            for (row, v) in rows.iter_mut().zip(&sweep.values) {
                row.splice(0..2, [number(*v)]);
            }
            (shown, (!found.is_empty()).then(|| format!("Shown: {name}, {why}")))
        }
    };
    doc.push(Block::Table { head, rows });
    if !search.history.is_empty() {
        let fig = figures::convergence_figure(search.history, objective);
        let caption = "Best objective of a feasible layout against the number of evaluations (before the first feasible layout: the shaded band)";
        doc.figure("convergence", caption, fig.to_svg());
    }
    if let Some(SweepCurve { setting, range, points, .. }) = &search.sweep {
        let fig = figures::tradeoff_figure(setting, objective, *range, points);
        let caption = format!("Best objective against {setting} (trade-off), one point per feasible sweep point");
        doc.figure("tradeoff", &caption, fig.to_svg());
    }
    let runs: Vec<Run> = found.iter().skip(shown).take(1).map(|f| f.run).collect();
    push_figures(&mut doc, &runs, note.as_deref());
    doc
}

/// The row (index into [`SweepCurve::values`]) of the feasible sweep point with the lowest
/// objective, the first of equals; `None` when no point is feasible.
fn best_point(sweep: &SweepCurve) -> Option<usize> {
    let best = sweep.points.iter().filter(|p| p[1].is_finite()).min_by(|a, b| a[1].total_cmp(&b[1]))?;
    sweep.values.iter().position(|v| *v == best[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::compare;

    /// The paper's Patterns I-IV: the narrow table's header has one peak slip column (with its
    /// unit) and names the score column as the objective (it had `peak-slip` and `peak slip`).
    #[test]
    fn the_compare_table_names_the_objective_and_has_one_peak_slip_column() {
        let p = crate::paper::problem();
        let candidates =
            p.layouts().unwrap().iter().map(|n| (n.name.clone(), String::new(), n.layout.clone())).collect();
        let cmp = compare(candidates, &p.commands, p.model, None).unwrap();
        let table = comparison_table(&cmp, false);
        let head: Vec<&str> =
            table.lines().next().unwrap().split("  ").map(str::trim).filter(|c| !c.is_empty()).collect();
        let peak: Vec<&&str> = head.iter().filter(|c| c.contains("peak slip")).collect();
        assert_eq!(peak, [&"peak slip (m/s)"], "{table}");
        assert!(head.contains(&"objective: peak-slip"), "{table}");
        assert!(table.contains("objective: peak-slip, the score ranked by"), "{table}");
    }
}
