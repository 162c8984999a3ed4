//! The paper's three-roller simulation (paper §3) as data: `problems/paper.yaml`, four
//! candidate layouts (Patterns I-IV, elevation 0°, 10°, 20°, 30°) over a 360-heading sweep.

use serde::Serialize;

use crate::geometry::{Layout, reported_degrees};
use crate::metrics::SlipExtrema;
use crate::model::Kinematics;
use crate::problem::{self, Problem};
use crate::simulation::{CommandFailure, Simulation};

/// The shipped problem file behind `spheredrive paper`.
pub const PROBLEM_YAML: &str = include_str!("../problems/paper.yaml");

/// The paper's problem, parsed from [`PROBLEM_YAML`].
pub fn problem() -> Problem {
    problem::parse(PROBLEM_YAML).expect("problems/paper.yaml is valid (checked by tests)")
}

/// Achieved travel speed range over the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedRange {
    /// Smallest ‖V‖ (m/s).
    pub min: f64,
    /// Largest ‖V‖ (m/s).
    pub max: f64,
}

/// One pattern's row of the slip table (JSON `patterns[]`, docs/json.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PatternResult {
    /// Pattern name (I, II, III, IV).
    pub name: String,
    /// The shared elevation θ2 in degrees.
    pub elevation: f64,
    /// Achieved ‖V‖ range.
    pub speed: SpeedRange,
    /// Per roller: min/max slip speed and the headings where they occur.
    pub rollers: Vec<SlipExtrema>,
}

/// The slip table of one pattern from its simulation over the heading sweep.
pub fn pattern_result(name: &str, layout: &Layout, sim: &Simulation) -> Option<PatternResult> {
    let rollers = (0..layout.len()).map(|i| sim.slip_extrema(i)).collect::<Option<Vec<_>>>()?;
    let elevation = reported_degrees(layout.rollers.first()?.elevation);
    let speed = SpeedRange { min: sim.summary.min_speed, max: sim.summary.max_speed };
    Some(PatternResult { name: name.to_string(), elevation, speed, rollers })
}

/// One pattern: its row of the slip table, its layout and its simulation.
#[derive(Debug, Clone)]
pub struct PatternRun {
    /// The row of the slip table.
    pub result: PatternResult,
    /// The pattern's layout.
    pub layout: Layout,
    /// Its simulation over the heading sweep.
    pub sim: Simulation,
}

/// Runs every pattern of a problem whose commands are a heading sweep (none for a
/// design-only problem).
pub fn slip_table(problem: &Problem) -> Result<Vec<PatternRun>, CommandFailure> {
    let mut table = Vec::new();
    let Ok(layouts) = problem.layouts() else { return Ok(table) };
    for named in layouts.iter() {
        let sim = Simulation::run(&Kinematics::new(&named.layout), &problem.commands, problem.model)?;
        if let Some(result) = pattern_result(&named.name, &named.layout, &sim) {
            table.push(PatternRun { result, layout: named.layout.clone(), sim });
        }
    }
    Ok(table)
}
