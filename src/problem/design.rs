//! Validation of `design:` (docs/problem-files.md): template, constraints, objective, solver.

use serde_saphyr::Spanned;

use super::schema::{AngleSpec, ConstraintsSpec, DesignSpec, RollerSpec, SolverSpec, SymmetricSpec};
use super::tolerances::{self, Bound};
use super::{MAX_CONTACTS, ProblemError, keyword, kind, located, located_at, same_point, symmetric_coincident, weight};
use crate::design::{Angle, Constraints, Objective, Robust, RollerTemplate, SolverSettings, Template};
use crate::tolerance::Quantity;

/// The validated parts of `design:` that do not depend on the rest of the file.
pub struct DesignParts {
    pub template: Template,
    pub constraints: Constraints,
    pub objective: Objective,
    pub solver: SolverSettings,
    pub robust: Option<Robust>,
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
            return Err(located(s, "design: give either `rollers:` or `symmetric:`, not both".into()));
        }
        (None, None) => return Err(located(spec, "design needs `rollers:` or `symmetric:`".into())),
        (Some(list), None) => {
            if list.value.is_empty() || list.value.len() > MAX_CONTACTS {
                return Err(located(list, format!("design.rollers needs 1..={MAX_CONTACTS} contacts")));
            }
            let rollers = list.value.iter().enumerate().map(|(i, r)| roller(r, &format!("design.rollers[{i}]"), true));
            let rollers: Vec<RollerTemplate> = rollers.collect::<Result<_, _>>()?;
            always_coincident(list, &rollers)?;
            Template::Rollers(rollers)
        }
        (None, Some(s)) => {
            let (count, first) = symmetric(s, "design.symmetric", true)?;
            if matches!(first.elevation, Angle::Fixed(_)) {
                symmetric_coincident(s, "design.symmetric", count, &first)?;
            }
            Template::Symmetric { count, first }
        }
    };
    let objective = objective(d.objective.as_ref())?;
    let constraints = constraints(d.constraints.as_ref())?.defaulted(objective);
    let solver = solver(d.solver.as_ref())?;
    if let (Some(holding), Some(at)) = (constraints.holding, d.constraints.as_ref().and_then(|c| c.holding.as_ref())) {
        holding_reachable(&template, holding, at)?;
    }
    let robust = robust(spec, &template, &constraints, solver.seed)?;
    Ok(DesignParts { template, constraints, objective, solver, robust })
}

/// `design.robust` with `design.tolerances` (and `design.rollers[i].tolerances`): each needs
/// the other, and every contact's elevation tolerance must leave a holding angle of its range
/// whose ± tolerance stays within `holding`.
fn robust(
    spec: &Spanned<DesignSpec>,
    template: &Template,
    constraints: &Constraints,
    seed: u64,
) -> Result<Option<Robust>, ProblemError> {
    let d = &spec.value;
    let section = d.tolerances.as_ref().map(|t| tolerances::section(t, "design.tolerances")).transpose()?;
    let rollers: Vec<&Spanned<RollerSpec>> = d.rollers.as_ref().map_or(Vec::new(), |l| l.value.iter().collect());
    let count = match template {
        Template::Symmetric { count, .. } => *count,
        Template::Rollers(list) => list.len(),
    };
    let found = tolerances::for_layout(section.as_ref(), &rollers, count, "design")?;
    let (box_, written) = match (found, &d.robust) {
        (None, None) => return Ok(None),
        (None, Some(r)) => {
            let message = "design.robust needs design.tolerances: the ± bounds to be robust against, e.g. tolerances: {elevation: 1, tilt: 2}";
            return Err(located(r, message.into()));
        }
        (Some(_), None) => {
            let at = d.tolerances.as_ref().map_or(spec.referenced, |t| t.referenced);
            let message = "design.tolerances needs design.robust: what to minimise over them, e.g. robust: {statistic: worst-case, samples: 256}";
            return Err(located_at(at, message.into()));
        }
        (Some(found), Some(_)) => found,
    };
    if let Some((lo, hi)) = constraints.holding {
        fits_holding(template, &written, (lo, hi), spec)?;
    }
    let (statistic, samples) = match &d.robust {
        Some(r) => tolerances::robust(r)?,
        None => (crate::tolerance::Statistic::WorstCase, tolerances::DEFAULT_ROBUST_SAMPLES),
    };
    let robust = Robust::new(box_, statistic, samples, seed).map_err(|e| located(spec, e.to_string()))?;
    Ok(Some(robust))
}

/// Every contact has an elevation θ2 in its range with θ2 ± b within `holding`.
fn fits_holding(
    template: &Template,
    written: &[[Bound; 4]],
    (lo, hi): (f64, f64),
    spec: &Spanned<DesignSpec>,
) -> Result<(), ProblemError> {
    let k = Quantity::CONTACT.iter().position(|q| *q == Quantity::Elevation).unwrap_or(1);
    let rollers = spec.value.rollers.as_ref().map_or(&[][..], |l| &l.value[..]);
    for (i, ((e, range), b)) in elevations(template).iter().zip(written).enumerate() {
        let (b, at) = (b[k].value, b[k].at.unwrap_or(spec.referenced));
        let own = rollers.get(i).and_then(|r| r.value.tolerances.as_ref()).is_some_and(|t| t.value.elevation.is_some());
        let field = if own {
            format!("design.rollers[{i}].tolerances.elevation")
        } else {
            "design.tolerances.elevation".into()
        };
        let (from, to) = e.range();
        if !overlap((from, to), (lo + b, hi - b)) {
            let deg = crate::geometry::reported_degrees;
            let message = format!(
                "{field} ±{}° is larger than the design range allows: no elevation of {range} [{}, {}] keeps ±{}° within design.constraints.holding [{}, {}]",
                deg(b),
                deg(from),
                deg(to),
                deg(b),
                deg(lo),
                deg(hi)
            );
            return Err(located_at(at, message));
        }
    }
    Ok(())
}

/// Whether two ranges (radians) share a point, to 1e-12.
fn overlap((a, b): (f64, f64), (c, d): (f64, f64)) -> bool {
    a.max(c) <= b.min(d) + 1e-12
}

/// Each template contact's elevation (fixed or a range) with its field name.
fn elevations(template: &Template) -> Vec<(Angle, String)> {
    match template {
        Template::Symmetric { count, first } => vec![(first.elevation, "design.symmetric.elevation".into()); *count],
        Template::Rollers(list) => {
            list.iter().enumerate().map(|(i, t)| (t.elevation, format!("design.rollers[{i}].elevation"))).collect()
        }
    }
}

/// Every contact has an elevation θ2 in its range within `holding` (else no layout of the
/// design can meet the constraint): the error is located at `design.constraints.holding`.
fn holding_reachable(template: &Template, (lo, hi): (f64, f64), at: &Spanned<AngleSpec>) -> Result<(), ProblemError> {
    for (e, field) in elevations(template) {
        let (from, to) = e.range();
        if !overlap((from, to), (lo, hi)) {
            let deg = crate::geometry::reported_degrees;
            let range = if from == to { format!("{}", deg(from)) } else { format!("[{}, {}]", deg(from), deg(to)) };
            let message = format!(
                "design.constraints.holding [{}, {}] cannot be met: {field} is {range}, outside it; widen one of the two",
                deg(lo),
                deg(hi)
            );
            return Err(located(at, message));
        }
    }
    Ok(())
}

/// Two template contacts that touch the sphere at one point in every layout of the design:
/// both with a fixed elevation, and a fixed azimuth or the elevation of a pole.
fn always_coincident(list: &Spanned<Vec<Spanned<RollerSpec>>>, rollers: &[RollerTemplate]) -> Result<(), ProblemError> {
    let pole = |x: f64| (x.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-12;
    let fixed = |t: &RollerTemplate| match (t.azimuth, t.elevation) {
        (Angle::Fixed(_), Angle::Fixed(_)) => true,
        (_, Angle::Fixed(e)) => pole(e),
        _ => false,
    };
    for j in 0..rollers.len() {
        let at = |i: usize| rollers[i].at_lower_bounds();
        if let Some(i) = (0..j).find(|&i| fixed(&rollers[i]) && fixed(&rollers[j]) && same_point(&at(i), &at(j))) {
            let message = format!(
                "design.rollers[{j}] touches the sphere where design.rollers[{i}] does in every layout of the design: two contacts cannot share a point; move one or give it a range"
            );
            return Err(located(&list.value[j], message));
        }
    }
    Ok(())
}

/// An angle in degrees, or a range if `ranges` (under `design:`); elevations within [-90, 90].
fn angle(s: &Spanned<AngleSpec>, field: &str, elevation: bool, ranges: bool) -> Result<Angle, ProblemError> {
    if !ranges && matches!(s.value, AngleSpec::Range(..)) {
        return Err(located(s, format!("{field}: a range [lo, hi] is only allowed under `design:`")));
    }
    let check = |x: f64| -> Result<f64, ProblemError> {
        if !x.is_finite() {
            return Err(located(s, format!("{field} must be finite degrees, found {x}")));
        }
        if elevation && !(-90.0..=90.0).contains(&x) {
            return Err(located(s, format!("{field} must be within [-90, 90] degrees, found {x}")));
        }
        Ok(x.to_radians())
    };
    match s.value {
        AngleSpec::Fixed(x) => Ok(Angle::Fixed(check(x)?)),
        AngleSpec::Range(lo_deg, hi_deg) => {
            let (lo, hi) = (check(lo_deg)?, check(hi_deg)?);
            if lo > hi {
                return Err(located(s, format!("{field}: range [{lo_deg}, {hi_deg}] has lo > hi")));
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
        return Err(located(&s.count, format!("{field}.count must be within 1..={MAX_CONTACTS}, found {count}")));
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
                return Err(located(h, "design.constraints.holding must be a range [min, max] in degrees".into()));
            }
        },
    };
    let nonnegative = |s: &Option<Spanned<f64>>, field: &str, max: f64| -> Result<Option<f64>, ProblemError> {
        let Some(x) = s else { return Ok(None) };
        if !x.value.is_finite() || x.value < 0.0 || x.value > max {
            return Err(located(x, format!("{field} must be within [0, {max}], found {}", x.value)));
        }
        Ok(Some(x.value))
    };
    Ok(Constraints {
        holding,
        min_separation: nonnegative(&c.min_separation, "design.constraints.min_separation", 180.0)?
            .map(f64::to_radians),
        min_transmission: nonnegative(&c.min_transmission, "design.constraints.min_transmission", 10.0)?,
        max_roller_speed_ratio: match nonnegative(
            &c.max_roller_speed_ratio,
            "design.constraints.max_roller_speed_ratio",
            1e9,
        )? {
            None => None,
            Some(r) => (r > 0.0).then_some(r),
        },
        max_condition: match &c.max_condition {
            Some(k) if !(k.value.is_finite() && k.value >= 1.0) => {
                return Err(located(
                    k,
                    format!("design.constraints.max_condition must be a number >= 1, found {}", k.value),
                ));
            }
            k => k.as_ref().map(|k| k.value),
        },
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
    // Each count is checked where the file gives it, against the settings' own ranges.
    let count = |x: &Option<Spanned<i64>>, field: &'static str| -> Result<Option<i64>, ProblemError> {
        let Some(v) = x else { return Ok(None) };
        SolverSettings::check(field, v.value).map_err(|e| located(v, e.to_string()))?;
        Ok(Some(v.value))
    };
    if let Some(n) = count(&spec.iterations, "iterations")? {
        s.iterations = n as u64;
    }
    if let Some(n) = count(&spec.population, "population")? {
        s.population = n as usize;
    }
    if let Some(n) = count(&spec.restarts, "restarts")? {
        s.restarts = n as usize;
    }
    if let Some(seed) = &spec.seed {
        s.seed = u64::try_from(seed.value).map_err(|_| {
            located(seed, format!("design.solver.seed must be within 0..={}, found {}", i64::MAX, seed.value))
        })?;
    }
    Ok(s)
}
