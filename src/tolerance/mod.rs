//! Tolerance analysis (docs/models.md, "Tolerances and robust design"): how much a layout's
//! slip grows when it is built with errors. A layout's contacts are mounted a little off
//! (azimuth, elevation, tilt), their friction weights μN spread, the sphere is a little
//! smaller or larger; the controller knows the layout it runs on, so each deviated layout is
//! scored as a layout of its own, under the same commands and model.
//!
//! - [`bounds`]: the tolerance box (± per quantity and contact) and its distribution.
//! - [`deviation`]: points of the box, seeded samples and vertices, applied to a layout.
//! - [`stats`]: percentiles of a sample, and the statistics a robust design minimises.
//! - [`worst`]: the worst case over the box, from samples and vertices, refined by a bounded
//!   Nelder-Mead search.
//! - [`sensitivity`]: ∂(peak slip)/∂(each deviation) at the nominal layout.
//! - [`analysis`]: all of them for one layout ([`analysis::analyze`]).
//!
//! Every layout is scored by one call, [`evaluate`], so that a faster summary can take its
//! place without touching the rest.

pub mod analysis;
pub mod bounds;
pub mod deviation;
pub mod sensitivity;
pub mod stats;
pub mod worst;

pub use analysis::{Analysis, AnalysisError, Settings, analyze};
pub use bounds::{Axis, Bounds, Distribution, Quantity, ToleranceError, Tolerances};
pub use deviation::{RollerDeviation, deviate, deviations, samples, vertices};
pub use sensitivity::{FirstOrderMiss, Sensitivity, sensitivities};
pub use stats::{Spread, Statistic, SummarySpread};
pub use worst::WorstCase;

use crate::commands::CommandSet;
use crate::geometry::Layout;
use crate::metrics::Summary;
use crate::model::{Kinematics, Model};
use crate::simulation::{CommandFailure, summarize};

/// The summary of one (deviated) layout over the commands: the one evaluation every sample,
/// vertex, search step and difference quotient makes.
pub fn evaluate(layout: &Layout, commands: &CommandSet, model: Model) -> Result<Summary, CommandFailure> {
    summarize(&Kinematics::new(layout), commands, model)
}
