//! A command set run on one layout under a [`Model`]: roller speeds, ω, V and every slip per
//! command (with friction forces under `coulomb` and `creep`), and the summary metrics, both
//! from the evaluator (`evaluator`, docs/models.md, "The evaluator").

use nalgebra::{Vector2, Vector3};

use crate::commands::{CommandSet, WantedMotion};
use crate::evaluator::Evaluator;
pub use crate::evaluator::{CommandEvaluator, CommandFailure, Miss, Outcome, for_each_command};
use crate::geometry::travel_velocity;
use crate::metrics::{SlipExtrema, Summary};
use crate::model::{Kinematics, Model};

/// Summary metrics only, nothing stored (every command of `commands`, [`Evaluator::new`]).
pub fn summarize(kin: &Kinematics, commands: &CommandSet, model: Model) -> Result<Summary, CommandFailure> {
    Evaluator::new(model, commands).summary(kin)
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
        let mut stored = Stored {
            wanted: Vec::new(),
            targets: Vec::new(),
            speeds: Vec::with_capacity(k * n),
            omegas: Vec::with_capacity(k),
            slips: Vec::with_capacity(k * n),
            forces: Vec::new(),
            sticking: Vec::new(),
            misses: Vec::with_capacity(k),
        };
        let mut index = 0;
        // Under `headings: all` the summary is over every heading (docs/models.md).
        let summary = Evaluator::new(model, commands).run(kin, |o| {
            visit(o);
            index += 1;
            if (index - 1) % keep == 0 {
                stored.push(o);
            }
        })?;
        let Stored { wanted, targets, speeds, omegas, slips, forces, sticking, misses } = stored;
        let (radius, rollers) = (kin.radius(), n);
        Ok(Simulation { radius, rollers, wanted, targets, speeds, omegas, slips, forces, sticking, misses, summary })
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
        travel_velocity(self.radius, &self.omegas[k])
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

/// The commands kept by [`Simulation::run_with`], stored flat as they come.
struct Stored {
    wanted: Vec<WantedMotion>,
    targets: Vec<Vector3<f64>>,
    speeds: Vec<f64>,
    omegas: Vec<Vector3<f64>>,
    slips: Vec<Vector3<f64>>,
    forces: Vec<Vector3<f64>>,
    sticking: Vec<bool>,
    misses: Vec<Option<Miss>>,
}

impl Stored {
    fn push(&mut self, o: &Outcome) {
        self.wanted.extend(o.wanted.copied());
        self.targets.extend(o.target);
        self.speeds.extend_from_slice(o.speeds);
        self.omegas.push(o.omega);
        self.slips.extend_from_slice(o.slips);
        self.forces.extend_from_slice(o.forces.unwrap_or(&[]));
        self.sticking.extend_from_slice(o.sticking.unwrap_or(&[]));
        self.misses.push(o.miss);
    }
}
