//! `spheredrive optimize`: one search, or a trade-off sweep over a constraint.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use spheredrive::design::search::{DesignResult, optimize};
use spheredrive::design::{Design, Evaluation, Sweepable};
use spheredrive::geometry::reported_degrees;
use spheredrive::report::figures::Run;
use spheredrive::report::pages::{self, Found, SearchFigures, SweepCurve};
use spheredrive::report::text::{fixed, fmt_opt, parameters};
use spheredrive::report::{self, DesignJson, ProblemJson, ProblemText, number};
use spheredrive::{Keyword, Kinematics, Layout, Simulation};

use super::io::{OutDir, load, out, to_json};
use super::{Failure, Output};

const NO_FILE: &str = "optimize needs a problem file with a `design:` section, e.g. \
`spheredrive optimize problems/design-paper-holder.yaml`; the shipped design problems are problems/design-*.yaml";

/// Most values one `--sweep` may take.
const MAX_SWEEP_POINTS: usize = 10_001;

/// Runs `optimize`; exit code 1 (after the report) when no feasible layout was found.
pub fn run(file: Option<&Path>, output: &Output, seed: Option<u64>, sweep: Option<&str>) -> Result<(), Failure> {
    let file = file.ok_or_else(|| Failure::Input(NO_FILE.into()))?;
    let sweep = sweep.map(parse_sweep).transpose()?;
    let problem = load(file)?;
    let mut design = problem
        .design()
        .cloned()
        .ok_or_else(|| Failure::Input(format!("{}: no `design:` section; {NO_FILE}", file.display())))?;
    let dir = OutDir::open(output)?;
    if let Some(seed) = seed {
        design.solver.seed = seed;
    }
    let run = Search {
        name: &problem.name,
        source: file,
        design: &design,
        output,
        dir: dir.as_ref(),
        show: !output.quiet && !output.json && std::io::IsTerminal::is_terminal(&std::io::stderr()),
    };
    match sweep {
        None => run.single(),
        Some((parameter, values)) => run.swept(parameter, &values),
    }
}

/// One `optimize` run: what it searches and where its results go.
struct Search<'a> {
    name: &'a str,
    source: &'a Path,
    design: &'a Design,
    output: &'a Output,
    dir: Option<&'a OutDir>,
    /// Show the progress spinner.
    show: bool,
}

/// A spinner on stderr that appears once a search has run for a second.
fn progress_bar(show: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    if show {
        bar.set_style(
            ProgressStyle::with_template("{spinner} {elapsed} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
    }
    bar
}

pub(super) fn search(design: &Design, show: bool) -> Result<(DesignResult, f64), Failure> {
    let bar = progress_bar(show);
    let start = Instant::now();
    let tick = |n: usize| {
        if show && start.elapsed().as_secs_f64() > 1.0 {
            if bar.is_hidden() {
                bar.set_draw_target(ProgressDrawTarget::stderr());
            }
            bar.set_message(format!("{n} evaluations"));
            bar.tick();
        }
    };
    let result = optimize(design, &tick).map_err(|e| Failure::Input(e.to_string()));
    bar.finish_and_clear();
    Ok((result?, start.elapsed().as_secs_f64()))
}

impl Search<'_> {
    fn single(&self) -> Result<(), Failure> {
        let design = self.design;
        let (result, elapsed) = search(design, self.show)?;
        let doc = report::optimize_json(self.name, design, &result, elapsed);
        for w in &doc.warnings {
            super::say(&format!("warning: {}: {w}", self.source.display()));
        }
        let json = to_json(&doc)?;
        if self.output.json {
            out(&format!("{json}\n"))?;
        } else {
            out(&report::optimize_text(self.name, design, &result, elapsed))?;
        }
        if let Some(dir) = self.dir {
            dir.write("optimize.json", &json)?;
            dir.write("best.yaml", &self.best_yaml(design, &result.best)?)?;
            let named: Vec<(String, &Evaluation)> =
                result.candidates.iter().enumerate().map(|(k, e)| (format!("#{}", k + 1), e)).collect();
            let sims = simulate_all(design, &named)?;
            let found = found(&named, &sims, |_| design);
            let search = SearchFigures { history: &result.history, sweep: None };
            let landscape = spheredrive::report::map::landscape_blocks(design, &result.best.params);
            self.write_runs(dir, &found, &search, landscape)?;
        }
        if result.best.feasible() {
            return Ok(());
        }
        let why: Vec<String> = design
            .violations(&result.best.layout, result.best.summary.as_ref())
            .iter()
            .map(|v| v.to_string())
            .collect();
        Err(Failure::Other(format!("no feasible layout found; the closest one violates {}", why.join("; "))))
    }

    /// `best.yaml`: the layout as a complete problem file with a comment header.
    fn best_yaml(&self, design: &Design, best: &Evaluation) -> Result<String, Failure> {
        let state = if best.feasible() { "feasible" } else { "infeasible: the closest layout found" };
        let header = [
            format!("The best layout that `spheredrive optimize` found for {}", self.source.display()),
            format!(
                "(seed {}): {} = {}, {state}.",
                design.solver.seed,
                design.objective.name(),
                number(best.objective)
            ),
            "Run it with `spheredrive simulate` on this file.".to_string(),
        ];
        let text = ProblemText {
            header: &header,
            name: self.name,
            model: &design.model,
            commands: &design.commands,
            layout: &best.layout,
        };
        report::problem_yaml(&text).map_err(|e| Failure::Other(e.to_string()))
    }

    /// `commands.csv` and the report of the layouts found, ending with `landscape` (the maps).
    fn write_runs(
        &self,
        dir: &OutDir,
        found: &[Found],
        search: &SearchFigures,
        landscape: Vec<spheredrive::report::document::Block>,
    ) -> Result<(), Failure> {
        let entries: Vec<(&str, &Simulation)> = found.iter().map(|f| (f.run.name, f.run.sim)).collect();
        dir.write("commands.csv", &report::commands_csv(&entries))?;
        // Under `design.robust` the search (its history, the sweep's curve) minimised the robust
        // objective.
        let robust = if self.design.robust.is_some() { "robust " } else { "" };
        let objective = format!("{robust}{}", self.design.objective.name());
        let mut doc = pages::optimize_document(self.name, &objective, found, search);
        doc.blocks.extend(landscape);
        dir.write_report(&doc)
    }

    fn swept(&self, parameter: Sweepable, values: &[f64]) -> Result<(), Failure> {
        let start = Instant::now();
        let mut warnings = inactive(self.design, parameter, values);
        warnings.extend(unreachable(self.design, parameter, values));
        let say = |list: &[String]| list.iter().for_each(|w| super::say(&format!("warning: {w}")));
        say(&warnings);
        let designs: Vec<Design> = values
            .iter()
            .map(|&v| {
                let mut d = self.design.clone();
                d.set(parameter, v);
                d
            })
            .collect();
        let mut results = Vec::new();
        for d in &designs {
            results.push(search(d, self.show)?.0);
        }
        let lagging: Vec<String> = values
            .iter()
            .zip(&designs)
            .zip(&results)
            .flat_map(|((v, d), r)| {
                let at = format!("{}={}", parameter.name(), number(*v));
                d.warnings(&r.best).into_iter().map(move |w| format!("{at}: {w}"))
            })
            .collect();
        say(&lagging);
        warnings.extend(lagging);
        let points = values
            .iter()
            .zip(&designs)
            .zip(&results)
            .map(|((&value, d), r)| {
                let best = DesignJson::of(d, &r.best);
                SweepPoint {
                    value,
                    objective: best.objective,
                    feasible: best.feasible,
                    evaluations: r.evaluations,
                    best,
                }
            })
            .collect();
        let doc = SweepJson {
            name: self.name,
            objective: self.design.objective.name(),
            parameter: parameter.name(),
            problem: ProblemJson::of(self.design),
            points,
            warnings,
            elapsed_s: start.elapsed().as_secs_f64(),
        };
        let json = to_json(&doc)?;
        if self.output.json {
            out(&format!("{json}\n"))?;
        } else {
            out(&sweep_text(&doc, &designs, &results))?;
        }
        if let Some(dir) = self.dir {
            dir.write("sweep.json", &json)?;
            for ((v, d), r) in values.iter().zip(&designs).zip(&results) {
                dir.write(&format!("best-{}.yaml", number(*v)), &self.best_yaml(d, &r.best)?)?;
            }
            let named: Vec<(String, &Evaluation)> = results
                .iter()
                .zip(values)
                .map(|(r, v)| (format!("{}={}", parameter.name(), number(*v)), &r.best))
                .collect();
            let sims = simulate_all(self.design, &named)?;
            let found = found(&named, &sims, |k| &designs[k]);
            let feasible: Vec<[f64; 2]> = results
                .iter()
                .zip(values)
                .filter(|(r, _)| r.best.feasible())
                .map(|(r, v)| [*v, r.best.robust_objective.unwrap_or(r.best.objective)])
                .collect();
            let range = [values[0], values[values.len() - 1]];
            let curve = SweepCurve { setting: parameter.name(), range, points: feasible, values: values.to_vec() };
            let search = SearchFigures { history: &[], sweep: Some(curve) };
            self.write_runs(dir, &found, &search, Vec::new())?;
        }
        Ok(())
    }
}

/// The rows of the report: each layout found with its free parameters and violations under
/// the design it was found for (`design_of(k)`).
fn found<'a>(
    named: &'a [(String, &'a Evaluation)],
    sims: &'a [Simulation],
    design_of: impl Fn(usize) -> &'a Design,
) -> Vec<Found<'a>> {
    named
        .iter()
        .zip(sims)
        .enumerate()
        .map(|(k, ((n, e), sim))| {
            let d = design_of(k);
            Found {
                run: Run { name: n, layout: &e.layout, sim },
                parameters: parameters(d, &e.params),
                violations: d.violations(&e.layout, e.summary.as_ref()),
            }
        })
        .collect()
}

/// The sweep's text table, with the violated constraints of each infeasible point.
fn sweep_text(doc: &SweepJson, designs: &[Design], results: &[DesignResult]) -> String {
    let mut text = format!("== {}: best {} against {}\n", doc.name, doc.objective, doc.parameter);
    text.push_str(&format!(
        "   {:>16}  {:>10}  {:>12}  feasible  free parameters\n",
        doc.parameter, doc.objective, "transmission"
    ));
    for ((p, d), r) in doc.points.iter().zip(designs).zip(results) {
        let state = if p.feasible { "yes" } else { "no " };
        let params = parameters(d, &r.best.params);
        let t = fmt_opt(r.best.summary.as_ref().and_then(|s| s.min_transmission), 4);
        text.push_str(&format!(
            "   {:>16}  {:>10}  {t:>12}  {state}       {params}\n",
            number(p.value),
            fixed(p.objective, 6)
        ));
        for v in d.violations(&r.best.layout, r.best.summary.as_ref()) {
            text.push_str(&format!("   {:>16}  no feasible layout: the closest violates {v}\n", ""));
        }
    }
    text
}

/// Warnings for swept values that the template's own elevation range makes inactive.
fn inactive(design: &Design, parameter: Sweepable, values: &[f64]) -> Vec<String> {
    let (lo, hi) = design.elevation_range();
    let (list, edge, side): (Vec<f64>, f64, &str) = match parameter {
        Sweepable::HoldingMin => {
            (values.iter().copied().filter(|v| *v < lo.to_degrees() - 1e-9).collect(), lo, "below")
        }
        Sweepable::HoldingMax => {
            (values.iter().copied().filter(|v| *v > hi.to_degrees() + 1e-9).collect(), hi, "above")
        }
        _ => return Vec::new(),
    };
    let round = |x: f64| number(reported_degrees(x));
    let what = format!(
        "inactive: the template's elevations lie within [{}, {}] degrees, so a value {side} {} gives the answer of {}",
        round(lo),
        round(hi),
        round(edge),
        round(edge)
    );
    sweep_warning(parameter, &list, &what)
}

/// `--sweep NAME = V1, V2: WHAT` for the swept values `list`; nothing when it is empty.
fn sweep_warning(parameter: Sweepable, list: &[f64], what: &str) -> Vec<String> {
    if list.is_empty() {
        return Vec::new();
    }
    let shown: Vec<String> = list.iter().map(|v| number(*v)).collect();
    vec![format!("--sweep {} = {}: {what}", parameter.name(), shown.join(", "))]
}

/// Warnings for swept values that make `holding` unreachable: above the highest elevation of
/// some contact's range or the file's `holding.max` (for `holding.min`), below the lowest
/// elevation of some contact's range or the file's `holding.min` (for `holding.max`). Every
/// layout of those points violates holding.
fn unreachable(design: &Design, parameter: Sweepable, values: &[f64]) -> Vec<String> {
    let (top, bottom) = design.holding_limits();
    let (min, max) = design.holding_range();
    let (highest, lowest) = (top.min(max), bottom.max(min));
    let round = |x: f64| number(reported_degrees(x));
    let (list, text): (Vec<f64>, String) = match parameter {
        Sweepable::HoldingMin => (
            values.iter().copied().filter(|v| *v > highest.to_degrees() + 1e-9).collect(),
            format!(
                "above {}° (a contact's elevations reach {}° at most; holding.max is {}°)",
                round(highest),
                round(top),
                round(max)
            ),
        ),
        Sweepable::HoldingMax => (
            values.iter().copied().filter(|v| *v < lowest.to_degrees() - 1e-9).collect(),
            format!(
                "below {}° (a contact's elevations reach down to {}° only; holding.min is {}°)",
                round(lowest),
                round(bottom),
                round(min)
            ),
        ),
        _ => return Vec::new(),
    };
    sweep_warning(parameter, &list, &format!("no layout meets holding there: {} {text}", parameter.name()))
}

/// `NAME=FROM:TO:STEP` → the setting and the values FROM, FROM+STEP, … ≤ TO.
fn parse_sweep(spec: &str) -> Result<(Sweepable, Vec<f64>), Failure> {
    let bad = |what: String| Failure::Input(format!("--sweep `{spec}`: {what}"));
    let (name, range) =
        spec.split_once('=').ok_or_else(|| bad("expected NAME=FROM:TO:STEP, e.g. holding.min=10:60:5".into()))?;
    let parameter = Sweepable::from_name(name)
        .ok_or_else(|| bad(format!("`{name}` cannot be swept; allowed: {}", Sweepable::names().join(", "))))?;
    let parts: Vec<&str> = range.split(':').collect();
    let numbers: Option<Vec<f64>> =
        parts.iter().map(|p| p.trim().parse::<f64>().ok().filter(|x| x.is_finite())).collect();
    let (Some([from, to, step]), 3) = (numbers.as_deref().and_then(|n| <[f64; 3]>::try_from(n).ok()), parts.len())
    else {
        return Err(bad(format!("FROM:TO:STEP must be three finite numbers, found `{range}`")));
    };
    if step <= 0.0 {
        return Err(bad(format!("STEP must be > 0, found {step}")));
    }
    if from > to {
        return Err(bad(format!("FROM > TO ({from} > {to}): the values run from FROM up to TO")));
    }
    let points = ((to - from) / step + 1e-9).floor() + 1.0;
    if points > MAX_SWEEP_POINTS as f64 {
        return Err(bad(format!("STEP too small: {points:.0} points, at most {MAX_SWEEP_POINTS}")));
    }
    let (min, max) = match parameter {
        Sweepable::HoldingMin | Sweepable::HoldingMax => (-90.0, 90.0),
        Sweepable::MinSeparation => (0.0, 180.0),
        Sweepable::MinTransmission => (0.0, 10.0),
    };
    if from < min || to > max {
        return Err(bad(format!("{name} must stay within [{min}, {max}], found {from}..{to}")));
    }
    Ok((parameter, (0..points as usize).map(|k| from + step * k as f64).collect()))
}

#[derive(Serialize)]
struct SweepPoint {
    value: f64,
    objective: f64,
    feasible: bool,
    evaluations: usize,
    best: DesignJson,
}

#[derive(Serialize)]
struct SweepJson<'a> {
    name: &'a str,
    objective: &'static str,
    parameter: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    problem: Option<ProblemJson>,
    points: Vec<SweepPoint>,
    warnings: Vec<String>,
    elapsed_s: f64,
}

/// Each layout simulated over the design's command set (for the report's figures).
fn simulate_all(design: &Design, named: &[(String, &Evaluation)]) -> Result<Vec<Simulation>, Failure> {
    named
        .iter()
        .map(|(n, e)| {
            let l: &Layout = &e.layout;
            Simulation::run(&Kinematics::new(l), &design.commands, design.model)
                .map_err(|e| Failure::Other(format!("{n}: {e}")))
        })
        .collect()
}
