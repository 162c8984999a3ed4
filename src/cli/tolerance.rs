//! `spheredrive tolerance`: how much each layout's slip grows under its tolerances — the
//! spread over seeded samples, the worst case and the sensitivities.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use spheredrive::report::tolerance::{self, ProblemAnalysis, ProblemAnalysisError};
use spheredrive::tolerance::Settings;

use super::io::{OutDir, layouts_of, load, out, to_json};
use super::{Failure, Output};

/// Runs `tolerance` on one file.
pub fn run(file: &Path, output: &Output, samples: usize, seed: u64) -> Result<(), Failure> {
    let problem = load(file)?;
    let settings =
        Settings::new(samples, seed, problem.model).map_err(|e| Failure::Input(format!("--samples: {e}")))?;
    layouts_of(&problem, file)?;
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
    let tick = |name: &str, n: usize| {
        if show && start.elapsed().as_secs_f64() > 1.0 {
            if bar.is_hidden() {
                bar.set_draw_target(ProgressDrawTarget::stderr());
            }
            bar.set_message(format!("{name}: {n} evaluations"));
            bar.tick();
        }
    };
    let run = ProblemAnalysis::run(&problem, settings, &tick);
    bar.finish_and_clear();
    let run = run.map_err(|e| {
        let message = format!("{}: {e}", file.display());
        match e {
            ProblemAnalysisError::Failed { .. } => Failure::Other(message),
            _ => Failure::Input(message),
        }
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    let analysed = run.analysed();
    for a in &analysed {
        a.warnings().iter().for_each(|w| super::say(&format!("warning: {}: {}: {w}", file.display(), a.name)));
    }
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
