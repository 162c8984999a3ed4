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
                SpinJson::List(xs) => writeln!(out, "  spin: [{}]", list(&xs)).unwrap(),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{ContactKind, Roller};
    use crate::problem::{self, Subject};

    /// Writes a file for `commands` (the `commands:` text of a parsed file) and reads it back.
    fn round_trip(commands: &str) {
        let text = format!("sphere: {{radius: 0.25}}\nlayout: {{symmetric: {{count: 3, elevation: 1}}}}\n{commands}");
        let given = problem::parse(&text).unwrap();
        let layout = Layout::new(
            0.25,
            vec![
                Roller::new(0.1, 0.35, -1e-8),
                Roller::new(2.0, -0.2, 1.5).with_kind(ContactKind::Omni).with_weight(2.5),
                Roller::new(4.0, 0.0, 0.0).with_kind(ContactKind::Support),
            ],
        );
        let header = ["a header".to_string()];
        let p = ProblemText {
            header: &header,
            name: "a \"quoted\" name: x",
            model: &given.model,
            commands: &given.commands,
            layout: &layout,
        };
        let written = problem_yaml(&p).unwrap();
        let back = problem::parse(&written).unwrap_or_else(|e| panic!("{e}\n{written}"));
        assert!(written.starts_with("# a header\n"), "{written}");
        assert_eq!(back.name, "a \"quoted\" name: x");
        assert_eq!((back.model, &back.commands), (given.model, &given.commands), "{written}");
        let Subject::Layouts(l, None) = &back.subject else { panic!() };
        for (a, b) in l.first().layout.rollers.iter().zip(&layout.rollers) {
            // Angles are written in degrees rounded to 1e-9°.
            for (x, y) in [(a.azimuth, b.azimuth), (a.elevation, b.elevation), (a.tilt, b.tilt)] {
                assert!((x - y).abs() <= 0.6e-9f64.to_radians(), "{x} vs {y}");
            }
            assert_eq!((a.kind, a.weight), (b.kind, b.weight));
        }
    }

    #[test]
    fn every_form_of_commands_reads_back_as_written() {
        round_trip("");
        round_trip("commands: {speed: 0.3, spin: free, headings: [0, 450, 12.5]}\n");
        round_trip("commands: {speed: 0.3, spin: [-4, 0, 4.5], headings: all}\n");
        round_trip("commands: {speed: 2, spin: -1.5e-7, headings: {from: 10, to: 20, count: 3}}\n");
        round_trip("model: {slip: creep, creep_speed: 0.05}\ncommands: {headings: all}\n");
        round_trip(
            "model: {slip: coulomb, drive: exact}\ncommands: {roller_speeds: [[1, -2.5e-20, 3], [0.1, 0.2, 0.3]]}\n",
        );
    }

    #[test]
    fn numbers_are_shortest_round_trip_with_e_notation_at_the_extremes() {
        use crate::report::number;
        assert_eq!(number(0.1), "0.1");
        assert_eq!(number(20.0), "20");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(1.8369701987210297e-16), "1.8369701987210297e-16");
        assert_eq!(number(1e20), "1e20");
        assert_eq!(number(0.00001), "0.00001");
        for x in [std::f64::consts::PI, 1e-300, -123456.789, 2.5e-7] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x);
        }
    }
}
