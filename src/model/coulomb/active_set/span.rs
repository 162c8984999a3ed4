//! Small linear algebra of the active-set solver: orthonormal bases of the sticking rows,
//! 3×3 Cholesky, the 2×2 pseudo-inverse.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::DEPENDENT;

/// An orthonormal basis of a span (the undetermined directions first, then constraint rows).
#[derive(Debug, Clone, Copy)]
pub(super) struct Span {
    pub(super) q: [Vector3<f64>; 3],
    pub(super) n: usize,
    /// How many of the first vectors are undetermined directions.
    pub(super) nu: usize,
}

impl Span {
    pub(super) fn new(undetermined: &[Vector3<f64>]) -> Self {
        let mut s = Span { q: [Vector3::zeros(); 3], n: 0, nu: 0 };
        for u in undetermined.iter().take(3) {
            s.q[s.n] = *u;
            s.n += 1;
        }
        s.nu = s.n;
        s
    }

    /// Adds row `r` (unit norm); returns ⟨r, q_new⟩ when it is independent of the span.
    #[inline]
    pub(super) fn push(&mut self, r: &Vector3<f64>) -> Option<f64> {
        if self.n == 3 {
            return None;
        }
        let mut p = *r;
        for _ in 0..2 {
            for q in &self.q[..self.n] {
                p -= q * q.dot(&p);
            }
        }
        let pn = p.norm();
        if pn <= DEPENDENT {
            return None;
        }
        self.q[self.n] = p / pn;
        self.n += 1;
        Some(pn)
    }

    /// Projector onto the orthogonal complement of the span.
    #[inline]
    pub(super) fn free_projector(&self) -> Matrix3<f64> {
        self.q[..self.n].iter().fold(Matrix3::identity(), |p, q| p - q * q.transpose())
    }

    /// Projector onto the span of the constraint rows (without the undetermined directions).
    #[inline]
    pub(super) fn row_projector(&self) -> Matrix3<f64> {
        self.q[self.nu..self.n].iter().fold(Matrix3::zeros(), |p, q| p + q * q.transpose())
    }
}

/// Solves A x = b for a symmetric positive definite 3×3 A (Cholesky); `None` if not PD.
#[inline]
pub(super) fn spd_solve(a: &Matrix3<f64>, b: &Vector3<f64>) -> Option<Vector3<f64>> {
    let l11 = a[(0, 0)];
    if l11 <= 0.0 {
        return None;
    }
    let l11 = l11.sqrt();
    let l21 = a[(1, 0)] / l11;
    let l31 = a[(2, 0)] / l11;
    let d2 = a[(1, 1)] - l21 * l21;
    if d2 <= 0.0 {
        return None;
    }
    let l22 = d2.sqrt();
    let l32 = (a[(2, 1)] - l31 * l21) / l22;
    let d3 = a[(2, 2)] - l31 * l31 - l32 * l32;
    if d3 <= 0.0 {
        return None;
    }
    let l33 = d3.sqrt();
    let y1 = b.x / l11;
    let y2 = (b.y - l21 * y1) / l22;
    let y3 = (b.z - l31 * y1 - l32 * y2) / l33;
    let x3 = y3 / l33;
    let x2 = (y2 - l32 * x3) / l22;
    let x1 = (y1 - l21 * x2 - l31 * x3) / l11;
    let x = Vector3::new(x1, x2, x3);
    x.iter().all(|t| t.is_finite()).then_some(x)
}

/// Moore-Penrose inverse of a symmetric positive semi-definite 2×2 matrix.
pub(super) fn pinv2(n: &Matrix2<f64>) -> Matrix2<f64> {
    let (a, b, d) = (n[(0, 0)], n[(0, 1)], n[(1, 1)]);
    let tr = a + d;
    if tr <= 0.0 {
        return Matrix2::zeros();
    }
    let det = a * d - b * b;
    if det > 1e-12 * tr * tr {
        return Matrix2::new(d, -b, -b, a) / det;
    }
    // Rank one: n ≈ tr · ŵ ŵᵀ.
    let w = if a >= d { Vector2::new(a, b) } else { Vector2::new(b, d) };
    let w = w / w.norm();
    w * w.transpose() / tr
}
