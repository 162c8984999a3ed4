//! The torque bound of the dry inverse (docs/models.md, "Infeasible commands"): at ω_d, with
//! any roller speeds, contact i's friction torque q_i × F_i is r τ_i with τ_i on a half circle
//! of radius c_i (a sliding roller: its lateral force opposes its fixed lateral slip), in a
//! disc (a roller without lateral slip) or on a segment (an omniwheel). Its largest component
//! along a unit direction d has a closed form, h_i(d); H(d) = Σ h_i(d) bounds the component of
//! the net friction torque along d over every choice of speeds. H(d) < 0 proves that no speeds
//! hold ω_d: the friction always turns the sphere away along −d, by at least −r H(d).

use nalgebra::Vector3;

use super::kkt::{Piece, Term};
use crate::model::Kinematics;

/// A proof that no roller speeds hold ω_d: for every choice of speeds the net friction torque
/// at ω_d has a component along `direction` of at most −`margin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate {
    /// The unit torque direction d.
    pub direction: Vector3<f64>,
    /// m > 0 (N·m for weights μN in N).
    pub margin: f64,
}

/// A bound below this fraction of r Σ c_i does not count as a proof (round-off).
pub const MARGIN_TOL: f64 = 1e-9;

/// h_i(d): the largest d·τ_i over contact i's forces (see the module text), per unit r.
pub(super) fn term_bound(t: &Term, d: &Vector3<f64>) -> f64 {
    let (de, da) = (d.dot(&t.e), d.dot(&t.axis));
    match t.piece {
        // τ = c (s sin α E − cos α A), α ∈ [0, π]: d·τ = c (q sin α + p cos α).
        Piece::Arc { s, .. } => {
            let (p, q) = (-da, s * de);
            if q >= 0.0 { t.c * p.hypot(q) } else { t.c * p.abs() }
        }
        Piece::Disc { .. } | Piece::Rim { .. } => t.c * de.hypot(da),
        Piece::Omni { .. } | Piece::Bound { .. } => t.c * da.abs(),
    }
}

/// Σ h_i(d) over `terms`, per unit r.
pub(super) fn total(terms: &[Term], d: &Vector3<f64>) -> f64 {
    terms.iter().map(|t| term_bound(t, d)).sum()
}

/// The margin −H(d) > 0 (per unit r) when d proves infeasibility, beyond round-off.
pub(super) fn proves(terms: &[Term], d: &Vector3<f64>) -> Option<f64> {
    let csum: f64 = terms.iter().map(|t| t.c).sum();
    let h = total(terms, d);
    (h < -MARGIN_TOL * csum).then_some(-h)
}

/// The torque bound r H(d) at ω_d for a unit direction d (N·m for weights μN in N): no roller
/// speeds give a net friction torque with a larger component along d.
pub fn torque_bound(kin: &Kinematics, omega_d: &Vector3<f64>, d: &Vector3<f64>) -> f64 {
    let scale = kin.radius() * omega_d.norm();
    kin.radius() * total(&super::terms(kin, omega_d, scale), d)
}

/// A certificate of infeasibility at ω_d: the unit direction of least H, found by descent on
/// the sphere from `guesses` (the Newton multiplier's direction, the cone program's ray) and
/// the contacts' own directions, when its bound is negative.
pub fn certificate(kin: &Kinematics, omega_d: &Vector3<f64>, guesses: &[Vector3<f64>]) -> Option<Certificate> {
    let scale = kin.radius() * omega_d.norm();
    if scale == 0.0 {
        return None;
    }
    let terms = super::terms(kin, omega_d, scale);
    let mut starts: Vec<Vector3<f64>> = guesses.iter().filter(|g| g.norm() > 0.0).map(|g| g.normalize()).collect();
    for t in &terms {
        let n = t.e.cross(&t.axis);
        starts.extend([n, -n]);
    }
    let best =
        starts.into_iter().map(|d| descend(&terms, d)).min_by(|a, b| total(&terms, a).total_cmp(&total(&terms, b)))?;
    proves(&terms, &best).map(|m| Certificate { direction: best, margin: kin.radius() * m })
}

/// Pattern search on the unit sphere for a lower H: steps along two tangent directions,
/// halved when none lowers it, down to 1e-9 rad.
fn descend(terms: &[Term], mut d: Vector3<f64>) -> Vector3<f64> {
    let mut h = total(terms, &d);
    let mut step = 0.5;
    while step > 1e-9 {
        let u = d.cross(&if d.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() }).normalize();
        let w = d.cross(&u);
        let mut better = false;
        for dir in
            [u, -u, w, -w, (u + w) / 2f64.sqrt(), -(u + w) / 2f64.sqrt(), (u - w) / 2f64.sqrt(), (w - u) / 2f64.sqrt()]
        {
            let trial = (d + dir * step).normalize();
            let ht = total(terms, &trial);
            if ht < h {
                (d, h, better) = (trial, ht, true);
                break;
            }
        }
        if !better {
            step *= 0.5;
        }
    }
    d
}
