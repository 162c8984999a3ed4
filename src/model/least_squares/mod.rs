//! Forward kinematics under the least-squares slip model (DESIGN §2, paper eqs. 8-15).
//!
//! ω = argmin Σ c_i ‖Π_i ζ_i‖² has the closed form ω = K v with the 3×N layout matrix
//! K = −r G⁺ [c_1 η_1 … c_N η_N], G = Σ c_i r² (η_i η_iᵀ + e_i e_iᵀ) (omni: η_i η_iᵀ only).
//! K depends on the layout alone, so it is built once and every command is a product.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::contact::ContactKind;
use crate::geometry::{ContactFrame, Layout};

/// Eigenvalues at or below this fraction of the largest count as zero (rank decisions).
const RANK_TOL: f64 = 1e-12;

/// One contact prepared for fast evaluation: its frame, kind, weight and point q = r q̂.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    /// Contact frame (q̂, X, Y, η, e).
    pub frame: ContactFrame,
    /// Which directions carry friction.
    pub kind: ContactKind,
    /// c_i = μ_i N_i.
    pub weight: f64,
    /// q_i = r q̂_i.
    pub point: Vector3<f64>,
}

impl Contact {
    /// ζ_i = ω × q_i − v_i e_i, reduced to its frictional part Π_i ζ_i (DESIGN §1-§2).
    #[inline]
    pub fn slip(&self, omega: &Vector3<f64>, speed: f64) -> Vector3<f64> {
        let e = &self.frame.surface;
        match self.kind {
            ContactKind::Roller => omega.cross(&self.point) - e * speed,
            // Drive part only: ⟨ω × q, e⟩ = −r⟨η, ω⟩.
            ContactKind::Omni => e * (omega.cross(&self.point).dot(e) - speed),
            ContactKind::Support => Vector3::zeros(),
        }
    }
}

/// The layout matrix K and what it says about the layout (rank, undetermined directions).
#[derive(Debug, Clone)]
pub struct Kinematics {
    radius: f64,
    contacts: Vec<Contact>,
    /// Column i of K: the ω produced by unit speed of roller i.
    columns: Vec<Vector3<f64>>,
    /// Directions of ω on which no contact exerts friction torque (null space of G).
    undetermined: Vec<Vector3<f64>>,
}

impl Kinematics {
    /// Builds K = −r G⁺ [c_i η_i] with a rank-aware pseudo-inverse of the 3×3 matrix G.
    pub fn new(layout: &Layout) -> Self {
        let r = layout.radius;
        let contacts: Vec<Contact> = layout
            .rollers
            .iter()
            .map(|roller| {
                let frame = roller.frame();
                Contact { frame, kind: roller.kind, weight: roller.weight, point: frame.normal * r }
            })
            .collect();
        // G / r², so that the tolerance does not depend on the units of r.
        let mut gram = Matrix3::zeros();
        for c in &contacts {
            let (eta, e) = (&c.frame.axis, &c.frame.surface);
            match c.kind {
                ContactKind::Roller => gram += (eta * eta.transpose() + e * e.transpose()) * c.weight,
                ContactKind::Omni => gram += eta * eta.transpose() * c.weight,
                ContactKind::Support => {}
            }
        }
        let (pinv, undetermined) = pseudo_inverse(&gram);
        let columns = contacts
            .iter()
            .map(|c| match c.kind {
                ContactKind::Support => Vector3::zeros(),
                _ => pinv * c.frame.axis * (-c.weight / r),
            })
            .collect();
        Kinematics { radius: r, contacts, columns, undetermined }
    }

    /// Sphere radius r.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The prepared contacts, in layout order.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The contacts that carry friction (not supports, weight > 0), with their indices.
    pub fn frictional(&self) -> impl Iterator<Item = (usize, &Contact)> {
        self.contacts.iter().enumerate().filter(|(_, c)| c.kind != ContactKind::Support && c.weight > 0.0)
    }

    /// Number of contacts N.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// True for a layout without contacts.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The columns of K (3×N).
    pub fn columns(&self) -> &[Vector3<f64>] {
        &self.columns
    }

    /// ω = K v, the least-squares (minimum-norm if G is singular) angular velocity.
    #[inline]
    pub fn omega(&self, speeds: &[f64]) -> Vector3<f64> {
        debug_assert_eq!(speeds.len(), self.columns.len());
        self.columns.iter().zip(speeds).fold(Vector3::zeros(), |acc, (k, v)| acc + k * *v)
    }

    /// Unit directions along which ω is not fixed by the contacts (empty when G is regular).
    pub fn undetermined_directions(&self) -> &[Vector3<f64>] {
        &self.undetermined
    }

    /// Singular values of K, largest first (from the eigenvalues of K Kᵀ).
    pub fn singular_values(&self) -> [f64; 3] {
        let kkt = self.columns.iter().fold(Matrix3::zeros(), |acc, k| acc + k * k.transpose());
        let mut s: Vec<f64> = kkt.symmetric_eigenvalues().iter().map(|l| l.max(0.0).sqrt()).collect();
        s.sort_by(|a, b| b.total_cmp(a));
        [s[0], s[1], s[2]]
    }

    /// Rank of K (how many independent ω directions the roller speeds produce) and
    /// σ_max / σ_min over its non-zero singular values (1 = isotropic; `None` if K = 0).
    pub fn rank_and_condition(&self) -> (usize, Option<f64>) {
        let s = self.singular_values();
        let rank = s.iter().filter(|&&x| x > 0.0 && x > s[0] * RANK_TOL.sqrt()).count();
        (rank, (rank > 0).then(|| s[0] / s[rank - 1]))
    }

    /// Rank of K.
    pub fn rank(&self) -> usize {
        self.rank_and_condition().0
    }

    /// Condition number of K over its non-zero singular values.
    pub fn condition(&self) -> Option<f64> {
        self.rank_and_condition().1
    }
}

/// det(G) ≥ WELL_POSED · (tr G / 3)³ means every eigenvalue of the positive semi-definite G
/// is at least 10⁻³/27 of the largest: G is regular and the closed-form inverse is accurate.
const WELL_POSED: f64 = 1e-3;

/// Rank-aware pseudo-inverse of a symmetric positive semi-definite 3×3 matrix, and the unit
/// eigenvectors of its null space. Well-conditioned matrices take the closed-form inverse;
/// the others an eigendecomposition with a relative cut-off.
pub(crate) fn pseudo_inverse(g: &Matrix3<f64>) -> (Matrix3<f64>, Vec<Vector3<f64>>) {
    let mean = g.trace() / 3.0;
    let well_posed = mean > 0.0 && g.determinant() >= WELL_POSED * mean * mean * mean;
    if well_posed && let Some(inv) = g.try_inverse() {
        return (inv, Vec::new());
    }
    let eig = SymmetricEigen::new(*g);
    let largest = eig.eigenvalues.max();
    let mut pinv = Matrix3::zeros();
    let mut null = Vec::new();
    for k in 0..3 {
        let u: Vector3<f64> = eig.eigenvectors.column(k).into();
        let lambda = eig.eigenvalues[k];
        if largest > 0.0 && lambda > largest * RANK_TOL {
            pinv += u * u.transpose() / lambda;
        } else {
            // A direction has no sign: make its largest component positive, for stable reports.
            let big = u.iamax();
            null.push(if u[big] < 0.0 { -u } else { u }.map(|x| if x.abs() < 1e-12 { 0.0 } else { x }));
        }
    }
    (pinv, null)
}

/// Null space of Σ w_i w_iᵀ over the given vectors, as orthonormal columns (all of ℝ³ if none).
pub(crate) fn common_orthogonal(vectors: impl Iterator<Item = Vector3<f64>>) -> Vec<Vector3<f64>> {
    let gram = vectors.fold(Matrix3::zeros(), |acc, w| acc + w * w.transpose());
    pseudo_inverse(&gram).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Roller;

    #[test]
    fn single_roller_leaves_spin_about_its_normal_undetermined() {
        let layout = Layout::new(0.1, vec![Roller::new(0.3, 0.2, 0.4)]);
        let kin = Kinematics::new(&layout);
        let dirs = kin.undetermined_directions();
        assert_eq!(dirs.len(), 1);
        let q = layout.rollers[0].frame().normal;
        assert!((dirs[0].dot(&q).abs() - 1.0).abs() < 1e-12);
        let w = kin.omega(&[0.5]);
        assert!(w.iter().all(|x| x.is_finite()));
        // Minimum norm: nothing along the undetermined direction.
        assert!(w.dot(&q).abs() < 1e-12);
    }

    #[test]
    fn supports_only_give_zero_and_everything_undetermined() {
        let layout = Layout::new(0.1, vec![Roller::new(0.0, 0.0, 0.0).with_kind(ContactKind::Support)]);
        let kin = Kinematics::new(&layout);
        assert_eq!(kin.undetermined_directions().len(), 3);
        assert_eq!(kin.omega(&[1.0]), Vector3::zeros());
        assert_eq!(kin.rank(), 0);
        assert_eq!(kin.condition(), None);
    }
}
