//! The breakpoints between samples where the sticking set changes (see the module docs of
//! `dry_circle`, "The method", 2): a sign function of the contacts that change, bracketed by a
//! safeguarded Illinois iteration that keeps off the band about the change where the solver's
//! answers are not clean, and its zeros extrapolated from clean samples on either side.

use super::DryCircleFailure;
use crate::model::coulomb::track::Track;

/// The accuracy sought for a breakpoint (rad); a bracket this narrow ends the search.
pub const BREAK_TOL: f64 = 1e-12;
/// Most changes of the sticking set located between two samples before giving up.
const MAX_CHANGES: usize = 64;
/// Most solves the bracketing phase of one breakpoint may take (bisection alone needs 40
/// from a grid cell to BREAK_TOL).
const MAX_LOCATE: usize = 120;
/// The band about a breakpoint where the solver's answers are not clean, in units of the
/// commanded speed: a slip below STICK_TOL = 1e-6 of the speeds counts as sticking in the
/// certificate, and the active set is not certified there (the cone program answers).
/// Breakpoints are located from samples a few times this far out.
const BAND: f64 = 4e-6;
/// The bracketing phase stops at this many band widths.
const BAND_WIDTHS: f64 = 8.0;

impl Track<'_> {
    /// Every change of the sticking set between samples `lo` and `hi` (φ_lo < φ_hi, different
    /// sets), in order, each between a clean sample on either side.
    pub fn changes(&mut self, mut lo: usize, hi: usize, out: &mut Vec<Change>) -> Result<(), DryCircleFailure> {
        for _ in 0..MAX_CHANGES {
            if self.samples[lo].phi >= self.samples[hi].phi || self.samples[lo].set == self.samples[hi].set {
                return Ok(());
            }
            let change = self.locate(lo, hi)?;
            out.push(change);
            if self.samples[change.right].set == self.samples[hi].set {
                return Ok(());
            }
            lo = change.right;
        }
        Err(DryCircleFailure::Chattering { heading: self.samples[lo].phi })
    }

    /// A function of the samples that changes sign at a change from set `from` to set `to`:
    /// negative on `from`'s side, positive on the other, continuous through the change. With
    /// h_c = s_c / |V| where contact c slides and |F_c|/c_c − 1 ≤ 0 where it sticks:
    ///
    /// - a switch (some contacts start sticking as others release):
    ///   g = Σ_{c ∈ from∖to} s_c/V − Σ_{c ∈ to∖from} s_c/V, the slips that vanish on either side
    ///   (the forces of the contacts that stick jump there);
    /// - a release (from ⊃ to): g = h_c of the first contact c that releases, whose force
    ///   reaches its disc and whose slip then grows from zero;
    /// - a capture (from ⊂ to): g = −h_c of the first contact c that starts sticking.
    fn sign_function(&self, i: usize, from: u64, to: u64) -> f64 {
        let (out, inn) = (from & !to, to & !from);
        let n = self.contacts();
        let state = |c: usize| {
            let stuck = self.samples[i].set >> c & 1 == 1;
            if stuck { self.forces[i * n + c] - 1.0 } else { self.states[i * n + c] }
        };
        if out != 0 && inn != 0 {
            let sum = |mask: u64| (0..n).filter(|&c| mask >> c & 1 == 1).map(|c| self.states[i * n + c]).sum::<f64>();
            sum(out) - sum(inn)
        } else if out != 0 {
            state(out.trailing_zeros() as usize)
        } else {
            -state(inn.trailing_zeros() as usize)
        }
    }

    /// One change of the sticking set between samples `lo` and `hi` (see the module docs of
    /// `dry_circle`, "Breakpoints"): [`Track::bracket`] it to a few band widths, then take the
    /// zero of the quadratic through three clean samples on either side; the two zeros agree
    /// to about |g‴| (10 δ)³ / |g′| (`spread`).
    fn locate(&mut self, lo: usize, hi: usize) -> Result<Change, DryCircleFailure> {
        let (from, to) = (self.samples[lo].set, self.samples[hi].set);
        let (ia, ib, slope, hint) = self.bracket(lo, hi, from, to)?;
        let (a, b) = (self.samples[ia].phi, self.samples[ib].phi);
        let step = if slope > 0.0 { band(slope) } else { MAX_BAND };
        // After a solve inside the band at x, the sides start a band out from x.
        let start = |end: usize, toward: f64| match hint {
            Some(x) if (toward - x).abs() > 2.0 * step => Err(x + 2.0 * step * (toward - x).signum()),
            _ => Ok(end),
        };
        // The right side's set may differ from hi's and from ib's: a set that holds only at the
        // breakpoint itself (two contacts sticking where one takes over from the other) is
        // stepped over, and the change is from `from` to the set beyond.
        let right = self.side(start(ib, b), step, |set| set != from)?;
        let to = right.map_or(self.samples[ib].set, |k| self.samples[k[0]].set);
        let left = self.side(start(ia, a), -step, |set| set == from)?;
        let zero = |side: Option<[usize; 3]>| side.map(|k| self.quadratic_zero(k, from, to));
        let (l, r) = (zero(left), zero(right));
        let (left, right) = (left.map_or(ia, |k| k[0]), right.map_or(ib, |k| k[0]));
        let (pl, pr) = (self.samples[left].phi, self.samples[right].phi);
        let (at, spread) = match (l, r) {
            (Some(l), Some(r)) => (0.5 * (l + r), (l - r).abs()),
            (Some(x), None) | (None, Some(x)) => (x, pr - pl),
            (None, None) => (0.5 * (pl + pr), pr - pl),
        };
        Ok(Change { at: at.clamp(pl, pr), left, right, spread })
    }

    /// The bracketing phase of [`Track::locate`]: clean samples (i, j) with lo's set and
    /// another, at most [`BAND_WIDTHS`] band widths apart (or BREAK_TOL), the slope of the sign
    /// function between them, and the heading of a solve that fell inside the band, if one
    /// did (it ends the phase). Regula falsi with the Illinois modification on
    /// [`Track::sign_function`], each step aimed two band widths short of the estimated zero
    /// on the side farther from it (so that it lands on clean ground), bisection whenever the
    /// function disagrees with the sets or the bracket did not halve in three steps.
    fn bracket(
        &mut self,
        lo: usize,
        hi: usize,
        from: u64,
        to: u64,
    ) -> Result<(usize, usize, f64, Option<f64>), DryCircleFailure> {
        let (mut a, mut b) = (self.samples[lo].phi, self.samples[hi].phi);
        let (mut ia, mut ib) = (lo, hi);
        let sign = |g: f64, left: bool| if (g <= 0.0) == left { g } else { f64::NAN };
        let (mut ga, mut gb) =
            (sign(self.sign_function(lo, from, to), true), sign(self.sign_function(hi, from, to), false));
        let (mut side, mut stalls, mut hint) = (0i8, 0usize, None);
        let mut widths = [b - a; 3];
        // The slope of g on either side, from its last two samples there (g may jump at the
        // change itself, where the sets are not clean: a slope across it means nothing).
        let mut slopes = [0.0f64; 2];
        let mut last: [Option<(f64, f64)>; 2] = [None, None];
        for step in 1..=MAX_LOCATE {
            let slope = slopes[0].max(slopes[1]);
            let width = if slope > 0.0 { band(slope) } else { MAX_BAND };
            if b - a <= BREAK_TOL.max(BAND_WIDTHS * width) {
                break;
            }
            // Stalled: the bracket did not halve in three steps; after two stalls, bisection.
            if b - a > 0.5 * widths[step % 3] {
                stalls += 1;
                widths = [b - a; 3];
            }
            widths[step % 3] = b - a;
            let bisect = !(ga <= 0.0 && gb >= 0.0 && gb > ga) || stalls >= 2;
            let x = if bisect {
                0.5 * (a + b)
            } else {
                let zero = a + (b - a) * (ga / (ga - gb));
                if zero - a > b - zero { zero - 2.0 * width } else { zero + 2.0 * width }
            };
            let x = x.clamp(a + 0.25 * (b - a).min(width), b - 0.25 * (b - a).min(width));
            let i = self.sample(x, Some(from))?;
            if !self.samples[i].clean {
                hint = Some(x);
                break;
            }
            let g = self.sign_function(i, from, to);
            let k = usize::from(self.samples[i].set != from);
            if let Some((x0, g0)) = last[k] {
                slopes[k] = ((g - g0) / (x - x0)).abs();
            }
            last[k] = Some((x, g));
            if k == 0 {
                (a, ia, ga) = (x, i, sign(g, true));
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            } else {
                (b, ib, gb) = (x, i, sign(g, false));
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            }
        }
        let slope = slopes[0].max(slopes[1]);
        Ok((ia, ib, slope, hint))
    }

    /// Three clean samples (certified, with one sticking set that `accept` takes): the given
    /// one (`Ok`) or a solve at the given heading (`Err`), then one and two steps on; where
    /// one is not, the start moves out by the step, which doubles, up to three times.
    fn side(
        &mut self,
        first: Result<usize, f64>,
        step: f64,
        accept: impl Fn(u64) -> bool,
    ) -> Result<Option<[usize; 3]>, DryCircleFailure> {
        let (mut x, mut given) = match first {
            Ok(i) => (self.samples[i].phi, Some(i)),
            Err(x) => (x, None),
        };
        let mut step = step;
        'attempt: for _ in 0..4 {
            let mut found = [0; 3];
            for j in 0..3 {
                let i = match (j, given) {
                    (0, Some(i)) => i,
                    (0, None) => self.sample(x, None)?,
                    _ => self.sample(x + step * j as f64, Some(self.samples[found[0]].set))?,
                };
                let s = &self.samples[i];
                if !s.clean || !accept(s.set) || (j > 0 && s.set != self.samples[found[0]].set) {
                    (x, step, given) = (x + step, 2.0 * step, None);
                    continue 'attempt;
                }
                found[j] = i;
            }
            return Ok(Some(found));
        }
        Ok(None)
    }

    /// The zero, nearest the first sample, of the quadratic through the sign function at
    /// three samples (Newton from the secant's zero).
    fn quadratic_zero(&self, k: [usize; 3], from: u64, to: u64) -> f64 {
        let p = k.map(|i| (self.samples[i].phi, self.sign_function(i, from, to)));
        let d01 = (p[1].1 - p[0].1) / (p[1].0 - p[0].0);
        let d12 = (p[2].1 - p[1].1) / (p[2].0 - p[1].0);
        let c = (d12 - d01) / (p[2].0 - p[0].0);
        let g = |x: f64| p[0].1 + d01 * (x - p[0].0) + c * (x - p[0].0) * (x - p[1].0);
        let dg = |x: f64| d01 + c * (2.0 * x - p[0].0 - p[1].0);
        let mut x = if d01 != 0.0 { p[0].0 - p[0].1 / d01 } else { p[0].0 };
        for _ in 0..4 {
            let d = dg(x);
            if d == 0.0 {
                break;
            }
            x -= g(x) / d;
        }
        if x.is_finite() { x } else { p[0].0 }
    }
}

/// The widest band assumed (rad), also where the slope of the sign function is not known.
const MAX_BAND: f64 = 1e-5;

/// The width (rad) of the band for a sign function of slope `slope` (per rad), between
/// 1e-7 and [`MAX_BAND`].
fn band(slope: f64) -> f64 {
    (BAND / slope).clamp(1e-7, MAX_BAND)
}

/// A located change of the sticking set at φ = `at` (rad), between the clean samples `left`
/// (the set before) and `right` (the set after), with the distance between the zeros
/// extrapolated from either side (the accuracy of `at`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Change {
    pub at: f64,
    pub left: usize,
    pub right: usize,
    pub spread: f64,
}
