//! Every summary metric over a whole interval of headings under dry (Coulomb) friction with
//! the `tangent` drive (docs/models.md, "Every heading under dry friction"), without sampling.
//!
//! # The model
//!
//! At travel speed |V| > 0 and spin Ω, heading φ asks for
//! ω_d(φ) = (|V|/r)(−sin φ, cos φ, 0) + Ω z, and the tangent roller speeds are linear in it
//! (under `spin: free` through the spin choice P, with P z = 0):
//! v(φ) = cos φ · p + sin φ · q + w, a trigonometric polynomial of degree 1. The equilibrium
//! ω(v) = argmin Σ c_i ‖Π_i ζ_i(ω, v)‖ is positively homogeneous in v. On an interval where
//! the sticking set S (the contacts with Π_i ζ_i = 0) is fixed, ω solves a smooth system (the
//! sticking rows J_S u = g_S(φ) and the stationarity of the sliding sum on that affine set),
//! so ω(φ), every sliding slip and the travel velocity are smooth there, and analytic up to
//! the ends: a slip that vanishes at an end does so linearly (‖Π_j ζ_j‖ = ρ_j with ρ_j
//! analytic through 0). Along the circle S changes only at isolated headings, the
//! breakpoints, where the metrics have kinks. [`over_arc`] follows the equilibrium, cuts the
//! interval at its breakpoints and takes every metric piece by piece.
//!
//! # The method
//!
//! 1. **Grid.** [`CELLS_PER_TURN`] = 48 cells per turn (at least 8 on a shorter interval),
//!    each heading solved by the certified active-set solver warm-started from its neighbour
//!    (`coulomb::solve_warm`; an uncertified answer comes from the cone program and is
//!    counted in `fallbacks`).
//! 2. **Breakpoints.** Where two neighbours' sticking sets differ, a sign function g of the
//!    contacts that change (their slips s_c/|V|, or |F_c|/c_c − 1 for a contact whose force
//!    reaches its friction disc as it releases) is negative on the one side, positive on the
//!    other and continuous through the change. Within about 1e-6/|g′| rad of it the solver's
//!    answers are not clean (a slip below STICK_TOL = 1e-6 of the speeds counts as sticking
//!    in the certificate, the active set is not certified and the cone program answers, to
//!    about 1e-8), so g is not evaluated there: regula falsi with the Illinois modification,
//!    each step aimed two band widths short of the estimated zero, brackets the change to
//!    eight band widths (bisection as the safeguard), and the zero of the quadratic through
//!    three clean samples on either side (a band width apart) locates it; the two one-sided
//!    zeros agree to about |g‴| (10 δ)³/|g′| ([`Breakpoint::spread`] reports it; on the
//!    random layouts of tests/coulomb_circle.rs median 1.7e-13 rad, 77 % within the goal
//!    [`BREAK_TOL`] = 1e-12 rad, all within 1e-10). About 13 solves per breakpoint.
//! 3. **Mean and RMS.** On each piece, ∫ Σ_j s_j dφ and ∫ Σ_j s_j² dφ (s_j = ‖Π_j ζ_j‖ over the
//!    driven contacts) by adaptive 15-point Gauss–Kronrod panels, bisected until
//!    |K15 − G7| ≤ [`DRY_QUAD_TOL`] = 1e-10 of the integral (from the grid) in proportion to the
//!    panel's width; the sum of the |K15 − G7| is reported ([`DryArc::mean_error`],
//!    [`DryArc::mean_square_error`]). |K15 − G7| is the error of the 7-point Gauss rule; for
//!    an integrand analytic on the piece the K15 value kept is far more accurate (degree 22
//!    against 13), so the figure is a conservative estimate, not a proof (no bound on the
//!    integrand off the real axis is known here).
//! 4. **Peak and extrema.** For every driven contact's slip speed (the peak), the travel speed
//!    (largest and least) and the heading error ∠(V, u): the values at each piece's ends, from
//!    the quadratic through the three samples nearest the end (error about |f‴| d³, d ≲ 4e-5
//!    rad), and every local maximum of the samples of a piece (grid, breakpoint and quadrature
//!    headings, about 20 per piece, denser towards its ends) whose parabola through it and
//!    its neighbours predicts a gain that, taken 4 times, could beat the best so far, or
//!    whose kink predicts one that could (the lines through the two samples on either side,
//!    extended to where they meet: the parabola predicts at most a quarter of a kink's rise
//!    above the samples), refined by Brent's method inside its bracket to 1e-9
//!    rad in φ (value error ~ f″ · 1e-18). A gain below 1e-11 of the unit (|V|, or π for the
//!    angle) is the solver's noise and is not refined.
//!
//! # What is guaranteed, and what is assumed
//!
//! - Every piece at least one grid cell long contains a grid heading, so its set is seen and
//!   both its breakpoints are located. A shorter piece inside one cell whose ends have the
//!   same set (a contact that sticks briefly and releases) is missed by the grid; every
//!   quadrature node then checks its piece's set, and a node with another set is located on
//!   both sides and the piece cut and integrated anew. A piece that no grid heading and no
//!   node hits is missed: this needs a piece shorter than the node spacing there (about a
//!   tenth of the piece's length in the middle). The tests compare with 10⁵ headings.
//! - Smoothness within a piece is assumed (the implicit function theorem applies while the
//!   sliding Hessian is non-singular on the free directions and the minimum is unique); where
//!   the dry minimum is flat, the solver's choice (least Σ c_i ‖Π_i ζ_i‖²) is followed.
//! - Every value taken is that of a certified equilibrium on the interval or the limit of a
//!   piece's smooth functions at its end, so each extremum is at least every sample (to the
//!   solver's noise). A local maximum whose samples lie more than 4 times their parabola's
//!   gain below the best is not refined (this needs a curvature that the ~20 samples per
//!   piece do not show).
//!
//! Layouts of more than 64 contacts, the `exact` drive (whose inverse is a cone program per
//! heading) and `creep` stay on the sampled summary.

mod extrema;
mod locate;
pub mod peak;
mod pieces;
mod probe;
mod quadrature;

use crate::commands::Motions;
use crate::metrics::continuous::{ContinuousSummary, SpinCombination};
pub use crate::model::coulomb::track::DryCircleFailure;
use crate::model::coulomb::track::Track;
use crate::model::{DrivePolicy, Kinematics, LinearResponse};
use extrema::Quantity;
pub use locate::BREAK_TOL;
pub use pieces::{CELLS_PER_TURN, DRY_QUAD_TOL};
use pieces::{Integral, Piece};
pub use probe::{Probe, probe};

/// Most pieces hidden between samples that are searched for and cut out.
const MAX_HIDDEN: usize = 32;

/// A heading where the sticking set changes.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakpoint {
    /// φ (rad).
    pub heading: f64,
    /// The distance (rad) between the zeros of the sign function extrapolated from either
    /// side: the accuracy of `heading` (median about 2e-13; the goal is [`BREAK_TOL`], not
    /// always met: up to 1e-10).
    pub spread: f64,
    /// Which contacts stick just before it.
    pub before: Vec<bool>,
    /// Which contacts stick just after it.
    pub after: Vec<bool>,
}

/// Every summary metric over the headings φ ∈ [φ0, φ0 + span) at one speed and spin.
#[derive(Debug, Clone, PartialEq)]
pub struct DryArc {
    /// The metrics: peak = max_{φ, j} s_j(φ), mean = (1/(m · span)) ∫ Σ_j s_j dφ,
    /// RMS² = (1/(m · span)) ∫ Σ_j s_j² dφ over the m driven contacts, the travel speed's
    /// extrema and the largest heading error.
    pub summary: ContinuousSummary,
    /// A heading (rad) where the peak slip is taken.
    pub peak_heading: f64,
    /// The breakpoints in order.
    pub breakpoints: Vec<Breakpoint>,
    /// Headings (rad, to 1e-9) where a sliding contact's slip passes through zero without a
    /// change of the sticking set: kinks of the metrics, cut at like breakpoints.
    pub kinks: Vec<f64>,
    /// Estimated bound on the quadrature error of `summary.mean_slip` (m/s): Σ |K15 − G7|.
    pub mean_error: f64,
    /// The same for the mean of s² (m²/s², the square of `summary.rms_slip`).
    pub mean_square_error: f64,
    /// Forward solves made.
    pub solves: usize,
    /// Solves answered by the cone program (the active-set answer was not certified).
    pub fallbacks: usize,
    /// Both ends of the interval were solved cleanly where they lie (certified by the
    /// active-set solver). False where a breakpoint lies within the solver's band of an end
    /// (about 1e-5 rad), or an end's answer came from the cone program: the grid's end
    /// sample moves inwards past it, and the metrics between that end and the breakpoint are
    /// extrapolated from beyond it (off by up to the slope of the slips times the band).
    /// [`over_period`] moves its interval off such a breakpoint.
    pub ends_clean: bool,
}

/// The metrics over [from, from + span) (rad, 0 < span ≤ 2π) at travel speed `speed` (m/s) and
/// spin `spin` (rad/s; not used under `free_spin`) for the `tangent` speeds under dry
/// friction (see the module docs). For a layout with N-fold symmetry about z, span = 2π/N
/// gives the metrics of the whole circle.
pub fn over_arc(
    kin: &Kinematics,
    free_spin: bool,
    speed: f64,
    spin: f64,
    from: f64,
    span: f64,
) -> Result<DryArc, DryCircleFailure> {
    let Followed { mut track, pieces, order, integral, mut changes, mut kinks, ends_clean } =
        follow(kin, free_spin, speed, spin, from, span, Quadrature::Integrals)?;
    let integral = integral.unwrap_or_default();
    let m = track.driven.len();
    let (peak, peak_heading) = peak_slip(&mut track, &pieces, &order, speed, from)?;
    let max_speed = extrema::maximum(&mut track, &pieces, &order, &[Quantity::Speed], speed)?.0;
    let min_speed = least_speed(&mut track, &pieces, &order, speed)?;
    let pi = std::f64::consts::PI;
    let heading = extrema::maximum(&mut track, &pieces, &order, &[Quantity::Heading], pi)?.0;
    let per = 1.0 / (m.max(1) as f64 * span);
    let (mean, mean_sq) = (integral.sum * per, (integral.sum_sq * per).max(0.0));
    let slips = [peak, mean, mean_sq.sqrt()];
    let summary = ContinuousSummary::new(m, speed, slips, (min_speed, max_speed), heading.min(pi));
    changes.sort_by(|a, b| a.at.total_cmp(&b.at));
    let bits = |set: u64| (0..kin.len()).map(|i| set >> i & 1 == 1).collect::<Vec<bool>>();
    let breakpoints = changes
        .iter()
        .map(|c| Breakpoint {
            heading: c.at,
            spread: c.spread,
            before: bits(track.samples[c.left].set),
            after: bits(track.samples[c.right].set),
        })
        .collect();
    kinks.sort_by(f64::total_cmp);
    Ok(DryArc {
        summary,
        peak_heading,
        breakpoints,
        kinks,
        mean_error: integral.error * per,
        mean_square_error: integral.error_sq * per,
        solves: track.solves,
        fallbacks: track.fallbacks(),
        ends_clean,
    })
}

/// The peak slip over the pieces, the largest slip speed of a driven contact, and a heading
/// where it is taken (0 and `from` without driven contacts).
fn peak_slip(
    track: &mut Track,
    pieces: &[Piece],
    order: &[Vec<usize>],
    speed: f64,
    from: f64,
) -> Result<(f64, f64), DryCircleFailure> {
    let slips: Vec<Quantity> = track.driven.iter().map(|&k| Quantity::Slip(k)).collect();
    if slips.is_empty() { Ok((0.0, from)) } else { extrema::maximum(track, pieces, order, &slips, speed) }
}

/// The least travel speed over the pieces: minus the maximum of −‖V‖ (a speed that vanishes
/// at a kink extrapolates to just below 0 there, and counts as 0).
fn least_speed(track: &mut Track, pieces: &[Piece], order: &[Vec<usize>], speed: f64) -> Result<f64, DryCircleFailure> {
    Ok((-extrema::maximum(track, pieces, order, &[Quantity::Slowness], speed)?.0).max(0.0))
}

/// Whether [`follow`] integrates Σ_j s_j and Σ_j s_j² over its pieces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quadrature {
    /// The Gauss–Kronrod panels of the mean and RMS, whose nodes also check every piece's
    /// sticking set (step 3 of the module docs).
    Integrals,
    /// No integrals: the grid's and the breakpoints' samples alone (what the peak and the
    /// speed extrema need, [`peak::over_arc`]).
    SamplesOnly,
}

/// The equilibrium followed over an interval, cut into its pieces: the samples, the pieces
/// with their kept samples in order, the integrals (under [`Quadrature::Integrals`]), the
/// breakpoints and kinks found, and whether both ends were solved cleanly.
struct Followed<'a> {
    track: Track<'a>,
    pieces: Vec<Piece>,
    order: Vec<Vec<usize>>,
    integral: Option<Integral>,
    changes: Vec<locate::Change>,
    kinks: Vec<f64>,
    ends_clean: bool,
}

/// Steps 1-3 of the module docs over [from, from + span): the grid and its breakpoints, the
/// integrals per piece (under [`Quadrature::Integrals`]), then the pieces hidden between
/// samples and the kinks, cut out (and integrated) until none is found.
fn follow(
    kin: &Kinematics,
    free_spin: bool,
    speed: f64,
    spin: f64,
    from: f64,
    span: f64,
    quadrature: Quadrature,
) -> Result<Followed<'_>, DryCircleFailure> {
    let turn = std::f64::consts::TAU;
    let usable = speed > 0.0 && speed.is_finite() && span > 0.0 && span <= turn * (1.0 + 1e-15) && from.is_finite();
    if !usable || !spin.is_finite() {
        return Err(DryCircleFailure::NoInterval { speed, span });
    }
    let response = LinearResponse::new(kin, DrivePolicy::Tangent, free_spin);
    let spin = if free_spin { 0.0 } else { spin };
    let mut track = Track::new(kin, &response, speed, spin).ok_or(DryCircleFailure::TooManyContacts(kin.len()))?;
    let mut changes = Vec::new();
    let pieces = pieces::grid(&mut track, from, span, &mut changes)?;
    let ends_clean = pieces.first().is_some_and(|p| track.samples[p.left].phi == from)
        && pieces.last().is_some_and(|p| track.samples[p.right].phi == from + span);
    let tolerance = (quadrature == Quadrature::Integrals).then(|| tolerance(&track, speed, span));
    let integrate = |track: &mut Track, pieces: Vec<Piece>, changes: &mut Vec<locate::Change>| match tolerance {
        Some(t) => pieces::integrate(track, pieces, t, changes),
        None => Ok(pieces.into_iter().map(|p| (p, Integral::default())).collect()),
    };
    let mut done = integrate(&mut track, pieces, &mut changes)?;
    // Pieces shorter than the samples' spacing where a contact sticks briefly, and kinks where
    // a slip passes zero: cut and integrated anew until none is found.
    let pieces_of = |done: &[(Piece, Integral)]| done.iter().map(|d| d.0).collect::<Vec<_>>();
    let mut pieces = pieces_of(&done);
    let mut order = extrema::ordered(&track, &pieces);
    let mut kinks = Vec::new();
    for _ in 0..MAX_HIDDEN {
        let (p, parts) = match extrema::hidden(&mut track, &pieces, &order, speed)? {
            None => break,
            Some(extrema::Hidden::Set(p, node)) => (p, pieces::split(&mut track, &pieces[p], node, &mut changes)?),
            Some(extrema::Hidden::Kink(p, node)) => {
                kinks.push(track.samples[node].phi);
                (p, pieces::at_kink(&track, &pieces[p], node))
            }
        };
        let redone = integrate(&mut track, parts, &mut changes)?;
        done.splice(p..=p, redone);
        pieces = pieces_of(&done);
        order = extrema::ordered(&track, &pieces);
    }
    let integral = tolerance.map(|_| {
        done.iter().fold(Integral::default(), |t, (_, i)| Integral {
            sum: t.sum + i.sum,
            sum_sq: t.sum_sq + i.sum_sq,
            error: t.error + i.error,
            error_sq: t.error_sq + i.error_sq,
        })
    });
    Ok(Followed { track, pieces, order, integral, changes, kinks, ends_clean })
}

/// The quadrature's tolerance over an interval of length `span` from the grid's samples: the
/// integrals' sizes, at least the solver's noise (its answers are certified to 1e-12 of the
/// speeds) over the interval.
fn tolerance(track: &Track, speed: f64, span: f64) -> pieces::Tolerance {
    let m = track.driven.len();
    let grid = track.samples.len() as f64;
    let sizes = track.samples.iter().fold((0.0, 0.0), |(s, q), x| (s + x.sum, q + x.sum_sq));
    let noise = pieces::NOISE * speed * m as f64 * span;
    let scale = ((sizes.0 / grid * span).max(noise), (sizes.1 / grid * span).max(noise * speed));
    pieces::Tolerance::new(span, scale)
}

/// The metrics of a command set that stands for the whole circle ([`Motions::circle`]: one
/// speed |V| > 0, spins Ω_k at n_k commands each) over [from, from + span), spin by spin,
/// combined as the sampled summary combines its commands:
///
///   peak = max_k peak_k,   mean = Σ n_k mean_k / Σ n_k,   RMS² = Σ n_k RMS_k² / Σ n_k,
///
/// and the extremes of the speeds and heading errors over every k. Under `spin: free` the spin
/// asked for does not count (P z = 0): one interval stands for all.
#[derive(Debug, Clone, PartialEq)]
pub struct DryCircle {
    /// The combined metrics.
    pub summary: ContinuousSummary,
    /// A heading (rad) where the peak slip is taken, at the first spin that takes it.
    pub peak_heading: f64,
    /// Each spin (rad/s) with its interval's metrics.
    pub arcs: Vec<(f64, DryArc)>,
    /// Solves answered by the cone program, over every spin.
    pub fallbacks: usize,
}

/// [`DryCircle`] over [from, from + span) for the commands `motions`; `None` where they do
/// not stand for the circle.
pub fn over_motions_arc(
    kin: &Kinematics,
    motions: &Motions,
    from: f64,
    span: f64,
) -> Option<Result<DryCircle, DryCircleFailure>> {
    let (speed, spins) = motions.circle_spins()?;
    let mut arcs = Vec::with_capacity(spins.len());
    for &(spin, _) in spins {
        match over_arc(kin, motions.free_spin, speed, spin, from, span) {
            Ok(arc) => arcs.push((spin, arc)),
            Err(e) => return Some(Err(e)),
        }
    }
    combine(speed, spins, arcs).map(Ok)
}

/// Offsets (in grid cells) tried for the start of a period, in order.
const PERIOD_STARTS: [f64; 4] = [0.382, 0.618, 0.236, 0.0];

/// [`over_motions_arc`] over one period [φ0, φ0 + 2π/`fold`) of a layout that a turn by
/// 2π/`fold` about z maps onto itself (`fold` = 1: the whole circle). Any period gives the
/// metrics of the whole circle. φ0 is 0.382 of a grid cell, not 0, because symmetric layouts
/// put breakpoints at round headings (at tilt 0 a roller takes over sticking at heading 0
/// exactly); where a breakpoint still lies at an end ([`DryArc::ends_clean`]) the start moves
/// on (0.618, 0.236, then 0 cells). Where no start is clean, the first answer found counts
/// (else the last failure).
pub fn over_period(kin: &Kinematics, motions: &Motions, fold: usize) -> Option<Result<DryCircle, DryCircleFailure>> {
    periods(fold, |from, span| over_motions_arc(kin, motions, from, span), |c| c.arcs.iter().all(|(_, a)| a.ends_clean))
}

/// The first of the periods [φ0, φ0 + 2π/`fold`) at the starts of [`PERIOD_STARTS`] whose
/// answer of `over` is `clean`; else the first answer (else the last failure); `None` where
/// `over` says the commands are not a circle.
fn periods<T>(
    fold: usize,
    mut over: impl FnMut(f64, f64) -> Option<Result<T, DryCircleFailure>>,
    clean: impl Fn(&T) -> bool,
) -> Option<Result<T, DryCircleFailure>> {
    let span = std::f64::consts::TAU / fold.max(1) as f64;
    let cell = std::f64::consts::TAU / CELLS_PER_TURN as f64;
    let (mut first, mut failure) = (None, None);
    for offset in PERIOD_STARTS {
        match over(offset * cell, span)? {
            Ok(c) if clean(&c) => return Some(Ok(c)),
            Ok(c) => first = first.or(Some(c)),
            Err(e) => failure = Some(e),
        }
    }
    first.map(Ok).or(failure.map(Err))
}

/// The spins' metrics combined with weights n_k (see [`DryCircle`], [`SpinCombination`]).
fn combine(speed: f64, spins: &[(f64, usize)], arcs: Vec<(f64, DryArc)>) -> Option<DryCircle> {
    let mut total = SpinCombination::default();
    for ((_, n), (_, arc)) in spins.iter().zip(&arcs) {
        total.add(arc.summary, *n);
    }
    let fallbacks = arcs.iter().map(|(_, a)| a.fallbacks).sum();
    let peak = arcs.iter().map(|(_, a)| a).reduce(|p, a| if a.summary.peak_slip > p.summary.peak_slip { a } else { p });
    let peak_heading = peak.map_or(0.0, |a| a.peak_heading);
    Some(DryCircle { summary: total.finish(speed)?, peak_heading, arcs, fallbacks })
}
