//! `optimize`: one design search with its result document.

use std::time::Instant;

use crate::design::search::{self, DesignResult};
use crate::design::{Design, SettingsError};
use crate::report::{OptimizeJson, optimize_json};

/// One design search: the design as it ran (its seed included), what it found, how long it
/// took.
#[derive(Debug, Clone)]
pub struct Optimized {
    /// The design searched, with the seed it ran with.
    pub design: Design,
    /// What the search found.
    pub result: DesignResult,
    /// Wall time of the search (s).
    pub elapsed_s: f64,
}

impl Optimized {
    /// The `optimize --json` document (docs/json.md) of the problem named `name`.
    pub fn json(&self, name: &str) -> OptimizeJson {
        optimize_json(name, &self.design, &self.result, self.elapsed_s)
    }
}

/// `design` with `design.solver.seed` replaced by `seed` when one is given (`--seed`).
pub fn seeded(design: &Design, seed: Option<u64>) -> Design {
    let mut design = design.clone();
    if let Some(seed) = seed {
        design.solver.seed = seed;
    }
    design
}

/// Runs the search of `design` (docs/models.md, "Design optimisation") at `seed` (or the
/// design's own); `progress` is called now and then with the evaluation count. Fails only
/// for solver settings outside their ranges.
pub fn optimize(
    design: &Design,
    seed: Option<u64>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Optimized, SettingsError> {
    let design = seeded(design, seed);
    let start = Instant::now();
    let result = search::optimize(&design, progress)?;
    Ok(Optimized { design, result, elapsed_s: start.elapsed().as_secs_f64() })
}
