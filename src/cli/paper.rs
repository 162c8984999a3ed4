//! `spheredrive paper`: the paper's three-roller simulation (Patterns I-IV) and its slip table.

use spheredrive::report::figures::Run;
use spheredrive::report::{self, pages};
use spheredrive::{Simulation, paper};

use super::io::{check_out_dir, to_json, write_atomic, write_report};
use super::{Failure, Output};

/// Prints (or writes) the slip table and, with `--out`, Figures 4-9.
pub fn run(output: &Output) -> Result<(), Failure> {
    check_out_dir(output.out.as_deref())?;
    let problem = paper::problem();
    let table = paper::slip_table(&problem).map_err(|e| Failure::Other(format!("paper: {e}")))?;
    let patterns: Vec<_> = table.iter().map(|p| p.result.clone()).collect();
    let json = to_json(&serde_json::json!({ "patterns": patterns }))?;
    if output.json {
        println!("{json}");
    } else {
        print!("{}", report::paper_text(&patterns));
    }
    if let Some(dir) = &output.out {
        let entries: Vec<(&str, &Simulation)> = table.iter().map(|p| (p.result.name.as_str(), &p.sim)).collect();
        write_atomic(&dir.join("paper.json"), &json)?;
        write_atomic(&dir.join("commands.csv"), &report::commands_csv(&entries))?;
        let runs: Vec<Run> =
            table.iter().map(|p| Run { name: &p.result.name, layout: &p.layout, sim: &p.sim }).collect();
        write_report(dir, &pages::paper_document(&patterns, &runs))?;
    }
    Ok(())
}
