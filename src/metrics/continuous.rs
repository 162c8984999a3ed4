//! Metrics over every heading at once, without sampling (docs/models.md, "Every heading at
//! once"): under a linear response the slip of contact i over the circle of headings at one
//! speed is a quadratic form in the unit heading vector.

use nalgebra::Matrix3x2;

use crate::commands::Motions;
use crate::model::LinearResponse;

/// Under `headings: all` at one speed and no spin (or free spin): the exact peak of
/// ‖Π_i ζ_i‖² and of the squared slip ratio over every heading. With
/// ω_d = (|V|/r) R u, u = (cos φ, sin φ), R u = (−u_y, u_x, 0):
/// max_φ ‖S_i ω_d‖² = (|V|/r)² λ_max(Rᵀ S_iᵀ S_i R), a 2×2 eigenvalue per contact.
pub fn exact_peak(response: &LinearResponse, motions: &Motions) -> Option<(f64, f64)> {
    let first = motions.first()?;
    let same_speed = motions.iter().all(|m| m.speed == first.speed);
    let spinless = motions.free_spin || motions.iter().all(|m| m.spin == 0.0);
    if !(motions.all_headings && same_speed && spinless && first.speed > 0.0) {
        return None;
    }
    let rot = Matrix3x2::new(0.0, -1.0, 1.0, 0.0, 0.0, 0.0);
    let largest = response
        .slipping()
        .iter()
        .map(|&i| {
            let m = response.slip_map(i) * rot;
            (m.transpose() * m).symmetric_eigenvalues().max()
        })
        .fold(0.0f64, f64::max);
    let r = response.radius();
    let ratio_sq = largest / (r * r);
    Some((ratio_sq * first.speed * first.speed, ratio_sq))
}
