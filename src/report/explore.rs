//! What the explorer (`spheredrive explore`, docs/json.md, "explorer API") shows for one point
//! of a design: the summary, the constraint status, and the report's own figures (layout top
//! and side, polar peak slip, slip speed per contact) as SVG text. The page only places them.

use serde::Serialize;

use super::figures::{Run, layout_figure, peak_polar, slip_speed_figure};
use super::yaml::{ProblemText, UnwritableCommands, problem_yaml};
use crate::design::Design;
use crate::landscape::parameters;
use crate::metrics::Summary;
use crate::model::Kinematics;
use crate::simulation::Simulation;

/// Most contacts whose slip speed gets a panel.
pub const SLIP_PANELS: usize = 8;

/// The answer of `POST /api/evaluate` (docs/json.md, "explorer API").
#[derive(Debug, Clone, Serialize)]
pub struct PointJson {
    /// The free parameters (degrees), clamped into their ranges and rounded as reported
    /// (1e-9°), in the order of `GET /api/state`'s `parameters`.
    pub params: Vec<f64>,
    /// The design's objective at the point (`null` where infinite).
    pub objective: Option<f64>,
    /// Every constraint holds.
    pub feasible: bool,
    /// The violated constraints, one sentence each.
    pub violations: Vec<String>,
    /// The `simulate` summary of the layout (`null` when the solve failed).
    pub summary: Option<Summary>,
    /// Why the simulation failed, if it did.
    pub error: Option<String>,
    /// The layout drawing (top and side view).
    pub layout_svg: String,
    /// Peak slip speed against heading (polar).
    pub polar_svg: String,
    /// Slip speed per contact against heading.
    pub slip_speed_svg: String,
}

/// `params` (radians) clamped into their ranges and rounded as reported (1e-9°).
fn reported(design: &Design, params: &[f64]) -> Vec<f64> {
    design.clamped(params).iter().map(|x| crate::geometry::reported_degrees(*x).to_radians()).collect()
}

/// The layout of `params` (radians) as reported, its scores and figures.
pub fn point(design: &Design, name: &str, params: &[f64]) -> PointJson {
    let rounded = reported(design, params);
    let layout = design.layout(&rounded).as_reported();
    let sim = Simulation::run(&Kinematics::new(&layout), &design.commands, design.model);
    let e = design.judge(layout.clone());
    let violations = design.violations(&e.layout, e.summary.as_ref()).iter().map(|v| v.to_string()).collect();
    let objective = Some(e.robust_objective.unwrap_or(e.objective)).filter(|x| x.is_finite());
    let (summary, error, polar_svg, slip_speed_svg) = match &sim {
        Ok(sim) => {
            let runs = [Run { name, layout: &layout, sim }];
            let polar = peak_polar(&runs).to_svg();
            let slips = slip_speed_figure(&runs, SLIP_PANELS).to_svg();
            (Some(sim.summary.clone()), None, polar, slips)
        }
        Err(err) => (None, Some(err.to_string()), String::new(), String::new()),
    };
    PointJson {
        params: design.clamped(params).iter().map(|x| crate::geometry::reported_degrees(*x)).collect(),
        objective,
        feasible: e.feasible(),
        violations,
        summary,
        error,
        layout_svg: layout_figure(name, &layout, crate::report::figures::color(0)).to_svg(),
        polar_svg,
        slip_speed_svg,
    }
}

/// One slider of the page.
#[derive(Debug, Clone, Serialize)]
pub struct SliderJson {
    /// The parameter's name (as `map --x` takes it).
    pub name: String,
    /// Its range (degrees).
    pub lo: f64,
    pub hi: f64,
}

/// The sliders of a design, in parameter order.
pub fn sliders(design: &Design) -> Vec<SliderJson> {
    parameters(design)
        .into_iter()
        .map(|p| SliderJson {
            name: p.name,
            lo: crate::geometry::reported_degrees(p.range.0),
            hi: crate::geometry::reported_degrees(p.range.1),
        })
        .collect()
}

/// The layout of `params` (radians) as a problem file (`GET /api/problem.yaml`): the text
/// `simulate` reads back to the same layout.
pub fn problem_file(design: &Design, name: &str, params: &[f64]) -> Result<String, UnwritableCommands> {
    let rounded = reported(design, params);
    let layout = design.layout(&rounded).as_reported();
    let header =
        ["Saved from `spheredrive explore`.".to_string(), "Run it with `spheredrive simulate` on this file.".into()];
    let text = ProblemText { header: &header, name, model: &design.model, commands: &design.commands, layout: &layout };
    problem_yaml(&text)
}
