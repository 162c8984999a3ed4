//! Dry (Coulomb) friction (docs/models.md, "Coulomb"): ω = argmin Σ c_i ‖Π_i ζ_i(ω)‖, the
//! power-dissipation principle.
//!
//! The forward solve is an active-set Newton method on the three components of ω
//! ([`active_set`]), warm-started in a sweep from the previous command's sticking set, whose
//! every answer is checked against the optimality conditions ([`certificate`]): sliding
//! contacts carry c_i along −ζ_i/‖ζ_i‖, sticking ones a force inside their disc, and the net
//! friction torque Σ q_i × F_i is zero. An answer that fails is replaced by the second-order
//! cone program ([`cone`], clarabel), and counted. The inverse (the `exact` drive) is in
//! [`hold`]. `track` follows the equilibrium along the headings of a circle of wanted
//! motions, one warm-started certified solve per heading (what the evaluator's metrics over
//! every heading under dry friction take their samples from).

pub mod active_set;
pub mod certificate;
pub mod cone;
pub mod hold;
pub mod inverse;
pub(crate) mod track;

use nalgebra::Vector3;

use super::{Equilibrium, Forward, Hold, Infeasibility, Kinematics, SlipLaw, SolveFailure, WarmStart};

/// A contact slower than this fraction of the speed scale (roller speeds, r‖ω‖) sticks.
pub const STICK_TOL: f64 = 1e-6;

/// Dry friction: ω = argmin Σ c_i ‖Π_i ζ_i‖.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Coulomb;

impl SlipLaw for Coulomb {
    fn forward(&self, kin: &Kinematics, v: &[f64]) -> Result<Forward, SolveFailure> {
        solve(kin, v).map(Forward::Friction)
    }

    fn forward_warm(&self, kin: &Kinematics, v: &[f64], warm: &mut WarmStart) -> Result<Forward, SolveFailure> {
        solve_warm(kin, v, warm).map(Forward::Friction)
    }

    fn hold(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility> {
        inverse::hold(kin, omega_d)
    }

    fn hold_free_spin(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Option<Result<(f64, Hold), Infeasibility>> {
        Some(hold::hold_free_spin(kin, omega_d))
    }
}

/// The Coulomb equilibrium for roller speeds `v` (one per contact), from a cold start: the
/// active-set answer when it is certified, else the cone program's.
pub fn solve(kin: &Kinematics, v: &[f64]) -> Result<Equilibrium, SolveFailure> {
    solve_warm(kin, v, &mut WarmStart::default())
}

/// [`solve`] warm-started from `warm`'s sticking set and ω, which it replaces by the answer's;
/// a fallback to the cone program adds one to `warm.fallbacks`.
pub fn solve_warm(kin: &Kinematics, v: &[f64], warm: &mut WarmStart) -> Result<Equilibrium, SolveFailure> {
    let e = match active_set::solve_from(kin, v, &mut warm.active, warm.omega.as_slice()) {
        Ok(e) => e,
        Err(_) => {
            warm.fallbacks += 1;
            let e = cone::solve(kin, v)?;
            warm.active.clone_from(&e.sticking);
            e
        }
    };
    warm.omega = Some(e.omega);
    Ok(e)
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
