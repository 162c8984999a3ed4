//! Dry (Coulomb) friction (DESIGN §2): ω = argmin Σ c_i ‖Π_i ζ_i(ω)‖, the power-dissipation
//! principle. Solved as a second-order cone program with clarabel:
//!
//! minimise Σ c_i t_i over (ω, t) subject to ‖(d_i, l_i)‖ ≤ t_i, where
//! d_i = −r⟨η_i, ω⟩ − v_i (drive part) and l_i = r⟨e_i, ω⟩ (lateral part, rollers only).
//!
//! The cone duals are the friction forces on the sphere, F_i = z_d e_i + z_l η_i, with
//! ‖F_i‖ ≤ c_i, = c_i and F_i = −c_i ζ_i / ‖ζ_i‖ where the contact slides, and Σ q_i × F_i = 0.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::Vector3;

use crate::contact::ContactKind;
use crate::kinematics::Kinematics;

/// A contact slower than this fraction of the speed scale (roller speeds, r‖ω‖) sticks.
pub const STICK_TOL: f64 = 1e-6;

/// The friction equilibrium (dry or creep) for one set of roller speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionSolution {
    /// Sphere angular velocity (rad/s).
    pub omega: Vector3<f64>,
    /// Friction force on the sphere at each contact (N for weights μN in N); 0 for supports.
    pub forces: Vec<Vector3<f64>>,
    /// True where the contact sticks (‖Π_i ζ_i‖ at solver-noise level).
    pub sticking: Vec<bool>,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// The solver did not reach an optimum: its status, for the user.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SolveFailure {
    /// Clarabel's status, e.g. `MaxIterations` or `NumericalError`.
    pub status: String,
}

impl std::fmt::Display for SolveFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the Coulomb friction solve (clarabel) stopped with status {}", self.status)
    }
}

impl std::error::Error for SolveFailure {}

/// One cone row block: which contact, and whether it has a lateral row.
struct Cone {
    contact: usize,
    lateral: bool,
}

/// Solves the Coulomb equilibrium for roller speeds `v` (one per contact).
pub fn coulomb(kin: &Kinematics, v: &[f64]) -> Result<FrictionSolution, SolveFailure> {
    let r = kin.radius();
    let contacts = kin.contacts();
    let cones: Vec<Cone> =
        kin.frictional().map(|(i, c)| Cone { contact: i, lateral: c.kind == ContactKind::Roller }).collect();
    let n = 3 + cones.len();
    if cones.is_empty() {
        let zero = vec![Vector3::zeros(); contacts.len()];
        return Ok(FrictionSolution {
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
    let a = csc(b.len(), &columns);
    let p = CscMatrix::zeros((n, n));
    let mut q = vec![0.0; n];
    for (k, cone) in cones.iter().enumerate() {
        q[3 + k] = contacts[cone.contact].weight;
    }
    let settings = precise_settings(100);
    let mut solver =
        DefaultSolver::new(&p, &q, &a, &b, &specs, settings).map_err(|e| SolveFailure { status: format!("{e:?}") })?;
    solver.solve();
    let sol = &solver.solution;
    if !matches!(sol.status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(SolveFailure { status: format!("{:?}", sol.status) });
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
        .map(|(c, vi)| c.kind != ContactKind::Support && c.slip(&omega, *vi).norm() <= STICK_TOL * scale)
        .collect();
    Ok(FrictionSolution { omega, forces, sticking, iterations: sol.iterations })
}

/// Clarabel settings at 1e-12 tolerances (the speed error on the paper's dry case fell from
/// 2e-5 to 7.5e-8 against the defaults), quiet, at most `max_iter` iterations.
pub(crate) fn precise_settings(max_iter: u32) -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        tol_ktratio: 1e-10,
        max_iter,
        ..DefaultSettings::default()
    }
}

/// A CSC matrix from sparse columns of (row, value), rows ascending within a column.
pub(crate) fn csc(rows: usize, columns: &[Vec<(usize, f64)>]) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for col in columns {
        for &(r, x) in col {
            rowval.push(r);
            nzval.push(x);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, columns.len(), colptr, rowval, nzval)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Layout, Roller};

    #[test]
    fn paper_pattern_four_under_dry_friction_keeps_full_speed() {
        // DESIGN §2: dry friction keeps ‖V‖ = 1.000 on the paper's patterns, where least
        // squares gives 0.800, by spinning the sphere and letting a roller stick.
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        let phi = 0.0f64;
        let v = [(phi + 240f64.to_radians()).sin(), (phi + 120f64.to_radians()).sin(), phi.sin()];
        let s = coulomb(&kin, &v).unwrap();
        let speed = 0.1 * (s.omega.x.powi(2) + s.omega.y.powi(2)).sqrt();
        assert!((speed - 1.0).abs() < 1e-6, "speed {speed}");
        assert!(s.sticking.iter().any(|&x| x), "{:?}", s.sticking);
    }
}
