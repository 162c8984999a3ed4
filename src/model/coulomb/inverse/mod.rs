//! The fast dry inverse (docs/models.md, "`exact` under Coulomb"): the least-power roller
//! speeds that hold ω_d under dry friction, by Newton's method on the optimality conditions
//! (`kkt`) instead of a cone program, warm-started along a sweep from the previous
//! heading's forces and multiplier.
//!
//! Every answer is checked twice: its forces pass the tests of the convex relaxation (so it
//! dissipates least), and the forward active-set solve at its speeds returns ω_d. A command
//! Newton does not settle is handed to the cone-program inverse ([`super::hold`]), which is
//! also the tests' oracle; one whose multiplier runs off along a direction the relaxation's
//! torque bound ([`bound`]) proves infeasible is reported as such without it.

pub mod bound;
mod free_spin;
mod kkt;
mod scan;

pub use free_spin::hold_free_spin;

use nalgebra::Vector3;

use super::hold as cone_hold;
use crate::model::{Hold, Infeasibility, Kinematics};
use kkt::{Miss, Piece, Term};

/// The settings of the fast inverse, with their defaults ([`Settings::default`]); a value
/// built by hand must pass [`Settings::validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Newton stops when the residual of the conditions is below this times Σ c_i.
    pub tol: f64,
    /// Slack of the optimality tests (radial, rim, bound), relative to Σ c_i.
    pub test_tol: f64,
    /// Newton iterations per active set.
    pub max_iter: u32,
    /// Active sets tried (moves of sticking contacts between disc and rim) per start.
    pub max_moves: u32,
    /// A sliding angle with sin α below this counts as unbounded speeds (drive slip over
    /// 1/min_sine times the lateral slip).
    pub min_sine: f64,
    /// The forward solve at the answer's speeds must return ω_d to this, relative to ‖ω_d‖.
    pub hold_tol: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { tol: 1e-13, test_tol: 1e-10, max_iter: 40, max_moves: 6, min_sine: 6.7e-4, hold_tol: 1e-8 }
    }
}

/// A [`Settings`] field out of its range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("dry inverse setting {field} = {value} is out of range")]
pub struct InvalidSettings {
    /// The field's name.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
}

impl Settings {
    /// Checks every field: tolerances finite and in (0, 1), counts ≥ 1.
    pub fn validate(&self) -> Result<(), InvalidSettings> {
        let unit = |field, value: f64| {
            if value.is_finite() && value > 0.0 && value < 1.0 { Ok(()) } else { Err(InvalidSettings { field, value }) }
        };
        unit("tol", self.tol)?;
        unit("test_tol", self.test_tol)?;
        unit("min_sine", self.min_sine)?;
        unit("hold_tol", self.hold_tol)?;
        for (field, n) in [("max_iter", self.max_iter), ("max_moves", self.max_moves)] {
            if n == 0 {
                return Err(InvalidSettings { field, value: 0.0 });
            }
        }
        Ok(())
    }
}

/// What one fast inverse leaves for the next command of a sweep: the sliding angles, the
/// sticking forces and the multiplier of its answer, by contact.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HoldWarm {
    pieces: Vec<(usize, Piece)>,
    lambda: Vector3<f64>,
}

/// Lateral slips below this fraction of r‖ω_d‖ count as zero (the roller may stick), as in
/// the cone-program inverse.
const LATERAL_TOL: f64 = 1e-9;

/// The least-power speeds that hold ω_d (see the module text), from a cold start.
pub fn hold(kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility> {
    hold_warm(kin, omega_d, &mut HoldWarm::default())
}

/// [`hold`] warm-started from `warm`, which it replaces by the answer's forces.
pub fn hold_warm(kin: &Kinematics, omega_d: &Vector3<f64>, warm: &mut HoldWarm) -> Result<Hold, Infeasibility> {
    match fast(kin, omega_d, warm, &Settings::default()) {
        Fast::Held(h) => Ok(h),
        Fast::Proven => Err(Infeasibility::Unbalanced),
        Fast::NotFound => Err(Infeasibility::NotFound),
        Fast::Unsettled => cone_hold::hold(kin, omega_d),
    }
}

/// The outcome of the Newton path alone.
pub(crate) enum Fast {
    /// Certified least-power speeds.
    Held(Hold),
    /// The torque bound proves that no speeds exist.
    Proven,
    /// The scan, complete for these contacts, finds no balance, and the relaxation proves
    /// nothing.
    NotFound,
    /// Neither: the cone program decides.
    Unsettled,
}

/// The Newton path: starts from `warm` (when it fits this command) and from the tangent
/// forces (pure lateral, α = π/2).
pub(crate) fn fast(kin: &Kinematics, omega_d: &Vector3<f64>, warm: &mut HoldWarm, set: &Settings) -> Fast {
    if kin.out_of_range(omega_d) {
        return Fast::Unsettled;
    }
    let scale = kin.radius() * omega_d.norm();
    let cold = terms(kin, omega_d, scale);
    if cold.is_empty() || !cold.iter().any(|t| matches!(t.piece, Piece::Arc { .. })) {
        return Fast::Unsettled;
    }
    if let Some(found) = scan::least(&cold) {
        return polished(kin, omega_d, found, set);
    }
    if scan::covers(&cold) {
        // The scan is complete for these contacts: no balance on the circles.
        return match bound::certificate(kin, omega_d, &[]) {
            Some(_) => Fast::Proven,
            None => Fast::NotFound,
        };
    }
    let mut last = Vector3::zeros();
    for (start, lambda) in starts(&cold, warm) {
        match kkt::solve(start, lambda, set) {
            Ok(root) => {
                if let Some(h) = certified(kin, omega_d, &root.terms, root.proven, set) {
                    warm.pieces = root.terms.iter().map(|t| (t.contact, t.piece)).collect();
                    warm.lambda = root.lambda;
                    return Fast::Held(h);
                }
            }
            Err(Miss::NoRoot(l)) => last = l,
            Err(Miss::NotOptimal) => {}
        }
    }
    warm.pieces.clear();
    if last.norm() > 0.0 && bound::proves(&cold, &last.normalize()).is_some() {
        return Fast::Proven;
    }
    Fast::Unsettled
}

/// The scan's least-power balance polished by Newton (which also gives the multiplier of the
/// radial tests), certified by the forward solve.
fn polished(kin: &Kinematics, omega_d: &Vector3<f64>, found: Vec<Term>, set: &Settings) -> Fast {
    let power = |ts: &[Term]| ts.iter().map(Term::power).sum::<f64>();
    let (terms, proven) = match kkt::solve(found.clone(), Vector3::zeros(), set) {
        Ok(root) if power(&root.terms) <= power(&found) * (1.0 + 1e-12) => (root.terms, root.proven),
        _ => (found, false),
    };
    match certified(kin, omega_d, &terms, proven, set) {
        Some(h) => Fast::Held(h),
        None => Fast::Unsettled,
    }
}

/// The frictional contacts at ω_d, each with its piece at the tangent start.
fn terms(kin: &Kinematics, omega_d: &Vector3<f64>, scale: f64) -> Vec<Term> {
    let r = kin.radius();
    kin.frictional()
        .map(|(i, c)| {
            let lateral = r * c.frame.surface.dot(omega_d);
            let piece = match () {
                _ if !c.has_lateral() => Piece::Omni { a: 0.0 },
                _ if lateral.abs() <= LATERAL_TOL * scale => Piece::Disc { a: 0.0, b: 0.0 },
                _ => Piece::Arc { s: lateral.signum(), w: lateral.abs() / scale, alpha: std::f64::consts::FRAC_PI_2 },
            };
            Term { contact: i, c: c.weight, e: c.frame.surface, axis: c.frame.axis, piece }
        })
        .collect()
}

/// The starts: the warm one where its contacts and kinds match, then the tangent one.
fn starts(cold: &[Term], warm: &HoldWarm) -> Vec<(Vec<Term>, Vector3<f64>)> {
    let mut out = Vec::with_capacity(2);
    let fits = warm.pieces.len() == cold.len()
        && cold.iter().zip(&warm.pieces).all(|(t, (i, p))| *i == t.contact && same_kind(&t.piece, p));
    if fits {
        let mut start = cold.to_vec();
        for (t, (_, p)) in start.iter_mut().zip(&warm.pieces) {
            t.piece = match (t.piece, *p) {
                (Piece::Arc { s, w, .. }, Piece::Arc { alpha, .. }) => Piece::Arc { s, w, alpha },
                (_, p) => p,
            };
        }
        out.push((start, warm.lambda));
    }
    out.push((cold.to_vec(), Vector3::zeros()));
    out
}

/// Same contact role at ω_d: sliding with the same sign, or sticking of the same kind.
fn same_kind(now: &Piece, before: &Piece) -> bool {
    match (now, before) {
        (Piece::Arc { s, .. }, Piece::Arc { s: s0, .. }) => s == s0,
        (Piece::Disc { .. }, Piece::Disc { .. } | Piece::Rim { .. }) => true,
        (Piece::Omni { .. }, Piece::Omni { .. } | Piece::Bound { .. }) => true,
        _ => false,
    }
}

/// The speeds of a root, v_i = −r⟨A_i, ω_d⟩ − l_i a_i / b_i for sliding rollers, when the
/// forward solve at them returns ω_d; with the dissipation at ω_d.
fn certified(kin: &Kinematics, omega_d: &Vector3<f64>, terms: &[Term], proven: bool, set: &Settings) -> Option<Hold> {
    let r = kin.radius();
    let mut speeds = kin.tangent_speeds(omega_d);
    for t in terms {
        if let Piece::Arc { .. } = t.piece {
            let lateral = r * t.e.dot(omega_d);
            let (a, b) = t.force();
            speeds[t.contact] -= lateral * a / b;
        }
    }
    if !speeds.iter().all(|v| v.is_finite()) {
        return None;
    }
    let omega = super::solve(kin, &speeds).ok()?.omega;
    if (omega - omega_d).norm() > set.hold_tol * omega_d.norm() {
        return None;
    }
    let power = kin.contacts().iter().zip(&speeds).map(|(c, v)| c.weight * c.slip(omega_d, *v).norm()).sum();
    Some(Hold { speeds, power, least_power: proven })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Layout, Roller};
    use rand::{Rng, SeedableRng, rngs::StdRng};

    fn random_layout(rng: &mut StdRng, n: usize) -> Layout {
        let rollers = (0..n)
            .map(|_| {
                Roller::new(rng.random_range(-3.1..3.1), rng.random_range(-1.2..1.2), rng.random_range(-3.1..3.1))
                    .with_weight(rng.random_range(0.2..3.0))
            })
            .collect();
        Layout::new(0.1, rollers)
    }

    #[test]
    fn newton_agrees_with_the_cone_program_where_both_answer() {
        let mut rng = StdRng::seed_from_u64(7);
        let (mut unproven, mut scan_none) = (0, 0);
        let (mut fast_only, mut worse, mut fast_ok, mut cone_ok, mut proven, mut unsettled, mut both_infeasible) =
            (0, 0, 0, 0, 0, 0, 0);
        for k in 0..400 {
            let layout = random_layout(&mut rng, 3 + k % 2);
            let kin = Kinematics::new(&layout);
            let h: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let omega_d = Vector3::new(-h.sin(), h.cos(), rng.random_range(-5.0..5.0)) * 10.0;
            let oracle = cone_hold::hold(&kin, &omega_d);
            match fast(&kin, &omega_d, &mut HoldWarm::default(), &Settings::default()) {
                Fast::Held(f) => {
                    fast_ok += 1;
                    assert_ne!(
                        oracle,
                        Err(Infeasibility::Unbalanced),
                        "layout {k}: held where the relaxation is infeasible"
                    );
                    let Ok(o) = oracle else {
                        fast_only += 1;
                        continue;
                    };
                    if f.power > o.power * (1.0 + 1e-7) + 1e-12 {
                        worse += 1;
                    }
                    if o.least_power {
                        assert!((f.power - o.power).abs() <= 1e-6 * o.power, "{} {}", f.power, o.power);
                    }
                }
                Fast::NotFound => {
                    scan_none += 1;
                    if oracle.is_ok() {
                        cone_ok += 1;
                    }
                }
                Fast::Proven => {
                    proven += 1;
                    assert_eq!(oracle, Err(Infeasibility::Unbalanced), "layout {k}");
                }
                Fast::Unsettled => {
                    unsettled += 1;
                    if oracle == Err(Infeasibility::Unbalanced) {
                        unproven += 1;
                    }
                    if oracle.is_ok() {
                        cone_ok += 1;
                    } else {
                        both_infeasible += 1;
                    }
                }
            }
        }
        let counts = format!(
            "scan none {scan_none}, fast only {fast_only}, worse {worse}; fast {fast_ok} proven {proven} unsettled {unsettled} (cone ok {cone_ok}, cone infeasible {both_infeasible}, unbalanced {unproven})"
        );
        assert!(cone_ok <= 2, "the scan missed {cone_ok} commands the cone program holds: {counts}");
        assert!(worse <= 2, "{worse} answers dissipate more than the cone program's: {counts}");
    }
}

#[cfg(test)]
mod free_spin_tests {
    use super::*;
    use crate::geometry::{Layout, Roller};
    use rand::{Rng, SeedableRng, rngs::StdRng};

    #[test]
    fn free_spin_dissipates_no_more_than_the_cone_programs() {
        let mut rng = StdRng::seed_from_u64(11);
        let mut held = 0;
        for k in 0..120 {
            let rollers = (0..3)
                .map(|_| {
                    Roller::new(rng.random_range(-3.1..3.1), rng.random_range(-1.2..1.2), rng.random_range(-3.1..3.1))
                        .with_weight(rng.random_range(0.2..3.0))
                })
                .collect();
            let kin = Kinematics::new(&Layout::new(0.1, rollers));
            let h: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let omega_d = Vector3::new(-h.sin(), h.cos(), 0.0) * 10.0;
            let oracle = cone_hold::hold_free_spin(&kin, &omega_d);
            let fast = hold_free_spin(&kin, &omega_d);
            if let Ok((_, o)) = &oracle {
                let (_, f) = fast.as_ref().unwrap_or_else(|e| panic!("layout {k}: {e:?} where the oracle holds"));
                assert!(f.power <= o.power * (1.0 + 1e-6) + 1e-12, "layout {k}: {} > {}", f.power, o.power);
                held += 1;
            }
        }
        assert!(held > 30, "{held}");
    }
}
