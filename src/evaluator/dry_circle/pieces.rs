//! The pieces of a heading interval on which the sticking set is fixed (from a grid and the
//! located breakpoints), and the integrals of Σ_j s_j and Σ_j s_j² over them by adaptive
//! Gauss–Kronrod panels, every node of which checks that the sticking set is the piece's.

use super::DryCircleFailure;
use super::locate::Change;
use super::quadrature::{abscissae, rules};
use crate::model::coulomb::track::Track;

/// Grid cells per full turn (scaled down for a shorter interval, at least `MIN_CELLS` = 8).
pub const CELLS_PER_TURN: usize = 48;
/// Fewest grid cells on any interval.
const MIN_CELLS: usize = 8;
/// Relative tolerance of the quadrature: |K15 − G7| summed over the panels of the interval is
/// at most this times the integral's size (from the grid). It bounds the error of the Gauss
/// rule; the Kronrod value kept is far more accurate.
pub const DRY_QUAD_TOL: f64 = 1e-10;
/// The integrals need be no more accurate than the solver's noise: this fraction of |V| (of
/// |V|² for the squares) per contact, times the interval's length, over DRY_QUAD_TOL.
pub const NOISE: f64 = 1e-12 / DRY_QUAD_TOL;
/// Panels narrower than this fraction of the interval are accepted whatever their estimate.
const MIN_PANEL: f64 = 1e-9;
/// Panels with an answer from the cone program are not refined below this width (rad).
const NOISY_PANEL: f64 = 1e-5;
/// Most panels on one piece (the rest are accepted as they are).
const MAX_PANELS: usize = 512;
/// Changes closer than this (rad) are one.
const MERGE: f64 = 1e-9;
/// Most splits of pieces at a sticking set change that the grid missed.
const MAX_SPLITS: usize = 32;

/// A heading interval [a, b] (rad) with one sticking set, and a sample with that set at
/// either end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Piece {
    pub a: f64,
    pub b: f64,
    pub set: u64,
    pub left: usize,
    pub right: usize,
}

/// ∫ Σ_j s_j dφ and ∫ Σ_j s_j² dφ over the pieces, each with the sum of |K15 − G7| over its
/// panels.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Integral {
    pub sum: f64,
    pub sum_sq: f64,
    pub error: f64,
    pub error_sq: f64,
}

/// Solves the grid φ_k = from + k · span / N (k = 0..=N) in order, each warm-started from the
/// previous, locates every change of the sticking set between neighbours, and cuts
/// [from, from + span] there.
pub(super) fn grid(
    track: &mut Track,
    from: f64,
    span: f64,
    changes: &mut Vec<Change>,
) -> Result<Vec<Piece>, DryCircleFailure> {
    let cells = (CELLS_PER_TURN as f64 * span / std::f64::consts::TAU).ceil() as usize;
    let cells = cells.max(MIN_CELLS);
    // A grid heading inside a breakpoint's band moves off it, inwards at the interval's end.
    let nudge = 1e-4 * span / cells as f64;
    let mut nodes = Vec::with_capacity(cells + 1);
    for k in 0..=cells {
        let phi = if k == cells { from + span } else { from + span * k as f64 / cells as f64 };
        nodes.push(track.clean_sample(phi, if k == cells { -nudge } else { nudge })?);
    }
    let first = changes.len();
    for pair in nodes.windows(2) {
        if track.samples[pair[0]].set != track.samples[pair[1]].set {
            track.changes(pair[0], pair[1], changes)?;
        }
    }
    merge(track, changes, first);
    Ok(cut(track, from, from + span, nodes[0], nodes[cells], &changes[first..]))
}

/// Changes closer than [`MERGE`] (a set that holds only at one heading, where one contact
/// takes over sticking from another, seen by a grid heading that fell on it) become one, from
/// the set before the first to the set after the last; none where those are the same.
fn merge(track: &Track, changes: &mut Vec<Change>, first: usize) {
    let mut k = first;
    while k + 1 < changes.len() {
        let (c, d) = (changes[k], changes[k + 1]);
        if d.at - c.at > MERGE {
            k += 1;
            continue;
        }
        changes.remove(k + 1);
        if track.samples[c.left].set == track.samples[d.right].set {
            changes.remove(k);
        } else {
            changes[k] = Change { at: 0.5 * (c.at + d.at), right: d.right, spread: c.spread.max(d.spread), ..c };
        }
    }
}

/// [a, b] cut at `changes` (in order), with samples `left` and `right` at its ends.
fn cut(track: &Track, a: f64, b: f64, left: usize, right: usize, changes: &[Change]) -> Vec<Piece> {
    let mut pieces = Vec::with_capacity(changes.len() + 1);
    let (mut start, mut first, mut last) = (a, left, right);
    for c in changes {
        // A change located just outside [a, b] (from samples beside an end) cuts nothing:
        // before a, the interval starts with the set after it; after b, it ends before it.
        if c.at <= start {
            first = c.right;
            continue;
        }
        if c.at >= b {
            last = c.left;
            break;
        }
        pieces.push(Piece { a: start, b: c.at, set: track.samples[first].set, left: first, right: c.left });
        (start, first) = (c.at, c.right);
    }
    pieces.push(Piece { a: start, b, set: track.samples[first].set, left: first, right: last });
    pieces
}

/// The quadrature's tolerances per unit width (of Σ s_j and Σ s_j²) and its narrowest panel,
/// for an interval of length `span` whose integrals have the sizes `scale` (from the grid).
#[derive(Debug, Clone, Copy)]
pub(super) struct Tolerance {
    tol: (f64, f64),
    min_panel: f64,
}

impl Tolerance {
    pub fn new(span: f64, scale: (f64, f64)) -> Self {
        Tolerance { tol: (DRY_QUAD_TOL * scale.0 / span, DRY_QUAD_TOL * scale.1 / span), min_panel: MIN_PANEL * span }
    }
}

/// The integrals over every piece, to [`DRY_QUAD_TOL`] of the integrals' size; a quadrature node
/// whose sticking set is not its piece's reveals a change the grid missed: it is located, the
/// piece cut there ([`split`]) and the parts integrated anew. Returns the final pieces in
/// order, each with its integrals.
pub(super) fn integrate(
    track: &mut Track,
    pieces: Vec<Piece>,
    tolerance: Tolerance,
    changes: &mut Vec<Change>,
) -> Result<Vec<(Piece, Integral)>, DryCircleFailure> {
    let (mut done, mut splits) = (Vec::with_capacity(pieces.len()), 0);
    let mut work = pieces;
    work.reverse();
    while let Some(piece) = work.pop() {
        match piece_integral(track, &piece, tolerance)? {
            Ok(i) => done.push((piece, i)),
            Err(node) => {
                splits += 1;
                if splits > MAX_SPLITS {
                    return Err(DryCircleFailure::Chattering { heading: track.samples[node].phi });
                }
                let mut parts = split(track, &piece, node, changes)?;
                parts.reverse();
                work.extend(parts);
            }
        }
    }
    done.sort_by(|p, q| p.0.a.total_cmp(&q.0.a));
    Ok(done)
}

/// The piece cut at the changes around sample `node`, whose set is not the piece's: located
/// between it and the nearest samples with the piece's set on either side.
pub(super) fn split(
    track: &mut Track,
    piece: &Piece,
    node: usize,
    changes: &mut Vec<Change>,
) -> Result<Vec<Piece>, DryCircleFailure> {
    let found = changes.len();
    let (lo, hi) = neighbours(track, piece, node);
    track.changes(lo, node, changes)?;
    track.changes(node, hi, changes)?;
    Ok(cut(track, piece.a, piece.b, piece.left, piece.right, &changes[found..]))
}

/// The piece cut in two at sample `node`, a kink where a slip passes zero (the set is the
/// same on either side).
pub(super) fn at_kink(track: &Track, piece: &Piece, node: usize) -> Vec<Piece> {
    let x = track.samples[node].phi;
    vec![Piece { b: x, right: node, ..*piece }, Piece { a: x, left: node, ..*piece }]
}

/// The samples with the piece's set nearest to sample `node` on either side (the piece's
/// ends at the farthest).
fn neighbours(track: &Track, piece: &Piece, node: usize) -> (usize, usize) {
    let x = track.samples[node].phi;
    let (mut lo, mut hi) = (piece.left, piece.right);
    for (k, s) in track.samples.iter().enumerate() {
        if s.set != piece.set || s.phi < piece.a || s.phi > piece.b {
            continue;
        }
        if s.phi < x && s.phi > track.samples[lo].phi {
            lo = k;
        }
        if s.phi > x && s.phi < track.samples[hi].phi {
            hi = k;
        }
    }
    (lo, hi)
}

/// Adaptive K15 panels on one piece, bisected until |K15 − G7| ≤ tol · width for both
/// integrands; `Err(sample)` where a node's sticking set is not the piece's.
fn piece_integral(
    track: &mut Track,
    piece: &Piece,
    tolerance: Tolerance,
) -> Result<Result<Integral, usize>, DryCircleFailure> {
    let Tolerance { tol, min_panel } = tolerance;
    let mut total = Integral::default();
    let mut panels = vec![(piece.a, piece.b)];
    let mut count = 0;
    // Between a breakpoint and the clean sample next to it the solver's sets are not clean.
    let clean = (track.samples[piece.left].phi, track.samples[piece.right].phi);
    while let Some((a, b)) = panels.pop() {
        let (mut f, mut f2, mut noisy) = ([0.0; 15], [0.0; 15], false);
        for (k, &x) in abscissae(a, b).iter().enumerate() {
            let i = track.sample(x, Some(piece.set))?;
            let s = track.samples[i];
            // The cone program's sets follow the looser STICK_TOL rule: not compared.
            if s.set != piece.set && s.clean && x > clean.0 && x < clean.1 {
                return Ok(Err(i));
            }
            (f[k], f2[k]) = (s.sum, s.sum_sq);
            noisy |= !s.clean;
        }
        let ((k1, g1), (k2, g2)) = (rules(a, b, &f), rules(a, b, &f2));
        let (e1, e2) = ((k1 - g1).abs(), (k2 - g2).abs());
        let w = b - a;
        count += 1;
        // A panel with an answer of the cone program (accurate to about 1e-8) is not refined
        // below the band where the active set is not certified.
        let settled = w <= min_panel || (noisy && w <= NOISY_PANEL) || count + panels.len() >= MAX_PANELS;
        if (e1 <= tol.0 * w && e2 <= tol.1 * w) || settled {
            total.sum += k1;
            total.sum_sq += k2;
            total.error += e1;
            total.error_sq += e2;
        } else {
            let m = 0.5 * (a + b);
            panels.push((m, b));
            panels.push((a, m));
        }
    }
    Ok(Ok(total))
}
