//! A layout written as a complete problem file (docs/problem-files.md, "Result files of
//! `--out DIR`"): `optimize --out` writes its best layout as `best.yaml`, which
//! `spheredrive simulate` reads back to the same layout, model and commands.

use std::fmt::Write as _;

use super::csv::number;
use super::json::{CommandsJson, HeadingsJson, SpinJson};
use crate::commands::CommandSet;
use crate::geometry::{Layout, reported_degrees};
use crate::model::Model;
use crate::names::Keyword;

/// What a problem file of one layout holds.
#[derive(Debug, Clone, Copy)]
pub struct ProblemText<'a> {
    /// Comment lines at the top (without `#`).
    pub header: &'a [String],
    /// The problem's name.
    pub name: &'a str,
    /// Slip model and drive policy.
    pub model: &'a Model,
    /// The command set.
    pub commands: &'a CommandSet,
    /// The layout (its radius is the sphere's).
    pub layout: &'a Layout,
}

/// Wanted motions built in code from a list cannot be written as `commands:`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "the wanted motions were not given as one speed, spin and heading set, so they cannot be written as a problem file"
)]
pub struct UnwritableCommands;

/// The problem file: header comments, `name`, `sphere`, `model`, `commands` and `layout:`
/// with every contact's kind, angles (degrees, rounded to 1e-9°) and weight.
pub fn problem_yaml(p: &ProblemText) -> Result<String, UnwritableCommands> {
    let mut out = String::new();
    for line in p.header {
        writeln!(out, "# {line}").unwrap();
    }
    let name = serde_json::to_string(p.name).unwrap_or_else(|_| "\"\"".into());
    writeln!(out, "name: {name}").unwrap();
    writeln!(out, "sphere: {{radius: {}}}", number(p.layout.radius)).unwrap();
    write!(out, "model: {{slip: {}, drive: {}", p.model.slip.name(), p.model.drive.name()).unwrap();
    if let Some(s) = p.model.slip.creep_speed() {
        write!(out, ", creep_speed: {}", number(s)).unwrap();
    }
    out.push_str("}\n");
    out.push_str(&commands_yaml(p.commands)?);
    out.push_str("layout:\n  rollers:\n");
    for r in &p.layout.rollers {
        let angle = |x: f64| number(reported_degrees(x));
        writeln!(
            out,
            "    - {{kind: {}, azimuth: {}, elevation: {}, tilt: {}, weight: {}}}",
            r.kind.name(),
            angle(r.azimuth),
            angle(r.elevation),
            angle(r.tilt),
            number(r.weight)
        )
        .unwrap();
    }
    Ok(out)
}

fn commands_yaml(commands: &CommandSet) -> Result<String, UnwritableCommands> {
    let list = |xs: &[f64]| xs.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", ");
    let mut out = String::from("commands:\n");
    match CommandsJson::of(commands).ok_or(UnwritableCommands)? {
        CommandsJson::RollerSpeeds { roller_speeds } => {
            out.push_str("  roller_speeds:\n");
            roller_speeds.iter().for_each(|row| writeln!(out, "    - [{}]", list(row)).unwrap());
        }
        CommandsJson::Motions { speed, spin, headings } => {
            writeln!(out, "  speed: {}", number(speed)).unwrap();
            match spin {
                SpinJson::Value(x) => writeln!(out, "  spin: {}", number(x)).unwrap(),
                SpinJson::Free(word) => writeln!(out, "  spin: {word}").unwrap(),
            }
            match headings {
                HeadingsJson::Sweep { from, to, count } => {
                    writeln!(out, "  headings: {{from: {}, to: {}, count: {count}}}", number(from), number(to)).unwrap()
                }
                HeadingsJson::List(h) => writeln!(out, "  headings: [{}]", list(&h)).unwrap(),
                HeadingsJson::All(word) => writeln!(out, "  headings: {word}").unwrap(),
            }
        }
    }
    Ok(out)
}
