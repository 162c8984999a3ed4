//! Where the minimum is flat (docs/models.md, "Coulomb"): the minimiser of least Σ c_i ‖z_i‖²
//! on the optimal face.
//!
//! With the certificate's forces x_i fixed, u is a minimiser exactly when every contact whose
//! force is strictly inside its disc sticks (z_i = 0) and every other one slides along its
//! force, z_i = s_i x̂_i with s_i ≥ 0 (complementary slackness with a fixed dual solution).
//! Both are linear in u: an affine set cut by the half-spaces s_i ≥ 0, on which the
//! dissipation Σ c_i s_i is constant (the forces balance). Where that set is more than a
//! point, the answer is its point of least Σ c_i s_i²: the slip spread over the contacts that
//! share it, the same for every solver (an active-set method would otherwise stop at a vertex).

use nalgebra::{Matrix2, Vector2, Vector3};

use super::Solver;
use super::span::{Span, pinv2};

/// A force at least this fraction of its limit is on its friction circle: the contact may slide.
const ON_CIRCLE: f64 = 1e-9;

/// One contact that may slide on the face: s(y) = s0 + ⟨h, y⟩ ≥ 0, weight c.
#[derive(Debug, Clone, Copy)]
struct Slide {
    s0: f64,
    h: Vector2<f64>,
    c: f64,
}

impl Solver<'_> {
    /// The point of least Σ c_i s_i² on the optimal face through u, given the forces `x`
    /// (drive, lateral) per term at the stationary point; `None` where the face is the point u.
    pub(super) fn spread(&self, x: impl Fn(usize) -> Vector2<f64>) -> Option<Vector3<f64>> {
        // The rows fixed on the face: sticking contacts strictly inside their discs, and the
        // part of every other contact's slip across its force.
        let direction = |k: usize| {
            let t = &self.terms[k];
            let xk = x(k);
            let n = xk.norm();
            (n >= t.c * (1.0 - ON_CIRCLE) && n > 0.0).then(|| xk / n)
        };
        let mut span = Span::new(self.free);
        for (k, t) in self.terms.iter().enumerate() {
            match direction(k) {
                None => {
                    let (rows, m) = t.rows();
                    for row in rows.iter().take(m) {
                        span.push(row);
                    }
                }
                Some(zh) if t.roller => {
                    span.push(&(t.b * zh.x - t.a * zh.y));
                }
                Some(_) => {}
            }
        }
        if span.n == 3 {
            return None;
        }
        // An orthonormal basis of the face's directions.
        let start = span.n;
        for e in [Vector3::x(), Vector3::y(), Vector3::z()] {
            span.push(&e);
        }
        let basis = &span.q[start..span.n];
        let k = basis.len();
        let slides: Vec<Slide> = (0..self.terms.len())
            .filter_map(|i| {
                let zh = direction(i)?;
                let t = &self.terms[i];
                let h3 = if t.roller { t.a * zh.x + t.b * zh.y } else { t.a * zh.x };
                let h = Vector2::new(h3.dot(&basis[0]), if k > 1 { h3.dot(&basis[1]) } else { 0.0 });
                Some(Slide { s0: zh.dot(&t.z), h, c: t.c })
            })
            .collect();
        let y = least_spread(&slides, k, self.resolution())?;
        let u = self.u + basis[0] * y.x + if k > 1 { basis[1] * y.y } else { Vector3::zeros() };
        Some(u)
    }
}

/// Minimises Σ c (s0 + ⟨h, y⟩)² over y ∈ R^k (k = 1, 2; the second component 0 when k = 1)
/// subject to s0 + ⟨h, y⟩ ≥ 0 for every slide: the best feasible point among the
/// stationary points with none, one or two constraints held at zero (a convex quadratic
/// program: its minimum is one of them). `None` when y = 0 is best.
fn least_spread(slides: &[Slide], k: usize, tol: f64) -> Option<Vector2<f64>> {
    let mut hm = Matrix2::zeros();
    let mut g = Vector2::zeros();
    for s in slides {
        hm += s.h * s.h.transpose() * s.c;
        g += s.h * (s.c * s.s0);
    }
    if k == 1 {
        (hm[(0, 1)], hm[(1, 0)], hm[(1, 1)]) = (0.0, 0.0, 0.0);
    }
    let value = |y: &Vector2<f64>| slides.iter().map(|s| s.c * (s.s0 + s.h.dot(y)).powi(2)).sum::<f64>();
    let feasible = |y: &Vector2<f64>| slides.iter().all(|s| s.s0 + s.h.dot(y) >= -tol);
    let mut candidates: Vec<Vector2<f64>> = vec![-(pinv2(&hm) * g)];
    let hn = |s: &Slide| if k == 1 { Vector2::new(s.h.x, 0.0) } else { s.h };
    for (i, a) in slides.iter().enumerate() {
        let ha = hn(a);
        let nn = ha.norm_squared();
        if nn <= tol * tol {
            continue;
        }
        // On the line s_a = 0: y = y0 + t w.
        let y0 = -ha * (a.s0 / nn);
        if k == 1 {
            candidates.push(y0);
            continue;
        }
        let w = Vector2::new(-ha.y, ha.x) / nn.sqrt();
        let curvature = w.dot(&(hm * w));
        let t = if curvature > 0.0 { -w.dot(&(hm * y0 + g)) / curvature } else { 0.0 };
        candidates.push(y0 + w * t);
        for b in &slides[i + 1..] {
            let m = Matrix2::new(ha.x, ha.y, b.h.x, b.h.y);
            if let Some(inv) = m.try_inverse() {
                candidates.push(inv * Vector2::new(-a.s0, -b.s0));
            }
        }
    }
    let base = value(&Vector2::zeros());
    let best = candidates
        .into_iter()
        .filter(|y| y.iter().all(|x| x.is_finite()) && feasible(y))
        .map(|y| (value(&y), y))
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    // Move only for a clear gain: at round-off the vertex stays.
    (best.0 < base * (1.0 - 1e-9)).then_some(best.1)
}
