//! How a layout is scored under a command set, decided once (docs/models.md, "The
//! evaluator"). An [`Evaluator`] is chosen from the slip law, the drive, the command set and
//! the layout's symmetry, and holds the paths that give the metrics, tried in order until one
//! applies:
//!
//! - [`Path::LinearCircle`]: a linear law (least squares) where the commands stand for the
//!   whole circle of headings ([`Motions::circle`]): every metric over every heading at once
//!   ([`metrics::continuous`]);
//! - [`Path::LinearColumns`]: a linear law over listed wanted motions: the response summed
//!   column-wise (`metrics::lanes`);
//! - [`Path::DryPeriod`]: dry friction with the `tangent` drive over the circle: the
//!   equilibrium followed along one period of 2π/N headings ([`dry_circle`]);
//! - [`Path::Fundamental`]: an N-fold symmetric layout, command by command over the first
//!   1/N of evenly spaced headings (each orbit counts equally; the infeasible commands N
//!   times; see [`Evaluator::symmetric`]);
//! - [`Path::Commands`]: command by command ([`commands`]), which always applies.
//!
//! [`Evaluator::metrics`] gives the statistics alone (what a design cost needs),
//! [`Evaluator::summary`] adds K's structural numbers ([`Structure`]) in the one place a
//! [`Summary`] is built, [`Evaluator::run`] also shows every command's outcome (the
//! allocating variant behind `Simulation`), and [`Evaluator::in_place`] scores the linear
//! paths without heap allocation (the design loop). A new capability (a floor contact, a
//! motor envelope) is a new path here, chosen in [`Evaluator::new`].

pub mod commands;
pub mod dry_circle;
mod in_place;

use smallvec::SmallVec;

use crate::commands::{CommandSet, Motions};
use crate::metrics::{self, Metrics, SlipStats, Structure, Summary};
use crate::model::least_squares::speed_ratio;
use crate::model::{CircleResponse, DrivePolicy, Kinematics, Model, SlipLaw};
pub use commands::{CommandEvaluator, CommandFailure, Miss, Outcome, for_each_command};
use dry_circle::Probe;
use dry_circle::peak::DryPeak;

/// One way to the metrics of a layout over the command set (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    /// A linear law over the whole circle of headings, exactly.
    LinearCircle,
    /// A linear law over the listed wanted motions, column-wise.
    LinearColumns,
    /// Dry friction (`tangent`) over one period of 2π/N of the circle; N = 1: the circle.
    DryPeriod(usize),
    /// Command by command over the first 1/N of evenly spaced headings of an N-fold
    /// symmetric layout, the infeasible commands counted N times.
    Fundamental(usize),
    /// Command by command.
    Commands,
}

/// The paths that score layouts under one model and command set (module docs).
#[derive(Debug, Clone)]
pub struct Evaluator<'c> {
    model: Model,
    commands: &'c CommandSet,
    paths: SmallVec<[Path; 4]>,
}

impl<'c> Evaluator<'c> {
    /// The evaluator of every command of `commands` under `model`: a linear law over wanted
    /// motions over the circle, else column-wise; dry friction with the `tangent` drive over
    /// the circle from one whole turn; everything else (and the dry turn where it fails)
    /// command by command.
    pub fn new(model: Model, commands: &'c CommandSet) -> Self {
        let mut paths = SmallVec::new();
        if let CommandSet::Motions(motions) = commands {
            if model.slip.is_linear() && !model.spin_per_command(motions.free_spin) {
                if motions.circle().is_some() {
                    paths.push(Path::LinearCircle);
                }
                paths.push(Path::LinearColumns);
            } else if model.is_dry_tangent() && motions.circle().is_some() {
                paths.push(Path::DryPeriod(1));
            }
        }
        if !paths.contains(&Path::LinearColumns) {
            paths.push(Path::Commands);
        }
        Evaluator { model, commands, paths }
    }

    /// The design search's evaluator of a layout that a turn by 2π/`fold` about z maps onto
    /// itself (`fold` = 1: any layout). Every slip law is invariant under that turn, so the
    /// command at heading φ + 2π/N gives the slips, speeds and heading error of the command at
    /// φ, the contacts renumbered: under a non-linear law dry friction over the circle takes
    /// one period of 2π/N, and headings spaced evenly over the whole circle with a count N
    /// divides are taken over their first 1/N (the same peak, mean and RMS, speed extrema and
    /// heading error; 1/N of the infeasible commands, up to the solvers' tolerance at a
    /// threshold), before the paths of [`Evaluator::new`]. Linear laws are exact over the
    /// circle and keep those.
    pub fn symmetric(model: Model, commands: &'c CommandSet, fold: usize) -> Self {
        let every = Evaluator::new(model, commands);
        let CommandSet::Motions(motions) = commands else { return every };
        if fold < 2 || model.slip.is_linear() {
            return every;
        }
        let mut paths = SmallVec::new();
        if model.is_dry_tangent() && motions.circle().is_some() {
            paths.push(Path::DryPeriod(fold));
        }
        paths.push(Path::Fundamental(fold));
        paths.extend(every.paths);
        Evaluator { paths, ..every }
    }

    /// The paths, in the order they are tried.
    pub fn paths(&self) -> &[Path] {
        &self.paths
    }

    /// The same evaluator without its first path.
    pub fn rest(&self) -> Self {
        Evaluator { paths: self.paths.iter().skip(1).copied().collect(), ..self.clone() }
    }

    /// The model evaluated under.
    pub fn model(&self) -> Model {
        self.model
    }

    fn motions(&self) -> Option<&'c Motions> {
        match self.commands {
            CommandSet::Motions(m) => Some(m),
            CommandSet::RollerSpeeds { .. } => None,
        }
    }

    /// The metrics of the layout behind `kin` from the first path that applies (statistics
    /// only: no structural numbers of K).
    pub fn metrics(&self, kin: &Kinematics) -> Result<Metrics, CommandFailure> {
        for &path in &self.paths {
            if let Some(m) = self.by(path, kin) {
                return m;
            }
        }
        self.sampled(kin, self.commands)
    }

    /// The summary of the layout behind `kin` (JSON `summary`): [`Evaluator::metrics`] with
    /// the structural numbers of K.
    pub fn summary(&self, kin: &Kinematics) -> Result<Summary, CommandFailure> {
        Ok(summary(kin, &self.metrics(kin)?))
    }

    /// Every command's outcome shown to `visit` in order, and the summary: over every heading
    /// where a path gives it, else over the commands visited (the allocating variant behind
    /// `Simulation::run_with`).
    pub fn run(&self, kin: &Kinematics, mut visit: impl FnMut(&Outcome)) -> Result<Summary, CommandFailure> {
        let mut stats = SlipStats::default();
        stats.fallbacks = for_each_command(kin, self.commands, self.model, |o| {
            add(&mut stats, kin, o);
            visit(o);
        })?;
        let over_circle = |&path: &Path| match path {
            Path::LinearCircle | Path::DryPeriod(_) => self.by(path, kin).and_then(Result::ok),
            _ => None,
        };
        let metrics = self.paths.iter().find_map(over_circle).unwrap_or_else(|| Metrics::sampled(&stats));
        Ok(summary(kin, &metrics))
    }

    /// The metrics by one path; `None` where it does not apply (or, over the circle under dry
    /// friction, fails: the next path then answers).
    fn by(&self, path: Path, kin: &Kinematics) -> Option<Result<Metrics, CommandFailure>> {
        match path {
            Path::LinearCircle => self.linear_circle(kin).map(Ok),
            Path::LinearColumns => {
                let motions = self.motions()?;
                let response = self.model.slip.linear_response(kin, self.model.drive, motions.free_spin)?;
                Some(Ok(Metrics::sampled(&metrics::lanes::linear_stats(&response, motions))))
            }
            Path::DryPeriod(fold) => self.period(kin, fold).map(Ok),
            Path::Fundamental(fold) => self.fundamental(kin, fold),
            Path::Commands => Some(self.sampled(kin, self.commands)),
        }
    }

    /// [`Path::LinearCircle`].
    fn linear_circle(&self, kin: &Kinematics) -> Option<Metrics> {
        let motions = self.motions()?;
        motions.circle()?;
        let response = CircleResponse::new(kin, self.model.drive, motions.free_spin);
        metrics::over_circle(&response, motions)
    }

    /// [`Path::DryPeriod`].
    fn period(&self, kin: &Kinematics, fold: usize) -> Option<Metrics> {
        let motions = self.motions()?;
        let c = dry_circle::over_period(kin, motions, fold)?.ok()?;
        let max_roller_speed_ratio = tangent_speed_ratio(kin, motions);
        let over = Metrics::over_circle(&c.summary, 0, c.fallbacks);
        Some(Metrics { peak_heading: Some(c.peak_heading), max_roller_speed_ratio, ..over })
    }

    /// [`Path::Fundamental`].
    fn fundamental(&self, kin: &Kinematics, fold: usize) -> Option<Result<Metrics, CommandFailure>> {
        let mut spec = self.motions()?.spec()?;
        spec.headings = spec.headings.fundamental(fold)?;
        let reduced = CommandSet::Motions(Motions::from_spec(spec));
        let metrics = self.sampled(kin, &reduced);
        Some(metrics.map(|m| Metrics { infeasible_commands: m.infeasible_commands * fold, ..m }))
    }

    /// [`Path::Commands`] over `commands`.
    fn sampled(&self, kin: &Kinematics, commands: &CommandSet) -> Result<Metrics, CommandFailure> {
        let mut stats = SlipStats::default();
        stats.fallbacks = for_each_command(kin, commands, self.model, |o| add(&mut stats, kin, o))?;
        Ok(Metrics::sampled(&stats))
    }

    /// The period 2π/N of the first path where it is [`Path::DryPeriod`].
    pub fn dry_fold(&self) -> Option<usize> {
        match self.paths.first() {
            Some(&Path::DryPeriod(fold)) => Some(fold),
            _ => None,
        }
    }

    /// The metrics of the first path alone where it is [`Path::DryPeriod`] (with the heading
    /// of the peak, [`Metrics::peak_heading`]); `None` where it is not or fails.
    pub fn dry_period(&self, kin: &Kinematics) -> Option<Metrics> {
        self.period(kin, self.dry_fold()?)
    }

    /// Under [`Path::DryPeriod`] first: the peak slip and least travel speed alone over the
    /// period ([`dry_circle::peak`]); `None` otherwise or where it fails.
    pub fn dry_peak(&self, kin: &Kinematics) -> Option<DryPeak> {
        dry_circle::peak::over_period(kin, self.motions()?, self.dry_fold()?)?.ok()
    }

    /// Under [`Path::DryPeriod`] first: the headings (rad) probed one by one until `enough`
    /// ([`dry_circle::probe`]); `None` otherwise or where a solve fails.
    pub fn dry_probe(&self, kin: &Kinematics, headings: &[f64], enough: impl FnMut(&Probe) -> bool) -> Option<Probe> {
        self.dry_fold()?;
        dry_circle::probe(kin, self.motions()?, headings, enough)
    }
}

/// The one construction of a [`Summary`]: the metrics with the structural numbers of K.
fn summary(kin: &Kinematics, metrics: &Metrics) -> Summary {
    Summary::new(metrics, &Structure::of(kin))
}

/// The roller speed ratio of the `tangent` drive over `motions`
/// ([`speed_ratio::of_rows`]): the dry paths over the circle, whose speeds are the tangent ones.
pub fn tangent_speed_ratio(kin: &Kinematics, motions: &Motions) -> Option<f64> {
    let response = CircleResponse::new(kin, DrivePolicy::Tangent, motions.free_spin);
    speed_ratio::of_rows(response.speed_rows(), kin.radius(), motions)
}

/// Adds one command's outcome to the sums.
fn add(stats: &mut SlipStats, kin: &Kinematics, o: &Outcome) {
    stats.add(kin, o.wanted, &o.omega, o.slips);
    stats.add_speeds(o.speeds, o.wanted, kin.radius());
    stats.infeasible += usize::from(o.miss.is_some());
}
