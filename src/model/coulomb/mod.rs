//! Dry (Coulomb) friction (docs/models.md, "Coulomb"): ω = argmin Σ c_i ‖Π_i ζ_i(ω)‖, the
//! power-dissipation principle. The forward solve is a second-order cone program (clarabel):
//!
//! minimise Σ c_i t_i over (ω, t) subject to ‖(d_i, l_i)‖ ≤ t_i, where
//! d_i = −r⟨η_i, ω⟩ − v_i (drive part) and l_i = r⟨e_i, ω⟩ (lateral part, rollers only).
//!
//! The cone duals are the friction forces on the sphere, F_i = z_d e_i + z_l η_i, with
//! ‖F_i‖ ≤ c_i, = c_i and F_i = −c_i ζ_i / ‖ζ_i‖ where the contact slides, and Σ q_i × F_i = 0.
//! The inverse (the `exact` drive) is in [`hold`].

pub mod hold;

use clarabel::solver::SupportedConeT;
use nalgebra::Vector3;

use super::socp::{self, solve_linear_cone};
use super::{Equilibrium, Forward, Hold, Infeasibility, Kinematics, SlipLaw, SolveFailure};

/// A contact slower than this fraction of the speed scale (roller speeds, r‖ω‖) sticks.
pub const STICK_TOL: f64 = 1e-6;

/// Dry friction: ω = argmin Σ c_i ‖Π_i ζ_i‖.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Coulomb;

impl SlipLaw for Coulomb {
    fn forward(&self, kin: &Kinematics, v: &[f64]) -> Result<Forward, SolveFailure> {
        solve(kin, v).map(Forward::Friction)
    }

    fn hold(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility> {
        hold::hold(kin, omega_d)
    }

    fn hold_free_spin(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Option<Result<(f64, Hold), Infeasibility>> {
        Some(hold::hold_free_spin(kin, omega_d))
    }
}

/// One cone row block: which contact, and whether it has a lateral row.
struct Cone {
    contact: usize,
    lateral: bool,
}

/// Solves the Coulomb equilibrium for roller speeds `v` (one per contact).
pub fn solve(kin: &Kinematics, v: &[f64]) -> Result<Equilibrium, SolveFailure> {
    let r = kin.radius();
    let contacts = kin.contacts();
    let cones: Vec<Cone> = kin.frictional().map(|(i, c)| Cone { contact: i, lateral: c.has_lateral() }).collect();
    let n = 3 + cones.len();
    if cones.is_empty() {
        let zero = vec![Vector3::zeros(); contacts.len()];
        return Ok(Equilibrium {
            omega: Vector3::zeros(),
            forces: zero,
            sticking: vec![false; contacts.len()],
            iterations: 0,
        });
    }
    // Dense columns of A (rows: t, d, [l] per cone) and b.
    let mut columns: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    let mut b = Vec::new();
    let mut specs = Vec::new();
    for (k, cone) in cones.iter().enumerate() {
        let c = &contacts[cone.contact];
        let row = b.len();
        columns[3 + k].push((row, -1.0));
        b.push(0.0);
        for (col, x) in columns.iter_mut().zip(c.frame.axis.iter()) {
            col.push((row + 1, r * x));
        }
        b.push(-v[cone.contact]);
        if cone.lateral {
            for (col, x) in columns.iter_mut().zip(c.frame.surface.iter()) {
                col.push((row + 2, -r * x));
            }
            b.push(0.0);
        }
        specs.push(SupportedConeT::SecondOrderConeT(if cone.lateral { 3 } else { 2 }));
    }
    let mut q = vec![0.0; n];
    for (k, cone) in cones.iter().enumerate() {
        q[3 + k] = contacts[cone.contact].weight;
    }
    let sol = solve_linear_cone(&q, &columns, &b, &specs, 100)?;
    if !socp::solved(sol.status) {
        return Err(SolveFailure::Stopped(sol.status));
    }
    let mut omega = Vector3::new(sol.x[0], sol.x[1], sol.x[2]);
    // The objective is flat along undetermined directions: report the minimum-norm ω.
    for u in kin.undetermined_directions() {
        omega -= u * u.dot(&omega);
    }
    let mut forces = vec![Vector3::zeros(); contacts.len()];
    let mut row = 0;
    for cone in &cones {
        let f = &contacts[cone.contact].frame;
        let lateral = if cone.lateral { sol.z[row + 2] } else { 0.0 };
        forces[cone.contact] = f.surface * sol.z[row + 1] + f.axis * lateral;
        row += if cone.lateral { 3 } else { 2 };
    }
    let scale = v.iter().fold(r * omega.norm(), |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    let sticking = contacts
        .iter()
        .zip(v)
        .map(|(c, vi)| c.is_driven() && c.slip(&omega, *vi).norm() <= STICK_TOL * scale)
        .collect();
    Ok(Equilibrium { omega, forces, sticking, iterations: sol.iterations })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Layout, Roller};

    #[test]
    fn paper_pattern_four_under_dry_friction_keeps_full_speed() {
        // Dry friction keeps ‖V‖ = 1.000 on the paper's patterns, where least
        // squares gives 0.800, by spinning the sphere and letting a roller stick.
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        let phi = 0.0f64;
        let v = [(phi + 240f64.to_radians()).sin(), (phi + 120f64.to_radians()).sin(), phi.sin()];
        let s = solve(&kin, &v).unwrap();
        let speed = 0.1 * (s.omega.x.powi(2) + s.omega.y.powi(2)).sqrt();
        assert!((speed - 1.0).abs() < 1e-6, "speed {speed}");
        assert!(s.sticking.iter().any(|&x| x), "{:?}", s.sticking);
    }
}
