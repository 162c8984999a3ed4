//! The command line: arguments → validated inputs → library calls → stdout / files.
//! JSON goes alone on stdout with `--json`; warnings and errors go to stderr.

use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};

mod compare;
mod export;
mod optimize;
mod stream;
use serde::Serialize;

use spheredrive::figures::Run;
use spheredrive::problem::{self, Problem};
use spheredrive::report::document::Document;
use spheredrive::report::pages;
use spheredrive::{CommandSet, DrivePolicy, Kinematics, Simulation, SlipModel, paper, report};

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
    /// Folder (must exist) for the report (report.md, report.html, one .svg per plot) and the
    /// data (JSON, per-command CSV); other files in it are left alone.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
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
        /// Problem file (YAML).
        file: PathBuf,
        #[command(flatten)]
        output: Output,
        /// Most command rows in the text table.
        #[arg(long, default_value_t = 12)]
        rows: usize,
    },
    /// Roller speeds for the file's wanted motions (slip-aware inverse kinematics, `exact`).
    Inverse {
        /// Problem file (YAML).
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
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Trade-off sweep: re-solve for each value, e.g. `holding.min=10:60:5` (from:to:step).
        #[arg(long, value_name = "NAME=FROM:TO:STEP")]
        sweep: Option<String>,
    },
    /// Candidate layouts side by side over one command set, ranked (problem files and
    /// `optimize --json` results; the commands and model come from the first problem file).
    Compare {
        /// Problem files (YAML) and optimisation results (JSON).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[command(flatten)]
        output: Output,
    },
    /// Export a layout for another tool (`export mjcf FILE`: a MuJoCo model).
    Export {
        #[command(subcommand)]
        what: export::Export,
    },
    /// Validate problem files without running them.
    Check {
        /// Problem files (YAML).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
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
        Command::Paper { output } => paper_command(&output),
        Command::Simulate { file, output, rows } => simulate_command(&file, &output, rows, None),
        Command::Inverse { file, output, rows } => simulate_command(&file, &output, rows, Some(DrivePolicy::Exact)),
        Command::Check { files } => check_command(&files),
        Command::Compare { files, output } => compare::run(&files, &output),
        Command::Export { what } => export::run(&what),
        Command::Optimize { file, output, seed, quiet, sweep } => {
            optimize::run(file.as_deref(), &output, seed, quiet, sweep.as_deref())
        }
    }
}

/// Reads and validates a problem file; every error names the file (and line and column).
pub fn load(path: &Path) -> Result<Problem, Failure> {
    let shown = path.display();
    if path.is_dir() {
        return Err(Failure::Input(format!("{shown}: is a directory, expected a problem file (YAML)")));
    }
    let bytes = fs::read(path).map_err(|e| Failure::Input(format!("{shown}: cannot read: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let before = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        Failure::Input(format!("{shown}:{line}:{column}: the file is not UTF-8 text"))
    })?;
    problem::parse(&text).map_err(|e| Failure::Input(format!("{shown}:{e}")))
}

fn check_command(files: &[PathBuf]) -> Result<(), Failure> {
    let mut first_error = None;
    for f in files {
        match load(f) {
            Ok(p) => eprintln!(
                "{}: ok ({}: {} layout(s), {} commands)",
                f.display(),
                p.name,
                p.layouts.len(),
                p.commands.len()
            ),
            Err(e) => {
                eprintln!("{}", e.message());
                first_error.get_or_insert(e);
            }
        }
    }
    match first_error {
        // Every message was printed above; the last line says how many failed.
        Some(_) => Err(Failure::Input("check: some problem files are not valid".into())),
        None => Ok(()),
    }
}

/// `simulate`, or `inverse` when `drive` overrides the file's drive policy with `exact`.
fn simulate_command(file: &Path, output: &Output, rows: usize, drive: Option<DrivePolicy>) -> Result<(), Failure> {
    check_out_dir(output.out.as_deref())?;
    let mut problem = load(file)?;
    if let Some(drive) = drive {
        inverse_applies(file, &problem)?;
        problem.model.drive = drive;
    }
    let stem = if drive.is_some() { "inverse" } else { "simulate" };
    let streamed = problem.commands.len() > stream::STREAM_ABOVE;
    let kins: Vec<Kinematics> = problem.layouts.iter().map(|n| Kinematics::new(&n.layout)).collect();
    let sims = if streamed {
        stream::simulate(&problem, &kins, output.json, output.out.as_deref(), stem)
            .map_err(|e| Failure::Other(format!("{}: {}", file.display(), e.message())))?
    } else {
        let run = |(named, kin): (&problem::NamedLayout, &Kinematics)| {
            Simulation::run(kin, &problem.commands, problem.model)
                .map_err(|e| Failure::Other(format!("{}: {}: {e}", file.display(), named.name)))
        };
        problem.layouts.iter().zip(&kins).map(run).collect::<Result<Vec<_>, _>>()?
    };
    for ((named, kin), sim) in problem.layouts.iter().zip(&kins).zip(&sims) {
        if !output.json {
            print!("{}", report::simulation_text(&named.name, &named.layout, kin, sim, rows));
            if streamed {
                println!(
                    "   (table and plots sample 1 in {} of {} commands)",
                    problem.commands.len().div_ceil(sim.len().max(1)),
                    problem.commands.len()
                );
            }
        }
        for w in report::warnings(kin) {
            eprintln!("warning: {}: {}", named.name, w);
        }
    }
    if !streamed {
        write_stored(&problem, &kins, &sims, output, stem)?;
    }
    if let Some(dir) = &output.out {
        let runs: Vec<Run> = problem
            .layouts
            .iter()
            .zip(&sims)
            .map(|(named, sim)| Run { name: &named.name, layout: &named.layout, sim })
            .collect();
        write_report(dir, &pages::simulation_document(&problem.name, &problem.model, &runs))?;
    }
    Ok(())
}

/// The JSON (stdout, `--out`) and CSV of simulations held in memory.
fn write_stored(
    problem: &Problem,
    kins: &[Kinematics],
    sims: &[Simulation],
    output: &Output,
    stem: &str,
) -> Result<(), Failure> {
    let objects: Vec<_> = problem
        .layouts
        .iter()
        .zip(kins)
        .zip(sims)
        .map(|((named, kin), sim)| report::simulation_json(&named.name, &problem.model, &named.layout, kin, sim))
        .collect();
    let json = if problem.from_candidates {
        to_json(&serde_json::json!({ "candidates": objects }))?
    } else {
        to_json(&objects[0])?
    };
    if output.json {
        println!("{json}");
    }
    if let Some(dir) = &output.out {
        let entries: Vec<(&str, &Simulation)> =
            problem.layouts.iter().zip(sims).map(|(n, s)| (n.name.as_str(), s)).collect();
        write_atomic(&dir.join(format!("{stem}.json")), &json)?;
        write_atomic(&dir.join("commands.csv"), &report::commands_csv(&entries))?;
    }
    Ok(())
}

/// `inverse` needs wanted motions, and (under creep) a fixed spin.
fn inverse_applies(file: &Path, problem: &Problem) -> Result<(), Failure> {
    if !matches!(problem.commands, CommandSet::Motions(_)) {
        return Err(Failure::Input(format!(
            "{}: `inverse` needs wanted motions (commands.speed / headings / spin), not commands.roller_speeds",
            file.display()
        )));
    }
    if let (SlipModel::Creep { .. }, CommandSet::Motions(m)) = (problem.model.slip, &problem.commands)
        && m.free_spin
    {
        return Err(Failure::Input(format!(
            "{}: `inverse` with commands.spin: free is available under least-squares and coulomb, not creep (not implemented)",
            file.display()
        )));
    }
    Ok(())
}

fn paper_command(output: &Output) -> Result<(), Failure> {
    check_out_dir(output.out.as_deref())?;
    let problem = paper::problem();
    let table = paper::slip_table(&problem).map_err(|e| Failure::Other(format!("paper: {e}")))?;
    let patterns: Vec<_> = table.iter().map(|(p, _)| p.clone()).collect();
    let json = to_json(&serde_json::json!({ "patterns": patterns }))?;
    if output.json {
        println!("{json}");
    } else {
        print!("{}", report::paper_text(&patterns));
    }
    if let Some(dir) = &output.out {
        let entries: Vec<(&str, &Simulation)> = table.iter().map(|(p, s)| (p.name.as_str(), s)).collect();
        write_atomic(&dir.join("paper.json"), &json)?;
        write_atomic(&dir.join("commands.csv"), &report::commands_csv(&entries))?;
        let runs: Vec<Run> = problem
            .layouts
            .iter()
            .zip(&table)
            .map(|(named, (p, sim))| Run { name: &p.name, layout: &named.layout, sim })
            .collect();
        write_report(dir, &pages::paper_document(&patterns, &runs))?;
    }
    Ok(())
}

pub fn to_json<T: Serialize>(value: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(value).map_err(|e| Failure::Other(format!("cannot encode JSON: {e}")))
}

/// Fails early, before any work, when `--out` is not a writable folder.
pub fn check_out_dir(dir: Option<&Path>) -> Result<(), Failure> {
    let Some(dir) = dir else { return Ok(()) };
    if !dir.is_dir() {
        return Err(Failure::Input(format!("--out {}: no such folder (create it first)", dir.display())));
    }
    let probe = dir.join(format!(".spheredrive-probe-{}", std::process::id()));
    fs::write(&probe, b"")
        .and_then(|_| fs::remove_file(&probe))
        .map_err(|e| Failure::Input(format!("--out {}: folder is not writable: {e}", dir.display())))
}

/// Writes every file of a report (report.md, report.html, the plots), each atomically.
pub fn write_report(dir: &Path, doc: &Document) -> Result<(), Failure> {
    doc.files().iter().try_for_each(|(name, text)| write_atomic(&dir.join(name), text))
}

/// Writes a file whole or not at all: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &Path, contents: &str) -> Result<(), Failure> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(contents.as_bytes()).and_then(|_| f.sync_all()))
        .and_then(|_| fs::rename(&tmp, path));
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        Failure::Other(format!("{}: cannot write: {e}", path.display()))
    })
}
