//! Exact drive under creep friction (DESIGN §3 under the creep law of [`crate::creep`]): the
//! roller speeds of least creep power Σ c_i (ρ_i − s) for which ω_d is the creep equilibrium.
//!
//! At ω_d each contact's lateral slip l_i is fixed and its drive slip d_i = −r⟨η_i, ω_d⟩ − v_i
//! is free. ω_d is the equilibrium exactly when F(d) = Σ c_i (l_i e_i − d_i η_i) / ρ_i = 0 with
//! ρ_i = √(d_i² + l_i² + s²) (the gradient of the creep power in ω). Smooth, so: a damped
//! Gauss–Newton step to F = 0 from the tangent speeds (d = 0), then sequential quadratic steps
//! on the power along F = 0, each followed by a return to F = 0. Drive slips over 1000 times
//! the motion's speed count as unbounded, and the speeds must hold ω_d in a forward creep
//! solve (to 1e-7), or the command is reported as not found. The result is a local
//! minimum of the power (`least_power` is false: not proven global).

use nalgebra::{DMatrix, DVector, Vector3};

use crate::contact::ContactKind;
use crate::creep::creep;
use crate::drive::tangent_speeds;
use crate::dry_drive::{DryDrive, Infeasibility, out_of_range};
use crate::kinematics::Kinematics;

/// One frictional contact at ω_d.
struct Term {
    contact: usize,
    weight: f64,
    surface: Vector3<f64>,
    axis: Vector3<f64>,
    lateral: f64,
}

/// F(d) and its 3×m Jacobian.
fn balance(terms: &[Term], d: &DVector<f64>, s: f64) -> (Vector3<f64>, DMatrix<f64>) {
    let mut f = Vector3::zeros();
    let mut jac = DMatrix::zeros(3, terms.len());
    for (k, t) in terms.iter().enumerate() {
        let rho = (d[k] * d[k] + t.lateral * t.lateral + s * s).sqrt();
        let dir = t.surface * t.lateral - t.axis * d[k];
        f += dir * (t.weight / rho);
        // ∂/∂d [(l e − d η)/ρ] = −η/ρ − (l e − d η) d/ρ³.
        let col = (-t.axis / rho - dir * (d[k] / rho.powi(3))) * t.weight;
        jac.set_column(k, &DVector::from_column_slice(col.as_slice()));
    }
    (f, jac)
}

/// Σ c (ρ − s), its gradient c d/ρ and the diagonal of its Hessian c (l² + s²)/ρ³.
fn power(terms: &[Term], d: &DVector<f64>, s: f64) -> (f64, DVector<f64>, DVector<f64>) {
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

/// Minimum-norm damped Gauss–Newton to F(d) = 0; `None` if it stalls.
fn restore(terms: &[Term], mut d: DVector<f64>, s: f64, tol: f64) -> Option<DVector<f64>> {
    let (mut f, mut jac) = balance(terms, &d, s);
    let mut damping = 1e-12;
    for _ in 0..200 {
        if f.norm() <= tol {
            return Some(d);
        }
        let jjt =
            &jac * jac.transpose() + DMatrix::identity(3, 3) * (damping * jac.norm_squared().max(f64::MIN_POSITIVE));
        let y = jjt.lu().solve(&DVector::from_column_slice(f.as_slice()))?;
        let trial = &d - jac.transpose() * y;
        let (f2, j2) = balance(terms, &trial, s);
        if f2.norm() < f.norm() {
            (d, f, jac) = (trial, f2, j2);
            damping = (damping * 0.1).max(1e-15);
        } else if damping > 1e8 {
            return None;
        } else {
            damping *= 10.0;
        }
    }
    (f.norm() <= tol).then_some(d)
}

/// The least-power roller speeds that hold ω_d under creep speed `s` (see the module text).
pub fn creep_exact(kin: &Kinematics, omega_d: &Vector3<f64>, s: f64) -> Result<DryDrive, Infeasibility> {
    if out_of_range(kin, omega_d) {
        return Err(Infeasibility::OutOfRange);
    }
    let r = kin.radius();
    let terms: Vec<Term> = kin
        .frictional()
        .map(|(i, c)| Term {
            contact: i,
            weight: c.weight,
            surface: c.frame.surface,
            axis: c.frame.axis,
            lateral: if c.kind == ContactKind::Roller { r * c.frame.surface.dot(omega_d) } else { 0.0 },
        })
        .collect();
    let weights: f64 = terms.iter().map(|t| t.weight).sum();
    let tol = 1e-13 * weights.max(f64::MIN_POSITIVE);
    let mut d = restore(&terms, DVector::zeros(terms.len()), s, tol).ok_or(Infeasibility::NotFound)?;
    for _ in 0..100 {
        let (p, g, h) = power(&terms, &d, s);
        let (_, jac) = balance(&terms, &d, s);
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
    let mut speeds = tangent_speeds(kin, omega_d);
    for (k, t) in terms.iter().enumerate() {
        speeds[t.contact] -= d[k];
    }
    let held = creep(kin, &speeds, s).is_ok_and(|c| (c.omega - omega_d).norm() <= 1e-7 * omega_d.norm());
    if !held {
        return Err(Infeasibility::NotFound);
    }
    Ok(DryDrive { speeds, power: power(&terms, &d, s).0, least_power: false })
}
