//! The optimality certificate of a dry-friction equilibrium (docs/models.md, "Coulomb"):
//! ω minimises Φ(ω) = Σ c_i ‖Π_i ζ_i(ω)‖ exactly when there are forces F_i with
//!
//! - F_i = −c_i Π_i ζ_i / ‖Π_i ζ_i‖ where the contact slides,
//! - ‖F_i‖ ≤ c_i where it sticks (a disc for a roller, a segment along e_i for an omniwheel),
//! - F_i = 0 on supports and contacts of zero weight,
//! - Σ q_i × F_i = 0 (net friction torque zero),
//!
//! and then Φ(ω) = −Σ ⟨F_i, ζ_i⟩ (the complementarity gap vanishes): the forces are dual
//! multipliers that prove ω optimal. [`certify`] checks all of it on an answer, independently
//! of how it was found.

use nalgebra::Vector3;

use super::STICK_TOL;
use crate::model::{Equilibrium, Kinematics};

/// Relative tolerance of the certificate (force law, discs, torque balance, duality gap).
pub const CERTIFICATE_TOL: f64 = 1e-12;

/// Which optimality condition an [`Equilibrium`] violates (see [`certify`]).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum CertificateFailure {
    /// `forces` or `sticking` does not have one entry per contact.
    #[error("forces or sticking flags do not match the contacts")]
    Shape,
    /// ω or a force is not finite.
    #[error("non-finite ω or force")]
    NonFinite,
    /// `sticking[contact]` disagrees with the STICK_TOL rule at ω.
    #[error("contact {contact}: sticking flag disagrees with its slip")]
    StickingFlag {
        /// The contact.
        contact: usize,
    },
    /// A support or a contact of zero weight carries a force.
    #[error("contact {contact}: force on a contact without friction")]
    ForceWithoutFriction {
        /// The contact.
        contact: usize,
    },
    /// A force leaves the tangent plane, or an omniwheel's has a part along its axis η.
    #[error("contact {contact}: force outside the directions that carry friction")]
    OffPlane {
        /// The contact.
        contact: usize,
    },
    /// ‖F‖ > c (disc of a roller, segment of an omniwheel).
    #[error("contact {contact}: |F| = {ratio} c")]
    OutsideDisc {
        /// The contact.
        contact: usize,
        /// ‖F‖ / c.
        ratio: f64,
    },
    /// A sliding contact's force is not −c Π ζ / ‖Π ζ‖.
    #[error("contact {contact}: sliding force off −c ζ/|ζ| by {error} c")]
    SlidingForce {
        /// The contact.
        contact: usize,
        /// ‖F + c ζ̂‖ / c.
        error: f64,
    },
    /// Σ q_i × F_i ≠ 0.
    #[error("net friction torque {residual} Σc r")]
    Torque {
        /// ‖Σ q_i × F_i‖ / (Σ c_i r).
        residual: f64,
    },
    /// Σ (c_i ‖Π ζ_i‖ + ⟨F_i, ζ_i⟩) > 0: the forces do not certify the dissipation.
    #[error("complementarity gap {gap} Σc V")]
    Gap {
        /// The gap over Σ c_i · speed scale.
        gap: f64,
    },
}

/// The speed scale of the STICK_TOL rule: V = max(r ‖ω‖, max |v_i|).
pub fn speed_scale(kin: &Kinematics, v: &[f64], omega: &Vector3<f64>) -> f64 {
    v.iter().fold(kin.radius() * omega.norm(), |m, x| m.max(x.abs()))
}

/// Checks that `s` is a dry-friction equilibrium for speeds `v`, independently of how it was
/// found: sliding contacts carry c_i along −Π_iζ_i/‖Π_iζ_i‖ (to the tolerance plus the
/// round-off of that direction, 64 ε V / ‖Π_iζ_i‖ with V the speed scale), sticking ones a
/// force in their disc (roller) or segment along e_i (omniwheel), supports and zero weights
/// none, the net torque Σ q_i × F_i vanishes (to the tolerance plus the directions' round-off,
/// Σ_sliding c_i 64 ε V / ‖Π_iζ_i‖ relative to r), and the complementarity gap
/// Σ (c_i‖Π_iζ_i‖ + ⟨F_i, ζ_i⟩) vanishes (the forces then prove ω optimal), all to
/// [`CERTIFICATE_TOL`] relative. The sticking flags must follow the STICK_TOL rule.
pub fn certify(kin: &Kinematics, v: &[f64], s: &Equilibrium) -> Result<(), CertificateFailure> {
    let n = kin.len();
    if s.forces.len() != n || s.sticking.len() != n || v.len() != n {
        return Err(CertificateFailure::Shape);
    }
    let mut flags = s.sticking.clone();
    check(kin, v, &s.omega, &s.forces, &mut flags, Flags::Compare)
}

/// What [`check`] does with the sticking flags.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Flags {
    /// They must agree with the STICK_TOL rule at ω.
    Compare,
    /// They are written from the rule.
    Write,
}

/// The checks of [`certify`] on ω and the forces; the sticking flags of the STICK_TOL rule
/// are compared with `sticking` or written into it.
pub(super) fn check(
    kin: &Kinematics,
    v: &[f64],
    omega: &Vector3<f64>,
    forces: &[Vector3<f64>],
    sticking: &mut [bool],
    flags: Flags,
) -> Result<(), CertificateFailure> {
    if !omega.iter().all(|x| x.is_finite()) {
        return Err(CertificateFailure::NonFinite);
    }
    let tol = CERTIFICATE_TOL;
    let csum: f64 = kin.frictional().map(|(_, c)| c.weight).sum();
    let scale = speed_scale(kin, v, omega);
    let stick_limit = if csum > 0.0 { STICK_TOL * scale.max(f64::MIN_POSITIVE) } else { -1.0 };
    let (mut torque, mut gap) = (Vector3::zeros(), 0.0);
    // Round-off of the sliding directions, carried into the torque: Σ c_i 64 ε V / ‖ζ_i‖.
    let mut noise = 0.0;
    for (i, c) in kin.contacts().iter().enumerate() {
        let f = forces[i];
        if !f.iter().all(|x| x.is_finite()) {
            return Err(CertificateFailure::NonFinite);
        }
        let slip = c.slip(omega, v[i]);
        let stuck = c.is_driven() && slip.norm() <= stick_limit;
        match flags {
            Flags::Compare if sticking[i] != stuck => return Err(CertificateFailure::StickingFlag { contact: i }),
            Flags::Compare => {}
            Flags::Write => sticking[i] = stuck,
        }
        if !c.is_frictional() {
            if f.norm() > tol * csum {
                return Err(CertificateFailure::ForceWithoutFriction { contact: i });
            }
            continue;
        }
        let w = c.weight;
        let off = f.dot(&c.frame.normal).abs();
        let off = if c.has_lateral() { off } else { off.max(f.dot(&c.frame.axis).abs()) };
        if off > tol * w {
            return Err(CertificateFailure::OffPlane { contact: i });
        }
        if f.norm() > w * (1.0 + tol) {
            return Err(CertificateFailure::OutsideDisc { contact: i, ratio: f.norm() / w });
        }
        if !stuck {
            // The direction of a small slip is known to its round-off, ~ε V / ‖ζ‖.
            let error = (f + slip * (w / slip.norm())).norm() / w;
            let roundoff = 64.0 * f64::EPSILON * scale / slip.norm();
            noise += w * roundoff;
            if error > tol + roundoff {
                return Err(CertificateFailure::SlidingForce { contact: i, error });
            }
        }
        torque += c.point.cross(&f);
        gap += w * slip.norm() + f.dot(&slip);
    }
    if csum > 0.0 {
        let residual = torque.norm() / (csum * kin.radius());
        if residual > tol + noise / csum {
            return Err(CertificateFailure::Torque { residual });
        }
        let gap = gap / (csum * scale.max(f64::MIN_POSITIVE));
        if gap > tol {
            return Err(CertificateFailure::Gap { gap });
        }
    }
    Ok(())
}
