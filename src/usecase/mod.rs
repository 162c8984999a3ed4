//! The use cases (docs/architecture.md): a validated problem in, a result and its document
//! out, the same for the command line (`src/cli/`) and the Python package (`python/`), which
//! keep only their arguments and their output. [`optimize()`] runs a design's search,
//! [`sweep()`] a trade-off sweep over one constraint; the simulate and inverse documents are
//! [`crate::report::simulate_document`] and [`crate::report::inverse_document`], the
//! tolerance analysis [`crate::report::tolerance::ProblemAnalysis::run`].

pub mod optimize;
pub mod sweep;

pub use optimize::{Optimized, optimize, seeded};
pub use sweep::{MAX_SWEEP_POINTS, Sweep, SweepError, Swept, sweep};
