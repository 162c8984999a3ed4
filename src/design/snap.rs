//! The final snap (docs/models.md, "Design optimisation", "Snapping to round values"): a
//! search ends a hair away from an optimum that lies on a round value (a tilt of −2e-6° where
//! the optimum is 0, an elevation 1e-10° inside its bound), and some reported numbers are
//! ill-conditioned there (K's rank and condition number jump at tilt 0 exactly). Each
//! parameter of a feasible result is moved to its round value where the full evaluation's
//! cost stays within [`SNAP_TOLERANCE`] of the unsnapped cost and the design stays feasible.
//!
//! The rule, deterministic and never worse than the unsnapped cost c₀ by more than
//! [`SNAP_TOLERANCE`] × |c₀|:
//!
//! 1. every parameter's round value ([`round_value`]);
//! 2. all of them together, accepted if [acceptable](#acceptance);
//! 3. else one parameter at a time in parameter order ([`Design::bounds`]), each accepted
//!    (and kept for the next) if the point with it snapped is acceptable.
//!
//! <a id="acceptance"></a>A point is acceptable when its full evaluation
//! ([`Design::reported`]) is feasible and its cost ([`Evaluation::cost`]) is at most
//! c₀ + [`SNAP_TOLERANCE`] × |c₀|, with c₀ that of the unsnapped point (not of the last
//! accepted one, so the tolerance does not add up over the steps). Infeasible results are
//! left as they are.

use super::{Design, Evaluation};

/// Round values are multiples of this many degrees (or a bound of the parameter's range).
pub const SNAP_STEP_DEGREES: f64 = 1e-3;

/// Multiples of [`SNAP_STEP_DEGREES`] per degree, an integer, so that a multiple is computed
/// as `k / 1000` (exact for whole degrees: 20°, not 20.000000000000004°).
const STEPS_PER_DEGREE: f64 = 1e3;

/// A snapped point may cost at most this much more than the unsnapped one, relative.
pub const SNAP_TOLERANCE: f64 = 1e-9;

/// The round value of `x` (radians) in [lo, hi]: of the bounds and the nearest multiple of
/// [`SNAP_STEP_DEGREES`] clamped into the range, the one nearest to `x` clamped (a bound where
/// they tie, so that a bound comes back exactly as the file wrote it); −0 is 0.
pub fn round_value(x: f64, lo: f64, hi: f64) -> f64 {
    let x = x.clamp(lo, hi);
    let grid = ((x.to_degrees() * STEPS_PER_DEGREE).round() / STEPS_PER_DEGREE).to_radians().clamp(lo, hi);
    let nearest = [lo, hi, grid].into_iter().fold(lo, |a, b| if (b - x).abs() < (a - x).abs() { b } else { a });
    nearest + 0.0
}

/// The snapped result of a reported evaluation `e` of this design (the module docs' rule):
/// `e` itself where it is infeasible, no parameter has a round value other than its own, or
/// no snap is acceptable.
pub fn snap(design: &Design, e: &Evaluation) -> Evaluation {
    let bounds = design.bounds();
    if !e.feasible() || e.params.len() != bounds.len() {
        return e.clone();
    }
    let c0 = e.cost();
    let limit = c0 + SNAP_TOLERANCE * c0.abs();
    let acceptable = |x: &[f64]| {
        let t = design.reported(x, None);
        (t.feasible() && t.cost() <= limit).then_some(t)
    };
    let round: Vec<f64> = e.params.iter().zip(&bounds).map(|(x, (lo, hi))| round_value(*x, *lo, *hi)).collect();
    if round == e.params {
        return e.clone();
    }
    if let Some(t) = acceptable(&round) {
        return t;
    }
    let mut best = e.clone();
    for k in 0..round.len() {
        if best.params[k] == round[k] {
            continue;
        }
        let mut x = best.params.clone();
        x[k] = round[k];
        if let Some(t) = acceptable(&x) {
            best = t;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_values_are_multiples_or_bounds() {
        let r = |d: f64| d.to_radians();
        let (lo, hi) = (r(20.0), r(60.0));
        assert_eq!(round_value(r(-2.184e-6), r(-90.0), r(90.0)), 0.0);
        assert!(round_value(r(-2.184e-6), r(-90.0), r(90.0)).is_sign_positive());
        assert_eq!(round_value(r(20.0) + 1e-12, lo, hi), lo);
        assert_eq!(round_value(r(20.0) - 1e-3, lo, hi), lo, "clamped into the range first");
        assert_eq!(round_value(r(59.99999), lo, hi), hi);
        assert_eq!(round_value(r(37.12345), lo, hi), r(37.123));
        // A bound that is no multiple: the nearer of it and the multiple.
        let odd = r(20.0004);
        assert_eq!(round_value(r(20.00041), odd, hi), odd);
        assert_eq!(round_value(r(20.0008), odd, hi), r(20.001));
    }
}
