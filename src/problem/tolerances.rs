//! Validation of `tolerances:`, `rollers[i].tolerances` and `design.robust`
//! (docs/problem-files.md, section `tolerances:`): every bound finite, ≥ 0 and within its
//! limit, located where it is written.

use serde_saphyr::Spanned;

use super::schema::{RobustSpec, RollerSpec, RollerTolerancesSpec, TolerancesSpec};
use super::{ProblemError, keyword, located, located_at};
use crate::design::robust::ROBUST_SAMPLES;
use crate::tolerance::{Bounds, Distribution, Statistic, Tolerances};

/// Samples of a robust design without `design.robust.samples`.
pub const DEFAULT_ROBUST_SAMPLES: usize = 256;

/// One bound as written: its value (radians or relative) and where it stands.
#[derive(Debug, Clone, Copy)]
pub struct Bound {
    pub value: f64,
    pub at: Option<serde_saphyr::Location>,
}

/// Every contact's bounds as written (where each stands, for located errors).
pub type Written = Vec<[Bound; 4]>;

/// A validated `tolerances:` section: the bounds every contact gets unless it gives its own.
#[derive(Debug, Clone, Copy)]
pub struct Section {
    /// Azimuth, elevation, tilt (radians), weight (relative).
    pub contact: [Bound; 4],
    /// Radius (relative).
    pub radius: f64,
    pub distribution: Distribution,
    pub common: bool,
    /// Where the section starts.
    pub at: serde_saphyr::Location,
}

/// One bound: finite, ≥ 0, at most `max` (degrees for angles), or `< max` if `open`.
fn bound(s: &Option<Spanned<f64>>, field: &str, angle: bool, max: f64, open: bool) -> Result<Bound, ProblemError> {
    let Some(v) = s else { return Ok(Bound { value: 0.0, at: None }) };
    let x = v.value;
    let unit = if angle { "°" } else { "" };
    if !x.is_finite() || x < 0.0 {
        return Err(located(v, format!("{field} must be a finite number >= 0 (a ± bound), found {x}")));
    }
    if (open && x >= max) || (!open && x > max) {
        let relation = if open { "below" } else { "at most" };
        return Err(located(v, format!("{field} must be {relation} {max}{unit}, found {x}{unit}")));
    }
    Ok(Bound { value: if angle { x.to_radians() } else { x }, at: Some(v.referenced) })
}

/// The four contact bounds of a section or a contact, in the order of [`Bounds`].
fn contact_bounds(parts: [&Option<Spanned<f64>>; 4], field: &str) -> Result<[Bound; 4], ProblemError> {
    let names = ["azimuth", "elevation", "tilt", "weight"];
    let mut out = [Bound { value: 0.0, at: None }; 4];
    for (k, (p, name)) in parts.into_iter().zip(names).enumerate() {
        let angle = k < 3;
        out[k] = bound(p, &format!("{field}.{name}"), angle, if angle { 90.0 } else { 1.0 }, false)?;
    }
    Ok(out)
}

/// Validates a `tolerances:` section named `field`.
pub fn section(spec: &Spanned<TolerancesSpec>, field: &str) -> Result<Section, ProblemError> {
    let t = &spec.value;
    let contact = contact_bounds([&t.azimuth, &t.elevation, &t.tilt, &t.weight], field)?;
    let radius = bound(&t.radius, &format!("{field}.radius"), false, 1.0, true)?.value;
    let distribution = match &t.distribution {
        Some(d) => keyword(d, &format!("{field}.distribution"))?,
        None => Distribution::Uniform,
    };
    let common = t.common.as_ref().is_some_and(|c| c.value);
    Ok(Section { contact, radius, distribution, common, at: spec.referenced })
}

/// The bounds of one contact: its own `tolerances:` over the section's, bound by bound.
fn roller_bounds(
    section: &Section,
    own: Option<&Spanned<RollerTolerancesSpec>>,
    field: &str,
) -> Result<[Bound; 4], ProblemError> {
    let Some(own) = own else { return Ok(section.contact) };
    if section.common {
        return Err(located(
            own,
            format!(
                "{field}: common-mode tolerances (common: true) share one deviation among every contact; per-contact tolerances need common: false"
            ),
        ));
    }
    let o = &own.value;
    let mine = contact_bounds([&o.azimuth, &o.elevation, &o.tilt, &o.weight], field)?;
    Ok(std::array::from_fn(|k| if mine[k].at.is_some() { mine[k] } else { section.contact[k] }))
}

/// The tolerance box of `count` contacts from a section and each contact's own
/// `tolerances:` (`rollers`, empty for `symmetric:`), with every contact's bounds as
/// written; `None` when neither gives any.
pub fn for_layout(
    section: Option<&Section>,
    rollers: &[&Spanned<RollerSpec>],
    count: usize,
    field: &str,
) -> Result<Option<(Tolerances, Written)>, ProblemError> {
    let own = |i: usize| rollers.get(i).and_then(|r| r.value.tolerances.as_ref());
    if section.is_none() && (0..count).all(|i| own(i).is_none()) {
        return Ok(None);
    }
    let zero = Section {
        contact: [Bound { value: 0.0, at: None }; 4],
        radius: 0.0,
        distribution: Distribution::Uniform,
        common: false,
        at: serde_saphyr::Location::UNKNOWN,
    };
    let section = section.unwrap_or(&zero);
    let mut written = Vec::with_capacity(count);
    for i in 0..count {
        written.push(roller_bounds(section, own(i), &format!("{field}.rollers[{i}].tolerances"))?);
    }
    let bounds = written
        .iter()
        .map(|b| Bounds::new(b[0].value, b[1].value, b[2].value, b[3].value))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| located_at(section.at, e.to_string()))?;
    let tolerances = Tolerances::new(bounds, section.radius, section.distribution, section.common)
        .map_err(|e| located_at(section.at, e.to_string()))?;
    Ok(Some((tolerances, written)))
}

/// `design.robust`: the statistic (default `worst-case`) and the samples (default 256).
pub fn robust(spec: &Spanned<RobustSpec>) -> Result<(Statistic, usize), ProblemError> {
    let r = &spec.value;
    let statistic = match &r.statistic {
        Some(s) => keyword(s, "design.robust.statistic")?,
        None => Statistic::WorstCase,
    };
    let samples = match &r.samples {
        None => DEFAULT_ROBUST_SAMPLES,
        Some(n) => {
            let (lo, hi) = (*ROBUST_SAMPLES.start() as i64, *ROBUST_SAMPLES.end() as i64);
            if n.value < lo || n.value > hi {
                return Err(located(n, format!("design.robust.samples must be within {lo}..={hi}, found {}", n.value)));
            }
            n.value as usize
        }
    };
    Ok((statistic, samples))
}
