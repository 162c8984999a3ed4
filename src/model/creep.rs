//! Creep friction (docs/models.md, "Creep"; regularised Coulomb):
//! ω = argmin Σ c_i (√(‖Π_i ζ_i‖² + s²) − s) with creep speed s (m/s). Smooth and strictly
//! convex where friction acts; as s → 0 it becomes `coulomb`, and for slips much smaller than
//! s it becomes weighted least squares with weights c_i / s (the paper's model). Rubber
//! rollers creep at small slip and slide at large.
//!
//! Forward: Newton's method with an Armijo line search on the three components of ω, from the
//! least-squares ω, with a continuation in s (from the slip scale down to s, ×0.1 per stage)
//! so that each stage starts inside the region where Newton converges fast.
//!
//! Inverse (the `exact` drive, fixed spin): the roller speeds of least creep power
//! Σ c_i (ρ_i − s) for which ω_d is the creep equilibrium. At ω_d each contact's lateral slip
//! l_i is fixed and its drive slip d_i = −r⟨η_i, ω_d⟩ − v_i is free. ω_d is the equilibrium
//! exactly when F(d) = Σ c_i (l_i e_i − d_i η_i) / ρ_i = 0 with ρ_i = √(d_i² + l_i² + s²) (the
//! gradient of the creep power in ω). Smooth, so: a damped Gauss–Newton step to F = 0 from
//! the tangent speeds (d = 0), then sequential quadratic steps on the power along F = 0, each
//! followed by a return to F = 0. Drive slips over 1000 times the motion's speed count as
//! unbounded, and the speeds must hold ω_d in a forward creep solve (to 1e-7), or the command
//! is reported as not found. The result is a local minimum of the power (`least_power` is
//! false: not proven global).

use nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};

use super::{Equilibrium, Forward, Hold, Infeasibility, Kinematics, SlipLaw, SolveFailure};

/// The creep law with its creep speed s (finite, > 0, m/s).
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Creep {
    speed: f64,
}

/// A creep speed that is not a finite number > 0.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the creep speed must be a finite number > 0 (m/s), found {0}")]
pub struct InvalidCreepSpeed(pub f64);

impl Creep {
    /// The creep law at creep speed `s` m/s, which must be finite and > 0.
    pub fn new(s: f64) -> Result<Self, InvalidCreepSpeed> {
        if s.is_finite() && s > 0.0 { Ok(Creep { speed: s }) } else { Err(InvalidCreepSpeed(s)) }
    }

    /// The creep speed s (m/s).
    pub fn speed(self) -> f64 {
        self.speed
    }
}

impl SlipLaw for Creep {
    fn forward(&self, kin: &Kinematics, v: &[f64]) -> Result<Forward, SolveFailure> {
        solve(kin, v, self.speed).map(Forward::Friction)
    }

    fn hold(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility> {
        hold(kin, omega_d, self.speed)
    }

    /// Not available: the creep inverse fixes the spin.
    fn hold_free_spin(&self, _: &Kinematics, _: &Vector3<f64>) -> Option<Result<(f64, Hold), Infeasibility>> {
        None
    }

    fn has_free_spin_inverse(&self) -> bool {
        false
    }
}

/// One frictional contact: rows of Π_i ζ_i = J ω + g in the (drive, lateral) basis.
struct Term {
    contact: usize,
    weight: f64,
    drive: Vector3<f64>,
    lateral: Option<Vector3<f64>>,
    speed: f64,
}

impl Term {
    /// (d, l) = (−r⟨η, ω⟩ − v, r⟨e, ω⟩); l = 0 for omniwheels.
    fn slip(&self, w: &Vector3<f64>) -> Vector2<f64> {
        Vector2::new(self.drive.dot(w) - self.speed, self.lateral.map_or(0.0, |l| l.dot(w)))
    }
}

/// Value, gradient and Hessian of Σ c (√(‖z‖² + s²) − s) at ω.
fn objective(terms: &[Term], w: &Vector3<f64>, s: f64) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let (mut f, mut g, mut h) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for t in terms {
        let z = t.slip(w);
        let rho = (z.norm_squared() + s * s).sqrt();
        f += t.weight * z.norm_squared() / (rho + s); // ρ − s without cancellation
        let lat = t.lateral.unwrap_or_else(Vector3::zeros);
        // J = [drive; lateral]; ∇ = c Jᵀ z / ρ; ∇² = c Jᵀ (I/ρ − z zᵀ/ρ³) J.
        g += (t.drive * z.x + lat * z.y) * (t.weight / rho);
        let m = (nalgebra::Matrix2::identity() - z * z.transpose() / (rho * rho)) * (t.weight / rho);
        let rows = [t.drive, lat];
        for a in 0..2 {
            for b in 0..2 {
                h += rows[a] * rows[b].transpose() * m[(a, b)];
            }
        }
    }
    (f, g, h)
}

/// Solves the creep equilibrium for roller speeds `v` with creep speed `creep_speed` (> 0).
pub fn solve(kin: &Kinematics, v: &[f64], creep_speed: f64) -> Result<Equilibrium, SolveFailure> {
    let r = kin.radius();
    let terms: Vec<Term> = kin
        .frictional()
        .map(|(i, c)| Term {
            contact: i,
            weight: c.weight,
            drive: -c.frame.axis * r,
            lateral: c.lateral_direction().map(|e| e * r),
            speed: v[i],
        })
        .collect();
    let free = kin.undetermined_directions();
    let project = |x: Vector3<f64>| free.iter().fold(x, |x, u| x - u * u.dot(&x));
    let mut w = project(kin.omega(v));
    let scale = v.iter().fold(r * w.norm(), |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    let weights: f64 = terms.iter().map(|t| t.weight).sum();
    let mut iterations = 0u32;
    let mut s = scale.max(creep_speed);
    loop {
        s = s.max(creep_speed);
        for _ in 0..200 {
            let (f, g, h) = objective(&terms, &w, s);
            let g = project(g);
            let step = newton_step(&h, &g, free);
            // Converged when the gradient is at round-off and the Newton step too: for large
            // s the objective is flat (curvature c r²/s), so a small gradient alone can still
            // leave ω far off.
            if g.norm() <= 1e-13 * weights * r && step.norm() * r <= 1e-13 * scale {
                break;
            }
            iterations += 1;
            // Armijo on f; where the predicted decrease is below f's round-off, on ‖∇f‖ instead.
            let resolvable = -g.dot(&step) > 1e-13 * (1.0 + f.abs());
            let accept = |t: f64| {
                let (ft, gt, _) = objective(&terms, &(w + step * t), s);
                if resolvable { ft <= f + 1e-4 * t * g.dot(&step) } else { project(gt).norm() < g.norm() }
            };
            let mut t = 1.0;
            while t > 1e-12 && !accept(t) {
                t *= 0.5;
            }
            if t <= 1e-12 {
                break; // no descent left at round-off level
            }
            w += step * t;
        }
        if s <= creep_speed {
            break;
        }
        s *= 0.1;
    }
    if !w.iter().all(|x| x.is_finite()) {
        return Err(SolveFailure::Diverged);
    }
    let mut forces = vec![Vector3::zeros(); kin.len()];
    let mut sticking = vec![false; kin.len()];
    for t in &terms {
        let c = &kin.contacts()[t.contact];
        let z = t.slip(&w);
        let rho = (z.norm_squared() + creep_speed * creep_speed).sqrt();
        forces[t.contact] = -(c.frame.surface * z.x + c.frame.axis * z.y) * (t.weight / rho);
        sticking[t.contact] = z.norm() < creep_speed;
    }
    Ok(Equilibrium { omega: w, forces, sticking, iterations })
}

/// Δ = −H⁻¹ g on the determined subspace (H is singular along undetermined directions).
fn newton_step(h: &Matrix3<f64>, g: &Vector3<f64>, free: &[Vector3<f64>]) -> Vector3<f64> {
    let mut h = *h;
    for u in free {
        h += u * u.transpose() * (h.trace().max(1.0));
    }
    let step = h.try_inverse().map_or(-g, |inv| -(inv * g));
    free.iter().fold(step, |x, u| x - u * u.dot(&x))
}

/// One frictional contact at ω_d (the inverse).
struct HoldTerm {
    contact: usize,
    weight: f64,
    surface: Vector3<f64>,
    axis: Vector3<f64>,
    lateral: f64,
}

/// F(d) and its 3×m Jacobian.
fn balance(terms: &[HoldTerm], d: &DVector<f64>, s: f64) -> Balance {
    let mut f = Vector3::zeros();
    let mut scale = 0.0;
    let mut jac = DMatrix::zeros(3, terms.len());
    for (k, t) in terms.iter().enumerate() {
        let rho = (d[k] * d[k] + t.lateral * t.lateral + s * s).sqrt();
        let dir = t.surface * t.lateral - t.axis * d[k];
        f += dir * (t.weight / rho);
        scale += dir.norm() * (t.weight / rho);
        // ∂/∂d [(l e − d η)/ρ] = −η/ρ − (l e − d η) d/ρ³.
        let col = (-t.axis / rho - dir * (d[k] / rho.powi(3))) * t.weight;
        jac.set_column(k, &DVector::from_column_slice(col.as_slice()));
    }
    Balance { f, jac, scale }
}

/// The net friction force F(d) = Σ c (l e − d η)/ρ, its Jacobian in d, and the size of its
/// terms Σ c ‖l e − d η‖/ρ, against which F's residual is judged.
struct Balance {
    f: Vector3<f64>,
    jac: DMatrix<f64>,
    scale: f64,
}

/// Σ c (ρ − s), its gradient c d/ρ and the diagonal of its Hessian c (l² + s²)/ρ³.
fn power(terms: &[HoldTerm], d: &DVector<f64>, s: f64) -> (f64, DVector<f64>, DVector<f64>) {
    let (mut p, mut g, mut h) = (0.0, DVector::zeros(terms.len()), DVector::zeros(terms.len()));
    for (k, t) in terms.iter().enumerate() {
        let rest = t.lateral * t.lateral + s * s;
        let rho = (d[k] * d[k] + rest).sqrt();
        p += t.weight * (d[k] * d[k] + t.lateral * t.lateral) / (rho + s); // ρ − s without cancellation
        g[k] = t.weight * d[k] / rho;
        h[k] = t.weight * rest / rho.powi(3);
    }
    (p, g, h)
}

/// Minimum-norm damped Gauss–Newton to F(d) = 0, until ‖F‖ ≤ `tol` times the size of its
/// terms (forces of c u/s for slips u ≪ s: the residual is judged against them, not against
/// c); `None` if it stalls.
fn restore(terms: &[HoldTerm], mut d: DVector<f64>, s: f64, tol: f64) -> Option<DVector<f64>> {
    let mut b = balance(terms, &d, s);
    let mut damping = 1e-12;
    for _ in 0..200 {
        if b.f.norm() <= tol * b.scale {
            return Some(d);
        }
        let jjt = &b.jac * b.jac.transpose()
            + DMatrix::identity(3, 3) * (damping * b.jac.norm_squared().max(f64::MIN_POSITIVE));
        let y = jjt.lu().solve(&DVector::from_column_slice(b.f.as_slice()))?;
        let trial = &d - b.jac.transpose() * y;
        let next = balance(terms, &trial, s);
        if next.f.norm() < b.f.norm() {
            (d, b) = (trial, next);
            damping = (damping * 0.1).max(1e-15);
        } else if damping > 1e8 {
            return None;
        } else {
            damping *= 10.0;
        }
    }
    (b.f.norm() <= tol * b.scale).then_some(d)
}

/// The least-power roller speeds that hold ω_d under creep speed `s` (see the module text).
pub fn hold(kin: &Kinematics, omega_d: &Vector3<f64>, s: f64) -> Result<Hold, Infeasibility> {
    if kin.out_of_range(omega_d) {
        return Err(Infeasibility::OutOfRange);
    }
    let r = kin.radius();
    let terms: Vec<HoldTerm> = kin
        .frictional()
        .map(|(i, c)| HoldTerm {
            contact: i,
            weight: c.weight,
            surface: c.frame.surface,
            axis: c.frame.axis,
            lateral: c.lateral_direction().map_or(0.0, |e| r * e.dot(omega_d)),
        })
        .collect();
    let tol = 1e-13;
    let mut d = restore(&terms, DVector::zeros(terms.len()), s, tol).ok_or(Infeasibility::NotFound)?;
    for _ in 0..100 {
        let (p, g, h) = power(&terms, &d, s);
        let jac = balance(&terms, &d, s).jac;
        // KKT of the quadratic model: [H Jᵀ; J 0] [Δ; λ] = [−g; 0].
        let m = terms.len();
        let mut kkt = DMatrix::zeros(m + 3, m + 3);
        for k in 0..m {
            kkt[(k, k)] = h[k].max(1e-300);
        }
        kkt.view_mut((0, m), (m, 3)).copy_from(&jac.transpose());
        kkt.view_mut((m, 0), (3, m)).copy_from(&jac);
        for k in 0..3 {
            kkt[(m + k, m + k)] = -1e-12 * jac.norm_squared().max(f64::MIN_POSITIVE);
        }
        let mut rhs = DVector::zeros(m + 3);
        rhs.rows_mut(0, m).copy_from(&(-&g));
        let Some(sol) = kkt.lu().solve(&rhs) else { break };
        let step = sol.rows(0, m).into_owned();
        if step.norm() <= 1e-12 * (1.0 + d.norm()) {
            break;
        }
        let mut t = 1.0;
        let better = loop {
            match restore(&terms, &d + &step * t, s, tol) {
                Some(next) if power(&terms, &next, s).0 < p => break Some(next),
                _ if t < 1e-6 => break None,
                _ => t *= 0.5,
            }
        };
        let Some(next) = better else { break };
        d = next;
    }
    // Drive slips far beyond the motion's own speed only approach a balance (as under dry
    // friction): no finite speeds. Then the speeds must really hold ω_d under creep.
    let bound = 1e3 * (r * omega_d.norm() + s);
    if d.iter().any(|x| x.abs() > bound) {
        return Err(Infeasibility::NotFound);
    }
    let mut speeds = kin.tangent_speeds(omega_d);
    for (k, t) in terms.iter().enumerate() {
        speeds[t.contact] -= d[k];
    }
    let held = solve(kin, &speeds, s).is_ok_and(|c| (c.omega - omega_d).norm() <= 1e-7 * omega_d.norm());
    if !held {
        return Err(Infeasibility::NotFound);
    }
    Ok(Hold { speeds, power: power(&terms, &d, s).0, least_power: false })
}
