//! `simulate` over very large command sets: every command's JSON and CSV row is
//! written as it is computed, and only a sample of the commands is kept in memory (for the
//! text table and the plots), so memory stays bounded however many commands there are.

use std::io::{BufWriter, ErrorKind, Write};

use serde::Serialize;
use spheredrive::problem::{NamedLayout, Problem};
use spheredrive::report::{self, csv_header, csv_row, outcome_json};
use spheredrive::{DrivePolicy, Kinematics, Simulation};

use super::Failure;
use super::io::{AtomicFile, OutDir, closed_is_fine, to_json};

/// Above this many commands `simulate` streams.
pub const STREAM_ABOVE: usize = 100_000;

/// Commands kept in memory per layout while streaming (table rows and plot points).
pub const KEPT: usize = 3_600;

/// Where the streamed text goes: stdout JSON, the JSON file, the CSV file.
struct Sinks {
    stdout: Option<BufWriter<std::io::Stdout>>,
    json: Option<AtomicFile>,
    csv: Option<AtomicFile>,
}

impl Sinks {
    /// Writes JSON text to stdout and the JSON file; stdout closed by its reader is dropped.
    fn json(&mut self, text: &str) -> std::io::Result<()> {
        if let Some(w) = &mut self.stdout
            && let Err(e) = w.write_all(text.as_bytes())
        {
            if e.kind() != ErrorKind::BrokenPipe {
                return Err(e);
            }
            self.stdout = None;
        }
        if let Some(f) = &mut self.json {
            f.out.write_all(text.as_bytes())?;
        }
        Ok(())
    }
}

#[derive(Serialize)]
struct Head<'a> {
    name: &'a str,
    model: report::ModelJson,
    layout: report::LayoutJson,
    no_slip_basis: Vec<Vec<f64>>,
    slip_free: spheredrive::noslip::SlipFree,
    warnings: Vec<String>,
}

/// Streams every layout's simulation; returns the sampled simulations for the table and plots.
pub fn simulate(
    problem: &Problem,
    layouts: &[NamedLayout],
    kins: &[Kinematics],
    json: bool,
    out: Option<&OutDir>,
    stem: &str,
) -> Result<Vec<Simulation>, Failure> {
    let io = |e: std::io::Error| Failure::Other(format!("cannot write the output: {e}"));
    let json_name = format!("{stem}.json");
    let mut sinks = Sinks {
        stdout: json.then(|| BufWriter::new(std::io::stdout())),
        json: out.map(|d| d.create(&json_name)).transpose()?,
        csv: out.map(|d| d.create("commands.csv")).transpose()?,
    };
    let keep = problem.commands.len().div_ceil(KEPT).max(1);
    let exact = problem.model.drive == DrivePolicy::Exact;
    let n = layouts.iter().map(|l| l.layout.len()).max().unwrap_or(0);
    if let Some(f) = &mut sinks.csv {
        f.out.write_all(csv_header(n).as_bytes()).map_err(io)?;
    }
    let from_candidates = problem.layouts().is_ok_and(|l| l.from_candidates);
    if from_candidates {
        sinks.json("{\"candidates\":[").map_err(io)?;
    }
    let mut sims = Vec::new();
    for (li, (named, kin)) in layouts.iter().zip(kins).enumerate() {
        let head = Head {
            name: &named.name,
            model: (&problem.model).into(),
            layout: (&named.layout).into(),
            no_slip_basis: spheredrive::noslip::no_slip_basis(kin),
            slip_free: spheredrive::noslip::slip_free(kin),
            warnings: report::warnings(kin),
        };
        let head = serde_json::to_string(&head).map_err(|e| Failure::Other(format!("cannot encode JSON: {e}")))?;
        let sep = if li > 0 { "," } else { "" };
        sinks.json(&format!("{sep}{},\"commands\":[", &head[..head.len() - 1])).map_err(io)?;
        let mut k = 0usize;
        let mut failure = None;
        let sim = Simulation::run_with(kin, &problem.commands, problem.model, keep, |o| {
            let c = outcome_json(o, kin.radius(), exact);
            let mut text = if k > 0 { String::from(",") } else { String::new() };
            text.push_str(&serde_json::to_string(&c).unwrap_or_default());
            let mut write = || -> std::io::Result<()> {
                sinks.json(&text)?;
                if let Some(f) = &mut sinks.csv {
                    f.out.write_all(csv_row(&named.name, k, &c, n).as_bytes())?;
                }
                Ok(())
            };
            if let Err(e) = write() {
                failure.get_or_insert(e);
            }
            k += 1;
        })
        .map_err(|e| Failure::Other(format!("{}: {e}", named.name)))?;
        if let Some(e) = failure {
            return Err(io(e));
        }
        sinks.json(&format!("],\"summary\":{}}}", to_json(&sim.summary)?)).map_err(io)?;
        sims.push(sim);
    }
    if from_candidates {
        sinks.json("]}").map_err(io)?;
    }
    sinks.json("\n").map_err(io)?;
    if let Some(w) = &mut sinks.stdout {
        w.flush().or_else(closed_is_fine)?;
    }
    for (file, name) in [(sinks.json.take(), json_name.as_str()), (sinks.csv.take(), "commands.csv")] {
        if let (Some(file), Some(dir)) = (file, out) {
            file.finish()?;
            dir.wrote(name);
        }
    }
    Ok(sims)
}
