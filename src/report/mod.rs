//! Result documents (docs/json.md): JSON with the contract's field names, CSV, text tables,
//! report pages and their SVG figures. Everything here builds strings or serde values;
//! writing them is the caller's business.

pub mod csv;
pub mod document;
pub mod explore;
pub mod figures;
pub mod json;
pub mod map;
pub mod pages;
pub mod simulate;
pub mod svg;
pub mod text;
pub mod tolerance;
pub mod yaml;

pub use csv::{commands_csv, csv_header, csv_row, number};
pub use json::{
    CommandJson, CommandsJson, ComparedJson, ComparisonJson, DesignJson, LayoutJson, ModelJson, OptimizeJson,
    ProblemJson, RollerJson, SimulationJson, SolverJson, SweepJson, SweepPoint, command_json, comparison_json,
    optimize_json, outcome_json, simulation_json,
};
pub use simulate::{RunError, SimulateDocument, inverse_document, simulate_document, simulation_document};
pub use text::{optimize_text, paper_text, simulation_text, status_text};
pub use yaml::{ProblemText, UnwritableCommands, problem_yaml};

use crate::model::Kinematics;
use text::fixed;

/// What a user should know about a summary: a roller speed ratio above
/// [`crate::design::DEFAULT_MAX_ROLLER_SPEED_RATIO`] (docs/models.md, "Roller speed ratio").
pub fn summary_warnings(summary: &crate::metrics::Summary) -> Vec<String> {
    let limit = crate::design::DEFAULT_MAX_ROLLER_SPEED_RATIO;
    let ratio = summary.max_roller_speed_ratio.filter(|r| *r > limit);
    ratio
        .map(|r| {
            format!(
                "a roller turns at {} times the commanded surface speed of the sphere (max_roller_speed_ratio > {limit}): \
                 the layout is nearly singular for these motions; check the motors' speed",
                fixed(r, 2)
            )
        })
        .into_iter()
        .collect()
}

/// What a user should know about a layout's kinematics (undetermined directions of ω).
pub fn warnings(kin: &Kinematics) -> Vec<String> {
    let dirs = kin.undetermined_directions();
    match dirs.len() {
        0 => Vec::new(),
        3 => vec!["no contact exerts friction: ω is undetermined in every direction; ω = 0 is reported".into()],
        _ => {
            let list: Vec<String> =
                dirs.iter().map(|d| format!("[{}, {}, {}]", fixed(d.x, 4), fixed(d.y, 4), fixed(d.z, 4))).collect();
            vec![format!(
                "the contacts exert no torque along {}: ω is undetermined there; the minimum-norm ω is reported",
                list.join(" and ")
            )]
        }
    }
}
