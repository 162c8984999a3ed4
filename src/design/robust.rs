//! Robust design (docs/models.md, "Tolerances and robust design"): a design is scored over
//! its tolerance box. The hard constraints must hold for every layout in the box (holding:
//! θ2 ± its tolerance within `holding`; separation: the pair's angle less the largest moves of
//! both contact points at least `min_separation`; transmission and feasibility at every
//! deviated layout scored), and the objective is a statistic of the per-sample objective over
//! one fixed, seeded set of deviations (common random numbers: every candidate sees the same
//! deviations, so the search sees a smooth function).

use std::borrow::Cow;

use super::{Design, Evaluation};
use crate::geometry::{Layout, great_circle_angle};
use crate::tolerance::{self, Axis, Statistic, Tolerances, deviate, samples, vertices};

/// Samples a robust design may draw.
pub const ROBUST_SAMPLES: std::ops::RangeInclusive<usize> = 1..=1_000_000;
/// Under `worst-case` the box's vertices join the samples when there are at most this many.
pub const ROBUST_VERTICES: usize = 64;

/// `design.robust` with its tolerance box and the fixed deviations it scores over.
#[derive(Debug, Clone, PartialEq)]
pub struct Robust {
    tolerances: Tolerances,
    statistic: Statistic,
    samples: usize,
    axes: Vec<Axis>,
    seed: u64,
    points: Vec<Vec<f64>>,
}

/// A sample count outside [`ROBUST_SAMPLES`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("design.robust.samples must be within 1..=1000000, found {0}")]
pub struct RobustSamples(pub usize);

impl Robust {
    /// Scores over `samples` deviations of `tolerances` drawn from `seed` (the design's
    /// `solver.seed`); under `worst-case` also over the vertices (when ≤ 64), and the nominal
    /// layout's own objective joins the maximum.
    pub fn new(tolerances: Tolerances, statistic: Statistic, samples: usize, seed: u64) -> Result<Self, RobustSamples> {
        if !ROBUST_SAMPLES.contains(&samples) {
            return Err(RobustSamples(samples));
        }
        let axes = tolerances.free_axes();
        let mut robust = Robust { tolerances, statistic, samples, axes, seed, points: Vec::new() };
        robust.points = robust.draw(seed);
        Ok(robust)
    }

    fn draw(&self, seed: u64) -> Vec<Vec<f64>> {
        let mut points = samples(&self.axes, self.tolerances.distribution(), self.samples, seed);
        if self.statistic == Statistic::WorstCase {
            points.extend(vertices(&self.axes, ROBUST_VERTICES).filter(|_| !self.axes.is_empty()).unwrap_or_default());
        }
        points
    }

    /// The tolerance box.
    pub fn tolerances(&self) -> &Tolerances {
        &self.tolerances
    }

    /// The statistic minimised.
    pub fn statistic(&self) -> Statistic {
        self.statistic
    }

    /// Samples drawn.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The seed the points were drawn from.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The points scored for seed `seed`: drawn once for the seed given to [`Robust::new`],
    /// drawn again for another (`optimize --seed`).
    pub fn points(&self, seed: u64) -> Cow<'_, [Vec<f64>]> {
        if seed == self.seed { Cow::Borrowed(&self.points) } else { Cow::Owned(self.draw(seed)) }
    }

    /// The same box and statistic with the points drawn from `seed`.
    pub fn reseeded(&self, seed: u64) -> Self {
        Robust { seed, points: self.draw(seed), ..self.clone() }
    }

    /// The largest angle (radians) contact i's point can move on the sphere within the box:
    /// b_θ1 max cos θ2 + b_θ2 over θ2 ± b_θ2.
    fn reach(&self, layout: &Layout, i: usize) -> f64 {
        let b = self.tolerances.roller(i);
        let (b1, b2) = (b.get(tolerance::Quantity::Azimuth), b.get(tolerance::Quantity::Elevation));
        let lowest = (layout.rollers[i].elevation.abs() - b2).max(0.0);
        b1 * lowest.cos() + b2
    }
}

impl Design {
    /// Holding and separation shortfalls (degrees) over the whole box of `robust`.
    fn box_violation(&self, robust: &Robust, layout: &Layout) -> f64 {
        let mut v = 0.0;
        if let Some((lo, hi)) = self.constraints.holding {
            for (i, r) in layout.rollers.iter().enumerate() {
                let b = robust.tolerances.elevation(i);
                v += (lo - (r.elevation - b)).max(0.0).to_degrees() + ((r.elevation + b) - hi).max(0.0).to_degrees();
            }
        }
        if let Some(min) = self.constraints.min_separation {
            let normals: Vec<_> = layout.rollers.iter().map(|r| r.frame().normal).collect();
            for i in 0..normals.len() {
                for j in i + 1..normals.len() {
                    let least = great_circle_angle(&normals[i], &normals[j])
                        - robust.reach(layout, i)
                        - robust.reach(layout, j);
                    v += (min - least).max(0.0).to_degrees();
                }
            }
        }
        v
    }

    /// Adds the robust objective and the constraints over the box to a nominal evaluation:
    /// `robust_objective` = the statistic of the objective over the deviated layouts, and
    /// `violation` = the box's holding and separation shortfalls + the largest of the nominal
    /// layout's violation and of what each deviated layout's summary violates (infeasible
    /// commands, transmission, rank). Unchanged without `design.robust`.
    pub fn robust_score(&self, nominal: Evaluation) -> Evaluation {
        let Some(robust) = &self.robust else { return nominal };
        let points = robust.points(self.solver.seed);
        let mut objectives = Vec::with_capacity(points.len() + 1);
        if robust.statistic == Statistic::WorstCase {
            objectives.push(nominal.objective);
        }
        let mut worst_violation = nominal.violation;
        for x in points.iter() {
            let layout = deviate(&nominal.layout, &robust.axes, x);
            let summary = tolerance::evaluate(&layout, &self.commands, self.model).ok();
            let (objective, violation) = self.rate_summary(summary.as_ref());
            objectives.push(objective);
            worst_violation = worst_violation.max(violation);
        }
        let violation = self.box_violation(robust, &nominal.layout) + worst_violation;
        Evaluation { robust_objective: Some(robust.statistic.of(&objectives)), violation, ..nominal }
    }
}
