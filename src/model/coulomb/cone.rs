//! The interior-point forward solve of dry friction: the second-order cone program
//!
//! minimise Σ c_i t_i over (ω, t) subject to ‖(d_i, l_i)‖ ≤ t_i, where
//! d_i = −r⟨η_i, ω⟩ − v_i (drive part) and l_i = r⟨e_i, ω⟩ (lateral part, rollers only),
//!
//! solved by clarabel. The cone duals are the friction forces on the sphere,
//! F_i = z_d e_i + z_l η_i. The fallback of the active-set solver, and its oracle in the tests.

use clarabel::solver::SupportedConeT;
use nalgebra::Vector3;

use super::STICK_TOL;
use crate::model::socp::{self, solve_linear_cone};
use crate::model::{Equilibrium, Kinematics, SolveFailure};

/// One cone row block: which contact, and whether it has a lateral row.
struct Cone {
    contact: usize,
    lateral: bool,
}

/// The Coulomb equilibrium for roller speeds `v` (one per contact) by the cone program.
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
