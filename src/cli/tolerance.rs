//! `spheredrive tolerance`: how much each layout's slip grows under its tolerances — the
//! spread over seeded samples, the worst case and the sensitivities.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use spheredrive::problem::NamedLayout;
use spheredrive::report::tolerance::{self, Analysed};
use spheredrive::tolerance::{Analysis, Settings, Tolerances, analyze};

use super::io::{OutDir, layouts_of, load, out, to_json};
use super::{Failure, Output};

const NO_TOLERANCES: &str = "no `tolerances:` section and no contact with its own `tolerances:`; add one, e.g. \
`tolerances: {elevation: 1, tilt: 2, weight: 0.2}` (± degrees, ± relative)";

/// Runs `tolerance` on one file.
pub fn run(file: &Path, output: &Output, samples: usize, seed: u64) -> Result<(), Failure> {
    let problem = load(file)?;
    let settings =
        Settings::new(samples, seed, problem.model).map_err(|e| Failure::Input(format!("--samples: {e}")))?;
    let shown = file.display();
    let layouts: Vec<NamedLayout> = layouts_of(&problem, file)?.iter().cloned().collect();
    if layouts.iter().all(|l| l.tolerances.is_none()) {
        return Err(Failure::Input(format!("{shown}: {NO_TOLERANCES}")));
    }
    let boxes: Vec<Tolerances> =
        layouts.iter().map(|l| l.tolerances.clone().unwrap_or_else(|| Tolerances::zero(l.layout.len()))).collect();
    let dir = OutDir::open(output)?;
    let show = !output.quiet && !output.json && std::io::IsTerminal::is_terminal(&std::io::stderr());
    let start = Instant::now();
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    if show {
        bar.set_style(
            ProgressStyle::with_template("{spinner} {elapsed} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
    }
    let mut analyses: Vec<Analysis> = Vec::with_capacity(layouts.len());
    for (named, tolerances) in layouts.iter().zip(&boxes) {
        let tick = |n: usize| {
            if show && start.elapsed().as_secs_f64() > 1.0 {
                if bar.is_hidden() {
                    bar.set_draw_target(ProgressDrawTarget::stderr());
                }
                bar.set_message(format!("{}: {n} evaluations", named.name));
                bar.tick();
            }
        };
        let analysis = analyze(&named.layout, tolerances, &problem.commands, problem.model, settings, &tick)
            .map_err(|e| Failure::Other(format!("{shown}: {}: {e}", named.name)))?;
        analyses.push(analysis);
    }
    bar.finish_and_clear();
    let elapsed = start.elapsed().as_secs_f64();
    let analysed: Vec<Analysed> = layouts
        .iter()
        .zip(&boxes)
        .zip(&analyses)
        .map(|((n, t), a)| Analysed { name: &n.name, layout: &n.layout, tolerances: t, analysis: a })
        .collect();
    let doc = tolerance::tolerance_json(&problem.name, &problem.model, samples, seed, &analysed, elapsed);
    let json = to_json(&doc)?;
    if output.json {
        out(&format!("{json}\n"))?;
    } else {
        out(&tolerance::tolerance_text_report(&problem.name, &problem.model, &analysed, elapsed))?;
    }
    if let Some(dir) = &dir {
        dir.write("tolerance.json", &json)?;
        let title = format!("Tolerance analysis: {}", problem.name);
        dir.write_report(&tolerance::tolerance_document(&title, &problem.model, samples, seed, &analysed))?;
    }
    Ok(())
}
