//! One command at a time (docs/models.md, "The evaluator"): the law's solve of each command
//! of a set with buffers allocated once, and what each did ([`Outcome`]). The law answers
//! every solve ([`SlipLaw`]); nothing here depends on which law it is.

use nalgebra::{Vector2, Vector3};

use crate::commands::{CommandSet, WantedMotion};
use crate::geometry::{degrees_in_circle, travel_velocity};
use crate::model::{
    DrivePolicy, Forward, Infeasibility, Kinematics, LinearResponse, Model, SlipLaw, SlipModel, SolveFailure, WarmStart,
};

/// What one command did.
#[derive(Debug, Clone, Copy)]
pub struct Outcome<'a> {
    /// The wanted motion, `None` for explicit roller speeds.
    pub wanted: Option<&'a WantedMotion>,
    /// The rotation aimed at (ω_d, with the chosen spin under `spin: free`).
    pub target: Option<Vector3<f64>>,
    /// Roller speeds (m/s).
    pub speeds: &'a [f64],
    /// Sphere angular velocity (rad/s).
    pub omega: Vector3<f64>,
    /// Π_i ζ_i per contact (m/s).
    pub slips: &'a [Vector3<f64>],
    /// Friction force on the sphere per contact (laws that compute forces: coulomb, creep).
    pub forces: Option<&'a [Vector3<f64>]>,
    /// Which contacts stick (laws that compute forces).
    pub sticking: Option<&'a [bool]>,
    /// Under `exact`: how far ω misses the aimed rotation, when the layout cannot produce it.
    pub miss: Option<Miss>,
}

/// A wanted rotation the layout cannot produce under `exact`: by how much ω misses it, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Miss {
    /// ω − ω_d (rad/s) with the speeds given instead (least squares: the least-squares best;
    /// dry friction: the tangent speeds).
    pub by: Vector3<f64>,
    /// Why no speeds produce it.
    pub why: Infeasibility,
}

impl Outcome<'_> {
    /// Travel velocity V = r (ω_y, −ω_x) (paper eq. 16).
    pub fn velocity(&self, radius: f64) -> Vector2<f64> {
        travel_velocity(radius, &self.omega)
    }

    /// Achieved heading φ = atan2(V_y, V_x) in [0°, 360°) (paper eq. 17); `None` when the
    /// sphere does not travel (‖V‖ at round-off level of the roller speeds).
    pub fn direction(&self, radius: f64) -> Option<f64> {
        let v = self.velocity(radius);
        let scale = self.speeds.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        (v.norm() > 1e-12 * scale).then(|| degrees_in_circle(v.y.atan2(v.x).to_degrees()))
    }
}

/// Evaluates commands on one layout with buffers allocated once.
#[derive(Debug, Clone)]
pub struct CommandEvaluator<'a> {
    kin: &'a Kinematics,
    law: SlipModel,
    free_spin: bool,
    /// `None` when the law is linear in ω_d (least squares): speeds, ω and slips then come
    /// from `response`. Otherwise the law is solved per command, and this is the policy that
    /// gives its speeds: the tangent speeds of `response`, or the law's inverse under `exact`.
    solved: Option<DrivePolicy>,
    /// The law's linear response, or for a solved law the tangent speeds (with the spin chosen
    /// for them when it is free; under `exact` only the fallback where the inverse finds none).
    response: LinearResponse,
    speeds: Vec<f64>,
    slips: Vec<Vector3<f64>>,
    forces: Vec<Vector3<f64>>,
    sticking: Vec<bool>,
    /// What each forward solve leaves for the next (commands in order are close headings).
    warm: WarmStart,
}

impl<'a> CommandEvaluator<'a> {
    /// An evaluator for the layout behind `kin`; `free_spin` as in `commands.spin: free`.
    pub fn new(kin: &'a Kinematics, model: Model, free_spin: bool) -> Self {
        let n = kin.len();
        let (solved, response) = match model.slip.linear_response(kin, model.drive, free_spin) {
            Some(response) => (None, response),
            None => {
                let tangent_free_spin = free_spin && model.drive == DrivePolicy::Tangent;
                (Some(model.drive), LinearResponse::new(kin, DrivePolicy::Tangent, tangent_free_spin))
            }
        };
        let zeros = vec![Vector3::zeros(); n];
        CommandEvaluator {
            kin,
            law: model.slip,
            free_spin,
            solved,
            response,
            speeds: vec![0.0; n],
            slips: zeros.clone(),
            forces: zeros,
            sticking: vec![false; n],
            warm: WarmStart::default(),
        }
    }

    /// Forward solves so far whose fast answer was not certified (dry friction), answered by
    /// the law's fallback instead.
    pub fn fallbacks(&self) -> usize {
        self.warm.fallbacks
    }

    /// One wanted motion.
    #[inline]
    pub fn motion<'s>(&'s mut self, wanted: &'s WantedMotion) -> Result<Outcome<'s>, SolveFailure> {
        let omega_d = wanted.omega(self.kin.radius());
        if self.solved == Some(DrivePolicy::Exact) {
            return self.held_motion(wanted, omega_d);
        }
        let miss = self.response.miss(&omega_d).map(|by| Miss { by, why: Infeasibility::OutOfRange });
        let target = Some(self.response.target(&omega_d));
        let omega = self.response.apply(&omega_d, &mut self.speeds, &mut self.slips);
        if self.solved.is_some() {
            return self.solved_outcome(wanted, target, |_| miss);
        }
        let (speeds, slips) = (&self.speeds, &self.slips);
        Ok(Outcome { wanted: Some(wanted), target, speeds, omega, slips, forces: None, sticking: None, miss })
    }

    /// `exact` under a solved law: the speeds from the law's inverse (with the spin it
    /// chooses under `spin: free`); where it finds none, the tangent speeds and the miss with
    /// its reason.
    fn held_motion<'s>(
        &'s mut self,
        wanted: &'s WantedMotion,
        omega_d: Vector3<f64>,
    ) -> Result<Outcome<'s>, SolveFailure> {
        let found = if self.free_spin {
            let free = self.law.hold_free_spin(self.kin, &omega_d);
            free.unwrap_or(Err(Infeasibility::NotFound)).map(|(spin, d)| (Vector3::new(omega_d.x, omega_d.y, spin), d))
        } else {
            self.law.hold(self.kin, &omega_d).map(|d| (omega_d, d))
        };
        let target = found.as_ref().map_or(omega_d, |(t, _)| *t);
        match &found {
            Ok((_, d)) => self.speeds.copy_from_slice(&d.speeds),
            Err(_) => _ = self.response.apply(&omega_d, &mut self.speeds, &mut self.slips),
        }
        let why = found.err();
        self.solved_outcome(wanted, Some(target), move |omega| why.map(|why| Miss { by: omega - target, why }))
    }

    /// Solves the law for the speeds in the buffer and reports the outcome; `miss` gets ω.
    fn solved_outcome<'s>(
        &'s mut self,
        wanted: &'s WantedMotion,
        target: Option<Vector3<f64>>,
        miss: impl FnOnce(Vector3<f64>) -> Option<Miss>,
    ) -> Result<Outcome<'s>, SolveFailure> {
        let v = std::mem::take(&mut self.speeds);
        let result = self.forward(&v);
        self.speeds = v;
        let (omega, friction) = result?;
        Ok(Outcome {
            wanted: Some(wanted),
            target,
            speeds: &self.speeds,
            omega,
            slips: &self.slips,
            forces: friction.then_some(&self.forces[..]),
            sticking: friction.then_some(&self.sticking[..]),
            miss: miss(omega),
        })
    }

    /// Explicit roller speeds.
    pub fn speeds<'s>(&'s mut self, v: &'s [f64]) -> Result<Outcome<'s>, SolveFailure> {
        let (omega, friction) = self.forward(v)?;
        Ok(Outcome {
            wanted: None,
            target: None,
            speeds: v,
            omega,
            slips: &self.slips,
            forces: friction.then_some(&self.forces[..]),
            sticking: friction.then_some(&self.sticking[..]),
            miss: None,
        })
    }

    /// The law's forward solve for speeds `v` into the slip (and force and sticking)
    /// buffers; returns ω and whether forces were computed.
    fn forward(&mut self, v: &[f64]) -> Result<(Vector3<f64>, bool), SolveFailure> {
        let forward = self.law.forward_warm(self.kin, v, &mut self.warm)?;
        let omega = forward.omega();
        for ((s, c), &vi) in self.slips.iter_mut().zip(self.kin.contacts()).zip(v) {
            *s = c.slip(&omega, vi);
        }
        match forward {
            Forward::Rotation(_) => Ok((omega, false)),
            Forward::Friction(eq) => {
                self.forces.copy_from_slice(&eq.forces);
                self.sticking.copy_from_slice(&eq.sticking);
                Ok((omega, true))
            }
        }
    }
}

/// Visits every command's outcome; stops at the first solver failure (naming the command).
/// Returns how many forward solves came from the law's fallback (`Summary::fallbacks`).
pub fn for_each_command(
    kin: &Kinematics,
    commands: &CommandSet,
    model: Model,
    mut visit: impl FnMut(&Outcome),
) -> Result<usize, CommandFailure> {
    let free_spin = matches!(commands, CommandSet::Motions(m) if m.free_spin);
    let mut eval = CommandEvaluator::new(kin, model, free_spin);
    let fail = |command: usize| move |failure: SolveFailure| CommandFailure { command, failure };
    match commands {
        CommandSet::Motions(motions) => {
            for (k, m) in motions.iter().enumerate() {
                visit(&eval.motion(m).map_err(fail(k))?);
            }
        }
        CommandSet::RollerSpeeds { speeds, .. } => {
            for (k, row) in speeds.chunks_exact(kin.len().max(1)).enumerate() {
                visit(&eval.speeds(row).map_err(fail(k))?);
            }
        }
    }
    Ok(eval.fallbacks())
}

/// A solver failure at one command.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("command {command}: {failure}")]
pub struct CommandFailure {
    /// 0-based command index.
    pub command: usize,
    /// What the solver said.
    pub failure: SolveFailure,
}
