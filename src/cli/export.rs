//! `spheredrive export mjcf`: a MuJoCo model of one layout driven at one command.

use std::path::{Path, PathBuf};

use clap::{Subcommand, ValueEnum};
use spheredrive::export::mjcf::{MjcfSettings, Regime};
use spheredrive::export::problem::{ProblemExportError, problem_mjcf};

use super::Failure;
use super::io::{layouts_of, load, out, write_atomic};

#[derive(Subcommand)]
pub enum Export {
    /// MuJoCo MJCF: sphere on a ball joint, rollers as pressed, velocity-driven capsules.
    Mjcf {
        /// Problem file (YAML), or an optimisation result (`optimize --json`, JSON).
        file: PathBuf,
        /// Which command drives the rollers (0-based, as in the JSON `commands` list).
        #[arg(long, default_value_t = 0)]
        command: usize,
        /// Contact settings: `dry` (hard contacts, Coulomb) or `viscous` (MuJoCo defaults).
        #[arg(long, value_enum, default_value_t = RegimeArg::Dry)]
        regime: RegimeArg,
        /// Which candidate of a `candidates:` file (its name); the first by default.
        #[arg(long)]
        candidate: Option<String>,
        /// Multiply the roller speeds (and so every slip) by this factor: dry friction scales
        /// with speed, while MuJoCo's contacts behave best at slips of centimetres per second.
        #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
        speed_scale: f64,
        /// Output file (written atomically); stdout without it.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
}

#[derive(Clone, Copy, ValueEnum)]
pub enum RegimeArg {
    Dry,
    Viscous,
}

/// Runs `export`.
pub fn run(what: &Export) -> Result<(), Failure> {
    let Export::Mjcf { file, command, regime, candidate, speed_scale, output } = what;
    if !(speed_scale.is_finite() && *speed_scale > 0.0) {
        return Err(Failure::Input(format!("--speed-scale {speed_scale}: must be a positive number")));
    }
    let xml = mjcf(file, *command, *regime, candidate.as_deref(), *speed_scale)?;
    match output {
        Some(path) => write_atomic(path, &xml),
        None => out(&xml),
    }
}

fn mjcf(
    file: &Path,
    command: usize,
    regime: RegimeArg,
    candidate: Option<&str>,
    scale: f64,
) -> Result<String, Failure> {
    let problem = load(file)?;
    let layouts = layouts_of(&problem, file)?;
    if candidate.is_none() && layouts.len() > 1 {
        super::say(&format!(
            "{}: {} candidates; exporting the first, `{}` (choose another with --candidate NAME)",
            file.display(),
            layouts.len(),
            layouts.first().name
        ));
    }
    let regime = match regime {
        RegimeArg::Dry => Regime::Dry,
        RegimeArg::Viscous => Regime::Viscous,
    };
    let settings = MjcfSettings { regime, ..MjcfSettings::default() };
    problem_mjcf(&problem, command, candidate, &settings, scale).map_err(|e| {
        let message = format!("{}: {e}", file.display());
        match e {
            ProblemExportError::Simulation(_) => Failure::Other(message),
            _ => Failure::Input(message),
        }
    })
}
