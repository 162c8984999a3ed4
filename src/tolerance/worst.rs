//! The worst case over the tolerance box (docs/models.md, "Tolerances and robust design"):
//! the largest peak slip among the points already scored (samples, vertices, the nominal
//! layout), refined by bounded Nelder-Mead runs (argmin) that start from the worst of them and
//! maximise the peak slip with every step clamped into the box.

use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

use super::bounds::Axis;
use super::deviation::clamp;
use crate::geometry::Layout;
use crate::metrics::Summary;

/// The worst layout found in the box.
#[derive(Debug, Clone, PartialEq)]
pub struct WorstCase {
    /// The point of the box, one value per free axis (radians or relative).
    pub point: Vec<f64>,
    /// The deviated layout at that point.
    pub layout: Layout,
    /// Its summary; `summary.peak_slip` is the worst peak slip found.
    pub summary: Summary,
    /// Evaluations of the local search (samples and vertices not counted).
    pub evaluations: usize,
}

/// How hard the local search tries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refinement {
    /// Most runs, each from one of the worst points scored (half from samples, half from
    /// vertices); fewer when the budget would give a run less than 20 (d + 1) evaluations,
    /// none when 0.
    pub starts: usize,
    /// The evaluations all runs may make together, about (0: no local search).
    pub evaluations: usize,
}

impl Refinement {
    /// Runs and iterations per run for a box of `d` dimensions: each Nelder-Mead iteration
    /// costs one or two evaluations after the d + 1 of its first simplex.
    fn plan(&self, d: usize) -> (usize, u64) {
        if self.starts == 0 || self.evaluations == 0 {
            return (0, 0);
        }
        let starts = self.starts.min(self.evaluations / (20 * (d + 1))).max(1);
        let per_run = self.evaluations / starts;
        (starts, (per_run.saturating_sub(d + 1) / 2).max(1) as u64)
    }
}

/// A point already scored: the point and its peak slip.
pub type Scored = (Vec<f64>, f64);

/// The peak slip at a point of the box, `None` when its evaluation failed.
pub type PeakAt<'a> = &'a (dyn Fn(&[f64]) -> Option<f64> + Sync);

/// −peak slip at the clamped point, as argmin minimises (f64::MAX where evaluation failed).
struct NegativePeak<'a> {
    peak: PeakAt<'a>,
    axes: &'a [Axis],
    evaluations: &'a AtomicUsize,
}

impl CostFunction for NegativePeak<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        Ok((self.peak)(&clamp(self.axes, x)).map_or(f64::MAX, |p| -p))
    }
}

/// The `count` highest-peak points of `scored`, highest first (ties in input order), without
/// repeats.
pub fn worst_of(scored: &[Scored], count: usize) -> Vec<Scored> {
    let mut order: Vec<usize> = (0..scored.len()).collect();
    order.sort_by(|&a, &b| scored[b].1.total_cmp(&scored[a].1).then(a.cmp(&b)));
    let mut out: Vec<Scored> = Vec::new();
    for k in order {
        if out.len() == count {
            break;
        }
        if !out.iter().any(|(x, _)| *x == scored[k].0) {
            out.push(scored[k].clone());
        }
    }
    out
}

/// One bounded Nelder-Mead run maximising the peak from `x0`: a simplex of a quarter of
/// each bound towards the centre of the box; returns the best clamped point and its peak.
fn climb(cost: NegativePeak, x0: &[f64], iterations: u64) -> Option<Scored> {
    let axes = cost.axes;
    let mut simplex = vec![x0.to_vec()];
    for (k, a) in axes.iter().enumerate() {
        let mut x = x0.to_vec();
        x[k] += if x0[k] > 0.0 { -0.25 * a.bound } else { 0.25 * a.bound };
        simplex.push(x);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-14).ok()?;
    let res = Executor::new(cost, solver).configure(|st| st.max_iters(iterations)).run().ok()?;
    let best = res.state().get_best_param()?;
    let peak = -res.state().get_best_cost();
    (peak.is_finite() && peak > -f64::MAX).then(|| (clamp(axes, best), peak))
}

/// Refines the worst case: Nelder-Mead runs (in parallel, gathered in start order) from the
/// worst points of `samples` and of `vertices`; returns the highest peak among every point
/// scored and every run's end, with the local search's evaluation count.
pub fn refine(
    peak: PeakAt,
    axes: &[Axis],
    samples: &[Scored],
    vertices: &[Scored],
    refinement: Refinement,
) -> (Option<Scored>, usize) {
    let (runs, iterations) = refinement.plan(axes.len());
    let from_vertices = if vertices.is_empty() { 0 } else { runs / 2 };
    let mut starts = worst_of(samples, runs - from_vertices);
    starts.extend(worst_of(vertices, runs - starts.len()));
    let evaluations = AtomicUsize::new(0);
    let ends: Vec<Option<Scored>> = if axes.is_empty() {
        Vec::new()
    } else {
        starts
            .par_iter()
            .map(|(x0, _)| climb(NegativePeak { peak, axes, evaluations: &evaluations }, x0, iterations))
            .collect()
    };
    let all: Vec<Scored> = samples.iter().chain(vertices).cloned().chain(ends.into_iter().flatten()).collect();
    (worst_of(&all, 1).pop(), evaluations.load(Ordering::Relaxed))
}
