//! Design optimisation (docs/models.md, "Design optimisation"): which arrangement minimises
//! slip over the motions the machine must make, under hard holding constraints.
//!
//! A [`Design`] names a layout template whose angles are fixed or free in a range, the
//! constraints, the objective and the solver settings. [`Design::evaluate`] scores one
//! parameter vector; [`search::optimize`] finds the best, and [`snap`] moves the best few to
//! round values where that costs nothing (docs/models.md, "Snapping to round values"). With `design.robust` every design
//! is also scored over its tolerance box ([`robust`]).

mod cost;
mod dry;
pub mod probe;
pub mod robust;
pub mod search;
pub mod snap;
pub mod swarm;

use std::fmt;

use nalgebra::Vector3;
use serde::Serialize;

use crate::commands::CommandSet;
use crate::evaluator::CommandFailure;
use crate::evaluator::Evaluator;
use crate::geometry::{ContactKind, Layout, Roller, great_circle_angle, reported_degrees, symmetric_rollers};
use crate::inline::PerContact;
use crate::metrics::{Metrics, Summary};
use crate::model::{Kinematics, Model};
use crate::names::{Keyword, keywords};
pub use dry::Memo;
pub use robust::Robust;

/// An angle of the template (radians): fixed, or free within [lo, hi].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Angle {
    /// A fixed value.
    Fixed(f64),
    /// A free parameter within the range.
    Free(f64, f64),
}

/// One contact of the template.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollerTemplate {
    /// θ1.
    pub azimuth: Angle,
    /// θ2, the holding angle.
    pub elevation: Angle,
    /// ψ.
    pub tilt: Angle,
    /// Contact kind.
    pub kind: ContactKind,
    /// c_i = μ_i N_i.
    pub weight: f64,
}

impl Angle {
    /// The value, or the lower bound of a range.
    pub fn lower(self) -> f64 {
        match self {
            Angle::Fixed(x) | Angle::Free(x, _) => x,
        }
    }

    /// [lo, hi]: the range, or [x, x] for a fixed value.
    pub fn range(self) -> (f64, f64) {
        match self {
            Angle::Fixed(x) => (x, x),
            Angle::Free(lo, hi) => (lo, hi),
        }
    }
}

impl RollerTemplate {
    /// The contact with every free angle at its lower bound (exact for fixed templates).
    pub fn at_lower_bounds(&self) -> Roller {
        let (azimuth, elevation, tilt) = (self.azimuth.lower(), self.elevation.lower(), self.tilt.lower());
        Roller { azimuth, elevation, tilt, kind: self.kind, weight: self.weight }
    }
}

/// The layout family searched.
#[derive(Debug, Clone, PartialEq)]
pub enum Template {
    /// N-fold symmetry: azimuths offset + 360°·j/N, one elevation and one tilt for all.
    Symmetric { count: usize, first: RollerTemplate },
    /// Every contact with its own angles.
    Rollers(Vec<RollerTemplate>),
}

/// Hard constraints (radians where angles).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Constraints {
    /// Every elevation within [min, max].
    pub holding: Option<(f64, f64)>,
    /// Smallest great-circle angle between contact points.
    pub min_separation: Option<f64>,
    /// Smallest achieved / commanded speed over the commands.
    pub min_transmission: Option<f64>,
    /// Largest roller speed over the commanded surface speed (`summary.max_roller_speed_ratio`);
    /// `None` (or 0 in a file) turns it off.
    pub max_roller_speed_ratio: Option<f64>,
    /// Largest condition number of K; a K of rank < 3 violates it.
    pub max_condition: Option<f64>,
}

/// The roller speed ratio above which a summary warns: a roller faster than 3 times the
/// ball's commanded surface speed. Not a default constraint: near a rank-2 optimum (the paper
/// holder's tilt 0) the exact drive's speeds jump (D⁺ against D⁻¹), so a limit of 3 leaves the
/// optimum an isolated feasible point that a search misses (docs/models.md).
pub const DEFAULT_MAX_ROLLER_SPEED_RATIO: f64 = 3.0;

/// The violation of `max_condition` by a K of rank < 3 (whose condition is infinite).
pub const RANK_DEFICIENT_CONDITION: f64 = 1e6;

/// The `min_transmission` of a slip-ratio objective when the file gives none
/// (docs/problem-files.md, "Design"): slip divided by the commanded speed rewards a layout
/// whose rollers turn while the ball stands still, so the ball must make at least half the
/// commanded speed. `min_transmission: 0` turns it off.
pub const DEFAULT_MIN_TRANSMISSION: f64 = 0.5;

/// Below this transmission `optimize` warns that the best layout lags the commanded motion.
pub const WARN_TRANSMISSION: f64 = 0.9;

impl Constraints {
    /// These constraints with the defaults an objective implies: `min_transmission`
    /// [`DEFAULT_MIN_TRANSMISSION`] for the slip-ratio objectives when it was not given.
    pub fn defaulted(self, objective: Objective) -> Self {
        let slip_ratio = objective != Objective::Condition;
        let default = slip_ratio.then_some(DEFAULT_MIN_TRANSMISSION);
        Constraints { min_transmission: self.min_transmission.or(default), ..self }
    }
}

keywords! {
    /// What is minimised, over the command set: slip divided by commanded speed.
    pub enum Objective {
        /// max over commands and contacts.
        PeakSlip => "peak-slip",
        /// mean over commands and contacts.
        MeanSlip => "mean-slip",
        /// root mean square over commands and contacts.
        RmsSlip => "rms-slip",
        /// Condition number σ_max/σ_min of K (1 = isotropic map from roller speeds to ω);
        /// a layout that cannot make every ω (rank < 3) violates it.
        Condition => "condition",
    }
}

impl Objective {
    /// The objective's value from a summary (absolute slip where there is no commanded speed).
    pub fn of(self, s: &Summary) -> f64 {
        match self {
            Objective::PeakSlip => s.peak_slip_ratio.unwrap_or(s.peak_slip),
            Objective::MeanSlip => s.mean_slip_ratio.unwrap_or(s.mean_slip),
            Objective::RmsSlip => s.rms_slip_ratio.unwrap_or(s.rms_slip),
            Objective::Condition => s.condition.unwrap_or(f64::INFINITY),
        }
    }

    /// The objective from the metrics alone: the value [`Objective::of`] takes from the
    /// summary built of them. `None` for `condition`, which needs K's singular values.
    pub fn of_metrics(self, m: &Metrics) -> Option<f64> {
        self.of_slips(m.slips, m.slip_ratios)
    }

    /// A slip objective from (peak, mean, RMS) of the slip and of the slip ratio (`None`: no
    /// commanded speed, the slip counts); `None` for `condition`.
    fn of_slips(self, slips: [f64; 3], ratios: Option<[f64; 3]>) -> Option<f64> {
        let k = match self {
            Objective::PeakSlip => 0,
            Objective::MeanSlip => 1,
            Objective::RmsSlip => 2,
            Objective::Condition => return None,
        };
        Some(ratios.map_or(slips[k], |r| r[k]))
    }
}

keywords! {
    /// Which search to run.
    pub enum Method {
        /// Particle swarm over the box, then Nelder-Mead polish from the best points.
        ParticleSwarm => "particle-swarm",
        /// Nelder-Mead from `restarts` seeded random starts.
        NelderMead => "nelder-mead",
    }
}

/// Solver settings (`design.solver`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverSettings {
    /// Search method.
    #[serde(serialize_with = "method_name")]
    pub method: Method,
    /// Iterations (generations) of the swarm; each Nelder-Mead run gets
    /// [`SolverSettings::polish_iterations`].
    pub iterations: u64,
    /// Particles in the swarm.
    pub population: usize,
    /// Nelder-Mead starts.
    pub restarts: usize,
    /// Seed of every random choice: the same seed gives the same result.
    pub seed: u64,
}

fn method_name<S: serde::Serializer>(m: &Method, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(m.name())
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings { method: Method::ParticleSwarm, iterations: 200, population: 40, restarts: 8, seed: 1 }
    }
}

/// The ranges of the solver settings, which [`SolverSettings::validate`] checks (and the
/// problem parser through [`SolverSettings::check`]).
pub const ITERATIONS: std::ops::RangeInclusive<u64> = 1..=1_000_000;
/// Particles in a swarm: at least 2, so that particles can exchange information.
pub const POPULATION: std::ops::RangeInclusive<usize> = 2..=100_000;
/// Nelder-Mead starts besides the swarm's best.
pub const RESTARTS: std::ops::RangeInclusive<usize> = 0..=10_000;

/// A solver setting outside its range.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("design.solver.{field} must be within {min}..={max}, found {found}")]
pub struct SettingsError {
    /// The setting's name in `design.solver`.
    pub field: &'static str,
    /// Its range and the value found.
    pub min: u64,
    pub max: u64,
    pub found: i64,
}

impl SolverSettings {
    /// The range of the setting `field` (`iterations`, `population` or `restarts`;
    /// [`ITERATIONS`], [`POPULATION`], [`RESTARTS`]), `None` for another name.
    pub fn range(field: &str) -> Option<(u64, u64)> {
        let wide = |r: std::ops::RangeInclusive<usize>| (*r.start() as u64, *r.end() as u64);
        match field {
            "iterations" => Some((*ITERATIONS.start(), *ITERATIONS.end())),
            "population" => Some(wide(POPULATION)),
            "restarts" => Some(wide(RESTARTS)),
            _ => None,
        }
    }

    /// Checks a value given for the setting `field` (any integer, as a problem file may give
    /// it) against its [`SolverSettings::range`].
    pub fn check(field: &'static str, found: i64) -> Result<(), SettingsError> {
        let (min, max) = Self::range(field).unwrap_or((0, u64::MAX));
        let within = u64::try_from(found).is_ok_and(|x| (min..=max).contains(&x));
        if within { Ok(()) } else { Err(SettingsError { field, min, max, found }) }
    }

    /// Checks every setting against its range, in the manner of Clarabel's
    /// `DefaultSettings::validate`: the defaults pass, and the search refuses settings that
    /// do not.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let wide = |x: u64| i64::try_from(x).unwrap_or(i64::MAX);
        Self::check("iterations", wide(self.iterations))?;
        Self::check("population", wide(self.population as u64))?;
        Self::check("restarts", wide(self.restarts as u64))
    }

    /// Iterations of each Nelder-Mead run: 4 × max(`iterations`, 50). A simplex step moves one
    /// vertex where a swarm generation moves every particle, so the polish gets more steps,
    /// and at least 200 so that a short swarm still ends in a converged polish.
    pub fn polish_iterations(&self) -> u64 {
        self.iterations.max(50) * 4
    }
}

/// A complete design problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Sphere radius (m).
    pub radius: f64,
    /// The layout family.
    pub template: Template,
    /// Hard constraints.
    pub constraints: Constraints,
    /// What is minimised.
    pub objective: Objective,
    /// How.
    pub solver: SolverSettings,
    /// The motions the machine must make.
    pub commands: CommandSet,
    /// Slip model and drive policy.
    pub model: Model,
    /// `design.robust`: score every design over its tolerance box.
    pub robust: Option<Robust>,
}

/// Designs that violate a constraint cost this much more than any feasible one.
pub const INFEASIBLE: f64 = 1e6;

/// A violation above this (degrees, or 100 × a transmission shortfall) is more than rounding
/// the angles to 1e-9° can mend, and more than the search's cost and the evaluation's can
/// differ by ([`Design::reported`]).
pub const MENDABLE: f64 = 1.0;

/// The objective where the violation is 0, else [`INFEASIBLE`] + violation.
fn penalised(objective: f64, violation: f64) -> f64 {
    if violation == 0.0 { objective } else { INFEASIBLE + violation }
}

/// One scored parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The free parameters (radians).
    pub params: Vec<f64>,
    /// The layout they give.
    pub layout: Layout,
    /// Metrics over the command set (`None` if the friction solve failed).
    pub summary: Option<Summary>,
    /// Why the summary is missing, when the friction solve failed at a command (the cause that
    /// [`Violation::Failed`] reports).
    pub failure: Option<CommandFailure>,
    /// The objective (slip ratio) of the nominal layout.
    pub objective: f64,
    /// Under `design.robust`: the statistic of the objective over the tolerance box.
    pub robust_objective: Option<f64>,
    /// Total constraint violation (degrees, or 100 × transmission shortfall); 0 = feasible.
    /// Under `design.robust` the constraints over the whole tolerance box.
    pub violation: f64,
}

impl Evaluation {
    /// True when every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violation == 0.0
    }

    /// What the search minimises: the (robust) objective if feasible, else [`INFEASIBLE`] +
    /// violation.
    pub fn cost(&self) -> f64 {
        penalised(self.robust_objective.unwrap_or(self.objective), self.violation)
    }
}

/// Something about a search's best layout that the user should know although it is feasible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DesignWarning {
    /// The smallest transmission ‖V‖/|V_d| is below [`WARN_TRANSMISSION`] under a slip-ratio
    /// objective: the ball lags the commanded motion, and the slip ratio rewards that.
    LowTransmission { achieved: f64, constraint: Option<f64> },
}

impl fmt::Display for DesignWarning {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match *self {
            DesignWarning::LowTransmission { achieved, constraint } => {
                let limit = match constraint {
                    Some(min) if min > 0.0 => format!("constraints.min_transmission is {min}"),
                    _ => "constraints.min_transmission is off".to_string(),
                };
                write!(
                    f,
                    "the best layout's transmission is {achieved:.4} (< {WARN_TRANSMISSION}): the ball travels at \
                     {:.1} % of the commanded speed, and the slip ratio rewards a ball that lags; {limit}",
                    100.0 * achieved
                )
            }
        }
    }
}

/// One constraint a layout violates, with what was found (docs/models.md, "Design
/// optimisation"); angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// `holding`: `outside` contacts lie outside [min, max]; the worst is `contact` (0-based)
    /// at `elevation`.
    Holding { contact: usize, elevation: f64, min: f64, max: f64, outside: usize },
    /// `min_separation`: `pairs` pairs are closer than `min`; the closest is `contacts`, `angle` apart.
    Separation { contacts: (usize, usize), angle: f64, min: f64, pairs: usize },
    /// `min_transmission`: the smallest achieved / commanded speed is `achieved` < `min`.
    Transmission { achieved: f64, min: f64 },
    /// Wanted motions that the layout cannot produce under `exact` drive.
    Infeasible { commands: usize },
    /// The `condition` objective needs K of rank 3.
    Rank { rank: usize },
    /// `max_roller_speed_ratio`: a roller turns at `ratio` times the commanded surface speed.
    SpeedRatio { ratio: f64, max: f64 },
    /// `max_condition`: K's condition number is `condition` (`None`: rank < 3) > `max`.
    Condition { condition: Option<f64>, max: f64 },
    /// The friction solve failed, so nothing could be checked: at which command and what the
    /// solver said, when known ([`Design::violations_of`]).
    Failed { cause: Option<CommandFailure> },
}

keywords! {
    /// What a [`Violation`] violates: a key of `design.constraints`, or what else a design
    /// must meet (JSON `violations[].constraint`).
    pub enum Constraint {
        /// `holding`: every elevation within [min, max].
        Holding => "holding",
        /// `min_separation`: contact points at least this far apart.
        MinSeparation => "min_separation",
        /// `min_transmission`: achieved / commanded speed at least this.
        MinTransmission => "min_transmission",
        /// Every wanted motion produced under `exact` drive (`summary.infeasible_commands` = 0).
        InfeasibleCommands => "infeasible_commands",
        /// K of rank 3 under the `condition` objective.
        Rank => "rank",
        /// `max_roller_speed_ratio`: no roller faster than this many commanded surface speeds.
        MaxRollerSpeedRatio => "max_roller_speed_ratio",
        /// `max_condition`: K's condition number at most this.
        MaxCondition => "max_condition",
        /// The friction solve succeeded.
        Evaluation => "evaluation",
    }
}

keywords! {
    /// The unit of [`Violation::amount`] (JSON `violations[].unit`).
    pub enum ViolationUnit {
        /// Angles.
        Degrees => "degrees",
        /// A transmission shortfall.
        Transmission => "achieved / commanded speed",
        /// A number of commands.
        Commands => "commands",
        /// A number of missing ranks of K.
        Ranks => "ranks",
        /// Roller speed over commanded surface speed.
        SpeedRatio => "roller speed / commanded surface speed",
        /// A condition number.
        Condition => "condition number",
        /// No amount (the evaluation failed).
        Unitless => "none",
    }
}

impl Violation {
    /// What is violated.
    pub fn constraint(&self) -> Constraint {
        match self {
            Violation::Holding { .. } => Constraint::Holding,
            Violation::Separation { .. } => Constraint::MinSeparation,
            Violation::Transmission { .. } => Constraint::MinTransmission,
            Violation::Infeasible { .. } => Constraint::InfeasibleCommands,
            Violation::Rank { .. } => Constraint::Rank,
            Violation::SpeedRatio { .. } => Constraint::MaxRollerSpeedRatio,
            Violation::Condition { .. } => Constraint::MaxCondition,
            Violation::Failed { .. } => Constraint::Evaluation,
        }
    }

    /// By how much, in [`Violation::unit`]: degrees for angles, the transmission shortfall,
    /// a count of commands or of missing ranks.
    pub fn amount(&self) -> f64 {
        match *self {
            Violation::Holding { elevation, min, max, .. } => (min - elevation).max(elevation - max).to_degrees(),
            Violation::Separation { angle, min, .. } => (min - angle).to_degrees(),
            Violation::Transmission { achieved, min } => min - achieved,
            Violation::Infeasible { commands } => commands as f64,
            Violation::Rank { rank } => 3usize.saturating_sub(rank) as f64,
            Violation::SpeedRatio { ratio, max } => ratio - max,
            Violation::Condition { condition, max } => condition.map_or(RANK_DEFICIENT_CONDITION, |c| c - max),
            Violation::Failed { .. } => f64::NAN,
        }
    }

    /// The unit of [`Violation::amount`].
    pub fn unit(&self) -> ViolationUnit {
        match self {
            Violation::Holding { .. } | Violation::Separation { .. } => ViolationUnit::Degrees,
            Violation::Transmission { .. } => ViolationUnit::Transmission,
            Violation::Infeasible { .. } => ViolationUnit::Commands,
            Violation::Rank { .. } => ViolationUnit::Ranks,
            Violation::SpeedRatio { .. } => ViolationUnit::SpeedRatio,
            Violation::Condition { .. } => ViolationUnit::Condition,
            Violation::Failed { .. } => ViolationUnit::Unitless,
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let deg = |x: f64| format!("{:.2}°", x.to_degrees() + 0.0);
        let by = self.amount();
        // An amount that rounds to 0.00 (a rounding-level miss) in e-notation.
        let by_deg = if by >= 0.005 { format!("{by:.2}") } else { format!("{by:.2e}") };
        match *self {
            Violation::Holding { contact, elevation, min, max, outside } => write!(
                f,
                "holding: {outside} contact(s) outside [{}, {}]; contact {} at {} is {by_deg}° outside",
                deg(min),
                deg(max),
                contact + 1,
                deg(elevation)
            ),
            Violation::Separation { contacts: (i, j), angle, min, pairs } => write!(
                f,
                "min_separation: {pairs} pair(s) closer than {}; contacts {} and {} are {} apart, {by_deg}° too close",
                deg(min),
                i + 1,
                j + 1,
                deg(angle)
            ),
            Violation::Transmission { achieved, min } => {
                // Enough decimals (4 to 12) that the two numbers read apart.
                let text = |x: f64, d: usize| format!("{x:.d$}");
                let d = (4..12).find(|&d| text(achieved, d) != text(min, d)).unwrap_or(12);
                let short = if by >= 1e-4 { format!("{by:.4}") } else { format!("{by:.2e}") };
                write!(f, "min_transmission: transmission {} < {}, {short} short", text(achieved, d), text(min, d))
            }
            Violation::Infeasible { commands } => {
                write!(
                    f,
                    "infeasible_commands: {commands} wanted motion(s) cannot be produced by the layout (exact drive)"
                )
            }
            Violation::Rank { rank } => write!(f, "rank: K has rank {rank}; the condition objective needs rank 3"),
            Violation::SpeedRatio { ratio, max } => write!(
                f,
                "max_roller_speed_ratio: a roller turns at {ratio:.4} times the commanded surface speed (> {max})"
            ),
            Violation::Condition { condition: Some(c), max } => {
                write!(f, "max_condition: K's condition number is {c:.4e} (> {max})")
            }
            Violation::Condition { condition: None, max } => {
                write!(f, "max_condition: K has rank < 3, its condition number is infinite (> {max})")
            }
            Violation::Failed { ref cause } => {
                write!(f, "the friction solve failed, so the layout could not be scored")?;
                cause.as_ref().map_or(Ok(()), |c| write!(f, " ({c})"))
            }
        }
    }
}

impl Design {
    /// [`Design::violations`] of an evaluation, a failed friction solve with its cause.
    pub fn violations_of(&self, e: &Evaluation) -> Vec<Violation> {
        let mut list = self.violations(&e.layout, e.summary.as_ref());
        for v in &mut list {
            if let Violation::Failed { cause } = v {
                cause.clone_from(&e.failure);
            }
        }
        list
    }

    /// Every constraint that a layout with this summary (`None`: its evaluation failed)
    /// violates, the worst case of each; empty when it is feasible.
    pub fn violations(&self, layout: &Layout, summary: Option<&Summary>) -> Vec<Violation> {
        let mut out = Vec::new();
        let c = &self.constraints;
        if let Some((min, max)) = c.holding {
            let off = |e: f64| (min - e).max(e - max);
            let outside: Vec<(usize, f64)> = layout
                .rollers
                .iter()
                .enumerate()
                .map(|(i, r)| (i, r.elevation))
                .filter(|(_, e)| off(*e) > 0.0)
                .collect();
            if let Some(&(contact, elevation)) = outside.iter().reduce(|a, b| if off(b.1) > off(a.1) { b } else { a }) {
                out.push(Violation::Holding { contact, elevation, min, max, outside: outside.len() });
            }
        }
        if let Some(min) = c.min_separation {
            let n = layout.len();
            let pairs = (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j)));
            let angles: Vec<((usize, usize), f64)> =
                pairs.zip(layout.separations()).filter(|(_, a)| *a < min).collect();
            if let Some(&(contacts, angle)) = angles.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
                out.push(Violation::Separation { contacts, angle, min, pairs: angles.len() });
            }
        }
        let Some(s) = summary else {
            out.push(Violation::Failed { cause: None });
            return out;
        };
        if let (Some(min), Some(achieved)) = (c.min_transmission, s.min_transmission)
            && achieved < min
        {
            out.push(Violation::Transmission { achieved, min });
        }
        if s.infeasible_commands > 0 {
            out.push(Violation::Infeasible { commands: s.infeasible_commands });
        }
        if self.objective == Objective::Condition && s.rank < 3 {
            out.push(Violation::Rank { rank: s.rank });
        }
        if let Some(max) = c.max_roller_speed_ratio.filter(|m| *m > 0.0)
            && let Some(ratio) = s.max_roller_speed_ratio.filter(|r| *r > max)
        {
            out.push(Violation::SpeedRatio { ratio, max });
        }
        if let Some(max) = c.max_condition {
            let condition = (s.rank == 3).then_some(s.condition).flatten();
            if condition.is_none_or(|k| k > max) {
                out.push(Violation::Condition { condition, max });
            }
        }
        out
    }

    /// What the user should know about a layout this design found: a slip-ratio objective
    /// with transmission below [`WARN_TRANSMISSION`].
    pub fn warnings(&self, e: &Evaluation) -> Vec<DesignWarning> {
        let low = e.summary.as_ref().and_then(|s| s.min_transmission).filter(|t| *t < WARN_TRANSMISSION);
        match low {
            Some(achieved) if self.objective != Objective::Condition => {
                vec![DesignWarning::LowTransmission { achieved, constraint: self.constraints.min_transmission }]
            }
            _ => Vec::new(),
        }
    }

    /// Bounds [lo, hi] of the free parameters, in template order (azimuth, elevation, tilt).
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        let free = |t: &RollerTemplate| {
            [t.azimuth, t.elevation, t.tilt].into_iter().filter_map(|a| match a {
                Angle::Free(lo, hi) => Some((lo, hi)),
                Angle::Fixed(_) => None,
            })
        };
        match &self.template {
            Template::Symmetric { first, .. } => free(first).collect(),
            Template::Rollers(list) => list.iter().flat_map(free).collect(),
        }
    }

    /// The lowest and the highest elevation (radians) any layout of the template can have,
    /// over every contact.
    pub fn elevation_range(&self) -> (f64, f64) {
        let all = self.elevation_bounds();
        all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| (lo.min(b.0), hi.max(b.1)))
    }

    /// The largest `holding.min` and the smallest `holding.max` (radians) that every contact
    /// can still meet: the least of the contacts' highest elevations and the greatest of their
    /// lowest ones. A holding range above the first or below the second cannot be met.
    pub fn holding_limits(&self) -> (f64, f64) {
        let all = self.elevation_bounds();
        all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(top, bottom), b| (top.min(b.1), bottom.max(b.0)))
    }

    /// The holding range [min, max] (radians); [−90°, 90°] without `holding`, the range a
    /// sweep of one bound starts from ([`Design::set`]).
    pub fn holding_range(&self) -> (f64, f64) {
        self.constraints.holding.unwrap_or((-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2))
    }

    /// Each template contact's elevation range (lo, hi) in radians (one for a symmetric one).
    fn elevation_bounds(&self) -> Vec<(f64, f64)> {
        match &self.template {
            Template::Symmetric { first, .. } => vec![first.elevation.range()],
            Template::Rollers(list) => list.iter().map(|t| t.elevation.range()).collect(),
        }
    }

    /// The name of each free parameter, in the order of [`Design::bounds`]: `elevation`,
    /// `tilt` for a symmetric template, `roller 2 tilt` when every contact has its own.
    pub fn parameter_names(&self) -> Vec<String> {
        let free = |t: &RollerTemplate| {
            [("azimuth", t.azimuth), ("elevation", t.elevation), ("tilt", t.tilt)]
                .into_iter()
                .filter(|(_, a)| matches!(a, Angle::Free(..)))
                .map(|(n, _)| n)
                .collect::<Vec<_>>()
        };
        match &self.template {
            Template::Symmetric { first, .. } => free(first).into_iter().map(String::from).collect(),
            Template::Rollers(list) => list
                .iter()
                .enumerate()
                .flat_map(|(i, t)| free(t).into_iter().map(move |n| format!("roller {} {n}", i + 1)))
                .collect(),
        }
    }

    /// The layout of a parameter vector (values clamped into their bounds).
    pub fn layout(&self, params: &[f64]) -> Layout {
        let mut rollers = Vec::new();
        self.rollers_into(params, &mut rollers);
        Layout::new(self.radius, rollers)
    }

    /// The contacts of [`Design::layout`]`(params)` written into `rollers` (cleared first).
    pub(crate) fn rollers_into(&self, params: &[f64], rollers: &mut Vec<Roller>) {
        let mut next = params.iter().copied();
        let mut take = |a: Angle| match a {
            Angle::Fixed(x) => x,
            Angle::Free(lo, hi) => next.next().unwrap_or(lo).clamp(lo, hi),
        };
        let mut roller = |t: &RollerTemplate| {
            let (azimuth, elevation, tilt) = (take(t.azimuth), take(t.elevation), take(t.tilt));
            Roller { azimuth, elevation, tilt, kind: t.kind, weight: t.weight }
        };
        rollers.clear();
        match &self.template {
            Template::Symmetric { count, first } => rollers.extend(symmetric_rollers(*count, roller(first))),
            Template::Rollers(list) => rollers.extend(list.iter().map(roller)),
        }
    }

    /// Scores one parameter vector: layout, summary, objective and constraint violation.
    pub fn evaluate(&self, params: &[f64]) -> Evaluation {
        let layout = self.layout(params);
        Evaluation { params: self.clamped(params), ..self.judge(layout) }
    }

    /// `params` clamped into the parameter box (as an evaluation reports them).
    pub fn clamped(&self, params: &[f64]) -> Vec<f64> {
        self.bounds().iter().zip(params).map(|((lo, hi), x)| x.clamp(*lo, *hi)).collect()
    }

    /// The evaluation of `params` on its layout as reported ([`Layout::as_reported`], angles
    /// to 1e-9°), so that the summary of a result is the summary of the layout its files
    /// carry, even where the summary is ill-conditioned in the angles (a condition number of
    /// 3e7 moves by 2e-4 under that rounding). A feasible layout whose rounding would break an
    /// active constraint (by ~1e-9) keeps its unrounded evaluation ([`Design::evaluate`],
    /// taken only where the rounded layout is infeasible and `cost`, the search's cost of
    /// `params` if known, is not above [`INFEASIBLE`] + [`MENDABLE`]).
    pub fn reported(&self, params: &[f64], cost: Option<f64>) -> Evaluation {
        let layout = self.layout(params);
        let rounded = self.clamped(params).iter().map(|x| reported_degrees(*x).to_radians()).collect();
        let rounded = Evaluation { params: rounded, ..self.judge(layout.as_reported()) };
        if rounded.feasible() || cost.is_some_and(|c| c > INFEASIBLE + MENDABLE) {
            return rounded;
        }
        let unrounded = self.evaluate(params);
        if unrounded.feasible() { unrounded } else { rounded }
    }

    /// Scores a given layout against this design's objective and constraints (no parameters),
    /// over the tolerance box under `design.robust`.
    pub fn judge(&self, layout: Layout) -> Evaluation {
        let summary = Evaluator::new(self.model, &self.commands).summary(&Kinematics::new(&layout));
        let failure = summary.as_ref().err().cloned();
        self.robust_score(Evaluation { failure, ..self.score(layout, summary.ok()) })
    }

    /// Scores a layout whose summary over this design's commands is already known (`None`
    /// when its evaluation failed): the nominal layout alone ([`Design::robust_score`] adds
    /// the tolerance box).
    pub fn score(&self, layout: Layout, summary: Option<Summary>) -> Evaluation {
        let (objective, violation) = self.rate_summary(summary.as_ref());
        let violation = violation + self.layout_violation(&layout);
        Evaluation { params: Vec::new(), layout, summary, failure: None, objective, robust_objective: None, violation }
    }

    /// The holding and separation shortfalls of `layout` ([`Design::geometric_violation`]
    /// with its rollers' normals).
    fn layout_violation(&self, layout: &Layout) -> f64 {
        let normals: PerContact<Vector3<f64>> = layout.rollers.iter().map(|r| r.frame().normal).collect();
        self.geometric_violation(&layout.rollers, |i| normals[i])
    }

    /// [`Design::rate`] of a summary's metrics and structural numbers.
    fn rate_summary(&self, summary: Option<&Summary>) -> (f64, f64) {
        let structure = || summary.map_or((0, None), |s| (s.rank, s.condition));
        self.rate(summary.map(Summary::metrics).as_ref(), structure)
    }

    /// The objective and the constraint violation that a layout's metrics decide (infeasible
    /// commands, transmission, the roller speed ratio, and where the `condition` objective or
    /// `max_condition` needs them the rank and condition of K that `structure` gives;
    /// [`INFEASIBLE`] when the metrics are missing).
    fn rate(&self, metrics: Option<&Metrics>, structure: impl FnOnce() -> (usize, Option<f64>)) -> (f64, f64) {
        let Some(m) = metrics else { return (f64::INFINITY, INFEASIBLE) };
        let mut violation = self.motion_violation(m.infeasible_commands, m.min_transmission, m.max_roller_speed_ratio);
        let needs_structure = self.objective == Objective::Condition || self.constraints.max_condition.is_some();
        let (rank, condition) = if needs_structure { structure() } else { (3, None) };
        let objective = match self.objective.of_metrics(m) {
            Some(objective) => objective,
            None => {
                violation += 3usize.saturating_sub(rank) as f64;
                condition.unwrap_or(f64::INFINITY)
            }
        };
        if let Some(max) = self.constraints.max_condition {
            let condition = (rank == 3).then_some(condition).flatten();
            violation += condition.map_or(RANK_DEFICIENT_CONDITION, |k| (k - max).max(0.0));
        }
        (objective, violation)
    }

    /// The violation of the constraints on the motion: one per infeasible command, 100 ×
    /// the shortfall of the transmission below `min_transmission`, and the excess of the
    /// roller speed ratio `speed_ratio` over `max_roller_speed_ratio`.
    fn motion_violation(
        &self,
        infeasible_commands: usize,
        min_transmission: Option<f64>,
        speed_ratio: Option<f64>,
    ) -> f64 {
        let short = match (self.constraints.min_transmission, min_transmission) {
            (Some(min), Some(t)) => 100.0 * (min - t).max(0.0),
            _ => 0.0,
        };
        let fast = match (self.constraints.max_roller_speed_ratio.filter(|m| *m > 0.0), speed_ratio) {
            (Some(max), Some(r)) => (r - max).max(0.0),
            _ => 0.0,
        };
        infeasible_commands as f64 + short + fast
    }

    /// Holding and separation shortfalls in degrees, of contacts `rollers` whose unit normals
    /// are `normal(i)`. A pair whose cosine is below cos(min) − 1e-12 is farther apart than the
    /// minimum by far more than rounding and adds 0 without its angle being taken.
    fn geometric_violation(&self, rollers: &[Roller], normal: impl Fn(usize) -> Vector3<f64>) -> f64 {
        let mut v = 0.0;
        if let Some((lo, hi)) = self.constraints.holding {
            for r in rollers {
                v += (lo - r.elevation).max(0.0).to_degrees() + (r.elevation - hi).max(0.0).to_degrees();
            }
        }
        if let Some(min) = self.constraints.min_separation {
            let n = rollers.len();
            let near = min.cos() - 1e-12;
            let pairs = (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j)));
            v += pairs
                .map(|(i, j)| (normal(i), normal(j)))
                .map(
                    |(a, b)| {
                        if a.dot(&b) < near { 0.0 } else { (min - great_circle_angle(&a, &b)).max(0.0).to_degrees() }
                    },
                )
                .sum::<f64>();
        }
        v
    }
}

keywords! {
    /// The design settings a trade-off sweep can vary (`optimize --sweep NAME=…`).
    pub enum Sweepable {
        /// The lower holding bound (degrees).
        HoldingMin => "holding.min",
        /// The upper holding bound (degrees).
        HoldingMax => "holding.max",
        /// The smallest angle between contacts (degrees).
        MinSeparation => "min_separation",
        /// The smallest transmission (achieved / commanded speed).
        MinTransmission => "min_transmission",
    }
}

impl Sweepable {
    /// The values a sweep may give it, as a problem file may: [−90, 90] degrees for the
    /// holding bounds, [0, 180] degrees for the separation, [0, 10] for the transmission.
    pub fn range(self) -> (f64, f64) {
        match self {
            Sweepable::HoldingMin | Sweepable::HoldingMax => (-90.0, 90.0),
            Sweepable::MinSeparation => (0.0, 180.0),
            Sweepable::MinTransmission => (0.0, 10.0),
        }
    }
}

impl Design {
    /// Sets one constraint (angles in degrees), for trade-off sweeps.
    pub fn set(&mut self, parameter: Sweepable, value: f64) {
        let holding = self.holding_range();
        let c = &mut self.constraints;
        match parameter {
            Sweepable::HoldingMin => c.holding = Some((value.to_radians(), holding.1)),
            Sweepable::HoldingMax => c.holding = Some((holding.0, value.to_radians())),
            Sweepable::MinSeparation => c.min_separation = Some(value.to_radians()),
            Sweepable::MinTransmission => c.min_transmission = Some(value),
        }
    }
}

#[cfg(test)]
mod violation_text {
    use super::Violation;

    /// A shortfall below the fourth decimal still reads as one: the numbers apart, the
    /// amount in e-notation.
    #[test]
    fn a_tiny_transmission_shortfall_reads_apart() {
        let text = Violation::Transmission { achieved: 0.5 - 3e-9, min: 0.5 }.to_string();
        assert_eq!(text, "min_transmission: transmission 0.499999997 < 0.500000000, 3.00e-9 short");
        let text = Violation::Transmission { achieved: 0.45, min: 0.5 }.to_string();
        assert_eq!(text, "min_transmission: transmission 0.4500 < 0.5000, 0.0500 short");
        let (min, max) = (20f64.to_radians(), 60f64.to_radians());
        let holding = |e: f64| Violation::Holding { contact: 0, elevation: e, min, max, outside: 1 }.to_string();
        assert!(holding(min - 1e-11).ends_with("contact 1 at 20.00° is 5.73e-10° outside"), "{}", holding(min - 1e-11));
        assert!(
            holding(min - 10f64.to_radians()).ends_with("is 10.00° outside"),
            "{}",
            holding(min - 10f64.to_radians())
        );
    }
}

#[cfg(test)]
mod settings {
    use super::{SettingsError, SolverSettings};

    /// The defaults pass; each count is refused one past either end of the range
    /// docs/problem-files.md gives it, and accepted at the ends.
    #[test]
    fn the_defaults_validate_and_each_range_is_checked_at_its_ends() {
        assert_eq!(SolverSettings::default().validate(), Ok(()));
        for (field, min, max) in [("iterations", 1, 1_000_000), ("population", 2, 100_000), ("restarts", 0, 10_000)] {
            assert_eq!(SolverSettings::range(field), Some((min, max)));
            for ok in [min as i64, max as i64] {
                assert_eq!(SolverSettings::check(field, ok), Ok(()), "{field} = {ok}");
            }
            for found in [min as i64 - 1, max as i64 + 1, -7] {
                assert_eq!(SolverSettings::check(field, found), Err(SettingsError { field, min, max, found }));
            }
        }
        let one = SolverSettings { population: 1, ..SolverSettings::default() };
        let error = one.validate().unwrap_err();
        assert_eq!(error.to_string(), "design.solver.population must be within 2..=100000, found 1");
    }
}
