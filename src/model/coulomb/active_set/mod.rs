//! The active-set Newton solver of dry friction (docs/models.md, "Coulomb"):
//! ω = argmin Σ c_i ‖Π_i ζ_i(ω)‖ on the three components of ω, answers certified by
//! [`super::certificate::certify`].
//!
//! In speed units u = r ω / V (V the largest roller speed), contact i has the slip
//! z_i = J_i u − g_i with orthonormal rows J_i = [−η_i; e_i] (omniwheel: [−η_i]) and
//! g_i = (v_i / V, 0). A set S of sticking contacts (z_i = 0) fixes u on an affine set of
//! k = 0-3 free dimensions; on it the sliding sum is smooth and Newton with a line search
//! minimises it, each step a k × k solve on an orthonormal basis of the free directions. A
//! contact whose slip a step drives (nearly) to zero is tried as sticking (the step then also
//! solves its rows) and kept if that lowers the dissipation; where the iteration stalls beside
//! a contact whose slip is at round-off (NEARLY_ZERO), that contact sticks, once; at a
//! stationary point the sticking forces λ_i solve Σ_sliding c_i J_iᵀ ẑ_i + Σ_S J_iᵀ λ_i = 0
//! (weighted minimum norm), and a contact whose λ_i leaves its disc (segment) is released
//! along the direction that lowers the dissipation. Where the minimum is flat, `face` moves
//! to its point of least Σ c_i ‖z_i‖². `line` holds the exact line search, `dependent`
//! what happens when the sticking rows are dependent, `span` the small linear algebra.

mod dependent;
mod face;
mod line;
mod span;

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::certificate::{self, CertificateFailure, Flags};
use crate::model::{Contact, Equilibrium, Kinematics};
use span::{Basis, Span, pinv2};

/// Contacts held inline (no heap allocation in the solve); larger layouts use a `Vec`.
use crate::inline::INLINE_CONTACTS as INLINE;
/// Outer iterations (steps, adds and releases) before giving up.
const MAX_ITER: u32 = 60;
/// Stationarity on the free subspace, relative to Σ c_i: ‖P_F ∇‖ ≤ GRAD_TOL Σ c_i (the
/// certificate allows a net torque of 1e-12 Σ c_i r).
const GRAD_TOL: f64 = 2e-13;
/// A slip at or below this (normalised units, times 1 + ‖u‖) is zero: the contact sticks.
const ZERO_SLIP: f64 = 1e-14;
/// A slip at or below this (as ZERO_SLIP) sticks where the iteration stalls beside it.
const NEARLY_ZERO: f64 = 1e-12;
/// A constraint row whose part outside the span of the others is below this is dependent.
const DEPENDENT: f64 = 1e-9;

/// Why the active-set solver gave no certified answer (the caller falls back to the cone
/// program).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Uncertified {
    /// No stationary point with feasible sticking forces within the iteration budget.
    #[error("the dry-friction Newton solve did not converge in {iterations} iterations")]
    NotConverged {
        /// Outer iterations spent.
        iterations: u32,
    },
    /// A sticking force left its disc, but releasing the contact lowers nothing
    /// (a degenerate sticking set whose forces are not unique).
    #[error("contact {contact}: sticking force outside its disc and no descent on release")]
    Stuck {
        /// The contact (layout index).
        contact: usize,
    },
    /// A speed is not finite, or the iteration produced a non-finite ω.
    #[error("non-finite roller speed or ω in the dry-friction Newton solve")]
    NonFinite,
    /// The answer failed its own certificate.
    #[error("the dry-friction answer is not certified: {0}")]
    Certificate(CertificateFailure),
}

/// One frictional contact in normalised units: slip z = (⟨a, u⟩ − v, ⟨b, u⟩).
#[derive(Debug, Clone, Copy)]
struct Term {
    contact: usize,
    c: f64,
    /// Drive row −η.
    a: Vector3<f64>,
    /// Lateral row e (zero for an omniwheel).
    b: Vector3<f64>,
    roller: bool,
    v: f64,
    stick: bool,
    /// Slip at the current iterate, and its norm.
    z: Vector2<f64>,
    zn: f64,
    /// J d for the direction of the current line search, its squared norm and norm.
    w: Vector2<f64>,
    ww: f64,
    wn: f64,
    /// Sticking force (multiplier), in the (drive, lateral) basis.
    lambda: Vector2<f64>,
}

impl Default for Term {
    fn default() -> Self {
        Term {
            contact: 0,
            c: 0.0,
            a: Vector3::zeros(),
            b: Vector3::zeros(),
            roller: false,
            v: 0.0,
            stick: false,
            z: Vector2::zeros(),
            zn: 0.0,
            w: Vector2::zeros(),
            ww: 0.0,
            wn: 0.0,
            lambda: Vector2::zeros(),
        }
    }
}

impl Term {
    #[inline]
    fn apply(&self, d: &Vector3<f64>) -> Vector2<f64> {
        Vector2::new(self.a.dot(d), if self.roller { self.b.dot(d) } else { 0.0 })
    }

    #[inline]
    fn slip(&self, u: &Vector3<f64>) -> Vector2<f64> {
        let mut z = self.apply(u);
        z.x -= self.v;
        z
    }

    /// Jᵀ x.
    #[inline]
    fn transpose(&self, x: &Vector2<f64>) -> Vector3<f64> {
        if self.roller { self.a * x.x + self.b * x.y } else { self.a * x.x }
    }

    /// The constraint rows (drive, lateral) and how many of them there are.
    #[inline]
    fn rows(&self) -> ([Vector3<f64>; 2], usize) {
        ([self.a, self.b], if self.roller { 2 } else { 1 })
    }
}

/// The active-set Newton iteration over the frictional terms.
struct Solver<'a> {
    terms: &'a mut [Term],
    free: &'a [Vector3<f64>],
    csum: f64,
    u: Vector3<f64>,
    /// Dissipation Σ c ‖z‖ at u.
    f: f64,
    iterations: u32,
    /// The span of the sticking rows for the sticking set given by the mask (≤ 64 terms).
    cached: Option<(u64, Span)>,
}

/// What a stationary point's multipliers say.
enum Multipliers {
    /// Sticking forces in their discs: optimal.
    Feasible,
    /// Descend along the direction (releasing the contacts it moves); the worst term.
    Descend(Vector3<f64>, usize),
    /// No descent found from releasing this term.
    Stuck(usize),
}

impl Solver<'_> {
    /// The round-off of the dissipation near u: changes below it are no progress.
    fn resolution(&self) -> f64 {
        16.0 * f64::EPSILON * self.csum * (1.0 + self.u.norm())
    }

    fn dissipation(&self, u: &Vector3<f64>) -> f64 {
        self.terms.iter().map(|t| t.c * t.slip(u).norm()).sum()
    }

    /// Slips and dissipation at u; contacts with zero slip join the sticking set.
    fn evaluate(&mut self) {
        let zero = ZERO_SLIP * (1.0 + self.u.norm());
        let mut f = 0.0;
        for t in self.terms.iter_mut() {
            t.z = t.slip(&self.u);
            let n = t.z.norm();
            t.zn = n;
            f += t.c * n;
            if n <= zero {
                t.stick = true;
            }
        }
        self.f = f;
    }

    /// Gradient and Hessian of the sliding sum at u (terms not sticking, except `skip`).
    fn grad_hess(&self, skip: Option<usize>) -> (Vector3<f64>, Matrix3<f64>) {
        let (mut g, mut h) = (Vector3::zeros(), Matrix3::zeros());
        for (k, t) in self.terms.iter().enumerate() {
            if t.stick || Some(k) == skip {
                continue;
            }
            let n = t.zn;
            if n == 0.0 {
                continue;
            }
            let zh = t.z / n;
            g += t.transpose(&zh) * t.c;
            if t.roller {
                // Rank one: (c/‖z‖) p pᵀ, accumulated on the upper triangle.
                let p = t.b * zh.x - t.a * zh.y;
                let s = t.c / n;
                let sp = p * s;
                h[(0, 0)] += sp.x * p.x;
                h[(0, 1)] += sp.x * p.y;
                h[(0, 2)] += sp.x * p.z;
                h[(1, 1)] += sp.y * p.y;
                h[(1, 2)] += sp.y * p.z;
                h[(2, 2)] += sp.z * p.z;
            }
        }
        h[(1, 0)] = h[(0, 1)];
        h[(2, 0)] = h[(0, 2)];
        h[(2, 1)] = h[(1, 2)];
        (g, h)
    }

    /// The span of the sticking rows (without term `skip`), and the minimum-norm correction δ0
    /// that zeroes their slips (rows dependent on earlier ones are left out).
    fn span(&self, skip: Option<usize>) -> (Span, Vector3<f64>) {
        let mut span = Span::new(self.free);
        let mut d0 = Vector3::zeros();
        for (k, t) in self.terms.iter().enumerate() {
            if !t.stick || Some(k) == skip {
                continue;
            }
            let (rows, m) = t.rows();
            for (j, row) in rows.iter().enumerate().take(m) {
                if let Some(pn) = span.push(row) {
                    d0 += span.q[span.n - 1] * ((-t.z[j] - row.dot(&d0)) / pn);
                }
            }
        }
        (span, d0)
    }

    /// The span of the sticking rows, from the cache while the sticking set is unchanged.
    fn basis(&mut self) -> Span {
        let mask = self.mask();
        if let (Some(mask), Some((cached, span))) = (mask, self.cached)
            && mask == cached
        {
            return span;
        }
        let span = self.span(None).0;
        self.cached = mask.map(|m| (m, span));
        span
    }

    /// The sticking set as a bit mask (`None` beyond 64 terms).
    fn mask(&self) -> Option<u64> {
        (self.terms.len() <= 64)
            .then(|| self.terms.iter().enumerate().fold(0u64, |m, (k, t)| m | (u64::from(t.stick) << k)))
    }

    /// Newton step on the sticking set `span` plus term k, whose slip the step also zeroes
    /// (its rows join the constraints, its part leaves ∇ = `g` and the Hessian `h`).
    fn newton_with(&self, k: usize, span: &Span, g: &Vector3<f64>, h: &Matrix3<f64>) -> Option<Vector3<f64>> {
        let t = &self.terms[k];
        let mut span = *span;
        let mut d0 = Vector3::zeros();
        let (rows, m) = t.rows();
        for (j, row) in rows.iter().enumerate().take(m) {
            let rho = -t.z[j] - row.dot(&d0);
            match span.push(row) {
                Some(pn) => d0 += span.q[span.n - 1] * (rho / pn),
                // The term's rows cannot all be met on the sticking set.
                None if rho.abs() > ZERO_SLIP * (1.0 + self.u.norm()) => return None,
                None => {}
            }
        }
        let n = t.z.norm();
        let zh = t.z / n;
        let g = g - t.transpose(&zh) * t.c;
        let mut h = *h;
        if t.roller {
            let q = t.b * zh.x - t.a * zh.y;
            h -= q * q.transpose() * (t.c / n);
        }
        let sigma = 1e-12 * (h.trace().abs() + self.csum);
        let y = span.complement().solve(&(h + Matrix3::identity() * sigma), &(-(g + h * d0)))?;
        Some(d0 + y)
    }

    /// ‖P ∇‖ of the sliding sum at u (the sticking set unchanged; `free` spans P).
    fn free_gradient_at(&self, u: &Vector3<f64>, free: &Basis) -> f64 {
        let mut g = Vector3::zeros();
        for t in self.terms.iter().filter(|t| !t.stick) {
            let z = t.slip(u);
            let n = z.norm();
            if n > 0.0 {
                g += t.transpose(&(z / n)) * t.c;
            }
        }
        free.norm_of(&g)
    }

    /// Sets w = J d on every term.
    fn set_direction(&mut self, d: &Vector3<f64>) {
        for t in self.terms.iter_mut() {
            t.w = t.apply(d);
            t.ww = t.w.norm_squared();
            t.wn = t.ww.sqrt();
        }
    }

    /// Sticking forces at a stationary point: the weighted minimum norm Σ ‖λ_i‖²/c_i subject
    /// to Σ_S J_iᵀ λ_i = −∇ (∇ the sliding gradient), unique when the sticking rows are
    /// independent. If a force leaves its disc: with independent rows, release the worst
    /// contact; with dependent rows, look for other forces in the discs, and failing that
    /// descend along the steepest descent direction.
    fn multipliers(&mut self, span: &Span, g: &Vector3<f64>) -> Multipliers {
        let mut m = Matrix3::zeros();
        let mut rows = 0;
        for t in self.terms.iter().filter(|t| t.stick) {
            m += t.a * t.a.transpose() * t.c;
            if t.roller {
                m += t.b * t.b.transpose() * t.c;
            }
            rows += t.rows().1;
        }
        let x = span.rows().solve(&m, &(-g)).unwrap_or_else(Vector3::zeros);
        let mut worst = (None, 1.0 + 1e-13);
        for (k, t) in self.terms.iter_mut().enumerate() {
            if !t.stick {
                continue;
            }
            t.lambda = t.apply(&x) * t.c;
            let ratio = t.lambda.norm() / t.c;
            if ratio > worst.1 {
                worst = (Some(k), ratio);
            }
        }
        let Some(k) = worst.0 else {
            return Multipliers::Feasible;
        };
        if rows == span.n - span.nu {
            return match self.release_direction(k, g) {
                Some(d) => Multipliers::Descend(d, k),
                None => Multipliers::Stuck(k),
            };
        }
        if self.redistribute() {
            return Multipliers::Feasible;
        }
        Multipliers::Descend(self.steepest_descent(g), k)
    }

    /// Direction releasing sticking term k: d = P Jᵀ (J P Jᵀ)⁺ λ̂ on the directions the other
    /// sticking contacts leave free (J d is the part of λ̂ they can reach), if it descends.
    fn release_direction(&self, k: usize, g: &Vector3<f64>) -> Option<Vector3<f64>> {
        let (span, _) = self.span(Some(k));
        let p = span.free_projector();
        let t = self.terms[k];
        let lhat = t.lambda / t.lambda.norm();
        let pa = p * t.a;
        let pb = if t.roller { p * t.b } else { Vector3::zeros() };
        let n = Matrix2::new(t.a.dot(&pa), t.a.dot(&pb), t.b.dot(&pa), t.b.dot(&pb));
        let x = pinv2(&n) * lhat;
        let d = pa * x.x + pb * x.y;
        let slope = t.c * t.apply(&d).norm() + g.dot(&d);
        (slope < -1e-12 * self.csum * d.norm()).then_some(d)
    }

    /// Moves along d, releasing every sticking contact d moves, to the minimum of the
    /// dissipation on that ray; false (nothing changed) if d does not descend.
    fn descend(&mut self, d: &Vector3<f64>, g: &Vector3<f64>) -> bool {
        let dn = d.norm();
        let mut slope = g.dot(d);
        let (_, h) = self.grad_hess(None);
        let mut moved = [false; INLINE];
        let mut moved_heap = Vec::new();
        for (k, t) in self.terms.iter().enumerate() {
            if !t.stick {
                continue;
            }
            let w = t.apply(d).norm();
            if w > 1e-9 * dn {
                slope += t.c * w;
                if k < INLINE {
                    moved[k] = true;
                } else {
                    moved_heap.push(k);
                }
            }
        }
        if slope.is_nan() || slope >= -1e-12 * self.csum * dn {
            return false;
        }
        let is_moved = |k: usize| if k < INLINE { moved[k] } else { moved_heap.contains(&k) };
        for (k, t) in self.terms.iter_mut().enumerate() {
            if is_moved(k) {
                t.stick = false;
            }
        }
        self.set_direction(d);
        let curv = d.dot(&(h * d));
        let t0 = if curv > 0.0 { -slope / curv } else { 1.0 };
        let step = self.line_min(t0.max(1e-300), slope);
        let trial = self.u + d * step;
        if self.dissipation(&trial) > self.f {
            for (k, t) in self.terms.iter_mut().enumerate() {
                if is_moved(k) {
                    t.stick = true;
                }
            }
            return false;
        }
        self.u = trial;
        true
    }

    /// Makes the sliding contact of least slip stick if that slip is at round-off (at most
    /// NEARLY_ZERO, times 1 + ‖u‖) and this rule has not made it stick before in this solve
    /// (`done`, a mask of the first 64 terms): the iteration can stall at such a kink without
    /// the slip falling below ZERO_SLIP. A row of the contact that depends on the sticking
    /// set's keeps its round-off slip (the drift correction then meets the others'); true if it
    /// did.
    fn stick_nearly_zero(&mut self, done: &mut u64) -> bool {
        let least = self.terms.iter().enumerate().filter(|(_, t)| !t.stick).min_by(|a, b| a.1.zn.total_cmp(&b.1.zn));
        let Some((k, t)) = least else {
            return false;
        };
        if k >= 64 || *done >> k & 1 == 1 || t.zn > NEARLY_ZERO * (1.0 + self.u.norm()) {
            return false;
        }
        *done |= 1 << k;
        self.terms[k].stick = true;
        true
    }

    /// Runs the active-set iteration from the current u and sticking set.
    fn run(&mut self) -> Result<(), Uncertified> {
        let mut stalled = false;
        // Progress on the current sticking set: (f, ‖P ∇‖) of the last iteration, and how many
        // iterations in a row changed f only at round-off without halving the gradient.
        let mut last: Option<(f64, f64)> = None;
        let mut slow = 0;
        // Contacts the stall rule made stick (once each).
        let mut nearly = 0u64;
        while self.iterations < MAX_ITER {
            self.iterations += 1;
            self.evaluate();
            let drift = self.terms.iter().filter(|t| t.stick).fold(0.0f64, |m, t| m.max(t.zn));
            if drift > 1e-15 * (1.0 + self.u.norm()) {
                // Back onto the sticking set (steps along nearly free directions drift off it).
                let (_, d0) = self.span(None);
                self.u += d0;
                self.evaluate();
            }
            let span = self.basis();
            let free = span.complement();
            let (g, h) = self.grad_hess(None);
            let pg = free.norm_of(&g);
            if let Some((f0, g0)) = last {
                slow = if f0 - self.f <= self.resolution() && pg > 0.5 * g0 { slow + 1 } else { 0 };
                stalled |= slow >= 2;
            }
            last = Some((self.f, pg));
            if stalled && pg > GRAD_TOL * self.csum && self.stick_nearly_zero(&mut nearly) {
                // Stalled at a kink: the contact whose slip is round-off sticks.
                stalled = false;
                (last, slow) = (None, 0);
                continue;
            }
            if stalled || pg <= GRAD_TOL * self.csum {
                match self.multipliers(&span, &g) {
                    Multipliers::Feasible => return Ok(()),
                    Multipliers::Descend(d, _) if self.descend(&d, &g) => {
                        stalled = false;
                        (last, slow) = (None, 0);
                        continue;
                    }
                    Multipliers::Descend(_, k) | Multipliers::Stuck(k) => {
                        return Err(Uncertified::Stuck { contact: self.terms[k].contact });
                    }
                }
            }
            // Newton on the free directions Q: d = −Q (Qᵀ (H + σ) Q)⁻¹ Qᵀ ∇.
            let sigma = 1e-12 * (h.trace() + self.csum);
            let Some(d) = free.solve(&(h + Matrix3::identity() * sigma), &(-g)) else {
                return Err(Uncertified::NonFinite);
            };
            let slope = g.dot(&d);
            if slope.is_nan() || slope >= 0.0 {
                stalled = true;
                continue;
            }
            // A decrease below the round-off of f: take the step if it shrinks the gradient.
            if -slope <= self.resolution() {
                let full = self.u + d;
                if self.free_gradient_at(&full, &free) < pg {
                    self.u = full;
                } else {
                    stalled = true;
                }
                continue;
            }
            self.set_direction(&d);
            // A slip the step nearly zeroes: try that contact as sticking.
            let mut candidate = None;
            let mut best = 0.25;
            for (k, t) in self.terms.iter().enumerate() {
                if t.stick {
                    continue;
                }
                let ww = t.ww;
                if ww == 0.0 {
                    continue;
                }
                let tau = -t.z.dot(&t.w) / ww;
                if tau <= 0.0 || tau > 2.0 {
                    continue;
                }
                let ratio = (t.z + t.w * tau).norm() / t.zn;
                if ratio < best {
                    best = ratio;
                    candidate = Some(k);
                }
            }
            // The minimum along the Newton direction (on a one-dimensional free set, the
            // minimum on the sticking set).
            let t = self.line_min(1.0, slope);
            let f_line = self.line_value(t);
            if let Some(k) = candidate
                && let Some(da) = self.newton_with(k, &span, &g, &h)
            {
                let snap = self.u + da;
                let f_snap = self.dissipation(&snap);
                if f_snap < self.f && f_snap <= f_line {
                    self.u = snap;
                    self.terms[k].stick = true;
                    (last, slow) = (None, 0);
                    continue;
                }
            }
            if f_line < self.f {
                self.u += d * t;
            } else {
                stalled = true;
            }
        }
        Err(Uncertified::NotConverged { iterations: self.iterations })
    }
}

/// The dry-friction equilibrium ω = argmin Σ c_i ‖Π_i ζ_i(ω)‖ for roller speeds `v` by the
/// active-set Newton method, from the least-squares ω and, when `active` has one entry per
/// contact, from that sticking set (the previous command's, in a sweep). On return `active`
/// holds the answer's sticking set (contacts whose slip is zero to round-off; the
/// `sticking` flags of the answer follow the looser STICK_TOL rule). Only certified answers
/// are returned ([`certify`](super::certificate::certify)); on `Err` the caller falls back
/// to the cone program.
pub fn solve(kin: &Kinematics, v: &[f64], active: &mut Vec<bool>) -> Result<Equilibrium, Uncertified> {
    solve_from(kin, v, active, &[])
}

/// [`solve`] that also tries `guesses` (ω in rad/s: the previous answer of a sweep, or one
/// extrapolated from the last two) as starting points: the iteration starts from whichever of
/// them and the least-squares ω dissipates least. The answer is the same minimiser.
pub fn solve_from(
    kin: &Kinematics,
    v: &[f64],
    active: &mut Vec<bool>,
    guesses: &[Vector3<f64>],
) -> Result<Equilibrium, Uncertified> {
    let contacts = kin.contacts();
    let n = contacts.len();
    assert_eq!(v.len(), n, "one speed per contact");
    let r = kin.radius();
    if !v.iter().all(|x| x.is_finite()) {
        return Err(Uncertified::NonFinite);
    }
    let frictional = kin.frictional().count();
    let vmax = kin.frictional().fold(0.0f64, |m, (i, _)| m.max(v[i].abs()));
    let warm = active.len() == n;
    if frictional == 0 || vmax == 0.0 {
        // Rest: no friction anywhere, or nothing driven (all sticking with zero force).
        active.clear();
        active.extend(contacts.iter().map(|c| c.is_frictional()));
        return finish(kin, v, Vector3::zeros(), vec![Vector3::zeros(); n], 0);
    }
    let build = |(i, c): (usize, &Contact)| Term {
        contact: i,
        c: c.weight,
        a: -c.frame.axis,
        b: c.lateral_direction().unwrap_or_else(Vector3::zeros),
        roller: c.has_lateral(),
        v: v[i] / vmax,
        stick: warm && active[i],
        ..Term::default()
    };
    let mut inline = [Term::default(); INLINE];
    let mut heap;
    let terms: &mut [Term] = if frictional <= INLINE {
        for (slot, t) in inline.iter_mut().zip(kin.frictional().map(build)) {
            *slot = t;
        }
        &mut inline[..frictional]
    } else {
        heap = kin.frictional().map(build).collect::<Vec<_>>();
        &mut heap[..]
    };
    let csum: f64 = terms.iter().map(|t| t.c).sum();
    let free = kin.undetermined_directions();
    let project = |x: Vector3<f64>| free.iter().fold(x, |x, q| x - q * q.dot(&x));
    let u0 = project(kin.omega(v) * (r / vmax));
    let mut solver = Solver { terms, free, csum, u: u0, f: 0.0, iterations: 0, cached: None };
    let mut least = solver.dissipation(&u0);
    for g in guesses.iter().map(|g| project(g * (r / vmax))).filter(|g| g.iter().all(|x| x.is_finite())) {
        let f = solver.dissipation(&g);
        if f < least {
            (least, solver.u) = (f, g);
        }
    }
    start(&mut solver, warm);
    solver.run()?;
    let omega = solver.u * (vmax / r);
    if !omega.iter().all(|x| x.is_finite()) {
        return Err(Uncertified::NonFinite);
    }
    // Forces: sliding −c ζ/‖ζ‖, sticking −(λ_d e + λ_l η). The (drive, lateral) components
    // keep a force in its plane (and an omniwheel's along e) even where a slip is so small
    // that its direction is round-off.
    let x = |t: &Term| if t.stick { t.lambda } else { t.z * (t.c / t.z.norm()) };
    let mut forces = vec![Vector3::zeros(); n];
    active.clear();
    active.resize(n, false);
    for t in solver.terms.iter() {
        let c = &contacts[t.contact];
        let x = x(t);
        forces[t.contact] = -(c.frame.surface * x.x + c.frame.axis * x.y);
        active[t.contact] = t.stick;
    }
    // Where the minimum is flat, the point of least Σ c ‖ζ‖² on it (the same forces certify it).
    if let Some(u) = solver.spread(|k| x(&solver.terms[k])) {
        let spread = u * (vmax / r);
        if let Ok(e) = finish(kin, v, spread, forces.clone(), solver.iterations) {
            return Ok(e);
        }
    }
    finish(kin, v, omega, forces, solver.iterations)
}

/// The answer with its sticking flags from the certificate's own pass (the STICK_TOL rule).
fn finish(
    kin: &Kinematics,
    v: &[f64],
    omega: Vector3<f64>,
    forces: Vec<Vector3<f64>>,
    iterations: u32,
) -> Result<Equilibrium, Uncertified> {
    let mut sticking = vec![false; kin.len()];
    certificate::check(kin, v, &omega, &forces, &mut sticking, Flags::Write).map_err(Uncertified::Certificate)?;
    Ok(Equilibrium { omega, forces, sticking, iterations })
}

/// The starting sticking set and u: the warm set projected onto, or (cold) the best of the
/// least-squares u and its projections onto each contact's no-slip set.
fn start(s: &mut Solver<'_>, warm: bool) {
    for t in s.terms.iter_mut() {
        t.z = t.slip(&s.u);
    }
    if warm {
        let (span, d0) = s.span(None);
        s.u += d0;
        // Drop contacts the projection could not make stick (inconsistent with the others).
        let zero = 1e-9 * (1.0 + s.u.norm());
        let u = s.u;
        let mut dropped = false;
        for t in s.terms.iter_mut() {
            if t.stick && t.slip(&u).norm() > zero {
                t.stick = false;
                dropped = true;
            }
        }
        // The span holds for the iteration while the set is unchanged.
        if !dropped {
            s.cached = s.mask().map(|m| (m, span));
        }
        return;
    }
    // Candidates: every contact of a small layout; in a larger one the two whose no-slip set
    // the first-order change of the dissipation, −⟨J_i ∇, z_i⟩, favours most.
    let mut picks = [usize::MAX; 2];
    if s.terms.len() > 4 {
        let mut g = Vector3::zeros();
        for t in s.terms.iter() {
            let n = t.z.norm();
            if n > 0.0 {
                g += t.transpose(&(t.z / n)) * t.c;
            }
        }
        let mut best = [f64::INFINITY; 2];
        for (k, t) in s.terms.iter().enumerate() {
            let change = -t.apply(&g).dot(&t.z);
            if change < best[0] {
                (best[1], picks[1]) = (best[0], picks[0]);
                (best[0], picks[0]) = (change, k);
            } else if change < best[1] {
                (best[1], picks[1]) = (change, k);
            }
        }
    }
    let mut best = (s.dissipation(&s.u), None, s.u);
    for (k, t) in s.terms.iter().enumerate() {
        if s.terms.len() > 4 && !picks.contains(&k) {
            continue;
        }
        // The rows are orthonormal and orthogonal to the undetermined directions.
        let trial = s.u - t.transpose(&t.z);
        let f = s.dissipation(&trial);
        if f < best.0 {
            best = (f, Some(k), trial);
        }
    }
    s.u = best.2;
    if let Some(k) = best.1 {
        s.terms[k].stick = true;
    }
}
