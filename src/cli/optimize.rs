//! `spheredrive optimize`: one search, or a trade-off sweep over a constraint.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use spheredrive::design::search::{DesignResult, optimize};
use spheredrive::design::{Design, Sweepable};
use spheredrive::report::figures::Run;
use spheredrive::report::pages::{self, SearchFigures};
use spheredrive::report::{self, DesignJson};
use spheredrive::{Keyword, Kinematics, Layout, Simulation};

use super::io::{check_out_dir, load, to_json, write_atomic, write_report};
use super::{Failure, Output};

const NO_FILE: &str = "optimize needs a problem file with a `design:` section, e.g. \
`spheredrive optimize problems/design-paper-holder.yaml`; the shipped design problems are problems/design-*.yaml";

/// Runs `optimize`; exit code 1 (after the report) when no feasible layout was found.
pub fn run(
    file: Option<&Path>,
    output: &Output,
    seed: Option<u64>,
    quiet: bool,
    sweep: Option<&str>,
) -> Result<(), Failure> {
    let file = file.ok_or_else(|| Failure::Input(NO_FILE.into()))?;
    check_out_dir(output.out.as_deref())?;
    let problem = load(file)?;
    let mut design = problem
        .design()
        .cloned()
        .ok_or_else(|| Failure::Input(format!("{}: no `design:` section; {NO_FILE}", file.display())))?;
    if let Some(seed) = seed {
        design.solver.seed = seed;
    }
    let show_progress = !quiet && !output.json && std::io::IsTerminal::is_terminal(&std::io::stderr());
    match sweep {
        None => single(&problem.name, &design, output, show_progress),
        Some(spec) => {
            let (parameter, values) = parse_sweep(spec)?;
            swept(&problem.name, &design, parameter, &values, output, show_progress)
        }
    }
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

fn search(design: &Design, show: bool) -> Result<(DesignResult, f64), Failure> {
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

fn single(name: &str, design: &Design, output: &Output, show: bool) -> Result<(), Failure> {
    let (result, elapsed) = search(design, show)?;
    let json = to_json(&report::optimize_json(name, design, &result, elapsed))?;
    if output.json {
        println!("{json}");
    } else {
        print!("{}", report::optimize_text(name, design, &result, elapsed));
    }
    if let Some(dir) = &output.out {
        write_atomic(&dir.join("optimize.json"), &json)?;
        let named: Vec<(String, Layout)> =
            result.candidates.iter().enumerate().map(|(k, e)| (format!("#{}", k + 1), e.layout.clone())).collect();
        let sims = simulate_all(design, &named)?;
        let runs: Vec<Run> = named.iter().zip(&sims).map(|((n, l), s)| Run { name: n, layout: l, sim: s }).collect();
        let search = SearchFigures { history: &result.history, sweep: None };
        write_report(dir, &pages::optimize_document(name, design.objective.name(), &runs, &search))?;
    }
    if result.best.feasible() {
        Ok(())
    } else {
        Err(Failure::Other("no feasible layout found; the closest one is reported".into()))
    }
}

/// `NAME=FROM:TO:STEP` → the setting and the values FROM, FROM+STEP, … ≤ TO.
fn parse_sweep(spec: &str) -> Result<(Sweepable, Vec<f64>), Failure> {
    let bad = || Failure::Input(format!("--sweep `{spec}`: expected NAME=FROM:TO:STEP, e.g. holding.min=10:60:5"));
    let (name, range) = spec.split_once('=').ok_or_else(bad)?;
    let parameter = Sweepable::from_name(name).ok_or_else(|| {
        Failure::Input(format!("--sweep: `{name}` cannot be swept; allowed: {}", Sweepable::names().join(", ")))
    })?;
    let parts: Vec<f64> =
        range.split(':').map(|p| p.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    let [from, to, step] = parts[..] else { return Err(bad()) };
    if !(from.is_finite() && to.is_finite() && step.is_finite())
        || step <= 0.0
        || to < from
        || (to - from) / step > 10_000.0
    {
        return Err(bad());
    }
    let count = ((to - from) / step + 1e-9).floor() as usize + 1;
    Ok((parameter, (0..count).map(|k| from + step * k as f64).collect()))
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
    points: Vec<SweepPoint>,
    elapsed_s: f64,
}

fn swept(
    name: &str,
    design: &Design,
    parameter: Sweepable,
    values: &[f64],
    output: &Output,
    show: bool,
) -> Result<(), Failure> {
    let start = Instant::now();
    let mut points = Vec::new();
    let mut bests = Vec::new();
    for &value in values {
        let mut d = design.clone();
        d.set(parameter, value);
        let (result, _) = search(&d, show)?;
        bests.push(result.best.layout.clone());
        let best = DesignJson::from(&result.best);
        points.push(SweepPoint {
            value,
            objective: best.objective,
            feasible: best.feasible,
            evaluations: result.evaluations,
            best,
        });
    }
    let doc = SweepJson {
        name,
        objective: design.objective.name(),
        parameter: parameter.name(),
        points,
        elapsed_s: start.elapsed().as_secs_f64(),
    };
    let json = to_json(&doc)?;
    if output.json {
        println!("{json}");
    } else {
        println!("== {name}: best {} against {}", doc.objective, doc.parameter);
        println!("   {:>16}  {:>10}  feasible", doc.parameter, doc.objective);
        for p in &doc.points {
            println!("   {:>16}  {:>10.6}  {}", p.value, p.objective, if p.feasible { "yes" } else { "no" });
        }
    }
    if let Some(dir) = &output.out {
        write_atomic(&dir.join("sweep.json"), &json)?;
        let named: Vec<(String, Layout)> =
            bests.into_iter().zip(values).map(|(l, v)| (format!("{}={v}", parameter.name()), l)).collect();
        let sims = simulate_all(design, &named)?;
        let runs: Vec<Run> = named.iter().zip(&sims).map(|((n, l), s)| Run { name: n, layout: l, sim: s }).collect();
        let points: Vec<[f64; 2]> = doc.points.iter().filter(|p| p.feasible).map(|p| [p.value, p.objective]).collect();
        let search = SearchFigures { history: &[], sweep: Some((parameter.name(), points)) };
        write_report(dir, &pages::optimize_document(name, design.objective.name(), &runs, &search))?;
    }
    Ok(())
}

/// Each layout simulated over the design's command set (for the report's figures).
fn simulate_all(design: &Design, named: &[(String, Layout)]) -> Result<Vec<Simulation>, Failure> {
    named
        .iter()
        .map(|(n, l)| {
            Simulation::run(&Kinematics::new(l), &design.commands, design.model)
                .map_err(|e| Failure::Other(format!("{n}: {e}")))
        })
        .collect()
}
