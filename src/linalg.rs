//! Small dense linear algebra shared by the models (docs/models.md, "Least squares"): the one
//! rank rule of the library, least squares on stacked systems of three unknowns by a thin SVD
//! (one-sided Jacobi on the three columns), and the closed forms that stand in for it where
//! they are provably as accurate.
//!
//! A least-squares problem min ‖A x − b‖ over x ∈ ℝ³ with A of m rows is solved from the SVD
//! A = U Σ Vᵀ, x = V Σ⁻¹ Uᵀ b, whose error grows like ε·κ(A). The normal equations
//! (AᵀA) x = Aᵀ b lose ε·κ(A)² instead, so they are used only where κ(AᵀA) is provably ≤
//! [`CLOSED_FORM_CONDITION`] (then κ(A) ≤ 10 and both errors are below 100 ε κ(A)).

use nalgebra::{Matrix3, Vector3};

use crate::inline::{Directions, RowsOfU};

/// The rank rule: of the singular values σ_1 ≥ σ_2 ≥ σ_3 of a matrix with `rows` rows, σ_k
/// counts when σ_k > max(rows, 3) · ε · σ_1 (ε the machine epsilon): the size of the
/// round-off an SVD leaves on a zero singular value. Returns that cut-off.
pub fn rank_cutoff(rows: usize, sigma_max: f64) -> f64 {
    rows.max(3) as f64 * f64::EPSILON * sigma_max
}

/// The number of singular values (descending) above the [`rank_cutoff`].
pub fn rank(sigma: &[f64; 3], rows: usize) -> usize {
    let cut = rank_cutoff(rows, sigma[0]);
    sigma.iter().filter(|&&s| s > 0.0 && s > cut).count()
}

/// κ(AᵀA) bound below which the closed forms on the 3×3 Gram matrix are used.
pub const CLOSED_FORM_CONDITION: f64 = 100.0;

/// True when the symmetric positive semi-definite G is provably well conditioned:
/// λ_max ≤ tr G and λ_min ≥ det G / (tr G / 2)², so tr(G)³ ≤ 4 κ det G bounds κ(G) by
/// [`CLOSED_FORM_CONDITION`].
#[inline]
pub fn well_conditioned(g: &Matrix3<f64>) -> bool {
    let (t, d) = (g.trace(), g.determinant());
    t > 0.0 && d > 0.0 && t * t * t <= 4.0 * CLOSED_FORM_CONDITION * d
}

/// The Gram matrix AᵀA = Σ a_k a_kᵀ of a stack of rows.
pub fn gram(rows: &[Vector3<f64>]) -> Matrix3<f64> {
    rows.iter().fold(Matrix3::zeros(), |g, a| g + a * a.transpose())
}

/// Sweeps of the one-sided Jacobi SVD: each sweep rotates every pair of the three columns
/// once; convergence is quadratic, so a handful suffice and this bound is never reached in
/// practice (the result is still an SVD to the accuracy reached).
const JACOBI_SWEEPS: usize = 40;

/// The thin SVD A = U Σ Vᵀ of the m×3 matrix whose rows are given, singular values descending.
#[derive(Debug, Clone, PartialEq)]
pub struct Svd {
    /// σ_1 ≥ σ_2 ≥ σ_3 ≥ 0 (zeros when there are fewer than three rows).
    pub sigma: [f64; 3],
    /// Right singular vectors v_k (unit), in the order of `sigma`.
    pub v: [Vector3<f64>; 3],
    /// Row i of U (the first three columns), for each row of A.
    pub u: RowsOfU,
    /// The rank by the [`rank_cutoff`].
    pub rank: usize,
}

impl Svd {
    /// The thin SVD of the stack by one-sided Jacobi (Hestenes): plane rotations J_pq applied
    /// to the three columns of A until every pair is orthogonal to rounding,
    /// |a_pᵀa_q| ≤ ε ‖a_p‖ ‖a_q‖ (or one of them is below ε ‖A‖_F); then A V = [a_1 a_2 a_3], σ_k = ‖a_k‖ and U e_k = a_k / σ_k.
    /// Each rotation is orthogonal, so the result is backward stable like a bidiagonal SVD
    /// (errors of order ε ‖A‖ in Σ, ε / gap in V), and it needs no heap beyond U's rows.
    /// Non-finite entries determine nothing.
    pub fn of_rows(rows: &[Vector3<f64>]) -> Self {
        let m = rows.len();
        if rows.iter().any(|r| !r.iter().all(|x| x.is_finite())) {
            return Svd::nothing(m);
        }
        let mut a: RowsOfU = rows.iter().map(|r| [r.x, r.y, r.z]).collect();
        // A column below ε ‖A‖_F is rounding noise (under every rank cut-off): rotating it
        // against the others changes nothing that matters and, for a rank-deficient A, would
        // never meet the orthogonality test.
        let noise = f64::EPSILON * f64::EPSILON * rows.iter().map(|r| r.norm_squared()).sum::<f64>();
        let mut v = Matrix3::<f64>::identity();
        for _ in 0..JACOBI_SWEEPS {
            let mut rotated = false;
            for (p, q) in [(0, 1), (0, 2), (1, 2)] {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for r in &a {
                    alpha += r[p] * r[p];
                    beta += r[q] * r[q];
                    gamma += r[p] * r[q];
                }
                if gamma == 0.0
                    || gamma.abs() <= f64::EPSILON * (alpha.sqrt() * beta.sqrt())
                    || alpha.min(beta) <= noise
                {
                    continue;
                }
                rotated = true;
                // The rotation that makes columns p and q orthogonal (the smaller angle).
                let zeta = (beta - alpha) / (2.0 * gamma);
                // √(1 + ζ²) without libm's slower hypot; beyond 1e150 t = 1/(2ζ) to rounding.
                let root = if zeta.abs() < 1e150 { (1.0 + zeta * zeta).sqrt() } else { zeta.abs() };
                let t = zeta.signum() / (zeta.abs() + root);
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for r in a.iter_mut() {
                    let (x, y) = (r[p], r[q]);
                    (r[p], r[q]) = (c * x - s * y, s * x + c * y);
                }
                for i in 0..3 {
                    let (x, y) = (v[(i, p)], v[(i, q)]);
                    (v[(i, p)], v[(i, q)]) = (c * x - s * y, s * x + c * y);
                }
            }
            if !rotated {
                break;
            }
        }
        let norms = [0, 1, 2].map(|k| a.iter().map(|r| r[k] * r[k]).sum::<f64>().sqrt());
        let mut order = [0usize, 1, 2];
        order.sort_by(|&p, &q| norms[q].total_cmp(&norms[p]));
        let sigma = order.map(|k| norms[k]);
        let v = order.map(|k| Vector3::new(v[(0, k)], v[(1, k)], v[(2, k)]));
        let unit = order.map(|k| if norms[k] > 0.0 { 1.0 / norms[k] } else { 0.0 });
        let u = a.iter().map(|r| [0, 1, 2].map(|j| r[order[j]] * unit[j])).collect();
        let rank = rank(&sigma, m);
        Svd { sigma, v, u, rank }
    }

    /// The SVD of a stack that determines nothing (m rows, all zero).
    fn nothing(m: usize) -> Self {
        let v = [Vector3::x(), Vector3::y(), Vector3::z()];
        Svd { sigma: [0.0; 3], v, u: smallvec::smallvec![[0.0; 3]; m], rank: 0 }
    }

    /// Unit vectors spanning the null space (the v_k beyond the rank), each with its largest
    /// component made positive and round-off entries (< 1e-12) zeroed, for stable reports.
    pub fn null_space(&self) -> Directions {
        self.v[self.rank..].iter().map(signed_direction).collect()
    }

    /// (AᵀA)⁺ = Σ_{k ≤ rank} v_k v_kᵀ / σ_k².
    pub fn gram_pseudo_inverse(&self) -> Matrix3<f64> {
        (0..self.rank)
            .fold(Matrix3::zeros(), |p, k| p + self.v[k] * self.v[k].transpose() / (self.sigma[k] * self.sigma[k]))
    }

    /// A⁺ applied to the unit vector of row `i`: Σ_{k ≤ rank} v_k U_ik / σ_k.
    pub fn pseudo_inverse_column(&self, i: usize) -> Vector3<f64> {
        (0..self.rank).fold(Vector3::zeros(), |x, k| x + self.v[k] * (self.u[i][k] / self.sigma[k]))
    }

    /// σ_1 / σ_rank, `None` for rank 0.
    pub fn condition(&self) -> Option<f64> {
        (self.rank > 0).then(|| self.sigma[0] / self.sigma[self.rank - 1])
    }
}

/// A direction has no sign: make its largest component positive and zero round-off entries.
fn signed_direction(u: &Vector3<f64>) -> Vector3<f64> {
    let big = u.iamax();
    let u = if u[big] < 0.0 { -u } else { *u };
    u.map(|x| if x.abs() < 1e-12 { 0.0 } else { x })
}

/// (AᵀA)⁺ and the null space of A for a stack of rows: the closed-form inverse of the Gram
/// matrix where it is [`well_conditioned`], else the SVD with the rank rule.
pub fn gram_pseudo_inverse(rows: &[Vector3<f64>]) -> (Matrix3<f64>, Directions) {
    gram_pseudo_inverse_of(&gram(rows), || Svd::of_rows(rows))
}

/// [`gram_pseudo_inverse`] from the Gram matrix g = AᵀA, with `svd` giving the SVD of A where
/// g is not [`well_conditioned`] (only then are the rows needed).
pub fn gram_pseudo_inverse_of(g: &Matrix3<f64>, svd: impl FnOnce() -> Svd) -> (Matrix3<f64>, Directions) {
    if well_conditioned(g)
        && let Some(inv) = g.try_inverse()
    {
        return (inv, Directions::new());
    }
    let svd = svd();
    (svd.gram_pseudo_inverse(), svd.null_space())
}

/// The null space of the stack whose rows are `vectors`, as orthonormal columns (all of ℝ³
/// when there are none).
pub fn common_orthogonal(vectors: impl Iterator<Item = Vector3<f64>>) -> Directions {
    gram_pseudo_inverse(&vectors.collect::<crate::inline::Rows>()).1
}

/// Singular values (descending) of the stack: from the eigenvalues of its Gram matrix where
/// they resolve every σ (all eigenvalues ≥ 1e-8 λ_max, so each σ is accurate to 1e-8
/// relative and far above the [`rank_cutoff`]), else from the SVD.
pub fn singular_values(rows: &[Vector3<f64>]) -> [f64; 3] {
    let e = gram(rows).symmetric_eigenvalues();
    let mut l = [e[0], e[1], e[2]];
    l.sort_by(|a, b| b.total_cmp(a));
    if l[0] > 0.0 && l[2] >= 1e-8 * l[0] {
        return [l[0].sqrt(), l[1].sqrt(), l[2].sqrt()];
    }
    Svd::of_rows(rows).sigma
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    #[test]
    fn the_svd_solves_a_badly_conditioned_stack_to_eps_kappa() {
        // Rows spanning ℝ³ with σ_3 / σ_1 = 1e-10: x = A⁺ (A x*) recovers x* to ~ε κ.
        let rows = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, 1.0, 1e-10)];
        let svd = Svd::of_rows(&rows);
        assert_eq!(svd.rank, 3);
        let want = Vector3::new(1.0, -2.0, 3.0);
        let x = (0..3).fold(Vector3::zeros(), |x, i| x + svd.pseudo_inverse_column(i) * rows[i].dot(&want));
        let kappa = svd.condition().unwrap();
        assert!(kappa > 1e10 && kappa < 1e11, "{kappa}");
        assert!((x - want).norm() / want.norm() <= 100.0 * f64::EPSILON * kappa, "{x:?}");
    }

    #[test]
    fn exactly_dependent_rows_lose_rank_and_name_the_null_direction() {
        let rows = [Vector3::new(1.0, 1.0, 0.0), Vector3::new(2.0, 2.0, 0.0), Vector3::new(0.0, 0.0, 3.0)];
        let svd = Svd::of_rows(&rows);
        assert_eq!(svd.rank, 2);
        let null = svd.null_space();
        let want = Vector3::new(1.0, -1.0, 0.0).normalize();
        assert_eq!(null.len(), 1);
        assert!((null[0].dot(&want).abs() - 1.0).abs() < 1e-12, "{null:?}");
        assert!(Svd::of_rows(&[]).null_space().len() == 3);
    }

    /// The Jacobi SVD against faer's bidiagonal SVD on random stacks of 1-24 rows, full rank,
    /// rank-deficient and badly scaled: the same singular values to 1e-14 σ_1, A = U Σ Vᵀ to
    /// 1e-14 ‖A‖, V orthonormal.
    #[test]
    fn the_jacobi_svd_agrees_with_a_bidiagonal_svd() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        for case in 0..3000 {
            let m = rng.random_range(1..=24);
            let rank = rng.random_range(0..=3usize);
            let basis: Vec<Vector3<f64>> = (0..3)
                .map(|_| {
                    Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                })
                .collect();
            let scale = 10f64.powf(rng.random_range(-8.0..8.0));
            let rows: Vec<Vector3<f64>> = (0..m)
                .map(|_| {
                    let mut w =
                        |k: usize| if k < rank { rng.random_range(-1.0..1.0) * 10f64.powi(-3 * k as i32) } else { 0.0 };
                    (basis[0] * w(0) + basis[1] * w(1) + basis[2] * w(2)) * scale
                })
                .collect();
            let svd = Svd::of_rows(&rows);
            let a = Mat::<f64>::from_fn(m.max(3), 3, |i, j| if i < m { rows[i][j] } else { 0.0 });
            let mut want: Vec<f64> = a.thin_svd().unwrap().S().column_vector().iter().copied().collect();
            want.sort_by(|p, q| q.total_cmp(p));
            let top = want[0].max(f64::MIN_POSITIVE);
            for k in 0..3 {
                assert!((svd.sigma[k] - want[k]).abs() <= 1e-14 * top, "case {case}: {:?} vs {want:?}", svd.sigma);
            }
            let vv = Matrix3::from_columns(&svd.v);
            assert!((vv.transpose() * vv - Matrix3::identity()).norm() <= 1e-14, "case {case}");
            for (i, r) in rows.iter().enumerate() {
                let back = (0..3).fold(Vector3::zeros(), |x, k| x + svd.v[k] * (svd.u[i][k] * svd.sigma[k]));
                assert!((back - r).norm() <= 1e-14 * top * (m as f64).sqrt(), "case {case}: {back:?} vs {r:?}");
            }
        }
    }

    #[test]
    fn the_closed_form_is_taken_only_below_its_condition_bound() {
        let g = |l: [f64; 3]| Matrix3::from_diagonal(&Vector3::from(l));
        assert!(well_conditioned(&g([1.0, 1.0, 1.0])));
        assert!(well_conditioned(&g([4.0, 2.0, 1.0])));
        assert!(!well_conditioned(&g([1.0, 1.0, 1e-3])));
        // Whatever the eigenvalues, acceptance proves κ ≤ CLOSED_FORM_CONDITION.
        for k in 0..200 {
            let t = k as f64 / 199.0;
            let l = [1.0, 0.5 + 0.5 * t, 10f64.powf(-3.0 * t)];
            if well_conditioned(&g(l)) {
                assert!(l[0] / l[2] <= CLOSED_FORM_CONDITION, "{l:?}");
            }
        }
    }
}
