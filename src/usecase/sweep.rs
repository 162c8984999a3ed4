//! `optimize --sweep NAME=FROM:TO:STEP`: the design re-solved at each value of one
//! constraint, each point also started from its neighbours' optima.

use std::time::Instant;

use crate::design::search::{self, DesignResult};
use crate::design::{Design, SettingsError, Sweepable};
use crate::geometry::reported_degrees;
use crate::names::Keyword;
use crate::report::{DesignJson, ProblemJson, SweepJson, SweepPoint, number};

use super::optimize::seeded;

/// Most values one sweep may take.
pub const MAX_SWEEP_POINTS: usize = 10_001;

/// A trade-off sweep: one constraint set to each of a list of values, in increasing order.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The constraint swept.
    pub parameter: Sweepable,
    /// Its values (degrees for angles), FROM, FROM + STEP, … ≤ TO.
    pub values: Vec<f64>,
}

/// A sweep specification `NAME=FROM:TO:STEP` that cannot be run; `spec` is the text given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// Not of the form NAME=FROM:TO:STEP.
    #[error("`{spec}`: expected NAME=FROM:TO:STEP, e.g. holding.min=10:60:5")]
    Form { spec: String },
    /// NAME is not a [`Sweepable`] constraint.
    #[error("`{spec}`: `{name}` cannot be swept; allowed: {allowed}")]
    Parameter { spec: String, name: String, allowed: String },
    /// FROM:TO:STEP is not three finite numbers.
    #[error("`{spec}`: FROM:TO:STEP must be three finite numbers, found `{range}`")]
    Numbers { spec: String, range: String },
    /// STEP ≤ 0.
    #[error("`{spec}`: STEP must be > 0, found {step}")]
    Step { spec: String, step: f64 },
    /// FROM > TO.
    #[error("`{spec}`: FROM > TO ({from} > {to}): the values run from FROM up to TO")]
    Order { spec: String, from: f64, to: f64 },
    /// More than [`MAX_SWEEP_POINTS`] values.
    #[error("`{spec}`: STEP too small: {points:.0} points, at most {MAX_SWEEP_POINTS}")]
    Points { spec: String, points: f64 },
    /// A value outside [`Sweepable::range`].
    #[error("`{spec}`: {name} must stay within [{min}, {max}], found {from}..{to}")]
    Range { spec: String, name: String, min: f64, max: f64, from: f64, to: f64 },
}

impl Sweep {
    /// Parses `NAME=FROM:TO:STEP` into the constraint and the values FROM, FROM+STEP, … ≤ TO
    /// (within 1e-9 of a step), each within the constraint's [`Sweepable::range`].
    pub fn parse(spec: &str) -> Result<Sweep, SweepError> {
        let text = || spec.to_string();
        let (name, range) = spec.split_once('=').ok_or_else(|| SweepError::Form { spec: text() })?;
        let parameter = Sweepable::from_name(name).ok_or_else(|| SweepError::Parameter {
            spec: text(),
            name: name.to_string(),
            allowed: Sweepable::names().join(", "),
        })?;
        let parts: Vec<&str> = range.split(':').collect();
        let numbers: Option<Vec<f64>> =
            parts.iter().map(|p| p.trim().parse::<f64>().ok().filter(|x| x.is_finite())).collect();
        let (Some([from, to, step]), 3) = (numbers.as_deref().and_then(|n| <[f64; 3]>::try_from(n).ok()), parts.len())
        else {
            return Err(SweepError::Numbers { spec: text(), range: range.to_string() });
        };
        if step <= 0.0 {
            return Err(SweepError::Step { spec: text(), step });
        }
        if from > to {
            return Err(SweepError::Order { spec: text(), from, to });
        }
        let points = ((to - from) / step + 1e-9).floor() + 1.0;
        if points > MAX_SWEEP_POINTS as f64 {
            return Err(SweepError::Points { spec: text(), points });
        }
        let (min, max) = parameter.range();
        if from < min || to > max {
            return Err(SweepError::Range { spec: text(), name: name.to_string(), min, max, from, to });
        }
        Ok(Sweep { parameter, values: (0..points as usize).map(|k| from + step * k as f64).collect() })
    }

    /// The name of the point at `value`, `NAME=VALUE`.
    fn point(&self, value: f64) -> String {
        format!("{}={}", self.parameter.name(), number(value))
    }

    /// What a user should know before the sweep runs: the values that the template's
    /// elevations make inactive, and those at which no layout meets holding.
    pub fn warnings(&self, design: &Design) -> Vec<String> {
        let mut warnings = self.inactive(design);
        warnings.extend(self.unreachable(design));
        warnings
    }

    /// Warnings for swept values that the template's own elevation range makes inactive.
    fn inactive(&self, design: &Design) -> Vec<String> {
        let (lo, hi) = design.elevation_range();
        let values = self.values.iter().copied();
        let (list, edge, side): (Vec<f64>, f64, &str) = match self.parameter {
            Sweepable::HoldingMin => (values.filter(|v| *v < lo.to_degrees() - 1e-9).collect(), lo, "below"),
            Sweepable::HoldingMax => (values.filter(|v| *v > hi.to_degrees() + 1e-9).collect(), hi, "above"),
            _ => return Vec::new(),
        };
        let round = |x: f64| number(reported_degrees(x));
        let what = format!(
            "inactive: the template's elevations lie within [{}, {}] degrees, so a value {side} {} gives the answer of {}",
            round(lo),
            round(hi),
            round(edge),
            round(edge)
        );
        self.warning(&list, &what)
    }

    /// `--sweep NAME = V1, V2: WHAT` for the swept values `list`; nothing when it is empty.
    fn warning(&self, list: &[f64], what: &str) -> Vec<String> {
        if list.is_empty() {
            return Vec::new();
        }
        let shown: Vec<String> = list.iter().map(|v| number(*v)).collect();
        vec![format!("--sweep {} = {}: {what}", self.parameter.name(), shown.join(", "))]
    }

    /// Warnings for swept values that make `holding` unreachable: above the highest elevation
    /// of some contact's range or the file's `holding.max` (for `holding.min`), below the
    /// lowest elevation of some contact's range or the file's `holding.min` (for
    /// `holding.max`). Every layout of those points violates holding.
    fn unreachable(&self, design: &Design) -> Vec<String> {
        let (top, bottom) = design.holding_limits();
        let (min, max) = design.holding_range();
        let (highest, lowest) = (top.min(max), bottom.max(min));
        let round = |x: f64| number(reported_degrees(x));
        let values = self.values.iter().copied();
        let (list, text): (Vec<f64>, String) = match self.parameter {
            Sweepable::HoldingMin => (
                values.filter(|v| *v > highest.to_degrees() + 1e-9).collect(),
                format!(
                    "above {}° (a contact's elevations reach {}° at most; holding.max is {}°)",
                    round(highest),
                    round(top),
                    round(max)
                ),
            ),
            Sweepable::HoldingMax => (
                values.filter(|v| *v < lowest.to_degrees() - 1e-9).collect(),
                format!(
                    "below {}° (a contact's elevations reach down to {}° only; holding.min is {}°)",
                    round(lowest),
                    round(bottom),
                    round(min)
                ),
            ),
            _ => return Vec::new(),
        };
        self.warning(&list, &format!("no layout meets holding there: {} {text}", self.parameter.name()))
    }
}

/// A sweep's results: one design and search per value.
#[derive(Debug, Clone)]
pub struct Swept {
    /// What was swept.
    pub sweep: Sweep,
    /// The design searched, with the seed it ran with.
    pub template: Design,
    /// The design at each value.
    pub designs: Vec<Design>,
    /// The search at each value, after the neighbours' starts (`from_neighbours`).
    pub results: Vec<DesignResult>,
    /// [`Sweep::warnings`], then what each point's best layout should warn of.
    pub warnings: Vec<String>,
    /// How many of [`Swept::warnings`] came after the searches (the points' own).
    pub lagging: usize,
    /// Wall time of the whole sweep (s).
    pub elapsed_s: f64,
}

impl Swept {
    /// The `optimize --sweep --json` document (docs/json.md) of the problem named `name`.
    pub fn json(&self, name: &str) -> SweepJson {
        let points = self
            .sweep
            .values
            .iter()
            .zip(&self.designs)
            .zip(&self.results)
            .map(|((&value, d), r)| {
                let best = DesignJson::of(d, &r.best);
                SweepPoint {
                    value,
                    objective: best.objective,
                    feasible: best.feasible,
                    evaluations: r.evaluations,
                    best,
                }
            })
            .collect();
        SweepJson {
            name: name.to_string(),
            objective: self.template.objective.name(),
            parameter: self.sweep.parameter.name(),
            problem: ProblemJson::of(&self.template),
            points,
            warnings: self.warnings.clone(),
            elapsed_s: self.elapsed_s,
        }
    }

    /// The warnings of the points' best layouts ([`Swept::lagging`]).
    pub fn lagging(&self) -> &[String] {
        &self.warnings[self.warnings.len() - self.lagging..]
    }
}

/// Runs `sweep` over `design` at `seed` (or the design's own): one search per value, then
/// each point started from its neighbours' optima (`from_neighbours`); `progress` is called
/// now and then with the evaluation count of the search running.
pub fn sweep(
    design: &Design,
    sweep: &Sweep,
    seed: Option<u64>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Swept, SettingsError> {
    let start = Instant::now();
    let template = seeded(design, seed);
    let designs: Vec<Design> = sweep
        .values
        .iter()
        .map(|&v| {
            let mut d = template.clone();
            d.set(sweep.parameter, v);
            d
        })
        .collect();
    let mut results = designs.iter().map(|d| search::optimize(d, progress)).collect::<Result<Vec<_>, _>>()?;
    from_neighbours(&designs, &mut results, progress);
    let mut warnings = sweep.warnings(&template);
    let lagging: Vec<String> = sweep
        .values
        .iter()
        .zip(&designs)
        .zip(&results)
        .flat_map(|((v, d), r)| {
            let at = sweep.point(*v);
            d.warnings(&r.best).into_iter().map(move |w| format!("{at}: {w}"))
        })
        .collect();
    let lagging_count = lagging.len();
    warnings.extend(lagging);
    Ok(Swept {
        sweep: sweep.clone(),
        template,
        designs,
        results,
        warnings,
        lagging: lagging_count,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// Each point polished from its neighbours' best layouts, from the first point to the last
/// and back ([`search::refine`]), then offered its neighbours' best layouts until none is
/// better ([`DesignResult::offer`]). The swept constraints do not change the objective, only
/// what is feasible, so a point whose constraint is looser than its neighbour's can take the
/// neighbour's optimum: it never scores worse than a tighter point (issue: a sweep of
/// `min_separation` scored 0.000350 at 20° and 0.000345 at 25°).
fn from_neighbours(designs: &[Design], results: &mut [DesignResult], progress: &(dyn Fn(usize) + Sync)) {
    let n = designs.len();
    for i in 1..n {
        let start = results[i - 1].best.params.clone();
        results[i] = search::refine(&designs[i], &results[i], &[start], progress);
    }
    for i in (0..n.saturating_sub(1)).rev() {
        let start = results[i + 1].best.params.clone();
        results[i] = search::refine(&designs[i], &results[i], &[start], progress);
    }
    let mut changed = true;
    while changed {
        changed = false;
        for i in 0..n {
            for j in [i.wrapping_sub(1), i + 1].into_iter().filter(|&j| j < n) {
                let offered = designs[i].reported(&results[j].best.params, None);
                changed |= results[i].offer(offered);
            }
        }
    }
}
