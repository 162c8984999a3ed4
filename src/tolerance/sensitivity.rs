//! Sensitivities of the peak slip at the nominal layout (docs/models.md, "Tolerances and
//! robust design"): ∂(peak slip)/∂x_k along every axis of the box, by central differences
//!
//! ```text
//! ∂P/∂x_k ≈ (P(x + h e_k) − P(x − h e_k)) / 2h,   h = clamp(b_k / 100, 1e-6, 1e-3)
//! ```
//!
//! (h = 1e-4 where b_k = 0), and the linear effect of the tolerance, |∂P/∂x_k| b_k, that ranks
//! which error to control first. Where several contacts share the peak (a symmetric layout),
//! the peak has a kink along a single contact's deviation and the quotient is the mean of the
//! two one-sided slopes.

use rayon::prelude::*;

use super::bounds::Axis;
use crate::commands::CommandSet;
use crate::geometry::Layout;
use crate::model::Model;
use crate::simulation::CommandFailure;

/// The sensitivity of the peak slip to one axis of the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensitivity {
    /// The axis (its bound is the tolerance).
    pub axis: Axis,
    /// ∂(peak slip)/∂x (m/s per radian for angles, m/s per unit relative deviation).
    pub value: f64,
    /// |value| × bound (m/s): the peak slip's first-order change across the tolerance.
    pub effect: f64,
}

/// The difference step along an axis of bound b: b / 100 within [1e-6, 1e-3], 1e-4 for b = 0.
pub fn step(bound: f64) -> f64 {
    if bound > 0.0 { (bound / 100.0).clamp(1e-6, 1e-3) } else { 1e-4 }
}

/// The sensitivities along every axis, ranked by effect (largest first), then by |value|, then
/// in axis order. Each quotient costs two evaluations, made in parallel.
pub fn sensitivities(
    layout: &Layout,
    axes: &[Axis],
    commands: &CommandSet,
    model: Model,
) -> Result<Vec<Sensitivity>, CommandFailure> {
    let peak_at = |k: usize, h: f64| {
        let mut x = vec![0.0; axes.len()];
        x[k] = h;
        super::evaluate(&super::deviate(layout, axes, &x), commands, model).map(|s| s.peak_slip)
    };
    let mut out = axes
        .par_iter()
        .enumerate()
        .map(|(k, axis)| {
            let h = step(axis.bound);
            let value = (peak_at(k, h)? - peak_at(k, -h)?) / (2.0 * h);
            Ok(Sensitivity { axis: *axis, value, effect: value.abs() * axis.bound })
        })
        .collect::<Result<Vec<_>, CommandFailure>>()?;
    // A stable sort keeps axis order among equals.
    out.sort_by(|a, b| b.effect.total_cmp(&a.effect).then(b.value.abs().total_cmp(&a.value.abs())));
    Ok(out)
}

/// How many times its first-order bound the worst case's growth may be before the
/// sensitivities are said not to describe it ([`FirstOrderMiss`]).
pub const FIRST_ORDER_MISS: f64 = 10.0;

/// The worst case grew far beyond what the sensitivities predict: worst − nominal peak slip
/// exceeds [`FIRST_ORDER_MISS`] × Σ_k |∂P/∂x_k| b_k (the first-order bound of the change
/// over the box, the sum of the effects), 10 % of the nominal peak slip and 1e-12 m/s. The peak slip is
/// then not smooth at the nominal layout, and the ranking by effect does not tell which error
/// to control (docs/models.md, "Tolerances and robust design").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderMiss {
    /// Worst minus nominal peak slip (m/s).
    pub increase: f64,
    /// Σ_k |∂P/∂x_k| b_k (m/s).
    pub bound: f64,
    /// Rank of the nominal layout's K.
    pub rank: usize,
}

impl FirstOrderMiss {
    /// The miss of a nominal peak slip `nominal` (K of rank `rank`), a worst case `worst` and
    /// the `sensitivities` over the box; `None` where the sensitivities describe the growth.
    pub fn of(nominal: f64, worst: f64, rank: usize, sensitivities: &[Sensitivity]) -> Option<Self> {
        let bound: f64 = sensitivities.iter().map(|s| s.effect).sum();
        let increase = worst - nominal;
        // 1e-12 m/s: growth at round-off level (a layout that does not slip) is no miss.
        let grown = increase > FIRST_ORDER_MISS * bound && increase > 0.1 * nominal && increase > 1e-12;
        grown.then_some(FirstOrderMiss { increase, bound, rank })
    }
}

impl std::fmt::Display for FirstOrderMiss {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let why = if self.rank < 3 {
            format!("K has rank {} there, and a small deviation makes it nearly singular", self.rank)
        } else {
            "a kink or a steep wall lies within the box".to_string()
        };
        write!(
            f,
            "the worst case is {:.4e} m/s above the nominal peak slip, more than {FIRST_ORDER_MISS}× the {:.3e} m/s that the sensitivities predict: the peak slip is not smooth at the nominal layout ({why}); rank the errors by the worst case's deviations, not by the sensitivities",
            self.increase, self.bound
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tolerance::Quantity;

    fn effects(list: &[f64]) -> Vec<Sensitivity> {
        let axis = Axis { roller: Some(0), quantity: Quantity::Tilt, bound: 1.0 };
        list.iter().map(|&e| Sensitivity { axis, value: e, effect: e }).collect()
    }

    #[test]
    fn a_miss_needs_growth_beyond_ten_times_the_first_order_bound_and_a_tenth_of_nominal() {
        let s = effects(&[0.01, 0.02]);
        // Within the bound, or beyond it but small against the nominal: no miss.
        assert_eq!(FirstOrderMiss::of(0.3, 0.33, 3, &s), None);
        assert_eq!(FirstOrderMiss::of(10.0, 10.5, 3, &s), None);
        let miss = FirstOrderMiss::of(0.3, 0.65, 2, &s).unwrap();
        assert!((miss.bound - 0.03).abs() < 1e-15 && (miss.increase - 0.35).abs() < 1e-12);
        assert!(miss.to_string().contains("K has rank 2 there"), "{miss}");
        // No first-order change at all (a smooth minimum): any growth above 10 % is a miss.
        assert!(FirstOrderMiss::of(0.3, 0.34, 3, &effects(&[0.0])).is_some());
        // A layout that does not slip grows by round-off only.
        assert_eq!(FirstOrderMiss::of(9.8e-18, 2.6e-16, 3, &effects(&[0.0])), None);
    }
}
