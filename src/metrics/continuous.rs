//! Metrics over every heading at once, without sampling (docs/models.md, "Every heading at
//! once"): every summary metric over the whole circle of headings, exactly.
//!
//! # The model
//!
//! At one travel speed |V| > 0 and spin Ω, heading φ asks for ω_d(φ) = (|V|/r) R u + Ω z with
//! u = (cos φ, sin φ) and R u = (−u_y, u_x, 0). Under least squares with a linear drive policy
//! everything is linear in ω_d ([`LinearResponse`](crate::model::LinearResponse)), so over
//! the circle of headings
//!
//! - the frictional slip of contact i is affine in u: Π_i ζ_i(φ) = A_i u + b_i with
//!   A_i = (|V|/r) S_i R (3×2) and b_i = Ω S_i z;
//! - the travel velocity is affine in u: V(φ) = B u + c with B = |V| T M R (2×2) and
//!   c = r Ω T M z, where T (x, y, z) = (y, −x).
//!
//! (Under `spin: free` the spin choice P is folded into S_i and M, and P z = 0, so b_i = 0 and
//! c = 0 whatever Ω.) The functions here take these small matrices and return every summary
//! metric over φ ∈ [0, 2π): the limit of the sampled summary as the number of headings grows.
//! Squared norms are non-negative trigonometric polynomials of degree 2,
//! f(φ) = ‖A u + b‖² = uᵀQu + 2pᵀu + ‖b‖² (Q = AᵀA, p = Aᵀb).
//!
//! # Methods and error bounds
//!
//! Bounds are on the mathematics; floating-point rounding adds a few units in the last place
//! per operation (the quadratures sum at most a few thousand terms).
//!
//! - **Peak** max_φ ‖A u + b‖ and **speed extrema** min/max_φ ‖B u + c‖: the extrema of a
//!   quadratic on the unit circle, from the Lagrange condition (Q − μ I) u = −p. In the
//!   eigenbasis of Q (λ1 ≥ λ2, p = (p1, p2)) the maximiser has u_k = p_k / (μ − λ_k) with the
//!   largest root μ ≥ λ1 of the secular equation Σ p_k² / (μ − λ_k)² = 1, which is monotone on
//!   (λ1, ∞) and bracketed by μ − λ1 ∈ [max(|p1|, |p2| − (λ1 − λ2)), ‖p‖]. Newton on
//!   1/‖u(μ)‖ − 1 (nearly linear, exact for one term) with bisection as safeguard converges
//!   to machine precision; the "hard case" p1 = 0, |p2| ≤ λ1 − λ2 has μ = λ1. The maximum is
//!   μ + pᵀu + ‖b‖², stationary in μ, so its error is second order in that of μ: exact to
//!   rounding. The minimum uses the smallest root (the maximum of −f), and the minimum speed is
//!   evaluated as ‖B u + c‖ at the minimiser, so that it stays accurate when the sphere nearly
//!   stops. With b = 0 the peak is √λ_max(AᵀA); with c = 0 the speeds are the singular values
//!   |α| ± |β| of B written as V = α e^{iφ} + β e^{−iφ} (complex notation).
//! - **RMS**: (1/2π)∫‖A u + b‖² dφ = ½ tr(AᵀA) + ‖b‖², exact.
//! - **Mean** (1/2π)∫‖A u + b‖ dφ, relative error ≤ 1e-13 by construction, proven as follows.
//!   - p = 0 (in particular b = 0): f = s1² cos² ψ + s2² sin² ψ in a rotated angle ψ, with
//!     s1² = λ1 + ‖b‖² ≥ s2² = λ2 + ‖b‖² (λ2 = ‖A e_x × A e_y‖²/λ1 stays accurate for A nearly
//!     of rank one), and the mean is the perimeter of an ellipse over 2π,
//!     (2/π) s1 E(1 − s2²/s1²), by the arithmetic-geometric mean:
//!     [(s1² + s2²)/2 − Σ_{n≥1} 2^{n−1} c_n²] / AGM(s1, s2), c_n = (a_{n−1} − b_{n−1})/2, stopped
//!     when c_n ≤ 1e-8 a_n (what is neglected is below 3e-17 relative); for s2/s1 < 1e-3 the
//!     expansion E(1 − m) = 1 + (m/4)(ln(16/m) − 1) + (3m²/32)(ln(16/m) − 13/6),
//!     m = s2²/s1² (remainder O(m³ ln m) < 1e-17). Exact to rounding. [`continuous_summary`]
//!     takes up to 8 such contacts side by side and, where s2 ≥ s1/5, sums the Gauss–Kummer
//!     series (s1 + s2)/2 · Σ_n C(½, n)² hⁿ, h = ((s1 − s2)/(s1 + s2))² ≤ 4/9, up to the term
//!     after which the tail C(½, N+1)² h^{N+1}/(1 − h) is below 1e-17: no square root chain.
//!   - [A | b] of rank one (an omniwheel, whose slip lies along e_i): ‖A u + b‖ = |ρ cos(φ − θ) +
//!     β| up to the part of A and b off the common direction, whose norm bounds the error;
//!     used when that is ≤ 1e-13 of the closed form (2/π)(√(ρ² − β²) + β asin(β/ρ)) (|β| < ρ)
//!     or |β|.
//!   - Otherwise √f is analytic where Re f > 0. Re f is harmonic, so by the minimum principle
//!     Re f > 0 on the strip |Im φ| ≤ a iff min_x Re f(x + ia) > 0, and Re f(x + ia) = c0 +
//!     cosh a (a1 cos x + b1 sin x) + cosh 2a (a2 cos 2x + b2 sin 2x) is again a quadratic on the
//!     circle: its minimum comes from the same secular equation. One or two such checks, from
//!     the quadratic model f_min + k x² at the minimiser, find a half-width a near the
//!     distance of the zeros of f nearest the real axis (the crude ρ1 (cosh a − 1) +
//!     ρ2 (cosh 2a − 1) = f_min/2 needs no check), and there
//!     |√f| ≤ M = (c0 + ρ1 cosh a + ρ2 cosh 2a)^{1/2} (ρ_k the amplitudes of the harmonics). The N-point trapezoidal rule then errs by at most 2M/(e^{aN} − 1)
//!     (Trefethen & Weideman, SIAM Review 2014, Thm 3.2, divided by 2π), so N =
//!     ⌈ln(1 + 2M/(10⁻¹³ L))/a⌉ with L = max(√f_min, c0/√f_max) ≤ mean (as √f ≥ f/√f_max)
//!     guarantees 1e-13 relative.
//!   - When f (nearly) touches zero, a is small (about √(f_min/f″)) and N large. Then the
//!     circle is cut at the minimiser φ0, where f(φ0 + x) = m + 4 sin²(x/2) H(x) + r sin x
//!     exactly (H of degree 1, r = f′(φ0) ≈ 0): the touching point and its |x| kink sit at the
//!     ends of [0, 2π]. Gauss–Legendre panels (8 to 32 nodes) are bisected until each is
//!     certified: on a rectangle about the panel, Re f ≥ F_lo − Σ_k C_k⁻ (cosh kY − 1) is
//!     positive (F_lo a lower bound of f from the factored form, C_k⁻ the most negative value
//!     of harmonic k there), so √f is analytic in a Bernstein ellipse E_ρ inside it, where the
//!     n-point rule errs by at most (64/15) M ρ^{−2n}/(ρ² − 1) per unit of half-length
//!     (Trefethen, *Approximation Theory and Approximation Practice*, Thm 19.3), and that must
//!     be within the panel's share (in proportion to its length) of half the tolerance. A
//!     panel whose whole integral is below 1/512 of the tolerance is taken by its midpoint
//!     value instead (this happens only next to points where f vanishes to rounding, a few
//!     times per level of bisection), and the bound reported counts what those cost.
//! - **Heading error** max_φ ∠(B u + c, u). With ζ = e^{−iφ} the velocity seen from the wanted
//!   direction is the complex quadratic w(ζ) = V e^{−iφ} = α + γζ + βζ² (|w| is the speed, arg w
//!   the signed heading error). θ = atan2(|Im w|, Re w) is stationary only where Im w = 0 (θ is 0
//!   or π there) or where arg w is, Re(ζ w′(ζ) w̄) = 0; both are real trigonometric polynomials
//!   of degree 2. Their roots are isolated exactly: the stationary points of such a polynomial
//!   are all roots of the secular equation (the two outer ones and the inner pair on
//!   (λ2, λ1), where it is convex), the polynomial is monotone between consecutive ones, and
//!   each sign change is a bracket for safeguarded Newton to machine precision. The maximum of
//!   θ over these candidates (and the stationary points themselves) is the maximum over the
//!   circle, exact to rounding (θ is stationary in φ there). With c = 0, w is a circle about α
//!   of radius |β|: the error is |arg α| + asin(|β|/|α|), or 180° when |β| > |α|; an offset
//!   at rounding level, |γ| ≤ 2e-15 (|α| + |β|) (exact drive with spin: M z = 0 up to
//!   rounding), takes the same closed form where ||α| − |β|| ≥ 1e-2 (|α| + |β|), which moves
//!   the speeds by at most |γ| and the angle by at most 3e-13 rad. Where V = 0
//!   exactly (B of rank one), the one-sided limits of the direction count, as they do for the
//!   samples next to such a heading (a sample exactly there counts 180°). Next to such points
//!   the direction of V, and so the heading error, is ill-conditioned.
//!
//! The summary averages the per-contact means and mean squares over the slipping contacts,
//! exactly as the sampled summary averages over (command, contact) samples.

mod circle;
mod mean;
mod travel;

use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector2, Vector3};

use crate::commands::Motions;
use crate::model::CircleResponse;
use circle::{Trig2, axes_squared, circle_max};
use mean::{EllipseLanes, mean_affine, slip_detail};
pub use travel::travel_extrema;

/// Every summary metric over the whole circle of headings at one speed and spin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousSummary {
    /// Slipping contacts (not supports) averaged over; 0 leaves the slip metrics at 0.
    pub contacts: usize,
    /// max over headings and contacts of ‖Π_i ζ_i‖ (m/s).
    pub peak_slip: f64,
    /// Mean of ‖Π_i ζ_i‖ over headings and contacts (m/s).
    pub mean_slip: f64,
    /// RMS of ‖Π_i ζ_i‖ over headings and contacts (m/s).
    pub rms_slip: f64,
    /// `peak_slip` / |V|.
    pub peak_slip_ratio: f64,
    /// `mean_slip` / |V|.
    pub mean_slip_ratio: f64,
    /// `rms_slip` / |V|.
    pub rms_slip_ratio: f64,
    /// Smallest achieved travel speed ‖V‖ (m/s).
    pub min_speed: f64,
    /// Largest achieved travel speed ‖V‖ (m/s).
    pub max_speed: f64,
    /// `min_speed` / |V|.
    pub min_transmission: f64,
    /// `max_speed` / |V|.
    pub max_transmission: f64,
    /// Largest angle between achieved and wanted travel direction (degrees).
    pub max_heading_error: f64,
}

impl ContinuousSummary {
    /// The summary of `contacts` slipping contacts at commanded speed |V| = `speed` from its
    /// metrics: slips (m/s), the travel speed's extrema (m/s) and the heading error (rad);
    /// the ratios are the slips and speeds over |V|.
    pub fn new(contacts: usize, speed: f64, slips: [f64; 3], speeds: (f64, f64), heading: f64) -> Self {
        let [peak, mean, rms] = slips;
        let per_speed = 1.0 / speed;
        ContinuousSummary {
            contacts,
            peak_slip: peak,
            mean_slip: mean,
            rms_slip: rms,
            peak_slip_ratio: peak * per_speed,
            mean_slip_ratio: mean * per_speed,
            rms_slip_ratio: rms * per_speed,
            min_speed: speeds.0,
            max_speed: speeds.1,
            min_transmission: speeds.0 * per_speed,
            max_transmission: speeds.1 * per_speed,
            max_heading_error: heading.to_degrees(),
        }
    }

    /// The peak, mean and RMS slip ratios, `None` without slipping contacts (where a summary
    /// reports no ratio).
    pub fn slip_ratios(&self) -> Option<[f64; 3]> {
        (self.contacts > 0).then_some([self.peak_slip_ratio, self.mean_slip_ratio, self.rms_slip_ratio])
    }
}

/// One contact's slip speed ‖A u + b‖ over the circle of headings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipCircle {
    /// Its maximum (m/s).
    pub peak: f64,
    /// Its mean (m/s).
    pub mean: f64,
    /// The mean of its square (m²/s²).
    pub mean_square: f64,
}

/// The summary over every heading from the per-contact slip maps (A_i, b_i) of the slipping
/// contacts, the travel map V = B u + c and the commanded speed |V| (> 0; `None` otherwise).
/// Allocation-free.
pub fn continuous_summary<I>(
    slips: I,
    travel: &Matrix2<f64>,
    offset: &Vector2<f64>,
    speed: f64,
) -> Option<ContinuousSummary>
where
    I: IntoIterator<Item = (Matrix3x2<f64>, Vector3<f64>)>,
{
    if !(speed > 0.0 && speed.is_finite()) {
        return None;
    }
    // First, so that its chain of square roots and a division overlaps the slips' work.
    let travel = travel_extrema(travel, offset);
    let mut totals = Totals::new();
    for (a, b) in slips {
        totals.add(&a, &b);
    }
    Some(totals.finish(speed, travel))
}

/// The slips' peak, sums of means and mean squares over the contacts added; contacts
/// without an odd harmonic (no spin) go through the [`EllipseLanes`] side by side.
struct Totals {
    contacts: usize,
    peak: f64,
    sum: f64,
    sum_sq: f64,
    lanes: EllipseLanes,
}

impl Totals {
    fn new() -> Self {
        Totals { contacts: 0, peak: 0.0, sum: 0.0, sum_sq: 0.0, lanes: EllipseLanes::new() }
    }

    /// Adds a contact whose slip is A u + b.
    fn add(&mut self, a: &Matrix3x2<f64>, b: &Vector3<f64>) {
        self.contacts += 1;
        let t = Trig2::of_affine3(a, b);
        self.sum_sq += t.c0;
        if t.c0 <= 0.0 {
            return;
        }
        if t.a1 == 0.0 && t.b1 == 0.0 {
            if self.lanes.push(&t, a, b) {
                self.flush();
            }
        } else {
            let fmax = circle_max(&t).value;
            self.peak = self.peak.max(fmax.sqrt());
            self.sum += mean_affine(a, b, &t, fmax).value;
        }
    }

    /// Adds a contact whose slip (in its own tangent frame) is A u + b, A 2×2. Without b,
    /// A u = α e^{iφ} + β e^{−iφ} with α = ((a11 + a22) + i(a21 − a12))/2,
    /// β = ((a11 − a22) + i(a21 + a12))/2, the mean square is |α|² + |β|² and the ellipse
    /// goes to the lanes as it is.
    #[inline(always)]
    fn add_plane(&mut self, a: &Matrix2<f64>, b: &Vector2<f64>) {
        if *b != Vector2::zeros() {
            let rows = |i: usize| [a[(i, 0)], a[(i, 1)]];
            let [x, y] = [rows(0), rows(1)];
            let a3 = Matrix3x2::new(x[0], x[1], y[0], y[1], 0.0, 0.0);
            return self.add(&a3, &Vector3::new(b.x, b.y, 0.0));
        }
        self.contacts += 1;
        let (p, q, r, s) = (a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]);
        let (aa, bb) = (0.25 * ((p + s).powi(2) + (r - q).powi(2)), 0.25 * ((p - s).powi(2) + (r + q).powi(2)));
        self.sum_sq += aa + bb;
        if aa + bb > 0.0 && self.lanes.push_complex(aa, bb, (p * s - q * r).abs()) {
            self.flush();
        }
    }

    fn flush(&mut self) {
        let (p, s) = self.lanes.flush();
        self.peak = self.peak.max(p);
        self.sum += s;
    }

    /// The summary at commanded speed |V| = `speed` with the travel's (min speed, max speed,
    /// heading error).
    #[inline(always)]
    fn finish(&mut self, speed: f64, travel: (f64, f64, f64)) -> ContinuousSummary {
        if self.lanes.n > 0 {
            self.flush();
        }
        let per_contact = 1.0 / self.contacts.max(1) as f64;
        let (mean, rms) = (self.sum * per_contact, (self.sum_sq * per_contact).sqrt());
        let (min_speed, max_speed, heading) = travel;
        ContinuousSummary::new(self.contacts, speed, [self.peak, mean, rms], (min_speed, max_speed), heading)
    }
}

/// The slip maps of the slipping contacts of `response` over the circle of headings at travel
/// speed `speed` (m/s) and spin `spin` (rad/s; ignored under `spin: free`), each in its
/// contact's tangent frame (drive, lateral): (d_i, l_i) = A_i u + b_i with
/// A_i = (|V|/r) [g_d g_l]ᵀ R and b_i = Ω [g_d g_l]ᵀ z.
pub fn plane_maps(
    response: &CircleResponse,
    speed: f64,
    spin: f64,
) -> impl Iterator<Item = (Matrix2<f64>, Vector2<f64>)> + '_ {
    let k = speed / response.radius();
    response.rows().iter().map(move |[d, l]| {
        // [g_d g_l]ᵀ R u = [g_d g_l]ᵀ (−u_y, u_x, 0).
        let a = Matrix2::new(d.y * k, d.x * -k, l.y * k, l.x * -k);
        (a, Vector2::new(d.z, l.z) * spin)
    })
}

/// [`plane_maps`] as 3×2 maps into ℝ³ (a third row of zeros), for [`continuous_summary`].
pub fn slip_maps(
    response: &CircleResponse,
    speed: f64,
    spin: f64,
) -> impl Iterator<Item = (Matrix3x2<f64>, Vector3<f64>)> + '_ {
    plane_maps(response, speed, spin).map(|(a, b)| {
        let a3 = Matrix3x2::new(a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)], 0.0, 0.0);
        (a3, Vector3::new(b.x, b.y, 0.0))
    })
}

/// The travel map V = B u + c of `response` at travel speed `speed` and spin `spin`:
/// B = |V| T M R, c = r Ω T M z with T (x, y, z) = (y, −x).
pub fn travel_map(response: &CircleResponse, speed: f64, spin: f64) -> (Matrix2<f64>, Vector2<f64>) {
    let m = response.omega_map();
    let b = Matrix2::new(m[(1, 1)], -m[(1, 0)], -m[(0, 1)], m[(0, 0)]) * speed;
    let c = Vector2::new(m[(1, 2)], -m[(0, 2)]) * (response.radius() * spin);
    (b, c)
}

/// The summary over every heading of a layout's response at one speed and spin: what
/// [`continuous_summary`] gives for [`slip_maps`] and [`travel_map`], from the 2×2 maps.
/// Where M P = I (`exact` drive, D regular, spin fixed), V = |V| u: the speeds are |V| and the
/// heading error 0, what [`travel_extrema`] gives there, without it.
pub fn response_summary(response: &CircleResponse, speed: f64, spin: f64) -> Option<ContinuousSummary> {
    if !(speed > 0.0 && speed.is_finite()) {
        return None;
    }
    let travel = if *response.omega_map() == Matrix3::identity() && spin.is_finite() {
        (speed, speed, 0.0)
    } else {
        let (b, c) = travel_map(response, speed, spin);
        travel_extrema(&b, &c)
    };
    let mut totals = Totals::new();
    for (a, b) in plane_maps(response, speed, spin) {
        totals.add_plane(&a, &b);
    }
    Some(totals.finish(speed, travel))
}

/// Peak, mean and mean square of ‖A u + b‖ over the unit circle (see the module docs).
pub fn slip_circle(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> SlipCircle {
    slip_detail(a, b).0
}

/// The mean of ‖A u + b‖ over the unit circle and the proven bound on its relative
/// quadrature error (≤ 1e-13; 0 where the method is exact to rounding).
pub fn mean_with_bound(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> (f64, f64) {
    let m = slip_detail(a, b).1;
    (m.value, m.bound)
}

/// max_φ ‖A u + b‖.
pub fn peak_norm(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> f64 {
    if *b == Vector3::zeros() {
        return axes_squared(a).0.sqrt();
    }
    circle_max(&Trig2::of_affine3(a, b)).value.max(0.0).sqrt()
}

/// (1/2π) ∫ ‖A u + b‖ dφ, relative error ≤ 1e-13 plus rounding (see the module docs).
pub fn mean_norm(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> f64 {
    slip_circle(a, b).mean
}

/// ((1/2π) ∫ ‖A u + b‖² dφ)^{1/2} = (½ tr(AᵀA) + ‖b‖²)^{1/2}.
pub fn rms_norm(a: &Matrix3x2<f64>, b: &Vector3<f64>) -> f64 {
    Trig2::of_affine3(a, b).c0.sqrt()
}

/// (min_φ, max_φ) of ‖B u + c‖.
pub fn speed_range(travel: &Matrix2<f64>, offset: &Vector2<f64>) -> (f64, f64) {
    let (lo, hi, _) = travel_extrema(travel, offset);
    (lo, hi)
}

/// max_φ of the angle (radians, in [0, π]) between B u + c and u (π where B u + c winds
/// around or through the wanted direction's opposite).
pub fn max_heading_error(travel: &Matrix2<f64>, offset: &Vector2<f64>) -> f64 {
    travel_extrema(travel, offset).2
}

/// The summary over every heading of a command set that stands for the whole circle
/// ([`Motions::circle`]: one speed |V| > 0, spins Ω_k at n_k commands each): the metrics of
/// each spin over φ ∈ [0, 2π), combined as the sampled summary combines its commands,
///
///   peak = max_k peak_k,   mean = Σ n_k mean_k / Σ n_k,   RMS² = Σ n_k RMS_k² / Σ n_k,
///
/// and extremes of the speeds and the heading error over every k. Under `spin: free` the spin
/// asked for does not count (P z = 0), so one circle stands for all. `None` where the commands
/// do not stand for the circle.
pub fn over_every_heading(response: &CircleResponse, motions: &Motions) -> Option<ContinuousSummary> {
    let (speed, spins) = motions.circle_spins()?;
    let mut total = SpinCombination::default();
    for &(spin, n) in spins {
        total.add(response_summary(response, speed, spin)?, n);
    }
    total.finish(speed)
}

/// Summaries over the circle at several spins combined as the sampled summary combines its
/// commands, each spin weighted by its n_k commands: peak = max_k peak_k,
/// mean = Σ n_k mean_k / Σ n_k, RMS² = Σ n_k RMS_k² / Σ n_k, and the extremes of the speeds
/// and heading errors. One spin's summary is kept as it is.
#[derive(Debug, Clone, Copy, Default)]
pub struct SpinCombination {
    /// The summary so far (its extrema), Σ n_k mean_k and Σ n_k RMS_k².
    total: Option<(ContinuousSummary, f64, f64)>,
    /// Σ n_k, and the number of spins added.
    count: f64,
    spins: usize,
}

impl SpinCombination {
    /// Adds the summary of a spin with `n` commands.
    pub fn add(&mut self, s: ContinuousSummary, n: usize) {
        let n = n as f64;
        self.total = Some(match self.total {
            None => (s, n * s.mean_slip, n * s.rms_slip * s.rms_slip),
            Some((t, sum, sum_sq)) => (
                ContinuousSummary {
                    peak_slip: t.peak_slip.max(s.peak_slip),
                    min_speed: t.min_speed.min(s.min_speed),
                    max_speed: t.max_speed.max(s.max_speed),
                    max_heading_error: t.max_heading_error.max(s.max_heading_error),
                    ..t
                },
                sum + n * s.mean_slip,
                sum_sq + n * s.rms_slip * s.rms_slip,
            ),
        });
        self.count += n;
        self.spins += 1;
    }

    /// The combined summary at commanded speed `speed`; `None` if no spin was added.
    pub fn finish(self, speed: f64) -> Option<ContinuousSummary> {
        let (t, sum, sum_sq) = self.total?;
        if self.spins == 1 {
            return Some(t);
        }
        let (mean, rms, per_speed) = (sum / self.count, (sum_sq / self.count).sqrt(), 1.0 / speed);
        Some(ContinuousSummary {
            mean_slip: mean,
            rms_slip: rms,
            peak_slip_ratio: t.peak_slip * per_speed,
            mean_slip_ratio: mean * per_speed,
            rms_slip_ratio: rms * per_speed,
            min_transmission: t.min_speed * per_speed,
            max_transmission: t.max_speed * per_speed,
            ..t
        })
    }
}
