//! The exact line minimum along a Newton step: the dissipation along u + t d is convex and
//! piecewise smooth in t, with kinks where a slip passes (nearly) through zero.

use super::{INLINE, Solver};

/// 1D Newton corrections at most of the line search's fast path.
const NEWTON_POLISH: usize = 4;

impl Solver<'_> {
    /// φ'(t) and φ''(t) of φ(t) = Σ_sliding c ‖z + t w‖ (w set on the terms). A slip that is
    /// zero at t (to round-off) contributes its one-sided slope ±c ‖w‖ (`right` or left).
    fn line_derivatives(&self, t: f64, right: bool) -> (f64, f64) {
        let (mut d1, mut d2) = (0.0, 0.0);
        for s in self.terms.iter().filter(|s| !s.stick) {
            let z = s.z + s.w * t;
            let n = z.norm();
            let (ww, wn) = (s.ww, s.wn);
            if n > 8.0 * f64::EPSILON * (s.zn + t.abs() * wn) {
                let zw = z.dot(&s.w);
                d1 += s.c * zw / n;
                d2 += s.c * (ww - zw * zw / (n * n)).max(0.0) / n;
            } else if right {
                d1 += s.c * wn;
            } else {
                d1 -= s.c * wn;
            }
        }
        (d1, d2)
    }

    /// Minimises φ(t) = f(u + t d) over t > 0 (φ'(0+) < 0), from the trial step `t0`.
    /// The slips z and the images w = J d must be set on the terms.
    pub(super) fn line_min(&self, t0: f64, slope0: f64) -> f64 {
        // Near the minimum the Newton step is nearly exact: 1D Newton corrections while they
        // shrink φ', to the tolerance of the bracketed search below (on a one-dimensional free
        // set this is the minimum on the sticking set, and spares an outer iteration).
        let (d1, d2) = self.line_derivatives(t0, true);
        let newton = t0 - d1 / d2;
        let scale: f64 = self.terms.iter().filter(|s| !s.stick).map(|s| s.c * s.wn).sum();
        if d1.abs() <= 0.1 * slope0.abs() && d2 > 0.0 && newton > 0.0 {
            let (mut t, mut slope, mut next, mut sign) = (t0, d1.abs(), newton, d1 > 0.0);
            for polish in 0..NEWTON_POLISH {
                let (n1, n2) = self.line_derivatives(next, true);
                // Kept only while |φ'| shrinks; after the first correction, a step across the
                // minimum (φ' changes sign: maybe over a kink) only where φ does not rise.
                if n1.is_nan() || n1.abs() > slope {
                    break;
                }
                if polish > 0 && (n1 > 0.0) != sign && self.line_value(next) > self.line_value(t) {
                    break;
                }
                sign = n1 > 0.0;
                (t, slope) = (next, n1.abs());
                next = t - n1 / n2;
                if slope <= 1e-14 * scale || n2 <= 0.0 || next <= 0.0 {
                    break;
                }
            }
            if t != t0 {
                return t;
            }
        }
        let slope = |t: f64| self.line_derivatives(t, true).0;
        let (mut lo, mut hi) = (0.0, t0);
        let mut dh = d1;
        let mut grow = 0;
        while dh < 0.0 {
            lo = hi;
            hi *= 4.0;
            dh = slope(hi);
            grow += 1;
            if grow > 40 {
                return hi;
            }
        }
        // The sharp kinks: where a slip comes (nearly) to zero inside the bracket, ascending.
        let mut kinks = [0.0f64; INLINE];
        let mut nk = 0;
        for s in self.terms.iter().filter(|s| !s.stick && s.ww > 0.0) {
            let tau = -s.z.dot(&s.w) / s.ww;
            if tau > lo && tau < hi && (s.z + s.w * tau).norm() <= 1e-3 * (s.zn + tau * s.wn) {
                if nk < INLINE {
                    kinks[nk] = tau;
                    nk += 1;
                } else {
                    // Keep the first met.
                    let (k, m) = kinks.iter().enumerate().fold((0, 0.0), |b, (k, &x)| if x > b.1 { (k, x) } else { b });
                    if tau < m {
                        kinks[k] = tau;
                    }
                }
            }
        }
        let kinks = &mut kinks[..nk];
        kinks.sort_unstable_by(f64::total_cmp);
        // The first kink where φ'(τ+) ≥ 0 (φ' is non-decreasing) closes the bracket.
        let (mut a, mut b) = (0usize, nk);
        while a < b {
            let m = (a + b) / 2;
            if slope(kinks[m]) >= 0.0 {
                b = m;
            } else {
                a = m + 1;
            }
        }
        if a > 0 {
            lo = kinks[a - 1];
        }
        if a < nk {
            hi = kinks[a];
            // The minimum is the kink itself when φ' changes sign there.
            if self.line_derivatives(hi, false).0 <= 0.0 {
                return hi;
            }
        }
        // Safeguarded Newton on φ' in (lo, hi) from the Newton point of t0, bisection (geometric
        // where the bracket is wide) where Newton leaves the bracket.
        let mut t = if d2 > 0.0 && newton > lo && newton < hi { newton } else { hi };
        // The step before last: Newton must at least halve it, else bisect (as in rtsafe).
        let mut older = hi - lo;
        let mut last = older;
        for _ in 0..100 {
            let (d1, d2) = self.line_derivatives(t, true);
            if d1.abs() <= 1e-14 * scale {
                return t;
            }
            if d1 < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            if hi - lo <= 1e-14 * hi {
                break;
            }
            let step = d1 / d2;
            let next = t - step;
            let newton_ok = d2 > 0.0 && next > lo && next < hi && 2.0 * step.abs() <= older;
            (older, last) = (last, if newton_ok { step.abs() } else { 0.5 * (hi - lo) });
            t = if newton_ok {
                next
            } else if lo == 0.0 {
                0.125 * hi
            } else if hi > 8.0 * lo {
                (lo * hi).sqrt()
            } else {
                0.5 * (lo + hi)
            };
        }
        hi
    }

    /// φ(t) = Σ c ‖z + t w‖ over every term (w set on the terms).
    pub(super) fn line_value(&self, t: f64) -> f64 {
        self.terms.iter().map(|s| s.c * (s.z + s.w * t).norm()).sum()
    }
}
