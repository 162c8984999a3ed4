//! The largest value over the heading interval of a smooth-per-piece function of the
//! equilibrium (a contact's slip speed, ±the travel speed, the heading error): every local
//! maximum of the samples on a piece that a parabola through it and its neighbours says can
//! beat the best value so far is refined by Brent's method inside its bracket.

use super::DryCircleFailure;
use super::pieces::Piece;
use crate::model::coulomb::track::Track;

/// Brent's method stops when the maximiser is known to this (rad): the value then errs by
/// about f″ · 1e-18, below rounding.
const X_TOL: f64 = 1e-9;
/// Most function values one refinement takes.
const MAX_STEPS: usize = 80;
/// A candidate's possible gain counts as this multiple of its parabola's.
const GAIN_MARGIN: f64 = 4.0;
/// A gain below this fraction of the objective's unit is the solver's noise (its answers are
/// certified to 1e-12): nothing to refine.
const FLAT: f64 = 1e-11;
/// Samples closer than this (rad) to a kept one on a piece are left out of the brackets.
const MIN_GAP: f64 = 1e-9;
/// (3 − √5)/2, the golden-section step.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// A function of the equilibrium whose maximum is sought.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Quantity {
    /// The slip speed of contact k (a driven one).
    Slip(usize),
    /// The travel speed ‖V‖.
    Speed,
    /// −‖V‖ (its maximum is minus the least speed).
    Slowness,
    /// The heading error ∠(V, u).
    Heading,
    /// −s_k, minus the slip speed of contact k (its maxima are where the slip dips).
    Grip(usize),
}

impl Quantity {
    /// The value at kept sample `i`.
    fn sampled(self, track: &Track, i: usize) -> f64 {
        let s = &track.samples[i];
        match self {
            Quantity::Slip(k) => track.slips[i * track.contacts() + k],
            Quantity::Speed => s.speed,
            Quantity::Slowness => -s.speed,
            Quantity::Heading => s.heading,
            Quantity::Grip(k) => -track.slips[i * track.contacts() + k],
        }
    }

    /// The value at heading φ, solved warm from `set`.
    fn at(self, track: &mut Track, phi: f64, set: u64) -> Result<f64, DryCircleFailure> {
        let e = track.solve(phi, Some(set))?;
        Ok(match self {
            Quantity::Slip(k) => track.slip(&e, k),
            Quantity::Speed => track.travel(phi, &e.omega).0,
            Quantity::Slowness => -track.travel(phi, &e.omega).0,
            Quantity::Heading => track.travel(phi, &e.omega).1,
            Quantity::Grip(k) => -track.slip(&e, k),
        })
    }
}

/// A local maximum of the samples on one piece: its bracket [lo, hi] ∋ x, the sampled value,
/// the gain its parabola predicts (0 where the parabola's vertex is not inside the bracket
/// above the sample) and the gain of a kink ([`kink_gain`]).
#[derive(Debug, Clone, Copy)]
struct Candidate {
    objective: Quantity,
    set: u64,
    lo: (f64, f64),
    x: f64,
    hi: (f64, f64),
    value: f64,
    gain: f64,
    kink: f64,
}

impl Candidate {
    /// How far above its sampled value the maximum may lie: [`GAIN_MARGIN`] times the
    /// parabola's gain, or the kink's gain where that is more.
    fn reach(&self) -> f64 {
        (GAIN_MARGIN * self.gain).max(self.kink)
    }
}

/// The kept samples of each piece (clean, with its set, within its interval: a cone-program
/// answer, good to about 1e-8, would spoil the extrapolations), sorted by heading, without
/// samples closer than [`MIN_GAP`] to their predecessor (the ends are kept).
pub(super) fn ordered(track: &Track, pieces: &[Piece]) -> Vec<Vec<usize>> {
    let mut all: Vec<usize> = (0..track.samples.len()).collect();
    all.sort_by(|&i, &j| track.samples[i].phi.total_cmp(&track.samples[j].phi));
    pieces
        .iter()
        .map(|p| {
            let mut kept: Vec<usize> = Vec::new();
            for &i in &all {
                let s = &track.samples[i];
                if !s.clean || s.set != p.set || s.phi < p.a || s.phi > p.b {
                    continue;
                }
                match kept.last_mut() {
                    // Keep the piece's right end over a sample just before it.
                    Some(last) if s.phi - track.samples[*last].phi < MIN_GAP => {
                        if i == p.right {
                            *last = i;
                        }
                    }
                    _ => kept.push(i),
                }
            }
            kept
        })
        .collect()
}

/// max over the interval of any of `objectives`, and a heading where it is taken: the largest
/// sample (every sample is an equilibrium on the interval, so this is a lower bound), raised
/// by refining the candidates that could beat it, most promising first. `scale` is the
/// objectives' unit (a gain below [`FLAT`] of it is rounding).
pub(super) fn maximum(
    track: &mut Track,
    pieces: &[Piece],
    order: &[Vec<usize>],
    objectives: &[Quantity],
    scale: f64,
) -> Result<(f64, f64), DryCircleFailure> {
    let mut best = (f64::NEG_INFINITY, f64::NAN);
    // Clean samples inside the interval (beside a breakpoint near an end of the interval some
    // lie just outside it; the cone program's answers, within the band of a breakpoint, are
    // good to about 1e-8 only, and the pieces' ends are extrapolated to the breakpoint).
    let (from, to) = (pieces.first().map_or(0.0, |p| p.a), pieces.last().map_or(0.0, |p| p.b));
    let inside = |s: &crate::model::coulomb::track::Sample| s.clean && (from..=to).contains(&s.phi);
    for &o in objectives {
        for i in (0..track.samples.len()).filter(|&i| inside(&track.samples[i])) {
            raise(&mut best, o.sampled(track, i), track.samples[i].phi);
        }
    }
    let mut candidates = Vec::new();
    for (piece, kept) in pieces.iter().zip(order) {
        for &o in objectives {
            let (value, at) = end_values(track, piece, kept, o);
            raise(&mut best, value, at);
            local_maxima(track, piece.set, kept, o, &mut candidates);
        }
    }
    let bound = |c: &Candidate| c.value + c.reach();
    candidates.sort_by(|p, q| bound(q).total_cmp(&bound(p)));
    for c in &candidates {
        if bound(c) < best.0 {
            break;
        }
        if c.gain <= FLAT * scale && c.kink <= FLAT * scale {
            continue;
        }
        let (o, set) = (c.objective, c.set);
        let (x, f) = brent_max(|x| o.at(track, x, set), c.lo, c.hi, (c.x, c.value))?;
        raise(&mut best, f, x);
    }
    Ok(best)
}

/// `best` = (value, heading) raised to (`value`, `at`) where that is larger.
fn raise(best: &mut (f64, f64), value: f64, at: f64) {
    if value > best.0 {
        *best = (value, at);
    }
}

/// The local maxima of objective `o` over the kept samples of one piece, with their brackets.
/// At a piece's end the parabola through the three end samples decides: a vertex inside the
/// end cell is a candidate, one beyond the end leaves the end sample as the maximum there.
/// Inside, a sample above both neighbours is a candidate where its parabola or the kink
/// through the samples two either side ([`kink_gain`]) predicts a gain.
fn local_maxima(track: &Track, set: u64, kept: &[usize], o: Quantity, out: &mut Vec<Candidate>) {
    let n = kept.len();
    if n < 3 {
        return;
    }
    let point = |k: usize| (track.samples[kept[k]].phi, o.sampled(track, kept[k]));
    for k in 0..n {
        let (x, v) = point(k);
        let (lo, hi, p) = match k {
            0 => (0, 1, [0, 1, 2]),
            _ if k == n - 1 => (n - 2, n - 1, [n - 3, n - 2, n - 1]),
            _ => (k - 1, k + 1, [k - 1, k, k + 1]),
        };
        if point(lo).1 > v || point(hi).1 > v {
            continue;
        }
        let Some((xv, fv)) = vertex(point(p[0]), point(p[1]), point(p[2])) else {
            continue;
        };
        let (a, b) = (point(lo), point(hi));
        let kink = if k >= 2 && k + 2 < n { kink_gain([point(k - 2), a, (x, v), b, point(k + 2)]) } else { 0.0 };
        let gain = if xv <= a.0 || xv >= b.0 || fv <= v { 0.0 } else { fv - v };
        if gain > 0.0 || kink > 0.0 {
            out.push(Candidate { objective: o, set, lo: a, x, hi: b, value: v, gain, kink });
        }
    }
}

/// The larger of the objective's values at the piece's two ends, and the end (heading) where
/// it is taken, from the quadratic through the three samples nearest each end (the ends of a
/// piece at a breakpoint lie a few band widths from the nearest clean sample; the functions
/// are smooth up to the ends, and the error of the extrapolation is about |f‴| d³ for
/// samples within d of the end).
fn end_values(track: &Track, piece: &Piece, kept: &[usize], o: Quantity) -> (f64, f64) {
    let n = kept.len();
    if n < 3 {
        return (f64::NEG_INFINITY, f64::NAN);
    }
    let point = |k: usize| (track.samples[kept[k]].phi, o.sampled(track, kept[k]));
    let at = |x: f64, p: [(f64, f64); 3]| {
        let l = |i: usize, j: usize, k: usize| (x - p[j].0) * (x - p[k].0) / ((p[i].0 - p[j].0) * (p[i].0 - p[k].0));
        p[0].1 * l(0, 1, 2) + p[1].1 * l(1, 0, 2) + p[2].1 * l(2, 0, 1)
    };
    // Extrapolated no farther than 16 times the three points' spread (the clean samples next
    // to a breakpoint are up to ten steps from it; farther, the nearest sample counts).
    let end = |x: f64, p: [(f64, f64); 3]| {
        let reach = (p[2].0 - p[0].0).abs();
        if (x - p[0].0).abs() <= 16.0 * reach { at(x, p) } else { p[0].1 }
    };
    let left = end(piece.a, [point(0), point(1), point(2)]);
    let right = end(piece.b, [point(n - 1), point(n - 2), point(n - 3)]);
    if right > left { (right, piece.b) } else { (left, piece.a) }
}

/// The gain at a kink of five samples p0..p4 (x increasing) about a local maximum p2: the
/// lines through p0, p1 and through p3, p4, extended to where they meet inside (x1, x3), meet
/// this far above p2. A maximum at a kink (where a sticking set changes between samples, or a
/// speed passes near zero) is a peak of two nearly straight sides, whose rise above p2 the
/// lines give exactly. The parabola through p1, p2, p3 predicts at most a quarter of it (a
/// tent of equal slopes with its tip half-way between two samples; less elsewhere), so that
/// even four times its gain falls short. At a smooth maximum the lines meet above it (by
/// 2 a h² for −a x² sampled at spacing h): a few more refinements. 0 where the sides do not
/// rise towards the middle or meet outside (x1, x3).
fn kink_gain(p: [(f64, f64); 5]) -> f64 {
    let left = (p[1].1 - p[0].1) / (p[1].0 - p[0].0);
    let right = (p[4].1 - p[3].1) / (p[4].0 - p[3].0);
    if !(left > 0.0 && right < 0.0) {
        return 0.0;
    }
    // p1 + left (x − x1) = p3 + right (x − x3).
    let x = (p[3].1 - p[1].1 + left * p[1].0 - right * p[3].0) / (left - right);
    if !(x > p[1].0 && x < p[3].0) {
        return 0.0;
    }
    (p[1].1 + left * (x - p[1].0) - p[2].1).max(0.0)
}

/// The vertex of the parabola through three points (x increasing) when it opens downwards.
fn vertex(p0: (f64, f64), p1: (f64, f64), p2: (f64, f64)) -> Option<(f64, f64)> {
    let d1 = (p1.1 - p0.1) / (p1.0 - p0.0);
    let d2 = (p2.1 - p1.1) / (p2.0 - p1.0);
    let c = (d2 - d1) / (p2.0 - p0.0);
    if c.is_nan() || c >= 0.0 {
        return None;
    }
    let x = 0.5 * (p0.0 + p1.0) - d1 / (2.0 * c);
    Some((x, p0.1 + d1 * (x - p0.0) + c * (x - p0.0) * (x - p1.0)))
}

/// Brent's method (parabolic steps safeguarded by golden sections, Brent 1973, ch. 5) for the
/// maximum of f on [a, b] from x ∈ [a, b], given (a, f(a)), (b, f(b)) and (x, f(x)) with
/// f(x) the largest, to [`X_TOL`]; the best value seen. The first step is the parabola's
/// through the three.
fn brent_max<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    (mut a, fa): (f64, f64),
    (mut b, fb): (f64, f64),
    (x0, f0): (f64, f64),
) -> Result<(f64, f64), E> {
    // Minimise g = −f; w, v the second and third best points, here the bracket's ends.
    let (mut x, mut gx) = (x0, -f0);
    let ((mut w, mut gw), (mut v, mut gv)) = if fa >= fb { ((a, -fa), (b, -fb)) } else { ((b, -fb), (a, -fa)) };
    let (mut d, mut e) = (0.0f64, b - a);
    for _ in 0..MAX_STEPS {
        let m = 0.5 * (a + b);
        let tol = X_TOL + 4.0 * f64::EPSILON * x.abs();
        if (x - m).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            let r = (x - w) * (gx - gv);
            let q = (x - v) * (gx - gw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < 2.0 * tol || b - u < 2.0 * tol {
                    d = if m > x { tol } else { -tol };
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= m { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol { x + d } else { x + tol.copysign(d) };
        let gu = -f(u)?;
        if gu <= gx {
            if u >= x {
                a = x
            } else {
                b = x
            }
            (v, gv, w, gw, x, gx) = (w, gw, x, gx, u, gu);
        } else {
            if u < x {
                a = u
            } else {
                b = u
            }
            if gu <= gw || w == x {
                (v, gv, w, gw) = (w, gw, u, gu);
            } else if gu <= gv || v == x || v == w {
                (v, gv) = (u, gu);
            }
        }
    }
    Ok((x, -gx))
}

/// What [`hidden`] found inside a piece, with the piece and the sample there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Hidden {
    /// A contact sticks where the piece's set says it slides: a piece shorter than the spacing
    /// of the samples there, which the grid and the quadrature nodes missed.
    Set(usize, usize),
    /// A sliding contact's slip vanishes at one heading without a change of the set (it
    /// passes through zero, ‖Π ζ‖ = |ρ| with ρ changing sign): a kink of the metrics.
    Kink(usize, usize),
}

/// A slip below this fraction of |V| at a slip's local minimum is a kink (it passes zero).
const KINK: f64 = 1e-8;
/// A local minimum of a slip below this fraction of |V| is searched for a kink, whatever its
/// parabola says (next to a kink the samples cluster, and a parabola through them is no
/// model of |ρ|).
const SMALL: f64 = 1e-4;

/// Kinks inside the pieces: at every local minimum of a sliding contact's slip whose parabola
/// dips below half its sampled value, or that is below [`SMALL`] |V|, the slip is minimised by Brent's method (to 1e-9 rad);
/// a minimiser where the set is another (and clean) is a hidden piece, else one where the
/// slip is below [`KINK`] |V| a kink.
pub(super) fn hidden(
    track: &mut Track,
    pieces: &[Piece],
    order: &[Vec<usize>],
    unit: f64,
) -> Result<Option<Hidden>, DryCircleFailure> {
    let frictional: Vec<usize> = (0..track.contacts()).filter(|&k| track.frictional(k)).collect();
    for (p, (piece, kept)) in pieces.iter().zip(order).enumerate() {
        let mut candidates = Vec::new();
        for &k in frictional.iter().filter(|&&k| piece.set >> k & 1 == 0) {
            local_maxima(track, piece.set, kept, Quantity::Grip(k), &mut candidates);
        }
        // Only the parabola's candidates: a kink's gain would send most slips' minima to
        // Brent's method (measured: more solves, and no piece found that the parabola misses).
        for c in candidates.into_iter().filter(|c| c.gain > 0.0) {
            // −value is the sampled slip, −value − gain the parabola's least.
            if -c.value - c.gain >= 0.5 * -c.value && -c.value > SMALL * unit {
                continue;
            }
            let (o, set) = (c.objective, c.set);
            let (x, least) = brent_max(|x| o.at(track, x, set), c.lo, c.hi, (c.x, c.value))?;
            let i = track.sample(x, Some(set))?;
            let s = &track.samples[i];
            let inside = s.phi > track.samples[piece.left].phi && s.phi < track.samples[piece.right].phi;
            if !inside {
                continue;
            }
            // A contact that sticks briefly has a slip of about 0 there too: the set decides.
            if s.clean && s.set != set {
                return Ok(Some(Hidden::Set(p, i)));
            }
            if -least <= KINK * unit {
                return Ok(Some(Hidden::Kink(p, i)));
            }
        }
    }
    Ok(None)
}
