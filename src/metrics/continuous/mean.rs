//! The mean of √f over the circle, f = ‖A u + b‖² ≥ 0: the perimeter of an ellipse (AGM,
//! Gauss–Kummer lanes), the rank-one closed form, the trapezoidal rule on a certified strip of
//! analyticity, certified Gauss–Legendre panels (the module docs of [`super`] give the bounds).

use std::f64::consts::{FRAC_2_PI, PI, TAU};

use nalgebra::{Matrix3x2, Vector2, Vector3};

use super::SlipCircle;
use super::circle::{Trig2, axes_squared, circle_max, circle_min, norm2};

/// Relative error bound of the quadratures behind the mean slip.
pub(super) const MEAN_QUAD_TOL: f64 = 1e-13;

/// Largest trapezoidal node count before the near-touching (panel) quadrature takes over.
pub(super) const TRAPEZOID_MAX: usize = 512;

/// How a mean was computed, with its proven relative error bound (0: exact to rounding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum MeanPath {
    /// No odd harmonic: the perimeter of an ellipse by the AGM.
    Ellipse,
    /// [A | b] of rank one: the closed form of mean |ρ cos + β|.
    RankOne,
    /// The trapezoidal rule with this many nodes.
    Trapezoid(usize),
    /// Certified Gauss–Legendre panels with this many nodes in all.
    Panels(usize),
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Mean {
    pub(super) value: f64,
    /// Proven bound on the relative quadrature error (0 when exact to rounding).
    pub(super) bound: f64,
    /// Read by the tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) path: MeanPath,
}

/// Peak, mean and mean square of ‖A u + b‖ over the circle, and how the mean was computed.
pub(super) fn slip_detail(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> (SlipCircle, Mean) {
    let t = Trig2::of_affine3(a, b);
    if t.c0 <= 0.0 {
        let zero = SlipCircle { peak: 0.0, mean: 0.0, mean_square: 0.0 };
        return (zero, Mean { value: 0.0, bound: 0.0, path: MeanPath::Ellipse });
    }
    if t.a1 == 0.0 && t.b1 == 0.0 {
        let (top, bottom) = axes_squared(a);
        let bb = b.norm_squared();
        let (hi, lo) = ((top + bb).sqrt(), (bottom + bb).sqrt());
        let mean = Mean { value: ellipse_mean(hi, lo), bound: 0.0, path: MeanPath::Ellipse };
        return (SlipCircle { peak: hi, mean: mean.value, mean_square: t.c0 }, mean);
    }
    let fmax = circle_max(&t).value;
    let mean = mean_affine(a, b, &t, fmax);
    (SlipCircle { peak: fmax.sqrt(), mean: mean.value, mean_square: t.c0 }, mean)
}

/// (1/2π) ∫ √(a² cos² φ + b² sin² φ) dφ = (2/π) a E(1 − b²/a²), a ≥ b ≥ 0, by the AGM.
pub(super) fn ellipse_mean(a: f64, b: f64) -> f64 {
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    if a == 0.0 {
        return 0.0;
    }
    let k = b / a;
    if k < 1e-3 {
        // E(1 − m) = 1 + (m/4)(ln(16/m) − 1) + (3m²/32)(ln(16/m) − 13/6) + O(m³ ln m).
        let m = k * k;
        if m == 0.0 {
            return FRAC_2_PI * a;
        }
        let l = (16.0 / m).ln();
        return FRAC_2_PI * a * (1.0 + 0.25 * m * (l - 1.0) + 3.0 / 32.0 * m * m * (l - 13.0 / 6.0));
    }
    // [(a² + b²)/2 − Σ_{n≥1} 2^{n−1} c_n²] / AGM(a, b), c_n = (a_{n−1} − b_{n−1})/2.
    let (mut x, mut y) = (a, b);
    let (mut sum, mut w) = (0.0, 1.0);
    loop {
        let c = 0.5 * (x - y);
        sum += w * c * c;
        w *= 2.0;
        if c <= 1e-8 * x {
            break;
        }
        (x, y) = (0.5 * (x + y), (x * y).sqrt());
    }
    (0.5 * (a * a + b * b) - sum) / (0.5 * (x + y))
}

/// Lanes of [`EllipseLanes`].
pub(super) const HEADING_LANES: usize = 8;

/// Up to [`HEADING_LANES`] contacts whose slip has no odd harmonic, so that their square roots and
/// series run side by side: independent lanes that the processor overlaps and vectorises.
/// Each holds its ellipse ‖A u‖ (semi-axes s1 ≥ s2) in the complex form of a 2×2 map,
/// A u ≅ α e^{iφ} + β e^{−iφ}: |α|² = ((s1 + s2)/2)², |β|² = ((s1 − s2)/2)² and s1 s2.
pub(super) struct EllipseLanes {
    pub(super) n: usize,
    /// |α| ≥ |β| (taken as each contact comes, so that its square roots overlap the next
    /// contact's work), h = |β|²/|α|² and s1 s2 = |α|² − |β|² (= |det A| for a 2×2 A).
    alpha: [f64; HEADING_LANES],
    beta: [f64; HEADING_LANES],
    h: [f64; HEADING_LANES],
    product: [f64; HEADING_LANES],
}

impl EllipseLanes {
    /// Empty lanes hold a circle of radius 1 (computed alongside, not counted).
    pub(super) fn new() -> Self {
        let (one, zero) = ([1.0; HEADING_LANES], [0.0; HEADING_LANES]);
        EllipseLanes { n: 0, alpha: one, beta: zero, h: zero, product: one }
    }

    /// Adds the ellipse ‖A u + b‖, b ⟂ A, of a contact (`t` = ‖A u + b‖² without odd
    /// harmonic, A 3×2); true when the lanes are full.
    #[inline]
    pub(super) fn push(&mut self, t: &Trig2, a: &Matrix3x2<f64>, b: &Vector3<f64>) -> bool {
        let bb = b.norm_squared();
        let cross = a.column(0).cross(&a.column(1)).norm_squared();
        self.push_gram(t.c0 - bb, t.a2, t.b2, cross, bb)
    }

    /// Adds the ellipse with s_k² = λ_k + `bb` from the eigenvalues λ1 ≥ λ2 of AᵀA given as
    /// `mid` = (λ1 + λ2)/2, the off-diagonal parts `diff`, `off` ((λ1 − λ2)/2 = √(diff² + off²))
    /// and `cross` = λ1 λ2: s1² + s2² = 2 (mid + bb) and s1 s2 = √((λ1 + bb)(λ2 + bb)), so
    /// |α|² = (s1 + s2)²/4 and |β|² = (s1 − s2)²/4 = (λ1 − λ2)² / (4 (s1 + s2)²) without
    /// cancellation. True when the lanes are full.
    #[inline]
    pub(super) fn push_gram(&mut self, mid: f64, diff: f64, off: f64, cross: f64, bb: f64) -> bool {
        let product = (cross + bb * (2.0 * mid + bb)).sqrt();
        let sum_sq = 2.0 * (mid + bb + product);
        self.push_complex(0.25 * sum_sq, (diff * diff + off * off) / sum_sq, product)
    }

    /// Adds the ellipse |α e^{iφ} + β e^{−iφ}| from |α|², |β|² (either order) and s1 s2 =
    /// ||α|² − |β|²|; true when the lanes are full.
    #[inline]
    pub(super) fn push_complex(&mut self, aa: f64, bb: f64, product: f64) -> bool {
        let l = self.n;
        let (big, small) = (aa.max(bb), aa.min(bb));
        (self.alpha[l], self.beta[l]) = (big.sqrt(), small.sqrt());
        (self.h[l], self.product[l]) = (small / big, product);
        self.n += 1;
        self.n == HEADING_LANES
    }

    /// The largest peak s1 = |α| + |β| and the sum of the means over the contacts held;
    /// empties the lanes. The mean by the Gauss–Kummer series (s1 + s2)/2 · Σ_n C(½, n)² hⁿ
    /// = |α| Σ_n C(½, n)² hⁿ, h = ((s1 − s2)/(s1 + s2))² = |β|²/|α|², for h ≤ [`KUMMER_H`]
    /// (s2 ≥ s1/5), truncated where the tail C(½, N+1)² h^(N+1)/(1 − h) is below 1e-17;
    /// [`ellipse_mean`] for the others.
    pub(super) fn flush(&mut self) -> (f64, f64) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor supports AVX2, checked just above.
                return unsafe { flush_avx2(self) };
            }
        }
        flush_generic(self)
    }
}

/// [`EllipseLanes::flush`] with four lanes to a vector register (the same numbers: each lane
/// takes the same operations in the same order).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn flush_avx2(lanes: &mut EllipseLanes) -> (f64, f64) {
    flush_generic(lanes)
}

#[inline(always)]
fn flush_generic(lanes: &mut EllipseLanes) -> (f64, f64) {
    let n = lanes.n.min(HEADING_LANES);
    let h = &lanes.h;
    // The largest h the series takes (a compare and a select per lane: NaN fails both tests,
    // and no h is −0, so this is `filter(h ≤ KUMMER_H).fold(0, f64::max)`).
    let hmax = h[..n].iter().fold(0.0, |m, &x| if x <= KUMMER_H && x > m { x } else { m });
    let terms = KUMMER_TERMS.iter().find(|(limit, _)| hmax <= *limit).map_or(0, |t| t.1);
    // Horner in h⁴ over quads (c_4k + c_4k+1 h) + (c_4k+2 + c_4k+3 h) h², four lanes at a
    // time held in registers: a short chain of dependent operations.
    let quads = &KUMMER.as_chunks::<4>().0[..terms / 4 + 1];
    let mut acc = [[0.0; 4]; HEADING_LANES / 4];
    for (h1, acc) in h.as_chunks::<4>().0.iter().zip(&mut acc).take(n.div_ceil(4)) {
        let h2 = h1.map(|x| x * x);
        let h4 = h2.map(|x| x * x);
        let mut a = [0.0; 4];
        for c in quads.iter().rev() {
            for l in 0..4 {
                let quad = (c[0] + c[1] * h1[l]) + (c[2] + c[3] * h1[l]) * h2[l];
                a[l] = a[l] * h4[l] + quad;
            }
        }
        *acc = a;
    }
    let acc = acc.as_flattened();
    let (mut top, mut sum) = (0.0f64, 0.0);
    for l in 0..n {
        let peak = lanes.alpha[l] + lanes.beta[l];
        top = if peak > top { peak } else { top };
        sum += if h[l] <= KUMMER_H { lanes.alpha[l] * acc[l] } else { ellipse_mean(peak, lanes.product[l] / peak) };
    }
    // Lanes past `n` keep finite values from before: computed alongside, never counted.
    lanes.n = 0;
    (top, sum)
}

/// Largest h = ((s1 − s2)/(s1 + s2))² taken by the Gauss–Kummer series (s2/s1 ≥ 0.2).
pub(super) const KUMMER_H: f64 = 4.0 / 9.0;

/// (h limit, last term N) with C(½, N+1)² h^(N+1)/(1 − h) < 1e-17 (computed exactly).
pub(super) const KUMMER_TERMS: [(f64, usize); 7] =
    [(0.02, 7), (0.05, 9), (0.11, 13), (0.18, 16), (0.26, 20), (0.35, 26), (KUMMER_H, 32)];

/// C(½, n)², n = 0..=35: the Gauss–Kummer series of the perimeter of an ellipse.
pub(super) const KUMMER: [f64; 36] = [
    1.0,
    0.25,
    0.015625,
    0.00390625,
    0.00152587890625,
    0.0007476806640625,
    0.00042057037353515625,
    0.00025963783264160156,
    0.00017140153795480728,
    0.0001190288458019495,
    8.599834109190851e-05,
    6.414339077309705e-05,
    4.910978356065243e-05,
    3.8430585064475054e-05,
    3.06366271241032e-05,
    2.481566797052359e-05,
    2.0380836682822598e-05,
    1.694289277871325e-05,
    1.4236736293224328e-05,
    1.2077563683656372e-05,
    1.0333865426828483e-05,
    8.910322740479662e-06,
    7.736700685302846e-06,
    6.760472385219737e-06,
    5.9418214323220346e-06,
    5.25019341759975e-06,
    4.661876625612796e-06,
    4.1582788419817835e-06,
    3.7246828020174842e-06,
    3.3493357538950325e-06,
    3.022775517890267e-06,
    2.737326112844958e-06,
    2.4867164223379123e-06,
    2.2657891368822716e-06,
    2.0702766226919544e-06,
    1.8966268896457517e-06,
];

/// The mean of ‖A u + b‖ when f has an odd harmonic.
pub(super) fn mean_affine(a: &Matrix3x2<f64>, b: &Vector3<f64>, t: &Trig2, fmax: f64) -> Mean {
    if let Some(m) = rank_one_mean(a, b) {
        return m;
    }
    let e = circle_min(t);
    let fmin = (a * Vector2::new(e.u[0], e.u[1]) + b).norm_squared();
    mean_sqrt(t, fmin, e.u, fmax)
}

/// The closed form when A's columns and b share one direction ê up to a part whose size
/// bounds the error: ‖v‖ − |êᵀv| ∈ [0, ‖v − ê êᵀv‖].
pub(super) fn rank_one_mean(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> Option<Mean> {
    let cols = [a.column(0).into_owned(), a.column(1).into_owned(), *b];
    let norms = cols.map(|v| v.norm());
    let k = if norms[0] >= norms[1] && norms[0] >= norms[2] {
        0
    } else if norms[1] >= norms[2] {
        1
    } else {
        2
    };
    if norms[k] == 0.0 {
        return None;
    }
    let e = cols[k] / norms[k];
    let along = cols.map(|v| e.dot(&v));
    let off: f64 = cols.iter().zip(&along).map(|(v, p)| (v - e * *p).norm()).sum();
    let (rho, beta) = (norm2(along[0], along[1]), along[2]);
    let value = if beta.abs() >= rho {
        beta.abs()
    } else {
        FRAC_2_PI * (((rho - beta) * (rho + beta)).sqrt() + beta * (beta / rho).asin())
    };
    let bound = off / value;
    (bound <= MEAN_QUAD_TOL).then_some(Mean { value: value + 0.5 * off, bound: 0.5 * bound, path: MeanPath::RankOne })
}

/// (1/2π) ∫ √f for f ≥ 0 with an odd harmonic, given its minimum (value and point) and maximum.
pub(super) fn mean_sqrt(t: &Trig2, fmin: f64, umin: [f64; 2], fmax: f64) -> Mean {
    let (rho1, rho2) = t.amplitudes();
    let lower = fmin.max(0.0).sqrt().max(t.c0 / fmax.sqrt());
    let a = strip(t, fmin, umin, rho1, rho2);
    if a > 0.0 {
        let bound = (t.c0 + rho1 * a.cosh() + rho2 * (2.0 * a).cosh()).sqrt();
        let n = ((1.0 + 2.0 * bound / (MEAN_QUAD_TOL * lower)).ln() / a).ceil();
        if n <= TRAPEZOID_MAX as f64 {
            let n = (n as usize).max(8).next_multiple_of(2);
            let value = trapezoid(t, n);
            let bound = 2.0 * bound / ((a * n as f64).exp() - 1.0) / lower;
            return Mean { value, bound, path: MeanPath::Trapezoid(n) };
        }
    }
    panels(t, umin, lower)
}

/// Largest strip half-width tried.
pub(super) const STRIP_MAX: f64 = 3.0;

/// A half-width a ≤ [`STRIP_MAX`] with Re f > 0 on |Im φ| ≤ a: 95 % of the distance of the
/// zeros of the quadratic model f_min + k x² at the minimiser (about that of the zeros of f
/// nearest the real axis) if min_x Re f(x + ia) > 0 there (Re f is harmonic: its minimum
/// over the strip is on the edge), else the geometric mean of that and the crude width
/// ρ1 (cosh a − 1) + ρ2 (cosh 2a − 1) = f_min/2 if that checks, else the crude width, which is
/// valid by construction. 0 when f_min = 0.
pub(super) fn strip(t: &Trig2, fmin: f64, umin: [f64; 2], rho1: f64, rho2: f64) -> f64 {
    if fmin <= 0.0 {
        return 0.0;
    }
    let q = rho1 + 4.0 * rho2;
    let target = 0.5 * fmin;
    let s = 2.0 * target / (q + (q * q + 8.0 * rho2 * target).sqrt());
    let lo = (1.0 + s).acosh().min(STRIP_MAX);
    // Whether the minimum of Re f on the edge at height a is safely positive.
    let edge = |a: f64| {
        let scale = t.c0.abs() + rho1 * a.cosh() + rho2 * (2.0 * a).cosh();
        circle_min(&t.at_height(a)).value > 1e-12 * scale
    };
    // First guess: the zeros of the quadratic model f_min + k x², k = f″(φ0)/2, at the minimiser.
    let [c, s] = umin;
    let k = -0.5 * (t.a1 * c + t.b1 * s) - 2.0 * (t.a2 * (c * c - s * s) + t.b2 * 2.0 * c * s);
    let guess = if k > 0.0 { 0.95 * (fmin / k).sqrt() } else { 2.0 * lo }.min(STRIP_MAX);
    if guess <= lo {
        return lo;
    }
    // Two checks at most: the guess, else the geometric mean of it and the crude width.
    for cand in [guess, (guess * lo).sqrt()] {
        if edge(cand) {
            return cand;
        }
    }
    lo
}

/// The N-point trapezoidal rule (N even) for the mean of √f, pairing φ and φ + π.
pub(super) fn trapezoid(t: &Trig2, n: usize) -> f64 {
    let (sh, ch) = (TAU / n as f64).sin_cos();
    let (mut c, mut s) = (1.0f64, 0.0f64);
    let mut sum = 0.0;
    for _ in 0..n / 2 {
        let even = t.c0 + t.a2 * (c * c - s * s) + t.b2 * (2.0 * c * s);
        let odd = t.a1 * c + t.b1 * s;
        sum += (even + odd).max(0.0).sqrt() + (even - odd).max(0.0).sqrt();
        (c, s) = (c * ch - s * sh, s * ch + c * sh);
    }
    sum / n as f64
}

pub(super) const GL8: [[f64; 2]; 4] = [
    [0.9602898564975363, 0.10122853629037626],
    [0.7966664774136267, 0.22238103445337448],
    [0.525532409916329, 0.31370664587788727],
    [0.1834346424956498, 0.362683783378362],
];
pub(super) const GL16: [[f64; 2]; 8] = [
    [0.9894009349916499, 0.027152459411754096],
    [0.9445750230732326, 0.062253523938647894],
    [0.8656312023878318, 0.09515851168249279],
    [0.755404408355003, 0.12462897125553388],
    [0.6178762444026438, 0.14959598881657674],
    [0.45801677765722737, 0.16915651939500254],
    [0.2816035507792589, 0.18260341504492358],
    [0.09501250983763744, 0.1894506104550685],
];
pub(super) const GL24: [[f64; 2]; 12] = [
    [0.9951872199970213, 0.0123412297999872],
    [0.9747285559713095, 0.028531388628933663],
    [0.9382745520027328, 0.04427743881741981],
    [0.8864155270044011, 0.05929858491543678],
    [0.820001985973903, 0.0733464814110803],
    [0.7401241915785544, 0.08619016153195327],
    [0.6480936519369755, 0.09761865210411388],
    [0.5454214713888396, 0.10744427011596563],
    [0.4337935076260451, 0.1155056680537256],
    [0.3150426796961634, 0.12167047292780339],
    [0.1911188674736163, 0.1258374563468283],
    [0.06405689286260563, 0.12793819534675216],
];
pub(super) const GL32: [[f64; 2]; 16] = [
    [0.9972638618494816, 0.007018610009470096],
    [0.9856115115452684, 0.01627439473090567],
    [0.9647622555875064, 0.02539206530926206],
    [0.9349060759377397, 0.03427386291302143],
    [0.8963211557660521, 0.04283589802222668],
    [0.84936761373257, 0.050998059262376175],
    [0.7944837959679424, 0.058684093478535544],
    [0.7321821187402897, 0.06582222277636185],
    [0.6630442669302152, 0.0723457941088485],
    [0.5877157572407623, 0.07819389578707031],
    [0.5068999089322294, 0.08331192422694675],
    [0.42135127613063533, 0.08765209300440381],
    [0.33186860228212767, 0.09117387869576389],
    [0.23928736225213706, 0.09384439908080457],
    [0.1444719615827965, 0.09563872007927486],
    [0.04830766568773832, 0.0965400885147278],
];

/// Gauss–Legendre rules (half of the symmetric nodes and weights on [−1, 1]) by size.
pub(super) const RULES: [&[[f64; 2]]; 4] = [&GL8, &GL16, &GL24, &GL32];

/// True when p + 2πk ∈ [lo, hi] for some integer k.
#[inline]
pub(super) fn covers(lo: f64, hi: f64, p: f64) -> bool {
    ((lo - p) / TAU).ceil() <= ((hi - p) / TAU).floor()
}

/// min and max of cos x over [lo, hi].
pub(super) fn cos_range(lo: f64, hi: f64) -> (f64, f64) {
    let (cl, ch) = (lo.cos(), hi.cos());
    let min = if covers(lo, hi, PI) { -1.0 } else { cl.min(ch) };
    let max = if covers(lo, hi, 0.0) { 1.0 } else { cl.max(ch) };
    (min, max)
}

/// f(φ0 + x) = m + 4 sin²(x/2) H(x) + r sin x with H(x) = h0 + h1 cos x + h2 sin x, about the
/// minimiser φ0, and what the panel certificates need.
pub(super) struct Factored {
    m: f64,
    h: [f64; 3],
    /// H = h0 + R cos(x − x_H).
    h_amp: f64,
    h_phase: f64,
    r: f64,
    /// Harmonic k of f(φ0 + x) is ρ_k cos(k x − θ_k).
    rho: [f64; 2],
    theta: [f64; 2],
    c0: f64,
}

impl Factored {
    pub(super) fn new(t: &Trig2, umin: [f64; 2]) -> Self {
        let g = t.rotated(umin[0], umin[1]);
        let m = (g.c0 + g.a1 + g.a2).max(0.0);
        let h = [-(0.5 * g.a1 + g.a2), -g.a2, -g.b2];
        Factored {
            m,
            h,
            h_amp: norm2(h[1], h[2]),
            h_phase: h[2].atan2(h[1]),
            r: g.b1 + 2.0 * g.b2,
            rho: [norm2(g.a1, g.b1), norm2(g.a2, g.b2)],
            theta: [g.b1.atan2(g.a1), g.b2.atan2(g.a2)],
            c0: g.c0,
        }
    }

    /// √f(φ0 + x), evaluated in the factored form (accurate next to the minimum).
    #[inline]
    pub(super) fn sqrt_at(&self, x: f64) -> f64 {
        let (sn, cs) = (0.5 * x).sin_cos();
        let (cx, sx) = (1.0 - 2.0 * sn * sn, 2.0 * sn * cs);
        let hv = self.h[0] + self.h[1] * cx + self.h[2] * sx;
        (self.m + 4.0 * sn * sn * hv + self.r * sx).max(0.0).sqrt()
    }

    /// Bounds of f(φ0 + x) over x ∈ [lo, hi].
    pub(super) fn range(&self, lo: f64, hi: f64) -> (f64, f64) {
        // 4 sin²(x/2) = 2 (1 − cos x); H = h0 + R cos(x − x_H).
        let (cmin, cmax) = cos_range(lo, hi);
        let (s_lo, s_hi) = (2.0 * (1.0 - cmax), 2.0 * (1.0 - cmin));
        let (hc_min, hc_max) = cos_range(lo - self.h_phase, hi - self.h_phase);
        let (h_lo, h_hi) = (self.h[0] + self.h_amp * hc_min, self.h[0] + self.h_amp * hc_max);
        let prod_lo = if h_lo >= 0.0 { s_lo * h_lo } else { s_hi * h_lo };
        let prod_hi = s_hi * h_hi.max(0.0);
        // |sin x| ≤ its largest value on the interval.
        let (smin, smax) = cos_range(lo - 0.5 * PI, hi - 0.5 * PI);
        let tilt = self.r.abs() * smin.abs().max(smax.abs());
        (self.m + prod_lo - tilt, self.m + prod_hi + tilt)
    }

    /// A lower bound of Re f(φ0 + x + iy) over [lo, hi] × [−Y, Y], given f ≥ `f_lo` there.
    pub(super) fn re_lower(&self, lo: f64, hi: f64, y: f64, f_lo: f64) -> f64 {
        let mut out = f_lo;
        for k in 0..2 {
            let kf = (k + 1) as f64;
            let (cmin, _) = cos_range(kf * lo - self.theta[k], kf * hi - self.theta[k]);
            out -= (-self.rho[k] * cmin).max(0.0) * ((kf * y).cosh() - 1.0);
        }
        out
    }
}

/// Certified adaptive Gauss–Legendre panels over [0, 2π] from the minimiser (module docs).
/// Half the absolute tolerance MEAN_QUAD_TOL·lower·2π of the integral is shared among certified
/// panels in proportion to their length; a panel whose whole contribution is below 1/512 of
/// it is taken by its midpoint instead (only next to points where f vanishes to rounding, a
/// few per bisection level), and the bound reports what those actually cost.
pub(super) fn panels(t: &Trig2, umin: [f64; 2], lower: f64) -> Mean {
    let f = Factored::new(t, umin);
    let budget = MEAN_QUAD_TOL * lower * TAU;
    let density = 0.5 * budget / TAU;
    let mut stack = [(0.0f64, 0.0f64); 96];
    stack[0] = (0.0, TAU);
    let mut depth = 1;
    let (mut total, mut err, mut nodes) = (0.0, 0.0, 0usize);
    while depth > 0 {
        depth -= 1;
        let (lo, hi) = stack[depth];
        let (c, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        // The panel's integral lies in [0, 2h √f_hi]: its midpoint errs by at most `crude`.
        let (_, f_hi) = f.range(lo, hi);
        let crude = h * f_hi.max(0.0).sqrt();
        if crude <= budget / 512.0 || h < 1e-15 || depth + 2 > stack.len() {
            total += crude;
            err += crude;
            continue;
        }
        match certify(&f, c, h, density * 2.0 * h) {
            Some(rule) => {
                let mut sum = 0.0;
                for &[x, w] in rule {
                    sum += w * (f.sqrt_at(c + h * x) + f.sqrt_at(c - h * x));
                }
                total += h * sum;
                nodes += 2 * rule.len();
            }
            None => {
                stack[depth] = (c, hi);
                stack[depth + 1] = (lo, c);
                depth += 2;
            }
        }
    }
    let value = total / TAU;
    let bound = (0.5 * budget + err) / TAU / value.max(lower);
    Mean { value, bound, path: MeanPath::Panels(nodes) }
}

/// The smallest Gauss–Legendre rule whose error bound on the panel c ± h is within `share`,
/// from the widest certified Bernstein ellipse among a few aspect ratios.
pub(super) fn certify(f: &Factored, c: f64, h: f64, share: f64) -> Option<&'static [[f64; 2]]> {
    for kappa in [3.0, 2.0, 1.4, 1.0, 0.7] {
        // Ellipse with semi-minor axis Y = κh and semi-major h√(1 + κ²): ρ = κ + √(1 + κ²).
        let y = kappa * h;
        let half = h * (1.0 + kappa * kappa).sqrt();
        let (lo, hi) = (c - half, c + half);
        let (f_lo, _) = f.range(lo, hi);
        if f.re_lower(lo, hi, y, f_lo) <= 0.0 {
            continue;
        }
        let rho = kappa + (1.0 + kappa * kappa).sqrt();
        let m = (f.c0 + f.rho[0] * y.cosh() + f.rho[1] * (2.0 * y).cosh()).sqrt();
        let scale = h * 64.0 / 15.0 * m / (rho * rho - 1.0);
        return RULES.into_iter().find(|rule| scale * rho.powi(-4 * rule.len() as i32) <= share);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::continuous::circle::tests::random_affine;
    use crate::metrics::continuous::slip_circle;
    use rand::SeedableRng;
    use rand::rngs::StdRng;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn ellipse_mean_matches_mpmath() {
        // (1/2π)∫√(a² cos² + b² sin²) = (2/π) a E(1 − b²/a²), mpmath at 40 digits.
        let cases = [
            (1.0, 0.5, 0.77098221259502),
            (1.0, 0.01, 0.6367945769720862),
            (1.0, 1.001e-3, 0.6366222579370389),
            (1.0, 0.999e-3, 0.63662224864996),
            (1.0, 1e-6, 0.6366197723722611),
            (3.0, 2.9999, 2.9999500002083366),
            (1.0, 1.0, 1.0),
            (2.0, 0.3, 1.3133785150002757),
            (1.0, 0.0, std::f64::consts::FRAC_2_PI),
        ];
        for (a, b, want) in cases {
            let got = ellipse_mean(a, b);
            assert!(rel(got, want) < 1e-15, "E({a}, {b}) = {got} vs {want}");
            assert_eq!(ellipse_mean(b, a), got);
        }
    }

    #[test]
    fn lanes_match_one_by_one() {
        let mut rng = StdRng::seed_from_u64(6);
        for n in 1..=HEADING_LANES {
            // `generic` takes the portable path of `flush`: the same bits as the dispatched one.
            let (mut lanes, mut generic) = (EllipseLanes::new(), EllipseLanes::new());
            let (mut peak, mut sum) = (0.0f64, 0.0);
            for k in 0..n {
                let (mut a, mut b) = random_affine(&mut rng);
                if k % 3 == 1 {
                    // Rank one (an omniwheel without spin): the expansion.
                    a.set_column(1, &(a.column(0) * 0.3));
                }
                if k % 2 == 0 {
                    b = Vector3::zeros();
                } else {
                    // b ⟂ A: still no odd harmonic.
                    b = a.column(0).cross(&a.column(1)).normalize() * b.norm();
                    if k % 3 == 1 {
                        b = Vector3::zeros();
                    }
                }
                let t = Trig2::of_affine3(&a, &b);
                assert!(t.a1.abs() < 1e-15 && t.b1.abs() < 1e-15);
                let t = Trig2 { a1: 0.0, b1: 0.0, ..t };
                lanes.push(&t, &a, &b);
                generic.push(&t, &a, &b);
                let one = slip_circle(&a, &b);
                peak = peak.max(one.peak);
                sum += one.mean;
            }
            let (p, s) = lanes.flush();
            assert!(rel(p, peak) < 1e-15 && rel(s, sum) < 1e-15, "{n}: {p} {s} vs {peak} {sum}");
            let (gp, gs) = flush_generic(&mut generic);
            assert_eq!((gp.to_bits(), gs.to_bits()), (p.to_bits(), s.to_bits()), "{n}");
        }
    }

    fn mat(rows: [[f64; 2]; 3]) -> Matrix3x2<f64> {
        Matrix3x2::new(rows[0][0], rows[0][1], rows[1][0], rows[1][1], rows[2][0], rows[2][1])
    }

    #[test]
    fn mean_matches_mpmath_where_the_slip_nearly_vanishes() {
        let a = mat([
            [-0.35233447033367526, -0.6983016521509962],
            [0.3018689460797075, -0.8551274266649145],
            [0.0717640086133784, -0.2686221661748289],
        ]);
        // b = −A u(0.7) + ε n: the slip comes within ~ε of zero at φ = 0.7 (mpmath, 40 digits).
        let touching = [
            ([0.7493385422887032, 0.24000610810672268, 0.17016300931776782], 1.0515450873864087),
            ([0.7196385422887033, 0.3192061081067227, 0.11868300931776782], 1.0328720946078933),
            ([0.7193388422887033, 0.3200053081067227, 0.11816352931776782], 1.0327553378057948),
            ([0.7193385422887033, 0.3200061081067227, 0.11816300931776781], 1.0327552222709868),
        ];
        for (k, (b, want)) in touching.into_iter().enumerate() {
            let m = slip_detail(&a, &Vector3::from(b)).1;
            assert!(rel(m.value, want) < 2e-13, "touching {k}: {m:?} vs {want}");
            assert!(m.bound <= MEAN_QUAD_TOL);
            if k >= 2 {
                assert!(matches!(m.path, MeanPath::Panels(_)), "{m:?}");
            }
        }
        // Nearly of rank one (an omniwheel perturbed by δ): two near-kinks.
        let rank_one = [
            ([[0.782, -0.235], [-0.007, 0.001], [1.043, -0.322]], [0.301, 0.009, 0.397], 0.9267152706639403),
            (
                [[0.780002, -0.239995], [-7e-06, 1e-06], [1.040003, -0.320002]],
                [0.300001, 9e-06, 0.399997],
                0.925091697523483,
            ),
            (
                [[0.7800000002, -0.2399999995], [-7e-10, 1e-10], [1.0400000003, -0.3200000002]],
                [0.3000000001, 9e-10, 0.3999999997],
                0.9250903351171466,
            ),
        ];
        for (k, (rows, b, want)) in rank_one.into_iter().enumerate() {
            let m = slip_detail(&mat(rows), &Vector3::from(b)).1;
            assert!(rel(m.value, want) < 2e-13, "rank one {k}: {m:?} vs {want}");
        }
    }

    #[test]
    fn omniwheel_slip_takes_the_closed_form() {
        let e = Vector3::new(0.6, 0.0, 0.8);
        for (beta, want) in [(0.5, None), (2.0, Some(2.0)), (-0.2, None)] {
            let (a, b) = (e * nalgebra::RowVector2::new(1.3, -0.4), e * beta);
            let m = slip_detail(&a, &b).1;
            assert_eq!(m.path, MeanPath::RankOne);
            if let Some(w) = want {
                assert!(rel(m.value, w) < 1e-15);
            }
            // Against the certified panels on the same function.
            let t = Trig2::of_affine3(&a, &b);
            let umin = circle_min(&t).u;
            let p = panels(&t, umin, 0.1);
            assert!(rel(p.value, m.value) < 2e-13, "{p:?} vs {m:?}");
        }
    }

    #[test]
    fn trapezoid_and_panels_agree() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut trapezoids = 0;
        for case in 0..200 {
            let (a, b) = random_affine(&mut rng);
            let t = Trig2::of_affine3(&a, &b);
            let fmax = circle_max(&t).value;
            let m = mean_affine(&a, &b, &t, fmax);
            assert!(m.bound <= MEAN_QUAD_TOL, "{m:?}");
            let e = circle_min(&t);
            let fmin = (a * Vector2::new(e.u[0], e.u[1]) + b).norm_squared();
            let lower = fmin.sqrt().max(t.c0 / fmax.sqrt());
            let p = panels(&t, e.u, lower);
            assert!(rel(p.value, m.value) < 3e-13, "case {case}: {p:?} vs {m:?}");
            // Independently: a trapezoidal rule far finer than needed.
            if let MeanPath::Trapezoid(n) = m.path {
                trapezoids += 1;
                assert!(rel(trapezoid(&t, 4 * n), m.value) < 2e-13);
            }
        }
        assert!(trapezoids > 150);
    }
}
