//! `spheredrive optimize`: one search, or a trade-off sweep over a constraint.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use spheredrive::design::search::DesignResult;
use spheredrive::design::{Design, Evaluation};
use spheredrive::report::figures::Run;
use spheredrive::report::pages::{self, Found, SearchFigures, SweepCurve};
use spheredrive::report::text::{fixed, fmt_opt, parameters};
use spheredrive::report::{self, ProblemText, SweepJson, number};
use spheredrive::usecase::{self, Sweep, Swept};
use spheredrive::{Keyword, Kinematics, Layout, Simulation};

use super::io::{OutDir, load, out, to_json};
use super::{Failure, Output};

const NO_FILE: &str = "optimize needs a problem file with a `design:` section, e.g. \
`spheredrive optimize problems/design-paper-holder.yaml`; the shipped design problems are problems/design-*.yaml";

/// Runs `optimize`; exit code 1 (after the report) when no feasible layout was found.
pub fn run(file: Option<&Path>, output: &Output, seed: Option<u64>, sweep: Option<&str>) -> Result<(), Failure> {
    let file = file.ok_or_else(|| Failure::Input(NO_FILE.into()))?;
    let sweep = sweep.map(|s| Sweep::parse(s).map_err(|e| Failure::Input(format!("--sweep {e}")))).transpose()?;
    let problem = load(file)?;
    let design = problem
        .design()
        .map(|d| usecase::seeded(d, seed))
        .ok_or_else(|| Failure::Input(format!("{}: no `design:` section; {NO_FILE}", file.display())))?;
    let dir = OutDir::open(output)?;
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
        Some(sweep) => run.swept(&sweep),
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

/// Runs `work` with a progress callback that shows the evaluation count once it has run for a
/// second (when `show`); a solver setting out of range is bad input.
fn with_progress<T>(
    show: bool,
    work: impl FnOnce(&(dyn Fn(usize) + Sync)) -> Result<T, spheredrive::design::SettingsError>,
) -> Result<T, Failure> {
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
    let result = work(&tick).map_err(|e| Failure::Input(e.to_string()));
    bar.finish_and_clear();
    result
}

/// The design search with the progress bar (when `show`): the best layout and the seconds it
/// took (`spheredrive map` when no `--at` point is given).
pub(super) fn search(design: &Design, show: bool) -> Result<(DesignResult, f64), Failure> {
    let run = with_progress(show, |tick| usecase::optimize(design, None, tick))?;
    Ok((run.result, run.elapsed_s))
}

impl Search<'_> {
    fn single(&self) -> Result<(), Failure> {
        let design = self.design;
        let run = with_progress(self.show, |tick| usecase::optimize(design, None, tick))?;
        let (result, elapsed) = (&run.result, run.elapsed_s);
        let doc = run.json(self.name);
        for w in &doc.warnings {
            super::say(&format!("warning: {}: {w}", self.source.display()));
        }
        let json = to_json(&doc)?;
        if self.output.json {
            out(&format!("{json}\n"))?;
        } else {
            out(&report::optimize_text(self.name, design, result, elapsed))?;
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
        let why: Vec<String> = design.violations_of(&result.best).iter().map(|v| v.to_string()).collect();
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

    fn swept(&self, sweep: &Sweep) -> Result<(), Failure> {
        let say = |list: &[String]| list.iter().for_each(|w| super::say(&format!("warning: {w}")));
        say(&sweep.warnings(self.design));
        let swept = with_progress(self.show, |tick| usecase::sweep(self.design, sweep, None, tick))?;
        say(swept.lagging());
        let doc = swept.json(self.name);
        let json = to_json(&doc)?;
        if self.output.json {
            out(&format!("{json}\n"))?;
        } else {
            out(&sweep_text(&doc, &swept))?;
        }
        if let Some(dir) = self.dir {
            dir.write("sweep.json", &json)?;
            self.write_sweep(dir, &swept)?;
        }
        Ok(())
    }

    /// A sweep's files besides `sweep.json`: each point's `best-VALUE.yaml`, `commands.csv`
    /// and the report.
    fn write_sweep(&self, dir: &OutDir, swept: &Swept) -> Result<(), Failure> {
        let (parameter, values) = (swept.sweep.parameter, &swept.sweep.values);
        let (designs, results) = (&swept.designs, &swept.results);
        for ((v, d), r) in values.iter().zip(designs).zip(results) {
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
        self.write_runs(dir, &found, &search, Vec::new())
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
                violations: d.violations_of(e),
            }
        })
        .collect()
}

/// The sweep's text table, with the violated constraints of each infeasible point.
fn sweep_text(doc: &SweepJson, swept: &Swept) -> String {
    let (designs, results): (&[Design], &[DesignResult]) = (&swept.designs, &swept.results);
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
        for v in d.violations_of(&r.best) {
            text.push_str(&format!("   {:>16}  no feasible layout: the closest violates {v}\n", ""));
        }
    }
    text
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
