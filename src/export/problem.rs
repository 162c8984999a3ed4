//! The MJCF of a problem file's layout at one of its commands (what `spheredrive export mjcf`
//! writes): the layout (the first, or a named candidate), the roller speeds the file's model
//! gives at that command, optionally scaled, exported by [`super::mjcf::export`].

use crate::model::Kinematics;
use crate::problem::{NoLayouts, Problem};
use crate::simulation::{CommandFailure, Simulation};

use super::mjcf::{ExportError, MjcfSettings, export};

/// Why a problem's layout could not be exported.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProblemExportError {
    /// A design-only file.
    #[error(transparent)]
    NoLayouts(#[from] NoLayouts),
    /// No candidate of that name.
    #[error("candidate `{name}` is not in the file; it has {}", .names.join(", "))]
    UnknownCandidate {
        /// The name asked for.
        name: String,
        /// The file's candidate names.
        names: Vec<String>,
    },
    /// A command index past the end of the command set.
    #[error("command {command}: the file has {count} commands (0 to {})", .count.max(&1) - 1)]
    CommandOutOfRange {
        /// The index asked for (0-based).
        command: usize,
        /// How many commands the file has.
        count: usize,
    },
    /// The speed scale is not a positive number.
    #[error("speed scale {0}: must be a positive number")]
    SpeedScale(String),
    /// The simulation that gives the roller speeds failed.
    #[error(transparent)]
    Simulation(#[from] CommandFailure),
    /// The layout cannot be modelled in MJCF.
    #[error(transparent)]
    Export(#[from] ExportError),
}

/// The MJCF of `problem`'s layout (`candidate` by name, else the first) driven at the roller
/// speeds of command `command` (0-based, as in the JSON `commands` list) under the file's
/// model, times `speed_scale` (dry friction scales with speed, while MuJoCo's contacts behave
/// best at slips of centimetres per second). The model is titled
/// `PROBLEM / LAYOUT / command K` (`PROBLEM / command K` where the layout bears the problem's
/// name: a `layout:` file).
pub fn problem_mjcf(
    problem: &Problem,
    command: usize,
    candidate: Option<&str>,
    settings: &MjcfSettings,
    speed_scale: f64,
) -> Result<String, ProblemExportError> {
    if !(speed_scale.is_finite() && speed_scale > 0.0) {
        return Err(ProblemExportError::SpeedScale(speed_scale.to_string()));
    }
    let layouts = problem.layouts()?;
    let named = match candidate {
        None => layouts.first(),
        Some(c) => layouts.find(c).ok_or_else(|| ProblemExportError::UnknownCandidate {
            name: c.to_string(),
            names: layouts.iter().map(|l| l.name.clone()).collect(),
        })?,
    };
    let count = problem.commands.len();
    if command >= count {
        return Err(ProblemExportError::CommandOutOfRange { command, count });
    }
    let kin = Kinematics::new(&named.layout);
    let sim = Simulation::run(&kin, &problem.commands, problem.model)?;
    let title = if named.name == problem.name {
        format!("{} / command {command}", problem.name)
    } else {
        format!("{} / {} / command {command}", problem.name, named.name)
    };
    let speeds: Vec<f64> = sim.roller_speeds(command).iter().map(|v| v * speed_scale).collect();
    Ok(export(&title, &named.layout, &speeds, settings)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::parse;

    const FILE: &str = "name: p\nsphere: {radius: 0.1}\ncommands: {headings: [0, 90]}\ncandidates:\n  - {name: a, symmetric: {count: 3, elevation: 10}}\n  - {name: b, symmetric: {count: 3, elevation: 20}}\n";

    #[test]
    fn picks_the_candidate_and_command_and_refuses_the_others() {
        let p = parse(FILE).unwrap();
        let s = MjcfSettings::default();
        let xml = problem_mjcf(&p, 1, Some("b"), &s, 1.0).unwrap();
        assert!(xml.contains("spheredrive: p / b / command 1"), "{xml}");
        let e = problem_mjcf(&p, 0, Some("c"), &s, 1.0).unwrap_err();
        assert_eq!(e.to_string(), "candidate `c` is not in the file; it has a, b");
        let e = problem_mjcf(&p, 2, None, &s, 1.0).unwrap_err();
        assert_eq!(e.to_string(), "command 2: the file has 2 commands (0 to 1)");
        assert!(matches!(problem_mjcf(&p, 0, None, &s, 0.0), Err(ProblemExportError::SpeedScale(_))));
        // One `layout:` is named as its problem: the name once.
        let one = parse("name: q\nsphere: {radius: 0.1}\nlayout: {symmetric: {count: 3, elevation: 10}}\n").unwrap();
        let xml = problem_mjcf(&one, 0, None, &s, 1.0).unwrap();
        assert!(xml.contains("model=\"spheredrive: q / command 0\""), "{xml}");
    }
}
