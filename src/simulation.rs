//! A command set run on one layout under a [`Model`]: roller speeds, ω, V and every slip per
//! command (with friction forces under `coulomb` and `creep`), and the summary metrics. The
//! model answers every solve ([`SlipLaw`]); nothing here depends on which law it is.

use nalgebra::{Vector2, Vector3};

use crate::commands::{CommandSet, WantedMotion};
use crate::geometry::degrees_in_circle;
use crate::metrics::{SlipExtrema, SlipStats, Summary};
use crate::model::{
    CircleResponse, DrivePolicy, Forward, Infeasibility, Kinematics, LinearResponse, Model, SlipLaw, SlipModel,
    SolveFailure, WarmStart,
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
        Vector2::new(self.omega.y, -self.omega.x) * radius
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
/// Returns how many forward solves came from the law's fallback ([`Summary::fallbacks`]).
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

fn add(stats: &mut SlipStats, kin: &Kinematics, o: &Outcome) {
    stats.add(kin, o.wanted, &o.omega, o.slips);
    stats.add_speeds(o.speeds, o.wanted, kin.radius());
    stats.infeasible += usize::from(o.miss.is_some());
}

/// The summary over every heading under dry friction with the `tangent` drive, where the
/// commands stand for the circle (`headings: all`), from one period of 2π/`fold`
/// ([`Summary::dry_over_fold`]; `fold` = 1 for any layout, N for an N-fold symmetric one);
/// `None` where the summary is not continuous.
pub(crate) fn dry_over_fold(kin: &Kinematics, commands: &CommandSet, model: Model, fold: usize) -> Option<Summary> {
    match commands {
        CommandSet::Motions(motions) if model.is_dry_tangent() => Summary::dry_over_fold(kin, motions, fold),
        _ => None,
    }
}

/// Summary metrics only, nothing stored (the optimiser's path). A linear law over wanted
/// motions takes the column-wise path, dry friction with the `tangent` drive under
/// `headings: all` the continuous one; everything else goes command by command.
pub fn summarize(kin: &Kinematics, commands: &CommandSet, model: Model) -> Result<Summary, CommandFailure> {
    if let CommandSet::Motions(motions) = commands
        && model.slip.is_linear()
        && !model.spin_per_command(motions.free_spin)
    {
        let response = || model.slip.linear_response(kin, model.drive, motions.free_spin).expect("a linear law");
        return Ok(Summary::linear(kin, model.drive, response, motions));
    }
    if let Some(summary) = dry_over_fold(kin, commands, model, 1) {
        return Ok(summary);
    }
    let mut stats = SlipStats::default();
    stats.fallbacks = for_each_command(kin, commands, model, |o| add(&mut stats, kin, o))?;
    Ok(Summary::new(kin, &stats))
}

/// Every command's result for one layout, stored flat (N values per command).
#[derive(Debug, Clone)]
pub struct Simulation {
    radius: f64,
    rollers: usize,
    wanted: Vec<WantedMotion>,
    targets: Vec<Vector3<f64>>,
    speeds: Vec<f64>,
    omegas: Vec<Vector3<f64>>,
    slips: Vec<Vector3<f64>>,
    forces: Vec<Vector3<f64>>,
    sticking: Vec<bool>,
    misses: Vec<Option<Miss>>,
    /// Metrics over all commands.
    pub summary: Summary,
}

impl Simulation {
    /// Runs the command set on the layout behind `kin` under `model`.
    pub fn run(kin: &Kinematics, commands: &CommandSet, model: Model) -> Result<Self, CommandFailure> {
        Self::run_with(kin, commands, model, 1, |_| {})
    }

    /// Runs every command, shows each outcome to `visit` (for streaming output), and stores
    /// only every `keep`-th command (0, keep, 2·keep, …): memory O(commands / keep), while the
    /// summary covers every command.
    pub fn run_with(
        kin: &Kinematics,
        commands: &CommandSet,
        model: Model,
        keep: usize,
        mut visit: impl FnMut(&Outcome),
    ) -> Result<Self, CommandFailure> {
        let keep = keep.max(1);
        let (k, n) = (commands.len().div_ceil(keep), kin.len());
        let mut stats = SlipStats::default();
        let mut sim = Simulation {
            radius: kin.radius(),
            rollers: n,
            wanted: Vec::new(),
            targets: Vec::new(),
            speeds: Vec::with_capacity(k * n),
            omegas: Vec::with_capacity(k),
            slips: Vec::with_capacity(k * n),
            forces: Vec::new(),
            sticking: Vec::new(),
            misses: Vec::with_capacity(k),
            summary: Summary::new(kin, &stats),
        };
        let mut index = 0;
        let fallbacks = for_each_command(kin, commands, model, |o| {
            add(&mut stats, kin, o);
            visit(o);
            index += 1;
            if (index - 1) % keep != 0 {
                return;
            }
            sim.wanted.extend(o.wanted.copied());
            sim.targets.extend(o.target);
            sim.speeds.extend_from_slice(o.speeds);
            sim.omegas.push(o.omega);
            sim.slips.extend_from_slice(o.slips);
            sim.forces.extend_from_slice(o.forces.unwrap_or(&[]));
            sim.sticking.extend_from_slice(o.sticking.unwrap_or(&[]));
            sim.misses.push(o.miss);
        })?;
        stats.fallbacks = fallbacks;
        // Under `headings: all` the summary is over every heading (docs/models.md).
        let every_heading = match commands {
            CommandSet::Motions(m) => {
                let circle = model.slip.is_linear() && !model.spin_per_command(m.free_spin) && m.circle().is_some();
                circle
                    .then(|| CircleResponse::new(kin, model.drive, m.free_spin))
                    .and_then(|c| Summary::every_heading(kin, &c, m))
                    .or_else(|| dry_over_fold(kin, commands, model, 1))
            }
            CommandSet::RollerSpeeds { .. } => None,
        };
        sim.summary = every_heading.unwrap_or_else(|| Summary::new(kin, &stats));
        Ok(sim)
    }

    /// Number of commands.
    pub fn len(&self) -> usize {
        self.omegas.len()
    }

    /// True when no command was run.
    pub fn is_empty(&self) -> bool {
        self.omegas.is_empty()
    }

    /// The wanted motion of command k (`None` for explicit roller speeds).
    pub fn wanted(&self, k: usize) -> Option<&WantedMotion> {
        self.wanted.get(k)
    }

    /// The rotation aimed at by command k (ω_d with the chosen spin), for wanted motions.
    pub fn target(&self, k: usize) -> Option<Vector3<f64>> {
        self.targets.get(k).copied()
    }

    /// Roller speeds of command k (m/s).
    pub fn roller_speeds(&self, k: usize) -> &[f64] {
        &self.speeds[k * self.rollers..(k + 1) * self.rollers]
    }

    /// Sphere angular velocity ω of command k (rad/s).
    pub fn omega(&self, k: usize) -> Vector3<f64> {
        self.omegas[k]
    }

    /// Command k as an [`Outcome`] (the same view `run_with` shows while running).
    pub fn outcome(&self, k: usize) -> Outcome<'_> {
        Outcome {
            wanted: self.wanted.get(k),
            target: self.target(k),
            speeds: self.roller_speeds(k),
            omega: self.omegas[k],
            slips: self.slips(k),
            forces: self.forces(k),
            sticking: self.sticking(k),
            miss: self.misses[k],
        }
    }

    /// The sphere's radius r (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Travel velocity V = r (ω_y, −ω_x) (paper eq. 16).
    pub fn velocity(&self, k: usize) -> Vector2<f64> {
        let w = self.omegas[k];
        Vector2::new(w.y, -w.x) * self.radius
    }

    /// Achieved heading φ = atan2(V_y, V_x) in [0°, 360°) (paper eq. 17); `None` when the
    /// sphere does not travel (‖V‖ at round-off level of the roller speeds).
    pub fn direction(&self, k: usize) -> Option<f64> {
        self.outcome(k).direction(self.radius)
    }

    /// Slips Π_i ζ_i of command k (m/s), one per contact.
    pub fn slips(&self, k: usize) -> &[Vector3<f64>] {
        &self.slips[k * self.rollers..(k + 1) * self.rollers]
    }

    /// Friction forces on the sphere at command k (N), under `coulomb` and `creep`.
    pub fn forces(&self, k: usize) -> Option<&[Vector3<f64>]> {
        self.forces.get(k * self.rollers..(k + 1) * self.rollers)
    }

    /// Which contacts stick at command k, under `coulomb` and `creep`.
    pub fn sticking(&self, k: usize) -> Option<&[bool]> {
        self.sticking.get(k * self.rollers..(k + 1) * self.rollers)
    }

    /// Under `exact`: how far ω misses the aimed rotation at command k, if infeasible.
    pub fn miss(&self, k: usize) -> Option<Miss> {
        self.misses[k]
    }

    /// Min/max slip speed of contact `i` over the wanted headings, `None` without headings.
    pub fn slip_extrema(&self, i: usize) -> Option<SlipExtrema> {
        if self.wanted.len() != self.len() || self.is_empty() {
            return None;
        }
        let headings: Vec<f64> = self.wanted.iter().map(|w| w.heading).collect();
        let scale = self.wanted.iter().map(|w| w.speed).fold(self.summary.peak_slip, f64::max);
        Some(SlipExtrema::find(&headings, |k| self.slips(k)[i].norm(), 1e-9 * scale))
    }
}
