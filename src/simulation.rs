//! Forward kinematics of one layout over a command set: roller speeds, ω, V and every slip
//! per command (with friction forces under `coulomb`), and the summary metrics.

use nalgebra::{Vector2, Vector3};

use crate::contact::SlipModel;
use crate::creep::creep;
use crate::creep_drive::creep_exact;
use crate::drive::{CommandSet, DrivePolicy, WantedMotion};
use crate::dry_drive::{Infeasibility, dry_exact, dry_free_spin};
use crate::friction::{SolveFailure, coulomb};
use crate::kinematics::Kinematics;
use crate::metrics::{SlipExtrema, SlipStats, Summary};
use crate::response::LinearResponse;

/// How slip and roller speeds are modelled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    /// The friction law (DESIGN §2).
    pub slip: SlipModel,
    /// How wanted motions become roller speeds (DESIGN §3).
    pub drive: DrivePolicy,
}

impl Default for Model {
    fn default() -> Self {
        Model { slip: SlipModel::LeastSquares, drive: DrivePolicy::Tangent }
    }
}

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
    /// Friction force on the sphere per contact (`coulomb` only).
    pub forces: Option<&'a [Vector3<f64>]>,
    /// Which contacts stick (`coulomb` only).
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
    slip: SlipModel,
    /// `exact` under dry or creep friction (solved per command, not by the linear response).
    dry_exact: bool,
    free_spin: bool,
    response: LinearResponse,
    speeds: Vec<f64>,
    slips: Vec<Vector3<f64>>,
    forces: Vec<Vector3<f64>>,
    sticking: Vec<bool>,
}

impl<'a> CommandEvaluator<'a> {
    /// An evaluator for the layout behind `kin`; `free_spin` as in `commands.spin: free`.
    pub fn new(kin: &'a Kinematics, model: Model, free_spin: bool) -> Self {
        let n = kin.len();
        let dry_exact = model.drive == DrivePolicy::Exact && model.slip != SlipModel::LeastSquares;
        let response = if dry_exact {
            LinearResponse::new(kin, DrivePolicy::Tangent, false)
        } else {
            LinearResponse::new(kin, model.drive, free_spin)
        };
        let zeros = vec![Vector3::zeros(); n];
        CommandEvaluator {
            kin,
            slip: model.slip,
            dry_exact,
            free_spin,
            response,
            speeds: vec![0.0; n],
            slips: zeros.clone(),
            forces: zeros,
            sticking: vec![false; n],
        }
    }

    /// One wanted motion.
    #[inline]
    pub fn motion<'s>(&'s mut self, wanted: &'s WantedMotion) -> Result<Outcome<'s>, SolveFailure> {
        let omega_d = wanted.omega(self.kin.radius());
        if self.dry_exact {
            return self.dry_motion(wanted, omega_d);
        }
        let miss = self.response.miss(&omega_d).map(|by| Miss { by, why: Infeasibility::OutOfRange });
        let target = Some(self.response.target(&omega_d));
        let omega = self.response.apply(&omega_d, &mut self.speeds, &mut self.slips);
        if self.slip == SlipModel::LeastSquares {
            let (speeds, slips) = (&self.speeds, &self.slips);
            return Ok(Outcome {
                wanted: Some(wanted),
                target,
                speeds,
                omega,
                slips,
                forces: None,
                sticking: None,
                miss,
            });
        }
        self.dry_outcome(wanted, target, |_| miss)
    }

    /// Solves dry friction for the speeds in the buffer and reports the outcome; `miss` gets ω.
    fn dry_outcome<'s>(
        &'s mut self,
        wanted: &'s WantedMotion,
        target: Option<Vector3<f64>>,
        miss: impl FnOnce(Vector3<f64>) -> Option<Miss>,
    ) -> Result<Outcome<'s>, SolveFailure> {
        let v = std::mem::take(&mut self.speeds);
        let result = self.dry(&v);
        self.speeds = v;
        let omega = result?;
        Ok(Outcome {
            wanted: Some(wanted),
            target,
            speeds: &self.speeds,
            omega,
            slips: &self.slips,
            forces: Some(&self.forces),
            sticking: Some(&self.sticking),
            miss: miss(omega),
        })
    }

    /// `exact` under dry friction: the least-power speeds that hold ω_d (or the best spin under
    /// `spin: free`); where none exist, the tangent speeds and the miss with its reason.
    fn dry_motion<'s>(
        &'s mut self,
        wanted: &'s WantedMotion,
        omega_d: Vector3<f64>,
    ) -> Result<Outcome<'s>, SolveFailure> {
        let found = match self.slip {
            SlipModel::Creep { speed } => creep_exact(self.kin, &omega_d, speed).map(|d| (omega_d, d)),
            _ if self.free_spin => {
                dry_free_spin(self.kin, &omega_d).map(|(spin, d)| (Vector3::new(omega_d.x, omega_d.y, spin), d))
            }
            _ => dry_exact(self.kin, &omega_d).map(|d| (omega_d, d)),
        };
        let target = found.as_ref().map_or(omega_d, |(t, _)| *t);
        match &found {
            Ok((_, d)) => self.speeds.copy_from_slice(&d.speeds),
            Err(_) => _ = self.response.apply(&omega_d, &mut self.speeds, &mut self.slips),
        }
        let why = found.err();
        self.dry_outcome(wanted, Some(target), move |omega| why.map(|why| Miss { by: omega - target, why }))
    }

    /// Explicit roller speeds.
    pub fn speeds<'s>(&'s mut self, v: &'s [f64]) -> Result<Outcome<'s>, SolveFailure> {
        if self.slip == SlipModel::LeastSquares {
            let omega = self.kin.omega(v);
            for ((s, c), &vi) in self.slips.iter_mut().zip(self.kin.contacts()).zip(v) {
                *s = c.slip(&omega, vi);
            }
            let slips = &self.slips;
            return Ok(Outcome {
                wanted: None,
                target: None,
                speeds: v,
                omega,
                slips,
                forces: None,
                sticking: None,
                miss: None,
            });
        }
        let omega = self.dry(v)?;
        Ok(Outcome {
            wanted: None,
            target: None,
            speeds: v,
            omega,
            slips: &self.slips,
            forces: Some(&self.forces),
            sticking: Some(&self.sticking),
            miss: None,
        })
    }

    /// Solves the Coulomb equilibrium for speeds `v` into the slip, force and sticking buffers.
    fn dry(&mut self, v: &[f64]) -> Result<Vector3<f64>, SolveFailure> {
        let sol = match self.slip {
            SlipModel::Creep { speed } => creep(self.kin, v, speed)?,
            _ => coulomb(self.kin, v)?,
        };
        for ((s, c), &vi) in self.slips.iter_mut().zip(self.kin.contacts()).zip(v) {
            *s = c.slip(&sol.omega, vi);
        }
        self.forces.copy_from_slice(&sol.forces);
        self.sticking.copy_from_slice(&sol.sticking);
        Ok(sol.omega)
    }
}

/// Visits every command's outcome; stops at the first solver failure (naming the command).
pub fn for_each_command(
    kin: &Kinematics,
    commands: &CommandSet,
    model: Model,
    mut visit: impl FnMut(&Outcome),
) -> Result<(), CommandFailure> {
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
    Ok(())
}

/// A solver failure at one command.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CommandFailure {
    /// 0-based command index.
    pub command: usize,
    /// What the solver said.
    pub failure: SolveFailure,
}

impl std::fmt::Display for CommandFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "command {}: {}", self.command, self.failure)
    }
}

impl std::error::Error for CommandFailure {}

fn add(stats: &mut SlipStats, kin: &Kinematics, o: &Outcome) {
    stats.add(kin, o.wanted, &o.omega, o.slips);
    stats.infeasible += usize::from(o.miss.is_some());
}

/// Summary metrics only, nothing stored (the optimiser's path). Least squares over wanted
/// motions takes the column-wise linear path; everything else goes command by command.
pub fn summarize(kin: &Kinematics, commands: &CommandSet, model: Model) -> Result<Summary, CommandFailure> {
    if let (SlipModel::LeastSquares, CommandSet::Motions(motions)) = (model.slip, commands) {
        return Ok(LinearResponse::new(kin, model.drive, motions.free_spin).summary(kin, motions));
    }
    let mut stats = SlipStats::default();
    for_each_command(kin, commands, model, |o| add(&mut stats, kin, o))?;
    Ok(Summary::new(kin, &stats))
}

/// An angle in degrees brought into [0, 360) (−0 and 360 − ε round to 0).
pub fn degrees_in_circle(deg: f64) -> f64 {
    let d = deg.rem_euclid(360.0);
    if d >= 360.0 - 1e-9 { 0.0 } else { d + 0.0 }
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
        for_each_command(kin, commands, model, |o| {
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
        if let (SlipModel::LeastSquares, CommandSet::Motions(m)) = (model.slip, commands)
            && let Some((peak_sq, ratio_peak_sq)) = LinearResponse::new(kin, model.drive, m.free_spin).exact_peak(m)
        {
            (stats.slip.peak_sq, stats.ratio.peak_sq) = (peak_sq, ratio_peak_sq);
        }
        sim.summary = Summary::new(kin, &stats);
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

    /// Friction forces on the sphere at command k (N), under `coulomb`.
    pub fn forces(&self, k: usize) -> Option<&[Vector3<f64>]> {
        self.forces.get(k * self.rollers..(k + 1) * self.rollers)
    }

    /// Which contacts stick at command k, under `coulomb`.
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
