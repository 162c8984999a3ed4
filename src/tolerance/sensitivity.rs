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
