//! `spheredrive paper`: the paper's three-roller simulation (Patterns I-IV) and its slip table.

use spheredrive::report::figures::Run;
use spheredrive::report::{self, pages};
use spheredrive::{Simulation, paper};

use super::io::{OutDir, out, to_json};
use super::{Failure, Output};

/// Prints (or writes) the slip table and, with `--out`, Figures 4-9.
pub fn run(output: &Output) -> Result<(), Failure> {
    let dir = OutDir::open(output)?;
    let problem = paper::problem();
    let table = paper::slip_table(&problem).map_err(|e| Failure::Other(format!("paper: {e}")))?;
    let patterns: Vec<_> = table.iter().map(|p| p.result.clone()).collect();
    let json = to_json(&serde_json::json!({ "patterns": patterns }))?;
    if output.json {
        out(&format!("{json}\n"))?;
    } else {
        out(&report::paper_text(&patterns))?;
    }
    if let Some(dir) = &dir {
        let entries: Vec<(&str, &Simulation)> = table.iter().map(|p| (p.result.name.as_str(), &p.sim)).collect();
        dir.write("paper.json", &json)?;
        dir.write("commands.csv", &report::commands_csv(&entries))?;
        let runs: Vec<Run> =
            table.iter().map(|p| Run { name: &p.result.name, layout: &p.layout, sim: &p.sim }).collect();
        dir.write_report(&pages::paper_document(&patterns, &runs))?;
    }
    Ok(())
}
