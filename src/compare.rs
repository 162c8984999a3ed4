//! Candidate layouts side by side (`spheredrive compare`): every candidate simulated over the
//! same command set, scored and put in rank order. With a design problem the score is its
//! objective (or, by [`Ranking::Robust`], its robust objective over the tolerance box) and
//! infeasible candidates rank last; otherwise the peak slip ratio.

use crate::commands::CommandSet;
use crate::design::{Design, Objective, Violation};
use crate::geometry::Layout;
use crate::model::{Kinematics, Model};
use crate::names::{Keyword, keywords};
use crate::simulation::{CommandFailure, Simulation};

/// One candidate's result.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Candidate name.
    pub name: String,
    /// Where it came from (a file name), for the report.
    pub source: String,
    /// The layout.
    pub layout: Layout,
    /// Its simulation over the command set (summary included).
    pub sim: Simulation,
    /// The score it is ranked by (lower is better).
    pub score: f64,
    /// Constraint status under the design problem: total violation (degrees; 0 = feasible).
    pub violation: Option<f64>,
    /// Under `design.robust`: the robust objective over the tolerance box.
    pub robust: Option<f64>,
    /// Each violated constraint under the design problem (empty when feasible or without one).
    pub violations: Vec<Violation>,
}

impl Entry {
    /// False only when a design's constraints are violated.
    pub fn feasible(&self) -> bool {
        self.violation.is_none_or(|v| v <= 0.0)
    }
}

/// Candidates in rank order, best first.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// What the score is.
    pub ranked_by: &'static str,
    /// The entries, best first.
    pub entries: Vec<Entry>,
}

/// A candidate to compare: name, source, layout.
pub type Candidate = (String, String, Layout);

/// A candidate whose simulation failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{candidate}: {failure}")]
pub struct CompareError {
    /// The candidate's name.
    pub candidate: String,
    /// Where its simulation failed.
    pub failure: CommandFailure,
}

keywords! {
    /// Which objective of a design ranks the candidates (`compare --by`).
    pub enum Ranking {
        /// The objective of the nominal layout.
        Nominal => "nominal",
        /// `design.robust`'s statistic of the objective over the tolerance box, with the
        /// constraints over the box.
        Robust => "robust",
    }
}

/// Simulates and ranks the candidates. The score is `design`'s objective (feasible first),
/// else the peak slip ratio (the peak slip for explicit roller speeds); ties keep input order.
pub fn compare(
    candidates: Vec<Candidate>,
    commands: &CommandSet,
    model: Model,
    design: Option<&Design>,
) -> Result<Comparison, CompareError> {
    compare_by(candidates, commands, model, design, Ranking::Nominal)
}

/// [`compare`], ranked by the nominal or the robust objective of `design` (the robust one
/// only where the design has `design.robust`; otherwise the nominal one). Under
/// `design.robust` every entry carries its robust objective either way.
pub fn compare_by(
    candidates: Vec<Candidate>,
    commands: &CommandSet,
    model: Model,
    design: Option<&Design>,
    by: Ranking,
) -> Result<Comparison, CompareError> {
    let robust = design.is_some_and(|d| d.robust.is_some());
    let by = if robust { by } else { Ranking::Nominal };
    let mut entries = Vec::with_capacity(candidates.len());
    for (name, source, layout) in candidates {
        let kin = Kinematics::new(&layout);
        let sim = Simulation::run(&kin, commands, model)
            .map_err(|failure| CompareError { candidate: name.clone(), failure })?;
        let (score, violation, robust, violations) = match design {
            Some(d) => {
                let nominal = d.score(layout.clone(), Some(sim.summary.clone()));
                let over_box = robust.then(|| d.robust_score(nominal.clone()));
                let robust_objective = over_box.as_ref().and_then(|e| e.robust_objective);
                let e = match (by, over_box) {
                    (Ranking::Robust, Some(e)) => e,
                    _ => nominal,
                };
                let violations = d.violations(&layout, Some(&sim.summary));
                (e.robust_objective.unwrap_or(e.objective), Some(e.violation), robust_objective, violations)
            }
            None => (Objective::PeakSlip.of(&sim.summary), None, None, Vec::new()),
        };
        entries.push(Entry { name, source, layout, sim, score, violation, robust, violations });
    }
    entries.sort_by(|a, b| b.feasible().cmp(&a.feasible()).then(a.score.total_cmp(&b.score)));
    let ranked_by = match (design, by) {
        (Some(_), Ranking::Robust) => "robust",
        (Some(d), Ranking::Nominal) => d.objective.name(),
        (None, _) => "peak-slip",
    };
    Ok(Comparison { ranked_by, entries })
}
