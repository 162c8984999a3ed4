//! The `simulate --json` and `inverse --json` documents of a problem (docs/json.md): every
//! layout of the file run over its command set, assembled as one document: a simulation
//! object for a `layout:` file, `{"candidates": [ … ]}` for a `candidates:` list.
//!
//! [`simulate_document`] and [`inverse_document`] run the simulations themselves;
//! [`simulation_document`] assembles simulations a caller has already run.

use serde::Serialize;

use super::json::{SimulationJson, simulation_json};
use crate::commands::CommandSet;
use crate::model::{DrivePolicy, Kinematics, Model};
use crate::problem::{NamedLayout, NoLayouts, Problem};
use crate::simulation::{CommandFailure, Simulation};

/// The `simulate --json` (and `inverse --json`) document.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum SimulateDocument {
    /// A file with `layout:`: its one simulation object.
    Single(Box<SimulationJson>),
    /// A file with `candidates:`: one simulation object per candidate, in file order.
    Candidates {
        /// The candidates' simulation objects.
        candidates: Vec<SimulationJson>,
    },
}

impl SimulateDocument {
    /// The simulation objects, in file order (one for a `layout:` file).
    pub fn simulations(&self) -> &[SimulationJson] {
        match self {
            SimulateDocument::Single(s) => std::slice::from_ref(s.as_ref()),
            SimulateDocument::Candidates { candidates } => candidates,
        }
    }

    /// The document as a JSON value (what `--json` prints).
    pub fn to_value(&self) -> serde_json::Value {
        // Every field is a string, number, bool, array or object with string keys.
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

/// Why a problem's document could not be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RunError {
    /// A design-only file: nothing to simulate.
    #[error(transparent)]
    NoLayouts(#[from] NoLayouts),
    /// `inverse` of a file whose commands are roller speeds.
    #[error("`inverse` needs wanted motions (commands.speed / headings / spin), not commands.roller_speeds")]
    NeedsMotions,
    /// A solver failed on one command of one layout.
    #[error("{layout}: {failure}")]
    Failed {
        /// The layout's name.
        layout: String,
        /// Which command, and what the solver said.
        failure: CommandFailure,
    },
}

/// Assembles the document from simulations already run, one per layout of `problem` (in file
/// order) under `model` (the file's, or with the `exact` drive for `inverse`).
pub fn simulation_document(
    problem: &Problem,
    model: &Model,
    layouts: &[NamedLayout],
    kins: &[Kinematics],
    sims: &[Simulation],
) -> SimulateDocument {
    let mut objects: Vec<SimulationJson> = layouts
        .iter()
        .zip(kins)
        .zip(sims)
        .map(|((named, kin), sim)| simulation_json(&named.name, model, &named.layout, kin, sim))
        .collect();
    let from_candidates = problem.layouts().is_ok_and(|l| l.from_candidates);
    if from_candidates || objects.is_empty() {
        SimulateDocument::Candidates { candidates: objects }
    } else {
        SimulateDocument::Single(Box::new(objects.swap_remove(0)))
    }
}

/// Runs every layout of the file over its commands under its model: the `simulate --json`
/// document.
pub fn simulate_document(problem: &Problem) -> Result<SimulateDocument, RunError> {
    run(problem, problem.model)
}

/// The same under the `exact` drive policy whatever the file says: the roller speeds for the
/// file's wanted motions (the `inverse --json` document).
pub fn inverse_document(problem: &Problem) -> Result<SimulateDocument, RunError> {
    if !matches!(problem.commands, CommandSet::Motions(_)) {
        return Err(RunError::NeedsMotions);
    }
    run(problem, Model { drive: DrivePolicy::Exact, ..problem.model })
}

fn run(problem: &Problem, model: Model) -> Result<SimulateDocument, RunError> {
    let layouts: Vec<NamedLayout> = problem.layouts()?.iter().cloned().collect();
    let kins: Vec<Kinematics> = layouts.iter().map(|n| Kinematics::new(&n.layout)).collect();
    let sims = layouts
        .iter()
        .zip(&kins)
        .map(|(named, kin)| {
            Simulation::run(kin, &problem.commands, model)
                .map_err(|failure| RunError::Failed { layout: named.name.clone(), failure })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(simulation_document(problem, &model, &layouts, &kins, &sims))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::parse;

    const SINGLE: &str = "name: one\nsphere: {radius: 0.1}\ncommands: {headings: [0, 90]}\nlayout: {symmetric: {count: 3, elevation: 30, azimuth: 30}}\n";

    #[test]
    fn a_layout_file_gives_one_object_and_candidates_a_list() {
        let doc = simulate_document(&parse(SINGLE).unwrap()).unwrap().to_value();
        assert_eq!(doc["name"], "one");
        assert_eq!(doc["commands"].as_array().unwrap().len(), 2);
        assert_eq!(doc["model"]["drive"], "tangent");
        let text = "sphere: {radius: 0.1}\ncandidates:\n  - {name: a, symmetric: {count: 3, elevation: 10}}\n";
        let doc = simulate_document(&parse(text).unwrap()).unwrap().to_value();
        assert_eq!(doc["candidates"][0]["name"], "a");
    }

    #[test]
    fn inverse_uses_the_exact_drive_and_needs_wanted_motions() {
        let doc = inverse_document(&parse(SINGLE).unwrap()).unwrap().to_value();
        assert_eq!(doc["model"]["drive"], "exact");
        assert_eq!(doc["commands"][0]["feasible"], true);
        let speeds = "sphere: {radius: 0.1}\ncommands: {roller_speeds: [[1, 0, 0]]}\nlayout: {symmetric: {count: 3, elevation: 30}}\n";
        assert_eq!(inverse_document(&parse(speeds).unwrap()).unwrap_err(), RunError::NeedsMotions);
        let design = "sphere: {radius: 0.1}\ndesign: {symmetric: {count: 3, elevation: [10, 20]}}\n";
        assert_eq!(simulate_document(&parse(design).unwrap()).unwrap_err(), RunError::NoLayouts(NoLayouts));
    }
}
