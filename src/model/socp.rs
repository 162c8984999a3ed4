//! The clarabel plumbing shared by the Coulomb forward solve and the dry inverse: precise
//! settings, sparse columns, and one call that runs a cone program.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::SolveFailure;

/// A solved cone program: primal x, cone duals z, iterations.
pub struct ConeSolution {
    /// Primal variables.
    pub x: Vec<f64>,
    /// Dual variables of the cone rows.
    pub z: Vec<f64>,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Clarabel's status (solved, infeasible, …).
    pub status: SolverStatus,
}

/// Minimises qᵀx subject to b − A x ∈ cones (A given by sparse `columns`), at the precise
/// settings with at most `max_iter` iterations. Any status is returned; a refused problem is
/// an error.
pub fn solve_linear_cone(
    q: &[f64],
    columns: &[Vec<(usize, f64)>],
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    max_iter: u32,
) -> Result<ConeSolution, SolveFailure> {
    let n = q.len();
    let a = csc(b.len(), columns);
    let p = CscMatrix::zeros((n, n));
    let mut solver = DefaultSolver::new(&p, q, &a, b, cones, precise_settings(max_iter))
        .map_err(|e| SolveFailure::Rejected(e.to_string()))?;
    solver.solve();
    let sol = &solver.solution;
    Ok(ConeSolution { x: sol.x.clone(), z: sol.z.clone(), iterations: sol.iterations, status: sol.status })
}

/// True for the statuses that carry an optimum.
pub fn solved(status: SolverStatus) -> bool {
    matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved)
}

/// Clarabel settings at 1e-12 tolerances (the speed error on the paper's dry case fell from
/// 2e-5 to 7.5e-8 against the defaults), quiet, at most `max_iter` iterations.
fn precise_settings(max_iter: u32) -> DefaultSettings<f64> {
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
fn csc(rows: usize, columns: &[Vec<(usize, f64)>]) -> CscMatrix<f64> {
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
