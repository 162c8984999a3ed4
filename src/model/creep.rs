//! Creep friction (DESIGN §2, regularised Coulomb): ω = argmin Σ c_i (√(‖Π_i ζ_i‖² + s²) − s)
//! with creep speed s (m/s). Smooth and strictly convex where friction acts; as s → 0 it
//! becomes `coulomb`, and for slips much smaller than s it becomes weighted least squares with
//! weights c_i / s (the paper's model). Rubber rollers creep at small slip and slide at large.
//!
//! Solved by Newton's method with an Armijo line search on the three components of ω, from the
//! least-squares ω, with a continuation in s (from the slip scale down to s, ×0.1 per stage)
//! so that each stage starts inside the region where Newton converges fast.

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::contact::ContactKind;
use crate::friction::{FrictionSolution, SolveFailure};
use crate::kinematics::Kinematics;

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
pub fn creep(kin: &Kinematics, v: &[f64], creep_speed: f64) -> Result<FrictionSolution, SolveFailure> {
    let r = kin.radius();
    let terms: Vec<Term> = kin
        .frictional()
        .map(|(i, c)| Term {
            contact: i,
            weight: c.weight,
            drive: -c.frame.axis * r,
            lateral: (c.kind == ContactKind::Roller).then(|| c.frame.surface * r),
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
            if g.norm() <= 1e-13 * weights * r {
                break;
            }
            iterations += 1;
            let step = newton_step(&h, &g, free);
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
        return Err(SolveFailure { status: "creep Newton iteration diverged".into() });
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
    Ok(FrictionSolution { omega: w, forces, sticking, iterations })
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
