//! Trigonometric polynomials of degree 2 and quadratics on the unit circle: the extrema of
//! f(φ) = uᵀQu + 2pᵀu + c on u = (cos φ, sin φ) from the secular equation, every stationary
//! point and every root (the module docs of [`super`] give the method and its bounds).

use std::f64::consts::TAU;

use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};

#[inline]
pub(super) fn norm2(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

/// f(φ) = c0 + a1 cos φ + b1 sin φ + a2 cos 2φ + b2 sin 2φ, equivalently uᵀQu + 2pᵀu on the
/// unit circle with Q = [[c0 + a2, b2], [b2, c0 − a2]] and p = (a1, b1)/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Trig2 {
    pub(super) c0: f64,
    pub(super) a1: f64,
    pub(super) b1: f64,
    pub(super) a2: f64,
    pub(super) b2: f64,
}

impl Trig2 {
    /// ‖A u + b‖² for a 3×2 A.
    #[inline]
    pub(super) fn of_affine3(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> Self {
        let (x, y) = (a.column(0), a.column(1));
        let (xx, yy, xy) = (x.norm_squared(), y.norm_squared(), x.dot(&y));
        Trig2 {
            c0: 0.5 * (xx + yy) + b.norm_squared(),
            a1: 2.0 * x.dot(b),
            b1: 2.0 * y.dot(b),
            a2: 0.5 * (xx - yy),
            b2: xy,
        }
    }

    /// ‖B u + c‖² for a 2×2 B.
    pub(super) fn of_affine2(m: &Matrix2<f64>, c: &Vector2<f64>) -> Self {
        let (x, y) = (m.column(0), m.column(1));
        let (xx, yy, xy) = (x.norm_squared(), y.norm_squared(), x.dot(&y));
        Trig2 {
            c0: 0.5 * (xx + yy) + c.norm_squared(),
            a1: 2.0 * x.dot(c),
            b1: 2.0 * y.dot(c),
            a2: 0.5 * (xx - yy),
            b2: xy,
        }
    }

    /// f at u = (cos φ, sin φ) = (c, s).
    #[inline]
    pub(super) fn at(&self, c: f64, s: f64) -> f64 {
        self.c0 + self.a1 * c + self.b1 * s + self.a2 * (c * c - s * s) + self.b2 * (2.0 * c * s)
    }

    /// df/dφ at u = (c, s).
    #[inline]
    pub(super) fn slope(&self, c: f64, s: f64) -> f64 {
        self.b1 * c - self.a1 * s + 2.0 * (self.b2 * (c * c - s * s) - self.a2 * (2.0 * c * s))
    }

    pub(super) fn neg(&self) -> Self {
        Trig2 { c0: -self.c0, a1: -self.a1, b1: -self.b1, a2: -self.a2, b2: -self.b2 }
    }

    /// x ↦ f(φ0 + x) for u0 = (cos φ0, sin φ0) = (c, s).
    pub(super) fn rotated(&self, c: f64, s: f64) -> Self {
        let (c2, s2) = (c * c - s * s, 2.0 * c * s);
        Trig2 {
            c0: self.c0,
            a1: self.a1 * c + self.b1 * s,
            b1: self.b1 * c - self.a1 * s,
            a2: self.a2 * c2 + self.b2 * s2,
            b2: self.b2 * c2 - self.a2 * s2,
        }
    }

    /// x ↦ Re f(x + i a).
    pub(super) fn at_height(&self, a: f64) -> Self {
        let (h1, h2) = (a.cosh(), (2.0 * a).cosh());
        Trig2 { c0: self.c0, a1: self.a1 * h1, b1: self.b1 * h1, a2: self.a2 * h2, b2: self.b2 * h2 }
    }

    /// Amplitudes ρ1, ρ2 of the two harmonics.
    pub(super) fn amplitudes(&self) -> (f64, f64) {
        (norm2(self.a1, self.b1), norm2(self.a2, self.b2))
    }
}

/// λ_max and λ_min of AᵀA for a 3×2 A; λ_min = |a × b|² / λ_max keeps its relative accuracy
/// when A is nearly of rank one.
pub(super) fn axes_squared(a: &Matrix3x2<f64>) -> (f64, f64) {
    let (x, y) = (a.column(0), a.column(1));
    let (xx, yy, xy) = (x.norm_squared(), y.norm_squared(), x.dot(&y));
    let top = 0.5 * (xx + yy) + norm2(0.5 * (xx - yy), xy);
    let bottom = if top > 0.0 { x.cross(&y).norm_squared() / top } else { 0.0 };
    (top, bottom.min(top))
}

/// A point of the unit circle and the value of a quadratic there.
#[derive(Debug, Clone, Copy)]
pub(super) struct Extreme {
    pub(super) u: [f64; 2],
    pub(super) value: f64,
}

/// The eigen-frame of the quadratic part of `t`: half the eigenvalue gap √(a2² + b2²) (the
/// eigenvalues are c0 ± that) and the unit eigenvector v1 of the larger one.
pub(super) fn frame(t: &Trig2) -> (f64, [f64; 2]) {
    let r = norm2(t.a2, t.b2);
    if r == 0.0 {
        return (0.0, [1.0, 0.0]);
    }
    let v = if t.a2 >= 0.0 { [t.a2 + r, t.b2] } else { [t.b2, r - t.a2] };
    let n = norm2(v[0], v[1]);
    (r, [v[0] / n, v[1] / n])
}

/// The eigen-frame, gap λ1 − λ2 and p in that frame.
#[inline]
pub(super) fn secular_data(t: &Trig2) -> (f64, [f64; 2], f64, f64, f64) {
    let (r, v1) = frame(t);
    let (px, py) = (0.5 * t.a1, 0.5 * t.b1);
    let p1 = v1[0] * px + v1[1] * py;
    let p2 = v1[0] * py - v1[1] * px;
    (r, v1, 2.0 * r, p1, p2)
}

/// A point (e1, e2) in the eigen-frame v1, v2 = (−v1_y, v1_x), normalised, in the plane.
#[inline]
pub(super) fn unframe(v1: [f64; 2], e1: f64, e2: f64) -> [f64; 2] {
    let n = norm2(e1, e2);
    let (e1, e2) = (e1 / n, e2 / n);
    [e1 * v1[0] - e2 * v1[1], e1 * v1[1] + e2 * v1[0]]
}

/// The root y ∈ [lo, hi] of pa²/y² + pb²/(gap + sign·y)² = 1, the secular equation in the
/// distance y > 0 of the multiplier from the pole belonging to pa, on an interval where the
/// left side decreases (so 1/‖u‖ − 1 increases, ≤ 0 at lo and ≥ 0 at hi). Newton on
/// 1/‖u‖ − 1, which is exactly linear near the pole, safeguarded by bisection.
pub(super) fn secular(pa: f64, pb: f64, gap: f64, sign: f64, lo: f64, hi: f64) -> f64 {
    secular_from(pa, pb, gap, sign, lo, hi, lo)
}

/// [`secular`] with Newton started at `start` ∈ [lo, hi].
pub(super) fn secular_from(pa: f64, pb: f64, gap: f64, sign: f64, mut lo: f64, mut hi: f64, start: f64) -> f64 {
    let eval = |y: f64| {
        let ta = pa / y;
        let d = gap + sign * y;
        let tb = pb / d;
        let psi = ta * ta + tb * tb;
        let dpsi = -2.0 * (ta * ta / y + sign * tb * tb / d);
        let inv = 1.0 / psi.sqrt();
        (inv - 1.0, -0.5 * inv * inv * inv * dpsi)
    };
    let mut y = start;
    for _ in 0..100 {
        let (f, df) = eval(y);
        if f == 0.0 {
            return y;
        }
        if f < 0.0 {
            lo = y;
        } else {
            hi = y;
        }
        let newton = y - f / df;
        if newton >= lo && newton <= hi {
            // Quadratic convergence: after a Newton step of 1e-8 the error is ~1e-16.
            if (newton - y).abs() <= 1e-8 * y {
                return newton;
            }
            y = newton;
        } else {
            y = 0.5 * (lo + hi);
        }
        if hi - lo <= 2.0 * f64::EPSILON * hi {
            return y;
        }
    }
    y
}

/// The maximum of a quadratic on the unit circle and where it is (the largest secular root).
pub(super) fn circle_max(t: &Trig2) -> Extreme {
    let (r, v1, gap, p1, p2) = secular_data(t);
    let (e1, e2, gain) = if p1 == 0.0 && p2.abs() <= gap {
        // Hard case (p ⟂ v1): μ = λ1.
        let e2 = if gap > 0.0 { p2 / gap } else { 0.0 };
        ((1.0 - e2 * e2).max(0.0).sqrt(), e2, p2 * e2)
    } else {
        let x = secular(p1, p2, gap, 1.0, p1.abs().max(p2.abs() - gap), norm2(p1, p2));
        let (e1, e2) = (p1 / x, p2 / (x + gap));
        (e1, e2, x + p1 * e1 + p2 * e2)
    };
    Extreme { u: unframe(v1, e1, e2), value: t.c0 + r + gain }
}

/// The minimum of a quadratic on the unit circle and where it is.
pub(super) fn circle_min(t: &Trig2) -> Extreme {
    let e = circle_max(&t.neg());
    Extreme { u: e.u, value: -e.value }
}

/// Every stationary point of `t` on the unit circle (at most 4; none when `t` is constant):
/// the roots of the secular equation outside [λ2, λ1], the inner pair where the (convex)
/// secular function dips below 1 on (λ2, λ1), and the hard-case points.
pub(super) fn stationary(t: &Trig2) -> ([[f64; 2]; 4], usize) {
    let (_, v1, gap, p1, p2) = secular_data(t);
    let mut pts = [[0.0; 2]; 4];
    let mut n = 0;
    let mut push = |e1: f64, e2: f64| {
        pts[n] = unframe(v1, e1, e2);
        n += 1;
    };
    if p1 == 0.0 && p2 == 0.0 {
        if gap > 0.0 {
            push(1.0, 0.0);
            push(-1.0, 0.0);
            push(0.0, 1.0);
            push(0.0, -1.0);
        }
    } else if p1 == 0.0 {
        push(0.0, 1.0);
        push(0.0, -1.0);
        if p2.abs() < gap {
            let e2 = p2 / gap;
            let e1 = (1.0 - e2 * e2).sqrt();
            push(e1, e2);
            push(-e1, e2);
        }
    } else if p2 == 0.0 {
        push(1.0, 0.0);
        push(-1.0, 0.0);
        if p1.abs() < gap {
            let e1 = -p1 / gap;
            let e2 = (1.0 - e1 * e1).sqrt();
            push(e1, e2);
            push(e1, -e2);
        }
    } else {
        let norm = norm2(p1, p2);
        let x = secular(p1, p2, gap, 1.0, p1.abs().max(p2.abs() - gap), norm);
        push(p1 / x, p2 / (x + gap));
        let w = secular(p2, p1, gap, 1.0, p2.abs().max(p1.abs() - gap), norm);
        push(-p1 / (w + gap), -p2 / w);
        if gap > 0.0 {
            // The secular function is smallest on (λ2, λ1) where (λ1 − μ)/(μ − λ2) = (|p1|/|p2|)^{2/3}.
            let ratio = (p1.abs() / p2.abs()).cbrt().powi(2);
            let yc = gap * ratio / (1.0 + ratio);
            let zc = gap / (1.0 + ratio);
            let psi_c = (p1 / yc).powi(2) + (p2 / zc).powi(2);
            if psi_c < 1.0 {
                // Start from the quadratic model about the minimum, ψ_c + ½ ψ″ (μ − μ_c)² = 1:
                // the two roots may be close (a near-inflection), where Newton from the poles
                // would only halve its distance each step.
                let curv = 6.0 * ((p1 / yc).powi(2) / (yc * yc) + (p2 / zc).powi(2) / (zc * zc));
                let off = (2.0 * (1.0 - psi_c) / curv).sqrt();
                let y = secular_from(p1, p2, gap, -1.0, p1.abs(), yc, (yc - off).clamp(p1.abs(), yc));
                push(-p1 / y, p2 / (gap - y));
                let z = secular_from(p2, p1, gap, -1.0, p2.abs(), zc, (zc - off).clamp(p2.abs(), zc));
                push(p1 / (z - gap), p2 / z);
            }
        }
    }
    (pts, n)
}

/// The real roots of `t` in angle, given all its stationary points: one per monotone arc
/// between consecutive stationary points where the sign changes, by safeguarded Newton.
pub(super) fn roots(t: &Trig2, stat: &[[f64; 2]]) -> ([f64; 4], usize) {
    let mut out = [0.0; 4];
    let mut n = 0;
    // Sorted by a pseudo-angle in [0, 4), monotone in the angle over [0, 2π).
    let pseudo = |p: &[f64; 2]| if p[1] >= 0.0 { 1.0 - p[0] } else { 3.0 + p[0] };
    let mut pts = [[0.0; 2]; 4];
    pts[..stat.len()].copy_from_slice(stat);
    let pts = &mut pts[..stat.len()];
    pts.sort_by(|a, b| pseudo(a).total_cmp(&pseudo(b)));
    for (k, lo) in pts.iter().enumerate() {
        let hi = &pts[(k + 1) % pts.len()];
        let (flo, fhi) = (t.at(lo[0], lo[1]), t.at(hi[0], hi[1]));
        if flo == 0.0 {
            out[n] = lo[1].atan2(lo[0]);
            n += 1;
        } else if flo * fhi < 0.0 {
            let a = lo[1].atan2(lo[0]);
            let mut b = hi[1].atan2(hi[0]);
            if b <= a {
                b += TAU;
            }
            out[n] = arc_root(t, a, b, flo, fhi);
            n += 1;
        }
    }
    (out, n)
}

/// The root of `t` between angles `lo` and `hi` where it changes sign (`flo` = t(lo),
/// `fhi` = t(hi)): Newton from the secant point, safeguarded by bisection.
pub(super) fn arc_root(t: &Trig2, mut lo: f64, mut hi: f64, flo: f64, fhi: f64) -> f64 {
    let mut x = lo - flo * (hi - lo) / (fhi - flo);
    if !(x > lo && x < hi) {
        x = 0.5 * (lo + hi);
    }
    for _ in 0..100 {
        let (s, c) = x.sin_cos();
        let f = t.at(c, s);
        if f == 0.0 {
            return x;
        }
        if (f > 0.0) == (flo > 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - f / t.slope(c, s);
        if newton > lo && newton < hi {
            // Quadratic convergence: after a Newton step of 1e-8 the error is ~1e-16.
            if (newton - x).abs() <= 1e-8 {
                return newton;
            }
            x = newton;
        } else {
            x = 0.5 * (lo + hi);
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(1.0) {
            return x;
        }
    }
    x
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    pub(in crate::metrics::continuous) fn random_affine(rng: &mut StdRng) -> (Matrix3x2<f64>, Vector3<f64>) {
        let a = Matrix3x2::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let b = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        (a, b)
    }

    fn random_trig(rng: &mut StdRng) -> Trig2 {
        let mut r = || rng.random_range(-1.0..1.0);
        Trig2 { c0: r(), a1: r(), b1: r(), a2: r(), b2: r() }
    }

    /// The largest of 4096 even samples of `g` over [0, 2π) and that sample refined by golden
    /// sections between its neighbours: (refined value, best sample).
    pub(in crate::metrics::continuous) fn refined_max(g: impl Fn(f64) -> f64) -> (f64, f64) {
        let n = 4096;
        let h = TAU / n as f64;
        let k = (0..n).max_by(|&i, &j| g(i as f64 * h).total_cmp(&g(j as f64 * h))).unwrap();
        let (mut lo, mut hi) = ((k as f64 - 1.0) * h, (k as f64 + 1.0) * h);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..80 {
            let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
            if g(x1) > g(x2) { hi = x2 } else { lo = x1 }
        }
        (g(0.5 * (lo + hi)), g(k as f64 * h))
    }

    /// Dense samples of `t`, refined by golden sections around the best sample.
    pub(in crate::metrics::continuous) fn sampled_extreme(t: &Trig2, max: bool) -> f64 {
        let sign = if max { 1.0 } else { -1.0 };
        sign * refined_max(|phi: f64| sign * t.at(phi.cos(), phi.sin())).0
    }

    #[test]
    fn circle_extrema_match_dense_sampling() {
        let mut rng = StdRng::seed_from_u64(1);
        for case in 0..400 {
            let mut t = if case % 2 == 0 {
                let (a, b) = random_affine(&mut rng);
                Trig2::of_affine3(&a, &b)
            } else {
                random_trig(&mut rng)
            };
            // Hard cases: no odd part, or p along the lower eigenvector only.
            if case % 7 == 0 {
                (t.a1, t.b1) = (0.0, 0.0);
            }
            if case % 11 == 0 {
                let (_, v1) = frame(&t);
                let p2 = rng.random_range(-1.0..1.0) * norm2(t.a2, t.b2);
                (t.a1, t.b1) = (-2.0 * p2 * v1[1], 2.0 * p2 * v1[0]);
            }
            let scale = t.c0.abs() + norm2(t.a1, t.b1) + norm2(t.a2, t.b2);
            for max in [true, false] {
                let e = if max { circle_max(&t) } else { circle_min(&t) };
                let want = sampled_extreme(&t, max);
                assert!((e.value - want).abs() < 1e-14 * scale, "case {case} max {max}: {} vs {want}", e.value);
                assert!((t.at(e.u[0], e.u[1]) - want).abs() < 1e-14 * scale);
                assert!((norm2(e.u[0], e.u[1]) - 1.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn stationary_points_and_roots_are_all_there_are() {
        let mut rng = StdRng::seed_from_u64(2);
        let n = 20000;
        for case in 0..300 {
            let t = random_trig(&mut rng);
            let scale = t.c0.abs() + norm2(t.a1, t.b1) + norm2(t.a2, t.b2);
            let (pts, k) = stationary(&t);
            for p in &pts[..k] {
                assert!(t.slope(p[0], p[1]).abs() < 1e-13 * scale, "case {case}");
            }
            let sign_changes = |g: &dyn Fn(f64) -> f64| {
                (0..n)
                    .filter(|&i| {
                        let (x, y) = (g(TAU * i as f64 / n as f64), g(TAU * (i + 1) as f64 / n as f64));
                        (x > 0.0) != (y > 0.0)
                    })
                    .count()
            };
            assert_eq!(k, sign_changes(&|phi: f64| t.slope(phi.cos(), phi.sin())), "case {case}: {t:?}");
            let (rts, m) = roots(&t, &pts[..k]);
            for phi in &rts[..m] {
                assert!(t.at(phi.cos(), phi.sin()).abs() < 1e-14 * scale);
            }
            assert_eq!(m, sign_changes(&|phi: f64| t.at(phi.cos(), phi.sin())), "case {case}: {t:?}");
        }
    }
}
