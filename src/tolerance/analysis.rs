//! The tolerance analysis of one layout (docs/models.md, "Tolerances and robust design"):
//! the nominal summary; the spread of the summary metrics over seeded samples of the box;
//! the worst case (samples, vertices, bounded local search); the sensitivities.
//!
//! Reproducible with rayon: the samples are drawn one after another from the seed first, then
//! evaluated in parallel and gathered in sample order.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::bounds::{Axis, Tolerances};
use super::deviation::{clamp, deviate, samples, vertices};
use super::evaluate;
use super::sensitivity::{FirstOrderMiss, Sensitivity, sensitivities};
use super::stats::{Metrics, SummarySpread};
use super::worst::{Refinement, Scored, WorstCase, refine};
use crate::commands::CommandSet;
use crate::geometry::Layout;
use crate::metrics::Summary;
use crate::model::{Model, SlipKind};
use crate::simulation::CommandFailure;

/// Samples an analysis may draw.
pub const SAMPLES: std::ops::RangeInclusive<usize> = 1..=1_000_000;
/// The box's vertices are all visited when there are at most this many (2¹²).
pub const VERTEX_LIMIT: usize = 1 << 12;

/// How an analysis samples and searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Deviation samples drawn (within [`SAMPLES`]).
    pub samples: usize,
    /// Seed of the samples.
    pub seed: u64,
    /// Vertices are visited when the box has at most this many.
    pub vertex_limit: usize,
    /// The local search of the worst case.
    pub refinement: Refinement,
}

impl Settings {
    /// `samples` seeded samples. Under a law that is linear in ω_d (least squares) every
    /// vertex up to [`VERTEX_LIMIT`] and a local search of about max(samples, 200)
    /// evaluations; under the others, where each evaluation solves a friction problem per
    /// command, the vertices only up to samples / 2 and a local search of about samples / 2,
    /// so that the worst case costs at most about what the samples do. At most four runs.
    pub fn new(samples: usize, seed: u64, model: Model) -> Result<Self, AnalysisError> {
        if !SAMPLES.contains(&samples) {
            return Err(AnalysisError::Samples(samples));
        }
        let linear = model.slip.kind() == SlipKind::LeastSquares;
        let (vertex_limit, evaluations) =
            if linear { (VERTEX_LIMIT, samples.max(200)) } else { (VERTEX_LIMIT.min(samples / 2), samples / 2) };
        let refinement = Refinement { starts: 4, evaluations };
        Ok(Settings { samples, seed, vertex_limit, refinement })
    }
}

/// Why an analysis could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The sample count is outside [`SAMPLES`].
    #[error("samples must be within 1..=1000000, found {0}")]
    Samples(usize),
    /// The box is for another number of contacts.
    #[error("the tolerances are for {tolerances} contacts, the layout has {contacts}")]
    Contacts {
        /// Contacts of the layout.
        contacts: usize,
        /// Contacts of the box.
        tolerances: usize,
    },
    /// The nominal layout's evaluation failed (a sample that fails is counted instead).
    #[error("the nominal layout: {0}")]
    Nominal(CommandFailure),
}

/// The tolerance analysis of one layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The nominal layout's summary.
    pub nominal: Summary,
    /// The dimensions of the box (axes with a bound > 0).
    pub axes: Vec<Axis>,
    /// The peak slip (m/s) of each sample whose evaluation succeeded, in sample order.
    pub peaks: Vec<f64>,
    /// The spread of the summary metrics over those samples.
    pub spread: SummarySpread,
    /// Samples whose evaluation failed (a friction solve that did not converge).
    pub failed: usize,
    /// Vertices of the box visited (0 when it has more than the limit, or no dimension).
    pub vertices: usize,
    /// The worst case found.
    pub worst: WorstCase,
    /// ∂(peak slip)/∂ each axis (every axis, bound 0 included), largest effect first.
    pub sensitivities: Vec<Sensitivity>,
}

impl Analysis {
    /// Whether the worst case grew far beyond the sensitivities' first-order bound
    /// ([`FirstOrderMiss`]).
    pub fn first_order_miss(&self) -> Option<FirstOrderMiss> {
        FirstOrderMiss::of(self.nominal.peak_slip, self.worst.summary.peak_slip, self.nominal.rank, &self.sensitivities)
    }
}

/// The metrics at every point, evaluated in parallel and gathered in order (`None` where the
/// evaluation failed); `tick` counts each evaluation.
fn evaluate_all(
    layout: &Layout,
    axes: &[Axis],
    points: &[Vec<f64>],
    commands: &CommandSet,
    model: Model,
    tick: &(dyn Fn() + Sync),
) -> Vec<Option<Metrics>> {
    points
        .par_iter()
        .map(|x| {
            tick();
            evaluate(&deviate(layout, axes, x), commands, model).ok().map(|s| Metrics::from(&s))
        })
        .collect()
}

/// The points whose evaluation succeeded, with their peak slip.
fn scored(points: &[Vec<f64>], results: &[Option<Metrics>]) -> Vec<Scored> {
    points.iter().zip(results).filter_map(|(x, m)| m.map(|m| (x.clone(), m.peak_slip()))).collect()
}

/// The tolerance analysis of `layout` under `commands` and `model`; `progress` is called now
/// and then with the number of evaluations made.
pub fn analyze(
    layout: &Layout,
    tolerances: &Tolerances,
    commands: &CommandSet,
    model: Model,
    settings: Settings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Analysis, AnalysisError> {
    if tolerances.len() != layout.len() {
        return Err(AnalysisError::Contacts { contacts: layout.len(), tolerances: tolerances.len() });
    }
    let nominal = evaluate(layout, commands, model).map_err(AnalysisError::Nominal)?;
    let axes = tolerances.free_axes();
    let count = AtomicUsize::new(1);
    let tick = || {
        let n = count.fetch_add(1, Ordering::Relaxed) + 1;
        if n.is_multiple_of(16) {
            progress(n);
        }
    };
    let points = samples(&axes, tolerances.distribution(), settings.samples, settings.seed);
    let results = if axes.is_empty() {
        vec![Some(Metrics::from(&nominal)); points.len()]
    } else {
        evaluate_all(layout, &axes, &points, commands, model, &tick)
    };
    let mut sampled = vec![(vec![0.0; axes.len()], nominal.peak_slip)];
    sampled.extend(scored(&points, &results));
    let corners = vertices(&axes, settings.vertex_limit).filter(|_| !axes.is_empty()).unwrap_or_default();
    let corner_results = evaluate_all(layout, &axes, &corners, commands, model, &tick);
    let corners = scored(&corners, &corner_results);
    let peak = |x: &[f64]| evaluate(&deviate(layout, &axes, x), commands, model).ok().map(|s| s.peak_slip);
    let (found, evaluations) = refine(&peak, &axes, &sampled, &corners, settings.refinement);
    let point = found.map_or_else(|| vec![0.0; axes.len()], |(x, _)| clamp(&axes, &x));
    let worst_layout = deviate(layout, &axes, &point);
    let summary = evaluate(&worst_layout, commands, model).unwrap_or_else(|_| nominal.clone());
    let metrics: Vec<Metrics> = results.iter().flatten().copied().collect();
    let all_axes = tolerances.axes();
    Ok(Analysis {
        peaks: metrics.iter().map(Metrics::peak_slip).collect(),
        spread: SummarySpread::of(&metrics),
        failed: results.iter().filter(|s| s.is_none()).count(),
        vertices: corner_results.len(),
        worst: WorstCase { point, layout: worst_layout, summary, evaluations },
        sensitivities: sensitivities(layout, &all_axes, commands, model).map_err(AnalysisError::Nominal)?,
        nominal,
        axes,
    })
}
