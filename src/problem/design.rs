//! Validation of `design:` (docs/problem-files.md): template, constraints, objective, solver.

use serde_saphyr::Spanned;

use super::schema::{AngleSpec, ConstraintsSpec, DesignSpec, RollerSpec, SolverSpec, SymmetricSpec};
use super::{MAX_CONTACTS, ProblemError, keyword, kind, located, weight};
use crate::design::{
    Angle, Constraints, ITERATIONS, Objective, POPULATION, RESTARTS, RollerTemplate, SolverSettings, Template,
};

/// The validated parts of `design:` that do not depend on the rest of the file.
pub struct DesignParts {
    pub template: Template,
    pub constraints: Constraints,
    pub objective: Objective,
    pub solver: SolverSettings,
}

impl DesignParts {
    /// Number of contacts of the template.
    pub fn contacts(&self) -> usize {
        match &self.template {
            Template::Symmetric { count, .. } => *count,
            Template::Rollers(list) => list.len(),
        }
    }
}

pub fn validate(spec: &Spanned<DesignSpec>) -> Result<DesignParts, ProblemError> {
    let d = &spec.value;
    let template = match d.layout() {
        (Some(_), Some(s)) => {
            return Err(located(s, "design", "design: give either `rollers:` or `symmetric:`, not both".into()));
        }
        (None, None) => return Err(located(spec, "design", "design needs `rollers:` or `symmetric:`".into())),
        (Some(list), None) => {
            if list.value.is_empty() || list.value.len() > MAX_CONTACTS {
                return Err(located(
                    list,
                    "design.rollers",
                    format!("design.rollers needs 1..={MAX_CONTACTS} contacts"),
                ));
            }
            let rollers = list.value.iter().enumerate().map(|(i, r)| roller(r, &format!("design.rollers[{i}]"), true));
            Template::Rollers(rollers.collect::<Result<_, _>>()?)
        }
        (None, Some(s)) => {
            let (count, first) = symmetric(s, "design.symmetric", true)?;
            Template::Symmetric { count, first }
        }
    };
    Ok(DesignParts {
        template,
        constraints: constraints(d.constraints.as_ref())?,
        objective: objective(d.objective.as_ref())?,
        solver: solver(d.solver.as_ref())?,
    })
}

/// An angle in degrees, or a range if `ranges` (under `design:`); elevations within [-90, 90].
fn angle(s: &Spanned<AngleSpec>, field: &str, elevation: bool, ranges: bool) -> Result<Angle, ProblemError> {
    if !ranges && matches!(s.value, AngleSpec::Range(..)) {
        return Err(located(s, field, format!("{field}: a range [lo, hi] is only allowed under `design:`")));
    }
    let check = |x: f64| -> Result<f64, ProblemError> {
        if !x.is_finite() {
            return Err(located(s, field, format!("{field} must be finite degrees, found {x}")));
        }
        if elevation && !(-90.0..=90.0).contains(&x) {
            return Err(located(s, field, format!("{field} must be within [-90, 90] degrees, found {x}")));
        }
        Ok(x.to_radians())
    };
    match s.value {
        AngleSpec::Fixed(x) => Ok(Angle::Fixed(check(x)?)),
        AngleSpec::Range(lo, hi) => {
            let (lo, hi) = (check(lo)?, check(hi)?);
            if lo > hi {
                let (a, b) = (lo.to_degrees(), hi.to_degrees());
                return Err(located(s, field, format!("{field}: range [{a}, {b}] has lo > hi")));
            }
            Ok(if lo == hi { Angle::Fixed(lo) } else { Angle::Free(lo, hi) })
        }
    }
}

fn optional(s: &Option<Spanned<AngleSpec>>, field: &str, ranges: bool) -> Result<Angle, ProblemError> {
    s.as_ref().map_or(Ok(Angle::Fixed(0.0)), |a| angle(a, field, false, ranges))
}

/// One contact (`rollers[i]`); `ranges` allows free angles (only under `design:`).
pub(super) fn roller(spec: &Spanned<RollerSpec>, field: &str, ranges: bool) -> Result<RollerTemplate, ProblemError> {
    let r = &spec.value;
    Ok(RollerTemplate {
        azimuth: angle(&r.azimuth, &format!("{field}.azimuth"), false, ranges)?,
        elevation: angle(&r.elevation, &format!("{field}.elevation"), true, ranges)?,
        tilt: optional(&r.tilt, &format!("{field}.tilt"), ranges)?,
        kind: kind(&r.kind, field)?,
        weight: weight(&r.weight, field)?,
    })
}

/// `symmetric:` as a contact count and the first contact.
pub(super) fn symmetric(
    spec: &Spanned<SymmetricSpec>,
    field: &str,
    ranges: bool,
) -> Result<(usize, RollerTemplate), ProblemError> {
    let s = &spec.value;
    let count = s.count.value;
    if count < 1 || count as usize > MAX_CONTACTS {
        return Err(located(
            &s.count,
            &format!("{field}.count"),
            format!("{field}.count must be within 1..={MAX_CONTACTS}, found {count}"),
        ));
    }
    let first = RollerTemplate {
        azimuth: optional(&s.azimuth, &format!("{field}.azimuth"), ranges)?,
        elevation: angle(&s.elevation, &format!("{field}.elevation"), true, ranges)?,
        tilt: optional(&s.tilt, &format!("{field}.tilt"), ranges)?,
        kind: kind(&s.kind, field)?,
        weight: weight(&s.weight, field)?,
    };
    Ok((count as usize, first))
}

fn constraints(spec: Option<&ConstraintsSpec>) -> Result<Constraints, ProblemError> {
    let Some(c) = spec else { return Ok(Constraints::default()) };
    let holding = match &c.holding {
        None => None,
        Some(h) => match angle(h, "design.constraints.holding", true, true)? {
            Angle::Free(lo, hi) => Some((lo, hi)),
            Angle::Fixed(x) if matches!(h.value, AngleSpec::Range(..)) => Some((x, x)),
            Angle::Fixed(_) => {
                return Err(located(
                    h,
                    "design.constraints.holding",
                    "design.constraints.holding must be a range [min, max] in degrees".into(),
                ));
            }
        },
    };
    let nonnegative = |s: &Option<Spanned<f64>>, field: &str, max: f64| -> Result<Option<f64>, ProblemError> {
        let Some(x) = s else { return Ok(None) };
        if !x.value.is_finite() || x.value < 0.0 || x.value > max {
            return Err(located(x, field, format!("{field} must be within [0, {max}], found {}", x.value)));
        }
        Ok(Some(x.value))
    };
    Ok(Constraints {
        holding,
        min_separation: nonnegative(&c.min_separation, "design.constraints.min_separation", 180.0)?
            .map(f64::to_radians),
        min_transmission: nonnegative(&c.min_transmission, "design.constraints.min_transmission", 10.0)?,
    })
}

fn objective(spec: Option<&Spanned<String>>) -> Result<Objective, ProblemError> {
    spec.map_or(Ok(Objective::PeakSlip), |o| keyword(o, "design.objective"))
}

fn solver(spec: Option<&SolverSpec>) -> Result<SolverSettings, ProblemError> {
    let mut s = SolverSettings::default();
    let Some(spec) = spec else { return Ok(s) };
    if let Some(m) = &spec.method {
        s.method = keyword(m, "design.solver.method")?;
    }
    let count = |x: &Option<Spanned<i64>>, field: &str, min: i64, max: i64| -> Result<Option<i64>, ProblemError> {
        let Some(v) = x else { return Ok(None) };
        if v.value < min || v.value > max {
            return Err(located(
                v,
                &format!("design.solver.{field}"),
                format!("design.solver.{field} must be within {min}..={max}, found {}", v.value),
            ));
        }
        Ok(Some(v.value))
    };
    let wide = |r: &std::ops::RangeInclusive<usize>| (*r.start() as i64, *r.end() as i64);
    let (lo, hi) = (*ITERATIONS.start() as i64, *ITERATIONS.end() as i64);
    if let Some(n) = count(&spec.iterations, "iterations", lo, hi)? {
        s.iterations = n as u64;
    }
    let (lo, hi) = wide(&POPULATION);
    if let Some(n) = count(&spec.population, "population", lo, hi)? {
        s.population = n as usize;
    }
    let (lo, hi) = wide(&RESTARTS);
    if let Some(n) = count(&spec.restarts, "restarts", lo, hi)? {
        s.restarts = n as usize;
    }
    if let Some(n) = count(&spec.seed, "seed", 0, i64::MAX)? {
        s.seed = n as u64;
    }
    Ok(s)
}
