//! The slip laws (docs/models.md): how the friction at every contact fixes the sphere's
//! rotation from the roller speeds (forward), and which roller speeds make it turn as wanted
//! (inverse, the `exact` drive policy).
//!
//! One file per law behind the [`SlipLaw`] trait, and a closed enum, [`SlipModel`], that
//! dispatches to them: [`least_squares`] (the paper's viscous law; it also builds the layout
//! matrix K and the linear fast path every sweep under it takes), [`coulomb`] (dry friction,
//! a cone program) and [`creep`] (regularised Coulomb). [`contacts`] is the one place that
//! knows what a contact kind transmits; `socp` is the clarabel plumbing shared by the
//! Coulomb forward and inverse solves. A fourth law is one new file implementing
//! [`SlipLaw`] and one variant of [`SlipModel`].
//!
//! Nothing here knows about command sets, summaries, files or terminals.

pub mod contacts;
pub mod coulomb;
pub mod creep;
pub mod least_squares;
mod socp;

use nalgebra::Vector3;

pub use contacts::Contact;
pub use coulomb::Coulomb;
pub use creep::{Creep, InvalidCreepSpeed};
pub use least_squares::LeastSquares;
pub use least_squares::{CircleResponse, FEASIBILITY_TOL, Kinematics, LinearResponse};

use crate::names::{Keyword, keywords};

keywords! {
    /// How a wanted motion becomes roller speeds (docs/models.md, "Drive policies").
    pub enum DrivePolicy {
        /// v_i = −r⟨η_i, ω_d⟩: cancels drive slip if the sphere did turn at ω_d (paper §3 inputs).
        Tangent => "tangent",
        /// Slip-aware inverse kinematics: the speeds for which the slip law's equilibrium is
        /// ω_d, slipping least (the paper's future work).
        Exact => "exact",
    }
}

keywords! {
    /// Which slip law, without its parameters (the names of `model.slip`).
    pub enum SlipKind {
        /// The paper's viscous law.
        LeastSquares => "least-squares",
        /// Dry friction.
        Coulomb => "coulomb",
        /// Regularised Coulomb with a creep speed.
        Creep => "creep",
    }
}

/// The friction law that fixes ω from the roller speeds (docs/models.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlipModel {
    /// Viscous friction, the paper's model: ω = argmin Σ c_i ‖Π_i ζ_i‖² (eqs. 8-15).
    LeastSquares,
    /// Dry friction: ω = argmin Σ c_i ‖Π_i ζ_i‖, a second-order cone program.
    Coulomb,
    /// Creep (regularised Coulomb) with creep speed s: ω = argmin Σ c_i (√(‖Π_i ζ_i‖² + s²) − s).
    Creep(Creep),
}

impl SlipModel {
    /// Which law, without parameters.
    pub fn kind(self) -> SlipKind {
        match self {
            SlipModel::LeastSquares => SlipKind::LeastSquares,
            SlipModel::Coulomb => SlipKind::Coulomb,
            SlipModel::Creep(_) => SlipKind::Creep,
        }
    }

    /// The name used in problem files and JSON.
    pub fn name(self) -> &'static str {
        self.kind().name()
    }

    /// The creep speed s (m/s) under `creep`.
    pub fn creep_speed(self) -> Option<f64> {
        match self {
            SlipModel::Creep(c) => Some(c.speed()),
            _ => None,
        }
    }
}

/// How slip and roller speeds are modelled: a slip law and a drive policy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    /// The friction law.
    pub slip: SlipModel,
    /// How wanted motions become roller speeds.
    pub drive: DrivePolicy,
}

impl Default for Model {
    fn default() -> Self {
        Model { slip: SlipModel::LeastSquares, drive: DrivePolicy::Tangent }
    }
}

impl Model {
    /// Dry (Coulomb) friction with the `tangent` drive: the model whose summary over every
    /// heading follows the equilibrium around the circle (docs/models.md, "Every heading under
    /// dry friction").
    pub fn is_dry_tangent(self) -> bool {
        self.slip == SlipModel::Coulomb && self.drive == DrivePolicy::Tangent
    }

    /// Least squares with the `exact` drive and `spin: free` (`free_spin`): each command gets
    /// the spin of least peak slip ([`least_squares::spin`]), which is not linear in the
    /// command, so the commands are solved one by one (no linear response, no summary over
    /// every heading at once).
    pub fn spin_per_command(self, free_spin: bool) -> bool {
        self.slip == SlipModel::LeastSquares && self.drive == DrivePolicy::Exact && free_spin
    }
}

/// A friction equilibrium with its contact forces (Coulomb and creep).
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Sphere angular velocity (rad/s).
    pub omega: Vector3<f64>,
    /// Friction force on the sphere at each contact (N for weights μN in N); 0 for supports.
    pub forces: Vec<Vector3<f64>>,
    /// True where the contact sticks (its slip at solver-noise level, or below the creep speed).
    pub sticking: Vec<bool>,
    /// Solver iterations.
    pub iterations: u32,
}

/// What one forward solve leaves for the next of a sweep, and what the sweep's solves needed.
/// Under dry friction: the last answer's sticking set, from which the next solve starts (close
/// headings share it), and how many answers came from the cone-program fallback. The other
/// laws keep nothing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WarmStart {
    /// The last answer's sticking set, by contact; empty for a cold start.
    pub active: Vec<bool>,
    /// The last answer's ω (rad/s): a second starting point for the next solve, taken where
    /// it dissipates less than the least-squares ω (close headings have close answers).
    pub omega: Option<Vector3<f64>>,
    /// Solves whose fast answer was not certified and came from the fallback instead.
    pub fallbacks: usize,
}

/// What a forward solve gives.
#[derive(Debug, Clone, PartialEq)]
pub enum Forward {
    /// The rotation alone: the viscous law computes no contact forces.
    Rotation(Vector3<f64>),
    /// A friction equilibrium with its contact forces and sticking contacts.
    Friction(Equilibrium),
}

impl Forward {
    /// The sphere's angular velocity (rad/s).
    pub fn omega(&self) -> Vector3<f64> {
        match self {
            Forward::Rotation(w) => *w,
            Forward::Friction(e) => e.omega,
        }
    }
}

/// Roller speeds that make a wanted rotation the law's equilibrium, and what they dissipate.
#[derive(Debug, Clone, PartialEq)]
pub struct Hold {
    /// Roller speeds (m/s), one per contact (0 for supports).
    pub speeds: Vec<f64>,
    /// The law's dissipation at ω_d: Σ c_i ‖Π_i ζ_i‖ (dry, W for weights μN in N),
    /// Σ c_i ‖Π_i ζ_i‖² (viscous), Σ c_i (ρ_i − s) (creep).
    pub power: f64,
    /// True when the speeds are proven to dissipate least.
    pub least_power: bool,
}

/// A forward solve that did not reach an answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SolveFailure {
    /// The cone solver stopped without an optimum, with its status.
    #[error("the Coulomb friction solve (clarabel) stopped with status {0:?}")]
    Stopped(clarabel::solver::SolverStatus),
    /// The cone solver refused the problem (a bug in how it was set up), with its message.
    #[error("the Coulomb friction solve (clarabel) refused its input: {0}")]
    Rejected(String),
    /// The creep Newton iteration left the finite numbers.
    #[error("the creep Newton iteration diverged")]
    Diverged,
}

/// Why no roller speeds make the sphere turn at ω_d.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Infeasibility {
    /// ω_d has a part no friction acts on (outside the range of K).
    OutOfRange,
    /// No forces within the friction discs, each lateral one opposing its sideways slip,
    /// have zero net torque: dry friction cannot hold this rotation (certified by the SOCP).
    Unbalanced,
    /// The convex relaxation balances only with a sliding force inside its friction circle,
    /// and no balance on the circles was found (by a scan complete up to its grid, or a
    /// projection): no speeds found (not proven by the relaxation).
    NotFound,
}

impl Infeasibility {
    /// One sentence for reports.
    pub fn reason(self) -> &'static str {
        match self {
            Infeasibility::OutOfRange => {
                "the layout cannot produce this rotation: part of it is outside the range of K"
            }
            Infeasibility::Unbalanced => {
                "dry friction cannot hold this rotation: no friction forces within the friction discs, each opposing its roller's sideways slip, have zero net torque"
            }
            Infeasibility::NotFound => {
                "no roller speeds found: the convex relaxation balances only with a sliding force below its friction limit, and no balance on the friction circles was found"
            }
        }
    }
}

/// A slip law: the forward and the inverse solve on a prepared layout.
pub trait SlipLaw {
    /// Forward: the sphere's rotation for roller speeds `v` (m/s, one per contact), with the
    /// contact forces where the law computes them.
    fn forward(&self, kin: &Kinematics, v: &[f64]) -> Result<Forward, SolveFailure>;

    /// [`SlipLaw::forward`] as one solve of a sweep: `warm` carries what the previous solve
    /// left and collects what this one needed. Laws that keep nothing ignore it.
    fn forward_warm(&self, kin: &Kinematics, v: &[f64], warm: &mut WarmStart) -> Result<Forward, SolveFailure> {
        let _ = warm;
        self.forward(kin, v)
    }

    /// Inverse at a fixed spin: roller speeds whose equilibrium is `omega_d`, dissipating least.
    fn hold(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility>;

    /// Inverse with the spin free: the spin (rad/s) and speeds that dissipate least for the
    /// travel part of `omega_d`; `None` when the law has no free-spin inverse.
    fn hold_free_spin(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Option<Result<(f64, Hold), Infeasibility>>;

    /// True when [`SlipLaw::hold_free_spin`] answers (`spin: free` with `exact` drive).
    fn has_free_spin_inverse(&self) -> bool {
        true
    }

    /// The linear maps from ω_d to speeds, ω and slips, when the law makes them linear (least
    /// squares under either drive policy): the fast path of sweeps. `None` for the others.
    fn linear_response(&self, _kin: &Kinematics, _drive: DrivePolicy, _free_spin: bool) -> Option<LinearResponse> {
        None
    }

    /// [`SlipLaw::linear_response`] written into `response` in place
    /// ([`LinearResponse::rebuild`]); false, leaving it as it was, where the law is not linear.
    fn rebuild_linear_response(
        &self,
        kin: &Kinematics,
        drive: DrivePolicy,
        free_spin: bool,
        response: &mut LinearResponse,
    ) -> bool {
        self.linear_response(kin, drive, free_spin).map(|r| *response = r).is_some()
    }

    /// True when [`SlipLaw::linear_response`] answers, whatever the layout (except under
    /// [`Model::spin_per_command`]).
    fn is_linear(&self) -> bool {
        false
    }
}

impl SlipModel {
    /// The law behind the name, as a trait object (closed dispatch: one arm per law).
    fn law(&self) -> &dyn SlipLaw {
        match self {
            SlipModel::LeastSquares => &LeastSquares,
            SlipModel::Coulomb => &Coulomb,
            SlipModel::Creep(c) => c,
        }
    }
}

impl SlipLaw for SlipModel {
    fn forward(&self, kin: &Kinematics, v: &[f64]) -> Result<Forward, SolveFailure> {
        self.law().forward(kin, v)
    }

    fn forward_warm(&self, kin: &Kinematics, v: &[f64], warm: &mut WarmStart) -> Result<Forward, SolveFailure> {
        self.law().forward_warm(kin, v, warm)
    }

    fn hold(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility> {
        self.law().hold(kin, omega_d)
    }

    fn hold_free_spin(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Option<Result<(f64, Hold), Infeasibility>> {
        self.law().hold_free_spin(kin, omega_d)
    }

    fn has_free_spin_inverse(&self) -> bool {
        self.law().has_free_spin_inverse()
    }

    fn linear_response(&self, kin: &Kinematics, drive: DrivePolicy, free_spin: bool) -> Option<LinearResponse> {
        self.law().linear_response(kin, drive, free_spin)
    }

    fn rebuild_linear_response(
        &self,
        kin: &Kinematics,
        drive: DrivePolicy,
        free_spin: bool,
        response: &mut LinearResponse,
    ) -> bool {
        self.law().rebuild_linear_response(kin, drive, free_spin, response)
    }

    fn is_linear(&self) -> bool {
        self.law().is_linear()
    }
}
