//! The command line: arguments → validated inputs → library calls → stdout / files, one file
//! per command. JSON goes alone on stdout with `--json`; warnings and errors go to stderr.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use spheredrive::Keyword;
use spheredrive::compare::Ranking;

mod check;
mod compare;
mod explore;
mod export;
mod io;
mod map;
mod optimize;
mod paper;
mod simulate;
mod stream;
mod tolerance;

/// A failure, with the exit code it maps to.
#[derive(Debug)]
pub enum Failure {
    /// Bad input (file, field, argument): exit code 2.
    Input(String),
    /// Anything else (an output that cannot be written): exit code 1.
    Other(String),
}

impl Failure {
    /// The process exit code.
    pub fn code(&self) -> u8 {
        match self {
            Failure::Input(_) => 2,
            Failure::Other(_) => 1,
        }
    }

    /// The one-line message.
    pub fn message(&self) -> &str {
        match self {
            Failure::Input(m) | Failure::Other(m) => m,
        }
    }
}

#[derive(Parser)]
#[command(
    name = "spheredrive",
    version,
    about = "Friction rollers driving a sphere: kinematics with slip, and layout design"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
pub struct Output {
    /// Machine-readable result on stdout, nothing else there.
    #[arg(long)]
    pub json: bool,
    /// Folder for the report (report.md, report.html, one .svg per plot) and the data (JSON,
    /// per-command CSV), created when missing; other files in it are left alone.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// No progress spinner, no `wrote FILE` lines.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's three-roller simulation (Patterns I-IV) and print its slip table.
    Paper {
        #[command(flatten)]
        output: Output,
    },
    /// Forward kinematics of the file's layout(s) over its command set.
    Simulate {
        /// Problem file (YAML), or an optimisation result (`optimize --json`, JSON).
        file: PathBuf,
        #[command(flatten)]
        output: Output,
        /// Most command rows in the text table.
        #[arg(long, default_value_t = 12)]
        rows: usize,
    },
    /// Roller speeds for the file's wanted motions (slip-aware inverse kinematics, `exact`).
    Inverse {
        /// Problem file (YAML), or an optimisation result (`optimize --json`, JSON).
        file: PathBuf,
        #[command(flatten)]
        output: Output,
        /// Most command rows in the text table.
        #[arg(long, default_value_t = 12)]
        rows: usize,
    },
    /// Run the file's design problem: the layout that slips least under its constraints.
    Optimize {
        /// Problem file (YAML) with a `design:` section.
        file: Option<PathBuf>,
        #[command(flatten)]
        output: Output,
        /// Seed for the search (overrides design.solver.seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Trade-off sweep: re-solve for each value, e.g. `holding.min=10:60:5` (from:to:step).
        #[arg(long, value_name = "NAME=FROM:TO:STEP")]
        sweep: Option<String>,
    },
    /// Candidate layouts side by side over one command set, ranked (problem files and
    /// `optimize --json` results; the commands and model come from the first file).
    Compare {
        /// Problem files (YAML) and optimisation results (JSON).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[command(flatten)]
        output: Output,
        /// Rank by the design's `nominal` objective or its `robust` one (needs `design.robust`).
        #[arg(long, default_value = "nominal", value_parser = ranking)]
        by: Ranking,
        /// Every column in the text table (it fits 120 columns without).
        #[arg(long)]
        wide: bool,
    },
    /// Export a layout for another tool (`export mjcf FILE`: a MuJoCo model).
    Export {
        #[command(subcommand)]
        what: export::Export,
    },
    /// How much each layout's slip grows under its `tolerances:`: the spread over seeded
    /// samples, the worst case over the tolerance box, and the sensitivities.
    Tolerance {
        /// Problem file (YAML) with a `tolerances:` section.
        file: PathBuf,
        #[command(flatten)]
        output: Output,
        /// Deviation samples per layout (1 to 1,000,000).
        #[arg(long, default_value_t = 1000)]
        samples: usize,
        /// Seed of the samples: the same seed gives the same result.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// The design's objective and feasibility over a grid of two free parameters (a slice
    /// along one without `--y`), through the best layout: map.json, map.csv, map.svg.
    Map {
        /// Problem file (YAML) with a `design:` section, or a layout file (every angle free).
        file: PathBuf,
        /// Parameter across, e.g. `elevation` or `rollers[0].tilt`.
        #[arg(long, value_name = "NAME")]
        x: String,
        /// Parameter up; without it, a 1-D slice along --x (slice.json, slice.csv, slice.svg).
        #[arg(long, value_name = "NAME")]
        y: Option<String>,
        /// Points per axis (1 to 2001).
        #[arg(long, default_value_t = 201)]
        resolution: usize,
        /// Values of the other free parameters (degrees), e.g. `--at tilt=10,azimuth=30`;
        /// the rest stay at the best layout's values.
        #[arg(long, value_name = "NAME=DEGREES")]
        at: Vec<String>,
        #[command(flatten)]
        output: Output,
    },
    /// A page on 127.0.0.1 with a slider per free parameter (or layout angle): the layout,
    /// the slip and the map redrawn on every move. Prints its URL; Ctrl-C ends it.
    Explore {
        /// Problem file (YAML): a design, or a layout (every angle free).
        file: PathBuf,
        /// Port on 127.0.0.1 (0: any free port).
        #[arg(long, default_value_t = 8765)]
        port: u16,
    },
    /// Validate problem files without running them.
    Check {
        /// Problem files (YAML).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// `--by NAME` of `compare`.
fn ranking(name: &str) -> Result<Ranking, String> {
    Ranking::from_name(name)
        .ok_or_else(|| format!("`{name}` is not a ranking; allowed: {}", Ranking::names().join(", ")))
}

/// Writes one line to stderr. A closed stderr (`2>&1 | head`) is not an error, and never a
/// panic as `eprintln!` would make it: the command goes on writing its files.
pub fn say(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// Parses the arguments and runs the command.
pub fn run() -> Result<(), Failure> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = e.exit_code();
            let _ = e.print();
            // clap's usage errors are bad input (2); --help and --version succeed.
            std::process::exit(code);
        }
    };
    match cli.command {
        Command::Paper { output } => paper::run(&output),
        Command::Simulate { file, output, rows } => simulate::run(&file, &output, rows, simulate::Direction::Forward),
        Command::Inverse { file, output, rows } => simulate::run(&file, &output, rows, simulate::Direction::Inverse),
        Command::Check { files } => check::run(&files),
        Command::Explore { file, port } => explore::run(&file, port),
        Command::Map { file, x, y, resolution, at, output } => {
            map::run(&map::MapArgs { file: &file, x: &x, y: y.as_deref(), resolution, at: &at }, &output)
        }
        Command::Tolerance { file, output, samples, seed } => tolerance::run(&file, &output, samples, seed),
        Command::Compare { files, output, by, wide } => compare::run(&files, &output, by, wide),
        Command::Export { what } => export::run(&what),
        Command::Optimize { file, output, seed, sweep } => {
            optimize::run(file.as_deref(), &output, seed, sweep.as_deref())
        }
    }
}
