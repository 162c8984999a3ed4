//! `spheredrive export mjcf`: a MuJoCo model of one layout driven at one command.

use std::path::{Path, PathBuf};

use clap::{Subcommand, ValueEnum};
use spheredrive::export::mjcf::{MjcfSettings, Regime, export};
use spheredrive::{Kinematics, Simulation};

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
        #[arg(long, default_value_t = 1.0)]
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
    let shown = file.display();
    let problem = load(file)?;
    let layouts = layouts_of(&problem, file)?;
    let named = match candidate {
        None => layouts.first(),
        Some(c) => layouts.find(c).ok_or_else(|| {
            let names: Vec<&str> = layouts.iter().map(|l| l.name.as_str()).collect();
            Failure::Input(format!("{shown}: --candidate `{c}` is not in the file; it has {}", names.join(", ")))
        })?,
    };
    let count = problem.commands.len();
    if command >= count {
        return Err(Failure::Input(format!(
            "{shown}: --command {command}: the file has {count} commands (0 to {})",
            count.max(1) - 1
        )));
    }
    let kin = Kinematics::new(&named.layout);
    let sim =
        Simulation::run(&kin, &problem.commands, problem.model).map_err(|e| Failure::Other(format!("{shown}: {e}")))?;
    let regime = match regime {
        RegimeArg::Dry => Regime::Dry,
        RegimeArg::Viscous => Regime::Viscous,
    };
    let settings = MjcfSettings { regime, ..MjcfSettings::default() };
    let title = format!("{} / {} / command {command}", problem.name, named.name);
    let speeds: Vec<f64> = sim.roller_speeds(command).iter().map(|v| v * scale).collect();
    export(&title, &named.layout, &speeds, &settings).map_err(|e| Failure::Input(format!("{shown}: {e}")))
}
