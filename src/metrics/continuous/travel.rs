//! The travel velocity over the circle of headings, V(φ) = B u + c: its smallest and largest
//! speed and the largest angle between V and the wanted direction u, exactly (the module docs
//! of [`super`] give the method).

use std::f64::consts::PI;

use nalgebra::{Complex, Matrix2, Vector2};

use super::circle::{Trig2, circle_max, circle_min, norm2, roots, stationary};

/// min_φ ‖B u + c‖, max_φ ‖B u + c‖ and the largest heading error (radians).
#[inline]
pub fn travel_extrema(travel: &Matrix2<f64>, offset: &Vector2<f64>) -> (f64, f64, f64) {
    let (alpha, beta, gamma) = complex_form(travel, offset);
    // Without an offset, or one at rounding level next to a V far from zero (‖V‖ moves by at
    // most |γ|, its direction by at most (π/2)|γ|/min|w| ≤ 3e-13 rad): the closed form.
    let (ra, rb) = (norm2(alpha.re, alpha.im), norm2(beta.re, beta.im));
    let rg = norm2(gamma.re, gamma.im);
    if rg == 0.0 || (rg <= 2e-15 * (ra + rb) && (ra - rb).abs() >= 1e-2 * (ra + rb)) {
        return spinless_travel(alpha, beta);
    }
    let t = Trig2::of_affine2(travel, offset);
    let hi = circle_max(&t).value.max(0.0).sqrt();
    let u = circle_min(&t).u;
    let lo = (travel * Vector2::new(u[0], u[1]) + offset).norm();
    (lo, hi.max(lo), heading_general(alpha, beta, gamma))
}

/// [`travel_extrema`] for V = α e^{iφ} + β e^{−iφ}: speeds |α| ± |β|; w = α + βζ² runs twice
/// round the circle about α of radius |β|, so the heading error is arg α + asin(|β|/|α|), or π
/// when |β| > |α|. |β| = |α| (B of rank one, the circle through 0) counts by its limit,
/// |arg α| + 90°, also when rounding puts |β| a hair above |α|.
#[inline]
pub(super) fn spinless_travel(alpha: Complex<f64>, beta: Complex<f64>) -> (f64, f64, f64) {
    let (aa, bb) = (alpha.norm_sqr(), beta.norm_sqr());
    let (ra, rb) = (aa.sqrt(), bb.sqrt());
    let speeds = ((ra - rb).abs(), ra + rb);
    if ra == 0.0 || rb > ra * (1.0 + 1e-12) {
        return (speeds.0, speeds.1, PI);
    }
    // The sine and cosine of arg α + asin(|β|/|α|), times |α|², then one arctangent;
    // q = √(|α|² − |β|²) = √det B alongside the other roots rather than after them.
    let (rb, side) = (rb.min(ra), alpha.im.abs());
    let q = (aa - bb).max(0.0).sqrt();
    let (sin, cos) = (side * q + alpha.re * rb, alpha.re * q - side * rb);
    let heading = if sin < 0.0 {
        PI
    } else if sin <= 1e-3 * cos {
        // Small errors (the usual case): atan x = x − x³/3 + x⁵/5 (next term < 1.5e-22 x).
        let x = sin / cos;
        let x2 = x * x;
        x * (1.0 - x2 * (1.0 / 3.0 - x2 * 0.2))
    } else {
        sin.atan2(cos)
    };
    (speeds.0, speeds.1, heading)
}

/// V = B u + c as α e^{iφ} + β e^{−iφ} + γ.
pub(super) fn complex_form(m: &Matrix2<f64>, c: &Vector2<f64>) -> (Complex<f64>, Complex<f64>, Complex<f64>) {
    let alpha = Complex::new(0.5 * (m[(0, 0)] + m[(1, 1)]), 0.5 * (m[(1, 0)] - m[(0, 1)]));
    let beta = Complex::new(0.5 * (m[(0, 0)] - m[(1, 1)]), 0.5 * (m[(1, 0)] + m[(0, 1)]));
    (alpha, beta, Complex::new(c.x, c.y))
}

/// max |arg w| for w = α + γζ + βζ², ζ = e^{−iφ}, over the stationary points of the angle.
pub(super) fn heading_general(alpha: Complex<f64>, beta: Complex<f64>, gamma: Complex<f64>) -> f64 {
    // Im w and Re w as trigonometric polynomials in φ.
    let im = Trig2 { c0: alpha.im, a1: gamma.im, b1: -gamma.re, a2: beta.im, b2: -beta.re };
    let re = Trig2 { c0: alpha.re, a1: gamma.re, b1: gamma.im, a2: beta.re, b2: beta.im };
    // Re(ζ w′ w̄) = |γ|² + 2|β|² + Re((γᾱ + 3βγ̄) ζ) + Re(2βᾱ ζ²): zero where arg w is stationary.
    let k1 = gamma * alpha.conj() + beta * gamma.conj() * 3.0;
    let k2 = beta * alpha.conj() * 2.0;
    let turn = Trig2 { c0: gamma.norm_sqr() + 2.0 * beta.norm_sqr(), a1: k1.re, b1: k1.im, a2: k2.re, b2: k2.im };
    let scale = norm2(alpha.re, alpha.im) + norm2(beta.re, beta.im) + norm2(gamma.re, gamma.im);
    // A candidate heading as (cos θ, |sin θ|) of the angle θ ∈ [0, π] between V and u,
    // unnormalised; candidates compare by cos θ, and only the worst one needs its angle.
    let angle = |c: f64, s: f64| -> (f64, f64) {
        let (x, d) = (im.at(c, s), re.at(c, s));
        let norm = norm2(x, d);
        if norm > 1e-13 * scale {
            return (d / norm, x.abs() / norm);
        }
        // V = 0 here: the one-sided limits of its direction are ±dw/dφ = ∓iζ(γ + 2βζ); the
        // worse of the two has cos θ = −|Re dw|/|dw|.
        let zeta = Complex::new(c, -s);
        let dw = Complex::new(0.0, -1.0) * zeta * (gamma + beta * zeta * 2.0);
        let norm = norm2(dw.re, dw.im);
        (-dw.re.abs() / norm, dw.im.abs() / norm)
    };
    let mut worst = angle(1.0, 0.0);
    let mut consider = |c: f64, s: f64| {
        let cand = angle(c, s);
        if cand.0 < worst.0 {
            worst = cand;
        }
    };
    // θ is stationary where arg w is (roots of `turn`) or where w is real (roots of `im`).
    for poly in [&im, &turn] {
        let (pts, n) = stationary(poly);
        for p in &pts[..n] {
            consider(p[0], p[1]);
        }
        let (rts, k) = roots(poly, &pts[..n]);
        for phi in &rts[..k] {
            let (s, c) = phi.sin_cos();
            consider(c, s);
        }
    }
    // Where Im w vanishes identically (to rounding) w is real: π wherever Re w < 0.
    let e = circle_min(&re);
    consider(e.u[0], e.u[1]);
    worst.1.atan2(worst.0).min(PI)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::continuous::circle::tests::{refined_max, sampled_extreme};
    use crate::metrics::continuous::{max_heading_error, speed_range};
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    fn sampled_heading(alpha: Complex<f64>, beta: Complex<f64>, gamma: Complex<f64>) -> f64 {
        let g = |phi: f64| {
            let z = Complex::new(phi.cos(), -phi.sin());
            let w = alpha + gamma * z + beta * z * z;
            w.im.abs().atan2(w.re)
        };
        let (refined, sampled) = refined_max(g);
        refined.max(sampled)
    }

    #[test]
    fn heading_error_matches_dense_sampling() {
        let mut rng = StdRng::seed_from_u64(4);
        let mut below_pi = 0;
        for case in 0..400 {
            let m = Matrix2::from_fn(|i, j| if i == j { 1.0 } else { 0.0 } + rng.random_range(-0.6..0.6));
            let c = Vector2::from_fn(|_, _| rng.random_range(-0.5..0.5)) * if case % 3 == 0 { 0.0 } else { 1.0 };
            let (alpha, beta, gamma) = complex_form(&m, &c);
            let got = max_heading_error(&m, &c);
            let want = sampled_heading(alpha, beta, gamma);
            assert!((got - want).abs() < 1e-12, "case {case}: {got} vs {want}");
            if gamma == Complex::new(0.0, 0.0) {
                let general = heading_general(alpha, beta, gamma);
                assert!((general - got).abs() < 1e-12, "case {case}: {general} vs {got}");
            }
            below_pi += usize::from(got < 3.0);
        }
        assert!(below_pi > 300);
    }

    #[test]
    fn speed_range_matches_dense_sampling() {
        let mut rng = StdRng::seed_from_u64(5);
        for case in 0..300 {
            let m = Matrix2::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let c = Vector2::from_fn(|_, _| rng.random_range(-1.0..1.0)) * if case % 3 == 0 { 0.0 } else { 1.0 };
            let t = Trig2::of_affine2(&m, &c);
            let (lo, hi) = speed_range(&m, &c);
            let scale = hi;
            assert!((hi - sampled_extreme(&t, true).sqrt()).abs() < 1e-14 * scale, "case {case}");
            let want = sampled_extreme(&t, false).max(0.0).sqrt();
            assert!((lo - want).abs() < 1e-7 * scale, "case {case}: {lo} vs {want}");
        }
    }
}
