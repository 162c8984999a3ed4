//! Dependent sticking rows: the sticking forces are not unique, so look for forces inside
//! their discs, and failing that descend along the steepest descent direction.

use nalgebra::{Matrix2, Matrix3, Vector3};

use super::Solver;
use super::span::spd_solve;

impl Solver<'_> {
    /// With dependent sticking rows the forces are not unique: looks for forces in their
    /// discs among λ + N y (N a basis of the null space of λ ↦ Σ J_iᵀ λ_i) by Newton on
    /// Σ (‖λ_i‖/c_i)^{2q}, q = 4, 16, 64 (ever closer to the largest ratio). Allocates (rare).
    pub(super) fn redistribute(&mut self) -> bool {
        // Stacked rows: entry k of λ belongs to term owner[k], component comp[k].
        let mut owner = Vec::new();
        let mut comp = Vec::new();
        for (i, t) in self.terms.iter().enumerate().filter(|(_, t)| t.stick) {
            for j in 0..t.rows().1 {
                owner.push(i);
                comp.push(j);
            }
        }
        let m = owner.len();
        let row = |k: usize| {
            let t = &self.terms[owner[k]];
            if comp[k] == 0 { t.a } else { t.b }
        };
        // Orthonormal basis of the range of Aᵀ (A = [rows as columns], 3×m), then its complement.
        let mut basis: Vec<Vec<f64>> = Vec::new();
        let add = |basis: &mut Vec<Vec<f64>>, mut x: Vec<f64>| {
            for _ in 0..2 {
                for b in basis.iter() {
                    let d: f64 = b.iter().zip(&x).map(|(p, q)| p * q).sum();
                    x.iter_mut().zip(b).for_each(|(q, p)| *q -= d * p);
                }
            }
            let n = x.iter().map(|q| q * q).sum::<f64>().sqrt();
            if n > 1e-9 {
                basis.push(x.into_iter().map(|q| q / n).collect());
                true
            } else {
                false
            }
        };
        for axis in 0..3 {
            add(&mut basis, (0..m).map(|k| row(k)[axis]).collect());
        }
        let range = basis.len();
        for k in 0..m {
            let mut e = vec![0.0; m];
            e[k] = 1.0;
            add(&mut basis, e);
        }
        let null = &basis[range..];
        let p = null.len();
        if p == 0 {
            return false;
        }
        let lambda0: Vec<f64> = (0..m).map(|k| self.terms[owner[k]].lambda[comp[k]]).collect();
        let lambda_at = |y: &nalgebra::DVector<f64>| -> Vec<f64> {
            (0..m).map(|k| lambda0[k] + (0..p).map(|j| null[j][k] * y[j]).sum::<f64>()).collect()
        };
        // Ratios ‖λ_i‖²/c_i² per term, from the stacked λ.
        let ratios = |l: &[f64]| {
            let mut s = vec![0.0; self.terms.len()];
            for k in 0..m {
                s[owner[k]] += l[k] * l[k];
            }
            for (i, t) in self.terms.iter().enumerate() {
                s[i] /= t.c * t.c;
            }
            s
        };
        let worst = |l: &[f64]| {
            let s = ratios(l);
            self.terms.iter().enumerate().filter(|(_, t)| t.stick).map(|(i, _)| s[i]).fold(0.0, f64::max)
        };
        let mut y = nalgebra::DVector::zeros(p);
        for q in [4i32, 16, 64] {
            let qf = f64::from(q);
            let phi = |y: &nalgebra::DVector<f64>| ratios(&lambda_at(y)).iter().map(|s| s.powi(q)).sum::<f64>();
            for _ in 0..50 {
                let l = lambda_at(&y);
                if worst(&l) <= 1.0 - 1e-12 {
                    for (k, x) in l.iter().enumerate() {
                        self.terms[owner[k]].lambda[comp[k]] = *x;
                    }
                    return true;
                }
                let s = ratios(&l);
                // ∇s_i = 2 N_iᵀ λ_i / c_i², ∇²s_i = 2 N_iᵀ N_i / c_i².
                let mut grad = nalgebra::DVector::zeros(p);
                let mut hess = nalgebra::DMatrix::zeros(p, p);
                for (i, t) in self.terms.iter().enumerate().filter(|(_, t)| t.stick) {
                    let ks: Vec<usize> = (0..m).filter(|&k| owner[k] == i).collect();
                    let c2 = t.c * t.c;
                    let mut gs = nalgebra::DVector::zeros(p);
                    let mut hs = nalgebra::DMatrix::zeros(p, p);
                    for &k in &ks {
                        for a in 0..p {
                            gs[a] += 2.0 * null[a][k] * l[k] / c2;
                            for b in 0..p {
                                hs[(a, b)] += 2.0 * null[a][k] * null[b][k] / c2;
                            }
                        }
                    }
                    let si = s[i].max(1e-300);
                    grad += &gs * (qf * si.powi(q - 1));
                    hess += hs * (qf * si.powi(q - 1)) + &gs * gs.transpose() * (qf * (qf - 1.0) * si.powi(q - 2));
                }
                let scale = hess.trace().max(f64::MIN_POSITIVE);
                for a in 0..p {
                    hess[(a, a)] += 1e-14 * scale;
                }
                let Some(step) = hess.cholesky().map(|c| c.solve(&(-&grad))) else {
                    break;
                };
                let f0 = phi(&y);
                let mut t = 1.0;
                while t > 1e-12 && phi(&(&y + &step * t)) > f0 {
                    t *= 0.5;
                }
                if t <= 1e-12 {
                    break;
                }
                y += &step * t;
            }
        }
        false
    }

    /// The steepest descent direction at u when the sticking forces cannot balance ∇:
    /// d = argmin ⟨∇, d⟩ + Σ_S c_i ‖J_i d‖ + ½‖d‖² (= −the minimum-norm subgradient), by
    /// Newton on the smoothed sum √(‖J_i d‖² + μ²), μ → 0 (a 3×3 strongly convex problem).
    pub(super) fn steepest_descent(&self, g: &Vector3<f64>) -> Vector3<f64> {
        let phi = |d: &Vector3<f64>, mu: f64| {
            let smooth: f64 =
                self.terms.iter().filter(|t| t.stick).map(|t| t.c * (t.apply(d).norm_squared() + mu * mu).sqrt()).sum();
            g.dot(d) + 0.5 * d.norm_squared() + smooth
        };
        let mut d = -g;
        let mut mu = 1e-2 * (g.norm() + self.csum);
        for _ in 0..10 {
            for _ in 0..30 {
                let (mut grad, mut hess) = (g + d, Matrix3::identity());
                for t in self.terms.iter().filter(|t| t.stick) {
                    let x = t.apply(&d);
                    let rho = (x.norm_squared() + mu * mu).sqrt();
                    grad += t.transpose(&x) * (t.c / rho);
                    let m = (Matrix2::identity() - x * x.transpose() / (rho * rho)) * (t.c / rho);
                    let (rows, n) = t.rows();
                    for a in 0..n {
                        for b in 0..n {
                            hess += rows[a] * rows[b].transpose() * m[(a, b)];
                        }
                    }
                }
                let Some(step) = spd_solve(&hess, &(-grad)) else {
                    break;
                };
                let f0 = phi(&d, mu);
                let mut s = 1.0;
                while s > 1e-10 && phi(&(d + step * s), mu) > f0 {
                    s *= 0.5;
                }
                d += step * s;
                if step.norm() * s <= 1e-13 * (d.norm() + mu) {
                    break;
                }
            }
            mu *= 0.1;
        }
        d
    }
}
