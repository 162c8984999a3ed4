//! `spheredrive simulate` (forward kinematics over the file's commands) and `spheredrive
//! inverse` (the same under the `exact` drive policy: the roller speeds for the wanted motions).

use std::path::Path;

use spheredrive::problem::{NamedLayout, Problem};
use spheredrive::report::figures::Run;
use spheredrive::report::{self, pages};
use spheredrive::{CommandSet, DrivePolicy, Kinematics, Simulation};

use super::io::{OutDir, layouts_of, load, out, to_json};
use super::{Failure, Output, stream};

/// Which way the file's commands are run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// The file's drive policy (`simulate`).
    Forward,
    /// The `exact` drive policy whatever the file says (`inverse`).
    Inverse,
}

/// Runs `simulate` or `inverse` on one file.
pub fn run(file: &Path, output: &Output, rows: usize, direction: Direction) -> Result<(), Failure> {
    let mut problem = load(file)?;
    let shown = file.display();
    let layouts: Vec<NamedLayout> = layouts_of(&problem, file)?.iter().cloned().collect();
    let stem = match direction {
        Direction::Forward => "simulate",
        Direction::Inverse => {
            if !matches!(problem.commands, CommandSet::Motions(_)) {
                return Err(Failure::Input(format!(
                    "{shown}: `inverse` needs wanted motions (commands.speed / headings / spin), not commands.roller_speeds"
                )));
            }
            problem.model.drive = DrivePolicy::Exact;
            "inverse"
        }
    };
    let dir = OutDir::open(output)?;
    let streamed = problem.commands.len() > stream::STREAM_ABOVE;
    let kins: Vec<Kinematics> = layouts.iter().map(|n| Kinematics::new(&n.layout)).collect();
    let sims = if streamed {
        stream::simulate(&problem, &layouts, &kins, output.json, dir.as_ref(), stem)
            .map_err(|e| Failure::Other(format!("{shown}: {}", e.message())))?
    } else {
        let run = |(named, kin): (&NamedLayout, &Kinematics)| {
            Simulation::run(kin, &problem.commands, problem.model)
                .map_err(|e| Failure::Other(format!("{shown}: {}: {e}", named.name)))
        };
        layouts.iter().zip(&kins).map(run).collect::<Result<Vec<_>, _>>()?
    };
    for ((named, kin), sim) in layouts.iter().zip(&kins).zip(&sims) {
        if !output.json {
            let table = match direction {
                Direction::Forward => report::text::CommandColumns::Motion,
                Direction::Inverse => report::text::CommandColumns::Speeds,
            };
            out(&report::simulation_text(&named.name, &named.layout, kin, sim, rows, table))?;
            if streamed {
                out(&format!(
                    "   (table and plots sample 1 in {} of {} commands)\n",
                    problem.commands.len().div_ceil(sim.len().max(1)),
                    problem.commands.len()
                ))?;
            }
        }
        for w in report::warnings(kin).into_iter().chain(report::summary_warnings(&sim.summary)) {
            super::say(&format!("warning: {}: {}", named.name, w));
        }
    }
    if !streamed {
        write_stored(&problem, &layouts, &kins, &sims, output, dir.as_ref(), stem)?;
    }
    if let Some(dir) = &dir {
        let runs: Vec<Run> = layouts
            .iter()
            .zip(&sims)
            .map(|(named, sim)| Run { name: &named.name, layout: &named.layout, sim })
            .collect();
        dir.write_report(&pages::simulation_document(&problem.name, &problem.model, &runs))?;
    }
    Ok(())
}

/// The JSON (stdout, `--out`) and CSV of simulations held in memory.
fn write_stored(
    problem: &Problem,
    layouts: &[NamedLayout],
    kins: &[Kinematics],
    sims: &[Simulation],
    output: &Output,
    dir: Option<&OutDir>,
    stem: &str,
) -> Result<(), Failure> {
    let json = to_json(&report::simulation_document(problem, &problem.model, layouts, kins, sims))?;
    if output.json {
        out(&format!("{json}\n"))?;
    }
    if let Some(dir) = dir {
        let entries: Vec<(&str, &Simulation)> = layouts.iter().zip(sims).map(|(n, s)| (n.name.as_str(), s)).collect();
        dir.write(&format!("{stem}.json"), &json)?;
        dir.write("commands.csv", &report::commands_csv(&entries))?;
    }
    Ok(())
}
