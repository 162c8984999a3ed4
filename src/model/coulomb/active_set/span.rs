//! Small linear algebra of the active-set solver: orthonormal bases of the sticking rows and
//! of the free directions, k × k solves on them, 3×3 Cholesky, the 2×2 pseudo-inverse.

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
        let project = |mut p: Vector3<f64>| {
            for q in &self.q[..self.n] {
                p -= q * q.dot(&p);
            }
            p
        };
        // Gram-Schmidt, repeated where the first pass cancelled more than half of the squared
        // norm ("twice is enough", Kahan-Parlett): the part left is then orthogonal to round-off.
        debug_assert!((r.norm() - 1.0).abs() < 1e-9, "rows are unit vectors");
        let mut p = project(*r);
        if p.norm_squared() < 0.5 {
            p = project(p);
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

    /// An orthonormal basis of the orthogonal complement of the span: the free directions.
    pub(super) fn complement(&self) -> Basis {
        let mut b = Basis { q: [Vector3::zeros(); 3], k: 3 - self.n };
        match self.n {
            0 => b.q = [Vector3::x(), Vector3::y(), Vector3::z()],
            1 => {
                // Crossed with the axis it is least aligned with.
                let q = self.q[0];
                let (x, y, z) = (q.x.abs(), q.y.abs(), q.z.abs());
                let e = if x <= y && x <= z {
                    Vector3::x()
                } else if y <= z {
                    Vector3::y()
                } else {
                    Vector3::z()
                };
                let t = q.cross(&e).normalize();
                b.q[0] = t;
                b.q[1] = q.cross(&t);
            }
            2 => b.q[0] = self.q[0].cross(&self.q[1]),
            _ => {}
        }
        b
    }

    /// An orthonormal basis of the constraint rows (without the undetermined directions).
    pub(super) fn rows(&self) -> Basis {
        let mut b = Basis { q: [Vector3::zeros(); 3], k: self.n - self.nu };
        b.q[..b.k].copy_from_slice(&self.q[self.nu..self.n]);
        b
    }
}

/// An orthonormal basis Q of k ≤ 3 vectors: the free directions of a sticking set, or its rows.
#[derive(Debug, Clone, Copy)]
pub(super) struct Basis {
    q: [Vector3<f64>; 3],
    k: usize,
}

impl Basis {
    /// ‖Qᵀ x‖: the norm of x's part in the span of Q.
    #[inline]
    pub(super) fn norm_of(&self, x: &Vector3<f64>) -> f64 {
        self.q[..self.k].iter().map(|q| q.dot(x).powi(2)).sum::<f64>().sqrt()
    }

    /// x = Q (Qᵀ A Q)⁻¹ Qᵀ b: the solution in span Q of P A P x = P b (P = Q Qᵀ), for a
    /// symmetric A; `None` where Qᵀ A Q is not positive definite. A k × k solve in place of
    /// the projected 3 × 3 one.
    #[inline]
    pub(super) fn solve(&self, a: &Matrix3<f64>, b: &Vector3<f64>) -> Option<Vector3<f64>> {
        let [q0, q1, _] = &self.q;
        let x = match self.k {
            0 => return Some(Vector3::zeros()),
            1 => {
                let m = q0.dot(&(a * q0));
                if m <= 0.0 {
                    return None;
                }
                q0 * (q0.dot(b) / m)
            }
            2 => {
                let (a0, a1) = (a * q0, a * q1);
                let (m00, m01, m11) = (q0.dot(&a0), q0.dot(&a1), q1.dot(&a1));
                let det = m00 * m11 - m01 * m01;
                if m00 <= 0.0 || det <= 0.0 {
                    return None;
                }
                let (b0, b1) = (q0.dot(b), q1.dot(b));
                q0 * ((m11 * b0 - m01 * b1) / det) + q1 * ((m00 * b1 - m01 * b0) / det)
            }
            // The whole space: Q Qᵀ = I.
            _ => return spd_solve(a, b),
        };
        x.iter().all(|t| t.is_finite()).then_some(x)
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    fn unit(rng: &mut StdRng) -> Vector3<f64> {
        Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize()
    }

    /// The k × k solves on the free directions and on the rows against the projected 3 × 3
    /// system (P A P + (I − P)) x = P b, solved by LU; the bases orthonormal and orthogonal to
    /// each other.
    #[test]
    fn solves_on_a_basis_match_the_projected_system() {
        let mut rng = StdRng::seed_from_u64(5);
        for case in 0..2000 {
            let m = nalgebra::Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let a = m * m.transpose() + Matrix3::identity() * 0.1;
            let b = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let undetermined: Vec<Vector3<f64>> = (0..case % 2).map(|_| unit(&mut rng)).collect();
            let mut span = Span::new(&undetermined);
            for _ in 0..(case / 2) % 4 {
                span.push(&unit(&mut rng));
            }
            let (free, rows) = (span.complement(), span.rows());
            assert_eq!(free.k + span.n, 3);
            assert_eq!(rows.k, span.n - span.nu);
            let all: Vec<Vector3<f64>> = span.q[..span.n].iter().chain(&free.q[..free.k]).copied().collect();
            for (i, p) in all.iter().enumerate() {
                for (j, q) in all.iter().enumerate() {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((p.dot(q) - want).abs() < 1e-12, "case {case}: basis not orthonormal");
                }
            }
            for basis in [free, rows] {
                let p = basis.q[..basis.k].iter().fold(Matrix3::zeros(), |p, q| p + q * q.transpose());
                let full = p * a * p + (Matrix3::identity() - p);
                let want = full.lu().solve(&(p * b)).unwrap();
                let got = basis.solve(&a, &b).unwrap();
                assert!((got - want).norm() <= 1e-9 * (1.0 + want.norm()), "case {case}: {got} vs {want}");
                assert!((basis.norm_of(&b) - (p * b).norm()).abs() <= 1e-12);
                // Not positive definite on the basis: no answer (the empty basis always has one).
                assert_eq!(basis.solve(&(-a), &b).is_none(), basis.k > 0, "case {case}");
            }
        }
    }
}
