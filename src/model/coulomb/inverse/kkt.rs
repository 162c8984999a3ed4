//! Newton's method on the optimality conditions of the least-power dry inverse
//! (docs/models.md, "`exact` under Coulomb", "The fast inverse").
//!
//! At ω_d each sliding roller's force is u_i = c_i (cos α_i, s_i sin α_i) (drive, lateral),
//! α_i ∈ (0, π), s_i = sign l_i, and dissipates p_i = c_i |l_i| / sin α_i; a sticking roller's
//! force (a, b) lies in its disc (or on its rim, angle θ), an omniwheel's a in [−c, c]. With
//! τ_i the torque direction b E_i − a A_i and λ ∈ R³ the multiplier of the balance Σ τ_i = 0,
//! the least-power speeds solve
//!
//! ∂p_i/∂x_i − λ·∂τ_i/∂x_i = 0 (each contact's unknowns x_i), Σ τ_i = 0,
//!
//! a square system solved here by damped Newton. A root is the relaxation's optimum, so the
//! exact least-power answer, when every sliding force also passes the radial test
//! p_i + λ·τ_i ≥ 0 (moving it inside its disc does not help), every rim force λ·τ_i ≥ 0, every
//! disc force fits its disc and every omniwheel force its segment: the conditions of the
//! convex relaxation, sufficient for its optimum. A disc force outside its disc moves to the
//! rim, a rim force failing its test back inside, an omniwheel's to its bound or off it: the
//! active set of the sticking contacts.

use nalgebra::{DMatrix, DVector, Vector3};

use super::Settings;

/// How one frictional contact enters the conditions, with its unknowns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Piece {
    /// Sliding roller: lateral slip sign s, scaled power weight w = |l| / V, angle α.
    Arc { s: f64, w: f64, alpha: f64 },
    /// Sticking roller, force (a, b) inside its disc.
    Disc { a: f64, b: f64 },
    /// Sticking roller, force c (cos θ, sin θ) on its rim.
    Rim { theta: f64 },
    /// Omniwheel, drive force a inside [−c, c].
    Omni { a: f64 },
    /// Omniwheel at a bound: a = ±c, no unknown.
    Bound { a: f64 },
}

/// One frictional contact: its index, weight c, frame directions E (surface) and A (axis).
#[derive(Debug, Clone, Copy)]
pub(super) struct Term {
    pub contact: usize,
    pub c: f64,
    pub e: Vector3<f64>,
    pub axis: Vector3<f64>,
    pub piece: Piece,
}

impl Term {
    fn unknowns(&self) -> usize {
        match self.piece {
            Piece::Arc { .. } | Piece::Rim { .. } | Piece::Omni { .. } => 1,
            Piece::Disc { .. } => 2,
            Piece::Bound { .. } => 0,
        }
    }

    /// The torque direction τ = b E − a A of the contact's force.
    pub fn torque(&self) -> Vector3<f64> {
        let (a, b) = self.force();
        self.e * b - self.axis * a
    }

    /// The force (a, b): drive and lateral parts.
    pub fn force(&self) -> (f64, f64) {
        match self.piece {
            Piece::Arc { s, alpha, .. } => (self.c * alpha.cos(), s * self.c * alpha.sin()),
            Piece::Disc { a, b } => (a, b),
            Piece::Rim { theta } => (self.c * theta.cos(), self.c * theta.sin()),
            Piece::Omni { a } | Piece::Bound { a } => (a, 0.0),
        }
    }

    /// Scaled power p = c w / sin α of a sliding roller, 0 otherwise.
    pub fn power(&self) -> f64 {
        match self.piece {
            Piece::Arc { w, alpha, .. } => self.c * w / alpha.sin(),
            _ => 0.0,
        }
    }

    /// ∂τ/∂x for each unknown (at most two).
    fn columns(&self) -> [Vector3<f64>; 2] {
        let z = Vector3::zeros();
        match self.piece {
            Piece::Arc { s, alpha, .. } => {
                let (sn, cs) = alpha.sin_cos();
                [(self.e * (s * cs) + self.axis * sn) * self.c, z]
            }
            Piece::Rim { theta } => {
                let (sn, cs) = theta.sin_cos();
                [(self.e * cs + self.axis * sn) * self.c, z]
            }
            Piece::Disc { .. } => [-self.axis, self.e],
            Piece::Omni { .. } => [-self.axis, z],
            Piece::Bound { .. } => [z, z],
        }
    }

    /// ∂p/∂x and ∂²p/∂x² − λ·∂²τ/∂x² for the first unknown (the others are linear).
    fn curvature(&self, lambda: &Vector3<f64>) -> (f64, f64) {
        match self.piece {
            Piece::Arc { w, alpha, .. } => {
                let (sn, cs) = alpha.sin_cos();
                let cw = self.c * w;
                // p = cw / sin α, τ'' = −τ.
                (-cw * cs / (sn * sn), cw * (1.0 + cs * cs) / (sn * sn * sn) + lambda.dot(&self.torque()))
            }
            Piece::Rim { .. } => (0.0, lambda.dot(&self.torque())),
            _ => (0.0, 0.0),
        }
    }

    /// Moves the unknowns by `dx` (as many as [`Term::unknowns`]).
    fn step(&mut self, dx: &[f64]) {
        match &mut self.piece {
            Piece::Arc { alpha, .. } => *alpha += dx[0],
            Piece::Rim { theta } => *theta += dx[0],
            Piece::Disc { a, b } => {
                *a += dx[0];
                *b += dx[1];
            }
            Piece::Omni { a } => *a += dx[0],
            Piece::Bound { .. } => {}
        }
    }
}

/// The residual of the conditions (stationarity per unknown, then the balance), in place.
fn residual(terms: &[Term], lambda: &Vector3<f64>, out: &mut DVector<f64>) {
    let mut k = 0;
    let mut balance = Vector3::zeros();
    for t in terms {
        let cols = t.columns();
        let (dp, _) = t.curvature(lambda);
        for (j, col) in cols.iter().take(t.unknowns()).enumerate() {
            out[k] = if j == 0 { dp } else { 0.0 } - lambda.dot(col);
            k += 1;
        }
        balance += t.torque();
    }
    out.fixed_rows_mut::<3>(k).copy_from(&balance);
}

/// The Jacobian [[H, −Jᵀ], [J, 0]] of [`residual`], in place.
fn jacobian(terms: &[Term], lambda: &Vector3<f64>, out: &mut DMatrix<f64>) {
    out.fill(0.0);
    let m = out.nrows() - 3;
    let mut k = 0;
    for t in terms {
        let cols = t.columns();
        let (_, h) = t.curvature(lambda);
        for (j, col) in cols.iter().take(t.unknowns()).enumerate() {
            if j == 0 {
                out[(k, k)] = h;
            }
            for r in 0..3 {
                out[(k, m + r)] = -col[r];
                out[(m + r, k)] = col[r];
            }
            k += 1;
        }
    }
}

/// A root of the conditions: the terms at it and the multiplier λ (scaled by V).
pub(super) struct Root {
    pub terms: Vec<Term>,
    pub lambda: Vector3<f64>,
    /// Every sliding force passes the radial test: the relaxation's optimum, least power.
    pub proven: bool,
}

/// Why Newton gave no certified least-power root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Miss {
    /// No root within the iterations; λ at the end (its direction may prove infeasibility).
    NoRoot(Vector3<f64>),
    /// A root with a sliding angle so close to 0 or π that the speeds are unbounded, or whose
    /// sticking forces never settle.
    NotOptimal,
}

/// Damped Newton from `terms` and `lambda`, with the active-set moves of the sticking
/// contacts, to a root whose sticking forces fit; `proven` when it also passes the radial
/// tests (otherwise a stationary point of the power on the circles, not proven least).
pub(super) fn solve(mut terms: Vec<Term>, mut lambda: Vector3<f64>, set: &Settings) -> Result<Root, Miss> {
    let csum: f64 = terms.iter().map(|t| t.c).sum();
    for _ in 0..set.max_moves {
        lambda = newton(&mut terms, lambda, csum, set)?;
        match moved(&mut terms, &lambda, csum, set) {
            Verdict::Settled { proven } => return Ok(Root { terms, lambda, proven }),
            Verdict::Moved => {}
            Verdict::Fails => return Err(Miss::NotOptimal),
        }
    }
    Err(Miss::NotOptimal)
}

/// Newton iterations to a root of the conditions for the current pieces; λ at the root.
fn newton(terms: &mut [Term], mut lambda: Vector3<f64>, csum: f64, set: &Settings) -> Result<Vector3<f64>, Miss> {
    let m: usize = terms.iter().map(Term::unknowns).sum();
    let mut f = DVector::zeros(m + 3);
    let mut jac = DMatrix::zeros(m + 3, m + 3);
    let mut trial = DVector::zeros(m + 3);
    residual(terms, &lambda, &mut f);
    let mut norm = f.norm();
    for _ in 0..set.max_iter {
        if norm <= set.tol * csum {
            return Ok(lambda);
        }
        jacobian(terms, &lambda, &mut jac);
        let Some(mut dx) = jac.clone().lu().solve(&(-&f)) else { return Err(Miss::NoRoot(lambda)) };
        // Keep every sliding angle inside (0, π): at most 0.9 of the way to its end.
        let mut scale: f64 = 1.0;
        let mut k = 0;
        for t in terms.iter() {
            if let Piece::Arc { alpha, .. } = t.piece {
                let d = dx[k];
                let room = if d > 0.0 { std::f64::consts::PI - alpha } else { alpha };
                if d.abs() > 0.9 * room {
                    scale = scale.min(0.9 * room / d.abs());
                }
            }
            k += t.unknowns();
        }
        dx *= scale;
        let saved: Vec<Term> = terms.to_vec();
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            apply(terms, &saved, &dx, t);
            let l2 = lambda + dx.fixed_rows::<3>(m) * t;
            residual(terms, &l2, &mut trial);
            let n2 = trial.norm();
            if n2 < norm * (1.0 - 1e-4 * t) || n2 <= set.tol * csum {
                (lambda, norm) = (l2, n2);
                f.copy_from(&trial);
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            terms.copy_from_slice(&saved);
            return Err(Miss::NoRoot(lambda));
        }
    }
    if norm <= set.tol * csum { Ok(lambda) } else { Err(Miss::NoRoot(lambda)) }
}

fn apply(terms: &mut [Term], saved: &[Term], dx: &DVector<f64>, t: f64) {
    let mut k = 0;
    for (term, old) in terms.iter_mut().zip(saved) {
        *term = *old;
        let u = term.unknowns();
        let step: Vec<f64> = (0..u).map(|j| dx[k + j] * t).collect();
        term.step(&step);
        k += u;
    }
}

enum Verdict {
    Settled { proven: bool },
    Moved,
    Fails,
}

/// The tests of a root; moves sticking contacts between disc and rim, segment and bound.
fn moved(terms: &mut [Term], lambda: &Vector3<f64>, csum: f64, set: &Settings) -> Verdict {
    let tol = set.test_tol * csum;
    let (mut moved, mut proven) = (false, true);
    for t in terms.iter_mut() {
        let lt = lambda.dot(&t.torque());
        match t.piece {
            Piece::Arc { alpha, .. } => {
                if alpha.sin() < set.min_sine {
                    return Verdict::Fails;
                }
                proven &= t.power() + lt >= -tol;
            }
            Piece::Disc { a, b } if a.hypot(b) > t.c => {
                t.piece = Piece::Rim { theta: b.atan2(a) };
                moved = true;
            }
            Piece::Rim { theta } if lt < -tol => {
                t.piece = Piece::Disc { a: 0.5 * t.c * theta.cos(), b: 0.5 * t.c * theta.sin() };
                moved = true;
            }
            Piece::Omni { a } if a.abs() > t.c => {
                t.piece = Piece::Bound { a: t.c * a.signum() };
                moved = true;
            }
            // At a bound the force must maximise λ·τ = −a λ·A over the segment.
            Piece::Bound { a } if -a * lambda.dot(&t.axis) < -tol => {
                t.piece = Piece::Omni { a: 0.5 * a };
                moved = true;
            }
            _ => {}
        }
    }
    if moved { Verdict::Moved } else { Verdict::Settled { proven } }
}
