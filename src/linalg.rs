//! Small dense linear algebra shared by the models: the rank rule and pseudo-inverses of
//! 3×3 symmetric positive semi-definite matrices (docs/models.md, "Least squares").

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Eigenvalues at or below this fraction of the largest count as zero (rank decisions).
pub const RANK_TOL: f64 = 1e-12;

/// det(G) ≥ WELL_POSED · (tr G / 3)³ means every eigenvalue of the positive semi-definite G
/// is at least 10⁻³/27 of the largest: G is regular and the closed-form inverse is accurate.
const WELL_POSED: f64 = 1e-3;

/// Rank-aware pseudo-inverse of a symmetric positive semi-definite 3×3 matrix, and the unit
/// eigenvectors of its null space. Well-conditioned matrices take the closed-form inverse;
/// the others an eigendecomposition with the relative cut-off [`RANK_TOL`].
pub fn pseudo_inverse(g: &Matrix3<f64>) -> (Matrix3<f64>, Vec<Vector3<f64>>) {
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
pub fn common_orthogonal(vectors: impl Iterator<Item = Vector3<f64>>) -> Vec<Vector3<f64>> {
    let gram = vectors.fold(Matrix3::zeros(), |acc, w| acc + w * w.transpose());
    pseudo_inverse(&gram).1
}
