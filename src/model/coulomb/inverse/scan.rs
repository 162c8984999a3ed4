//! Every balance of three sliding rollers (docs/models.md, "The fast inverse"): τ_1(α_1) +
//! τ_2(α_2) + τ_3(α_3) = −R with each τ_i(α) = c_i (s_i sin α E_i − cos α A_i) on a half
//! circle in contact i's tangent plane. For fixed α_3, the plane of contact 2 (normal n_2)
//! fixes α_1 up to two branches, n_2·τ_1(α_1) = −n_2·(R + τ_3); the rest W = −R − τ_3 − τ_1
//! then lies in that plane and the balance holds where ‖W‖ = c_2 with W on contact 2's half
//! circle. A scan of α_3 over (0, π) with bisection at each sign change of ‖W‖ − c_2 finds the
//! balances (up to pairs of roots closer than the grid), and a fourth sliding roller adds an
//! outer scan of its angle (the balances then form curves; the least power on the grid is
//! polished by Newton).

use nalgebra::Vector3;

use super::kkt::{Piece, Term};

/// Grid points of the scanned angle over (0, π).
const GRID: usize = 96;
/// Grid points of a fourth roller's angle.
const OUTER: usize = 24;

/// The angle's grid value k of n over (0, π), away from the ends.
fn grid(k: usize, n: usize) -> f64 {
    std::f64::consts::PI * (k as f64 + 0.5) / n as f64
}

/// τ_i(α) of a sliding term.
pub(super) fn tau(t: &Term, alpha: f64) -> Vector3<f64> {
    let Piece::Arc { s, .. } = t.piece else { return Vector3::zeros() };
    let (sn, cs) = alpha.sin_cos();
    (t.e * (s * sn) - t.axis * cs) * t.c
}

fn sign(t: &Term) -> f64 {
    if let Piece::Arc { s, .. } = t.piece { s } else { 1.0 }
}

/// α_1 on `branch` (0 or 1) with n·τ_1(α_1) = k, inside (0, π), if any.
fn first_angle(t: &Term, n: &Vector3<f64>, k: f64, branch: usize) -> Option<f64> {
    let p = t.c * sign(t) * n.dot(&t.e);
    let q = -t.c * n.dot(&t.axis);
    let rho = p.hypot(q);
    if rho <= 1e-12 * t.c || k.abs() > rho {
        return None;
    }
    // p sin α + q cos α = ρ sin(α + φ).
    let phi = q.atan2(p);
    let base = (k / rho).asin();
    let raw = if branch == 0 { base - phi } else { std::f64::consts::PI - base - phi };
    let alpha = raw.rem_euclid(std::f64::consts::TAU);
    (alpha > 0.0 && alpha < std::f64::consts::PI).then_some(alpha)
}

/// For α_3 on a branch: (‖W‖ − c_2, α_1, W), where the branch exists.
pub(super) fn gap(ts: &[Term; 3], rest: &Vector3<f64>, a3: f64, branch: usize) -> Option<(f64, f64, Vector3<f64>)> {
    let n = ts[1].e.cross(&ts[1].axis);
    let target = -rest - tau(&ts[2], a3);
    let a1 = first_angle(&ts[0], &n, n.dot(&target), branch)?;
    let w = target - tau(&ts[0], a1);
    Some((w.norm() - ts[1].c, a1, w))
}

/// Every balance of three sliding terms with the fixed torque `rest`: their angles.
pub(super) fn balances(ts: &[Term; 3], rest: &Vector3<f64>) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for branch in 0..2 {
        let mut prev: (f64, Option<f64>) = (0.0, None);
        for k in 0..=GRID {
            let a3 = (std::f64::consts::PI * k as f64 / GRID as f64).clamp(1e-9, std::f64::consts::PI - 1e-9);
            let here = (a3, gap(ts, rest, a3, branch).map(|(g, ..)| g));
            // Where the branch ends between two grid points (α_1 reaches 0 or π, or the two
            // branches meet), its last value stands in for the missing one.
            let pair = match (prev.1, here.1) {
                (Some(g0), Some(g1)) => Some((prev.0, g0, here.0, g1)),
                (Some(g0), None) if k > 0 => edge(ts, rest, branch, prev.0, here.0).map(|(x, g)| (prev.0, g0, x, g)),
                (None, Some(g1)) if k > 0 => edge(ts, rest, branch, here.0, prev.0).map(|(x, g)| (x, g, here.0, g1)),
                _ => None,
            };
            if let Some((x0, g0, x1, g1)) = pair
                && g0.signum() != g1.signum()
                && let Some(root) = bisect(ts, rest, branch, x0, g0, x1)
            {
                out.push(root);
            }
            prev = here;
        }
    }
    out
}

/// The end of a branch between `inside` (defined) and `outside` (not), to round-off: the
/// last defined angle and its gap.
fn edge(ts: &[Term; 3], rest: &Vector3<f64>, branch: usize, mut inside: f64, mut outside: f64) -> Option<(f64, f64)> {
    for _ in 0..60 {
        let mid = 0.5 * (inside + outside);
        if gap(ts, rest, mid, branch).is_some() { inside = mid } else { outside = mid }
    }
    gap(ts, rest, inside, branch).map(|(g, ..)| (inside, g))
}

/// Bisection of ‖W‖ − c_2 on [x0, x1] to round-off; the angles if W is on contact 2's half
/// circle (its lateral part along s_2).
fn bisect(ts: &[Term; 3], rest: &Vector3<f64>, branch: usize, mut x0: f64, g0: f64, mut x1: f64) -> Option<[f64; 3]> {
    for _ in 0..60 {
        let mid = 0.5 * (x0 + x1);
        let (g, ..) = gap(ts, rest, mid, branch)?;
        if g.signum() == g0.signum() {
            x0 = mid
        } else {
            x1 = mid
        }
        if x1 - x0 <= 1e-15 {
            break;
        }
    }
    let a3 = 0.5 * (x0 + x1);
    let (_, a1, w) = gap(ts, rest, a3, branch)?;
    let t2 = &ts[1];
    let lateral = sign(t2) * w.dot(&t2.e);
    if lateral <= 0.0 {
        return None;
    }
    let a2 = lateral.atan2(-w.dot(&t2.axis));
    Some([a1, a2, a3])
}

/// Scaled power Σ c w / sin α of sliding terms at the angles.
fn power(ts: &[Term], alphas: &[f64]) -> f64 {
    ts.iter()
        .zip(alphas)
        .map(|(t, a)| match t.piece {
            Piece::Arc { w, .. } => t.c * w / a.sin(),
            _ => 0.0,
        })
        .sum()
}

/// The balance of least power of three or four sliding terms on the grids, as the terms with
/// their angles set; `None` when the scan finds none.
pub(super) fn least(terms: &[Term]) -> Option<Vec<Term>> {
    let discs = terms.iter().filter(|t| matches!(t.piece, Piece::Disc { .. })).count();
    if discs == 1 && terms.len() == 3 {
        return least_with_disc(terms);
    }
    if discs > 0 || terms.iter().any(|t| !matches!(t.piece, Piece::Arc { .. })) {
        return None;
    }
    let mut best: Option<(f64, Vec<f64>)> = None;
    let mut consider = |alphas: Vec<f64>| {
        let p = power(terms, &alphas);
        if best.as_ref().is_none_or(|(b, _)| p < *b) {
            best = Some((p, alphas));
        }
    };
    match terms.len() {
        3 => {
            let ts = [terms[0], terms[1], terms[2]];
            for a in balances(&ts, &Vector3::zeros()) {
                consider(a.to_vec());
            }
        }
        4 => {
            // Each roller's angle in turn on the outer grid: a curve of balances narrow in
            // one angle is wide in another.
            for outer in 0..4 {
                let inner: Vec<usize> = (0..4).filter(|&i| i != outer).collect();
                let ts = [terms[inner[0]], terms[inner[1]], terms[inner[2]]];
                for k in 0..OUTER {
                    let a = grid(k, OUTER);
                    for b in balances(&ts, &tau(&terms[outer], a)) {
                        let mut alphas = vec![a; 4];
                        for (j, &i) in inner.iter().enumerate() {
                            alphas[i] = b[j];
                        }
                        consider(alphas);
                    }
                }
            }
        }
        _ => return None,
    }
    let (_, alphas) = best?;
    let mut out = terms.to_vec();
    for (t, a) in out.iter_mut().zip(alphas) {
        if let Piece::Arc { alpha, .. } = &mut t.piece {
            *alpha = a;
        }
    }
    Some(out)
}

/// Two sliding rollers and one sticking (`spin: free` at a spin where that roller has no
/// lateral slip): the sticking force −(τ_1 + τ_2) must lie in its plane (normal n), which
/// fixes α_1 from α_2 up to two branches, and inside its disc. The least power on a grid of
/// α_2, refined by golden section between its neighbours.
fn least_with_disc(terms: &[Term]) -> Option<Vec<Term>> {
    let d = terms.iter().position(|t| matches!(t.piece, Piece::Disc { .. }))?;
    let arcs: Vec<usize> = (0..3).filter(|&i| i != d).collect();
    // Either sliding angle as the free one: a curve steep in one is flat in the other.
    let a = along_disc_curve(terms[arcs[0]], terms[arcs[1]], &terms[d]);
    let b = along_disc_curve(terms[arcs[1]], terms[arcs[0]], &terms[d]).map(|(p, x, y)| (p, y, x));
    let (_, a1, a2) = match (a, b) {
        (Some(a), Some(b)) => Some(if a.0 <= b.0 { a } else { b }),
        (a, b) => a.or(b),
    }?;
    let (t1, t2, disc) = (terms[arcs[0]], terms[arcs[1]], terms[d]);
    let sum = tau(&t1, a1) + tau(&t2, a2);
    let mut out = terms.to_vec();
    for (i, a) in [(arcs[0], a1), (arcs[1], a2)] {
        if let Piece::Arc { alpha, .. } = &mut out[i].piece {
            *alpha = a;
        }
    }
    // b E − a A = −sum.
    out[d].piece = Piece::Disc { a: sum.dot(&disc.axis), b: -sum.dot(&disc.e) };
    Some(out)
}

/// The least power (p, α_1, α_2) along the balances with α_2 free: a grid, then golden
/// section between the best point's neighbours.
fn along_disc_curve(t1: Term, t2: Term, disc: &Term) -> Option<(f64, f64, f64)> {
    let n = disc.e.cross(&disc.axis);
    // Power at α_2 on a branch, +∞ where the branch or the disc does not reach.
    let at = |a2: f64, branch: usize| -> (f64, f64) {
        let t2v = tau(&t2, a2);
        let Some(a1) = first_angle(&t1, &n, -n.dot(&t2v), branch) else { return (f64::INFINITY, 0.0) };
        if (tau(&t1, a1) + t2v).norm() > disc.c {
            return (f64::INFINITY, a1);
        }
        (power(&[t1, t2], &[a1, a2]), a1)
    };
    let mut best: Option<(f64, f64, usize)> = None;
    for branch in 0..2 {
        for k in 0..GRID {
            let a2 = grid(k, GRID);
            let (p, _) = at(a2, branch);
            if p.is_finite() && best.is_none_or(|(b, ..)| p < b) {
                best = Some((p, a2, branch));
            }
        }
    }
    let (_, a2, branch) = best?;
    let h = std::f64::consts::PI / GRID as f64;
    let (mut lo, mut hi) = ((a2 - h).max(1e-9), (a2 + h).min(std::f64::consts::PI - 1e-9));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if at(x1, branch).0 <= at(x2, branch).0 { hi = x2 } else { lo = x1 }
    }
    let mid = 0.5 * (lo + hi);
    let a2 = if at(mid, branch).0 <= at(a2, branch).0 { mid } else { a2 };
    let (p, a1) = at(a2, branch);
    Some((p, a1, a2))
}

/// True when [`least`] enumerates every balance of these contacts (up to its grids): three
/// or four sliding rollers, or two and one sticking.
pub(super) fn covers(terms: &[Term]) -> bool {
    let arcs = terms.iter().filter(|t| matches!(t.piece, Piece::Arc { .. })).count();
    let discs = terms.iter().filter(|t| matches!(t.piece, Piece::Disc { .. })).count();
    (arcs == terms.len() && (3..=4).contains(&arcs)) || (arcs == 2 && discs == 1 && terms.len() == 3)
}
