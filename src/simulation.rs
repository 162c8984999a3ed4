//! Forward kinematics of one layout over a command set: ω, V and every slip per command,
//! with the summary metrics gathered in the same pass.

use nalgebra::{Vector2, Vector3};

use crate::drive::{CommandSet, DrivePolicy, WantedMotion};
use crate::kinematics::Kinematics;
use crate::metrics::{SlipExtrema, SlipStats, Summary};
use crate::response::LinearResponse;

/// Evaluates single commands on one layout with buffers allocated once: roller speeds from
/// the drive policy, ω = K v, and the slips Π_i ζ_i (DESIGN §2).
#[derive(Debug, Clone)]
pub struct CommandEvaluator<'a> {
    kin: &'a Kinematics,
    response: LinearResponse,
    speeds: Vec<f64>,
    slips: Vec<Vector3<f64>>,
}

impl<'a> CommandEvaluator<'a> {
    /// An evaluator for the layout behind `kin` under `drive`.
    pub fn new(kin: &'a Kinematics, drive: DrivePolicy) -> Self {
        let n = kin.len();
        let response = LinearResponse::new(kin, drive);
        CommandEvaluator {
            kin,
            response,
            speeds: vec![0.0; n],
            slips: vec![Vector3::zeros(); n],
        }
    }

    /// One wanted motion: (roller speeds, ω, slips).
    #[inline]
    pub fn motion(&mut self, wanted: &WantedMotion) -> (&[f64], Vector3<f64>, &[Vector3<f64>]) {
        let omega_d = wanted.omega(self.kin.radius());
        let omega = self
            .response
            .apply(&omega_d, &mut self.speeds, &mut self.slips);
        (&self.speeds, omega, &self.slips)
    }

    /// Explicit roller speeds: (ω, slips).
    #[inline]
    pub fn speeds(&mut self, speeds: &[f64]) -> (Vector3<f64>, &[Vector3<f64>]) {
        let omega = self.kin.omega(speeds);
        for ((s, c), &vi) in self.slips.iter_mut().zip(self.kin.contacts()).zip(speeds) {
            *s = c.slip(&omega, vi);
        }
        (omega, &self.slips)
    }
}

/// Visits every command: wanted motion (if any), roller speeds, ω = K v and the slips.
pub fn for_each_command(
    kin: &Kinematics,
    commands: &CommandSet,
    drive: DrivePolicy,
    mut visit: impl FnMut(Option<&WantedMotion>, &[f64], &Vector3<f64>, &[Vector3<f64>]),
) {
    let mut eval = CommandEvaluator::new(kin, drive);
    match commands {
        CommandSet::Motions(motions) => {
            for m in motions.iter() {
                let (v, omega, slips) = eval.motion(m);
                visit(Some(m), v, &omega, slips);
            }
        }
        CommandSet::RollerSpeeds { speeds, .. } => {
            for row in speeds.chunks_exact(kin.len().max(1)) {
                let (omega, slips) = eval.speeds(row);
                visit(None, row, &omega, slips);
            }
        }
    }
}

/// Summary metrics only, nothing stored (the optimiser's path).
pub fn summarize(kin: &Kinematics, commands: &CommandSet, drive: DrivePolicy) -> Summary {
    if let CommandSet::Motions(motions) = commands {
        return LinearResponse::new(kin, drive).summary(kin, motions);
    }
    let mut stats = SlipStats::default();
    for_each_command(kin, commands, drive, |w, _, omega, slips| {
        stats.add(kin, w, omega, slips)
    });
    Summary::new(kin, &stats)
}

/// An angle in degrees brought into [0, 360) (−0 and 360 − ε round to 0).
pub fn degrees_in_circle(deg: f64) -> f64 {
    let d = deg.rem_euclid(360.0);
    if d >= 360.0 - 1e-9 { 0.0 } else { d + 0.0 }
}

/// Every command's result for one layout, stored flat (N speeds and N slips per command).
#[derive(Debug, Clone)]
pub struct Simulation {
    radius: f64,
    rollers: usize,
    wanted: Vec<WantedMotion>,
    speeds: Vec<f64>,
    omegas: Vec<Vector3<f64>>,
    slips: Vec<Vector3<f64>>,
    /// Metrics over all commands.
    pub summary: Summary,
}

impl Simulation {
    /// Runs the command set on the layout behind `kin`.
    pub fn run(kin: &Kinematics, commands: &CommandSet, drive: DrivePolicy) -> Self {
        let k = commands.len();
        let n = kin.len();
        let mut stats = SlipStats::default();
        let mut wanted = Vec::new();
        let mut speeds = Vec::with_capacity(k * n);
        let mut omegas = Vec::with_capacity(k);
        let mut all_slips = Vec::with_capacity(k * n);
        for_each_command(kin, commands, drive, |w, v, omega, slips| {
            stats.add(kin, w, omega, slips);
            wanted.extend(w.copied());
            speeds.extend_from_slice(v);
            omegas.push(*omega);
            all_slips.extend_from_slice(slips);
        });
        let summary = Summary::new(kin, &stats);
        Simulation {
            radius: kin.radius(),
            rollers: n,
            wanted,
            speeds,
            omegas,
            slips: all_slips,
            summary,
        }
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

    /// Roller speeds of command k (m/s).
    pub fn roller_speeds(&self, k: usize) -> &[f64] {
        &self.speeds[k * self.rollers..(k + 1) * self.rollers]
    }

    /// Sphere angular velocity ω of command k (rad/s).
    pub fn omega(&self, k: usize) -> Vector3<f64> {
        self.omegas[k]
    }

    /// Travel velocity V = r (ω_y, −ω_x) (paper eq. 16).
    pub fn velocity(&self, k: usize) -> Vector2<f64> {
        let w = self.omegas[k];
        Vector2::new(w.y, -w.x) * self.radius
    }

    /// Achieved heading φ = atan2(V_y, V_x) in [0°, 360°) (paper eq. 17); `None` when the
    /// sphere does not travel (‖V‖ at round-off level of the roller speeds).
    pub fn direction(&self, k: usize) -> Option<f64> {
        let v = self.velocity(k);
        let scale = self
            .roller_speeds(k)
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        (v.norm() > 1e-12 * scale).then(|| degrees_in_circle(v.y.atan2(v.x).to_degrees()))
    }

    /// Slips Π_i ζ_i of command k (m/s), one per contact.
    pub fn slips(&self, k: usize) -> &[Vector3<f64>] {
        &self.slips[k * self.rollers..(k + 1) * self.rollers]
    }

    /// Min/max slip speed of contact `i` over the wanted headings, `None` without headings.
    pub fn slip_extrema(&self, i: usize) -> Option<SlipExtrema> {
        if self.wanted.len() != self.len() || self.is_empty() {
            return None;
        }
        let headings: Vec<f64> = self.wanted.iter().map(|w| w.heading).collect();
        let scale = self
            .wanted
            .iter()
            .map(|w| w.speed)
            .fold(self.summary.peak_slip, f64::max);
        Some(SlipExtrema::find(
            &headings,
            |k| self.slips(k)[i].norm(),
            1e-9 * scale,
        ))
    }
}
