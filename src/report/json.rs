//! JSON documents with the contract's field names (docs/json.md): serde structs built from
//! the library's results. Fields may be added, never renamed.

use serde::Serialize;

use super::warnings;
use crate::commands::{CommandSet, Headings, Spin};
use crate::compare::Comparison;
use crate::design::search::{DesignResult, Phase};
use crate::design::{Design, Evaluation, SolverSettings, Violation};
use crate::geometry::{Layout, reported_degrees};
use crate::metrics::Summary;
use crate::model::{DrivePolicy, Infeasibility, Kinematics, Model};
use crate::names::Keyword;
use crate::noslip::{SlipFree, no_slip_basis, slip_free};
use crate::simulation::{Miss, Outcome, Simulation};

/// One contact as written in JSON (angles in degrees).
#[derive(Debug, Clone, Serialize)]
pub struct RollerJson {
    pub kind: &'static str,
    pub azimuth: f64,
    pub elevation: f64,
    pub tilt: f64,
    pub weight: f64,
}

/// A layout as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct LayoutJson {
    pub radius: f64,
    pub rollers: Vec<RollerJson>,
}

impl From<&Layout> for LayoutJson {
    fn from(layout: &Layout) -> Self {
        let rollers = layout
            .rollers
            .iter()
            .map(|r| RollerJson {
                kind: r.kind.name(),
                azimuth: reported_degrees(r.azimuth),
                elevation: reported_degrees(r.elevation),
                tilt: reported_degrees(r.tilt),
                weight: r.weight,
            })
            .collect();
        LayoutJson { radius: layout.radius, rollers }
    }
}

/// The model as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct ModelJson {
    pub slip: &'static str,
    pub drive: &'static str,
    /// Creep speed s (m/s), under `creep` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub creep_speed: Option<f64>,
}

impl From<&Model> for ModelJson {
    fn from(m: &Model) -> Self {
        ModelJson { slip: m.slip.name(), drive: m.drive.name(), creep_speed: m.slip.creep_speed() }
    }
}

/// `commands` as a problem file gives them (docs/problem-files.md, "`commands:`"), so that a
/// result names the commands it ran and can be read back as a problem.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum CommandsJson {
    /// One speed, a spin or `free`, and the headings as given.
    Motions {
        /// |V_d| (m/s).
        speed: f64,
        /// ω_z (rad/s), a list of them, or `"free"`.
        spin: SpinJson,
        /// `{from, to, count}`, a list of degrees, or `"all"`.
        headings: HeadingsJson,
    },
    /// Explicit roller speeds, one row per command (m/s).
    RollerSpeeds {
        /// The rows.
        roller_speeds: Vec<Vec<f64>>,
    },
}

/// `spin`: a number (rad/s), a list of numbers or `"free"`.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum SpinJson {
    /// A fixed spin.
    Value(f64),
    /// Spins, each over every heading.
    List(Vec<f64>),
    /// `"free"`.
    Free(&'static str),
}

/// `headings`: a sweep, a list (degrees as given) or `"all"`.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum HeadingsJson {
    /// `{from, to, count}`.
    Sweep { from: f64, to: f64, count: usize },
    /// The listed headings.
    List(Vec<f64>),
    /// `"all"`.
    All(&'static str),
}

impl CommandsJson {
    /// The file form of a command set; `None` for wanted motions that were not given as one
    /// speed, spin and heading set (built in code from a list).
    pub fn of(commands: &CommandSet) -> Option<Self> {
        match commands {
            CommandSet::RollerSpeeds { rollers, speeds } => Some(CommandsJson::RollerSpeeds {
                roller_speeds: speeds.chunks((*rollers).max(1)).map(<[f64]>::to_vec).collect(),
            }),
            CommandSet::Motions(m) => {
                let spec = m.spec()?;
                let spin = match spec.spin {
                    Spin::Free => SpinJson::Free("free"),
                    Spin::Fixed(x) => SpinJson::Value(x),
                    Spin::List(list) => SpinJson::List(list),
                };
                let headings = match spec.headings {
                    Headings::Sweep { from, to, count } => HeadingsJson::Sweep { from, to, count },
                    Headings::List(list) => HeadingsJson::List(list),
                    Headings::All => HeadingsJson::All("all"),
                };
                Some(CommandsJson::Motions { speed: spec.speed, spin, headings })
            }
        }
    }
}

/// `sphere` of a problem file.
#[derive(Debug, Clone, Serialize)]
pub struct SphereJson {
    /// r (m).
    pub radius: f64,
}

/// What a search ran under, in the problem file's form (`optimize --json` `problem`): enough
/// to read the result back as a problem ([`crate::problem::parse_result`]).
#[derive(Debug, Clone, Serialize)]
pub struct ProblemJson {
    pub sphere: SphereJson,
    pub model: ModelJson,
    pub commands: CommandsJson,
}

impl ProblemJson {
    /// The design's sphere, model and commands; `None` as for [`CommandsJson::of`].
    pub fn of(design: &Design) -> Option<Self> {
        let commands = CommandsJson::of(&design.commands)?;
        Some(ProblemJson { sphere: SphereJson { radius: design.radius }, model: (&design.model).into(), commands })
    }
}

/// One command's result (JSON `commands[]`).
#[derive(Debug, Clone, Serialize)]
pub struct CommandJson {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading: Option<f64>,
    /// The rotation aimed at, ω_d (with the chosen spin under `spin: free`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wanted_omega: Option<[f64; 3]>,
    pub roller_speeds: Vec<f64>,
    pub omega: [f64; 3],
    pub velocity: [f64; 2],
    pub speed: f64,
    pub direction: Option<f64>,
    pub slip: Vec<[f64; 3]>,
    pub slip_speed: Vec<f64>,
    /// Friction force on the sphere per contact (N), under `coulomb`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_force: Option<Vec<[f64; 3]>>,
    /// Which contacts stick, under `coulomb`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sticking: Option<Vec<bool>>,
    /// Under `exact`: whether the layout can produce the wanted rotation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feasible: Option<bool>,
    /// Why not, when infeasible.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

fn triple(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Command k of a simulation as JSON; `exact` tells whether feasibility is reported.
pub fn command_json(sim: &Simulation, k: usize, exact: bool) -> CommandJson {
    outcome_json(&sim.outcome(k), sim.radius(), exact)
}

/// One command's outcome as JSON (also while streaming); `exact` as in [`command_json`].
pub fn outcome_json(o: &Outcome, radius: f64, exact: bool) -> CommandJson {
    let v = o.velocity(radius);
    CommandJson {
        heading: o.wanted.map(|m| m.heading),
        wanted_omega: o.target.map(|t| triple(&t)),
        roller_speeds: o.speeds.to_vec(),
        omega: triple(&o.omega),
        velocity: [v.x, v.y],
        speed: v.norm(),
        direction: o.direction(radius),
        slip: o.slips.iter().map(triple).collect(),
        slip_speed: o.slips.iter().map(|s| s.norm()).collect(),
        friction_force: o.forces.map(|f| f.iter().map(triple).collect()),
        sticking: o.sticking.map(<[bool]>::to_vec),
        feasible: (exact && o.wanted.is_some()).then_some(o.miss.is_none()),
        reason: o.miss.map(|m| miss_reason(&m)),
    }
}

/// Why a wanted motion is infeasible, with how far the speeds given instead miss it.
fn miss_reason(m: &Miss) -> String {
    // Components that print as 0.0000 print without a sign.
    let (n, d) = (m.by.norm(), m.by.normalize().map(|x| if x.abs() < 5e-5 { 0.0 } else { x }));
    match m.why {
        Infeasibility::OutOfRange => format!(
            "the layout cannot produce this rotation: ω misses it by {n:.3e} rad/s along [{:.4}, {:.4}, {:.4}], outside the range of K",
            d.x, d.y, d.z
        ),
        why => format!("{}; with the tangent speeds instead, ω misses it by {n:.3e} rad/s", why.reason()),
    }
}

/// One layout's simulation (the `simulate --json` object).
#[derive(Debug, Clone, Serialize)]
pub struct SimulationJson {
    pub name: String,
    pub model: ModelJson,
    pub layout: LayoutJson,
    pub commands: Vec<CommandJson>,
    pub summary: Summary,
    /// Orthonormal basis of the no-slip input space, one roller-speed vector each.
    pub no_slip_basis: Vec<Vec<f64>>,
    /// The rotations and travel directions that slip nowhere.
    pub slip_free: SlipFree,
    pub warnings: Vec<String>,
}

/// Builds the JSON object of one layout's simulation.
pub fn simulation_json(
    name: &str,
    model: &Model,
    layout: &Layout,
    kin: &Kinematics,
    sim: &Simulation,
) -> SimulationJson {
    SimulationJson {
        name: name.to_string(),
        model: model.into(),
        layout: layout.into(),
        commands: (0..sim.len()).map(|k| command_json(sim, k, model.drive == DrivePolicy::Exact)).collect(),
        summary: sim.summary.clone(),
        no_slip_basis: no_slip_basis(kin),
        slip_free: slip_free(kin),
        warnings: warnings(kin).into_iter().chain(super::summary_warnings(&sim.summary)).collect(),
    }
}

/// One violated constraint as written in JSON (`violations[]`).
#[derive(Debug, Clone, Serialize)]
pub struct ViolationJson {
    /// The [`crate::design::Constraint`] name: `holding`, `min_separation`, …
    pub constraint: &'static str,
    /// By how much, in `unit` (`null` when the evaluation failed).
    pub amount: Option<f64>,
    /// The [`crate::design::ViolationUnit`] name: `degrees`, `achieved / commanded speed`, …
    pub unit: &'static str,
    /// The same in words, naming the worst contact or pair.
    pub message: String,
}

impl From<&Violation> for ViolationJson {
    fn from(v: &Violation) -> Self {
        let amount = Some(v.amount()).filter(|x| x.is_finite());
        ViolationJson { constraint: v.constraint().name(), amount, unit: v.unit().name(), message: v.to_string() }
    }
}

/// One design as written in JSON (`best`, `candidates[]`).
#[derive(Debug, Clone, Serialize)]
pub struct DesignJson {
    pub layout: LayoutJson,
    pub objective: f64,
    /// Under `design.robust`: the statistic of the objective over the tolerance box.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robust_objective: Option<f64>,
    pub feasible: bool,
    /// Total constraint violation (degrees; 0 when feasible).
    pub violation: f64,
    /// Each violated constraint, the worst case of each (empty when feasible).
    pub violations: Vec<ViolationJson>,
    pub summary: Option<Summary>,
    /// `best` only: the layout under small mounting errors (docs/json.md, "`best.probe`").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub probe: Option<crate::design::probe::Probe>,
}

impl DesignJson {
    /// One evaluation of `design` as JSON.
    pub fn of(design: &Design, e: &Evaluation) -> Self {
        let finite = |x: f64| if x.is_finite() { x } else { f64::MAX };
        DesignJson {
            layout: (&e.layout).into(),
            objective: finite(e.objective),
            robust_objective: e.robust_objective.map(finite),
            feasible: e.feasible(),
            violation: finite(e.violation),
            violations: design.violations_of(e).iter().map(ViolationJson::from).collect(),
            summary: e.summary.clone(),
            probe: None,
        }
    }
}

/// Solver settings and status as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct SolverJson {
    #[serde(flatten)]
    pub settings: SolverSettings,
    /// Written in words ([`super::text::status_text`]).
    #[serde(serialize_with = "status_words")]
    pub status: Vec<Phase>,
}

fn status_words<S: serde::Serializer>(status: &[Phase], s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&super::text::status_text(status))
}

/// The `optimize --json` document.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeJson {
    pub name: String,
    pub objective: &'static str,
    pub model: ModelJson,
    /// The sphere, model and commands searched under, as the problem file gave them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<ProblemJson>,
    pub best: DesignJson,
    pub candidates: Vec<DesignJson>,
    pub evaluations: usize,
    pub elapsed_s: f64,
    pub feasible: bool,
    pub solver: SolverJson,
    /// What the user should know about `best` although it is feasible (e.g. a transmission
    /// below 0.9 under a slip-ratio objective); empty when nothing.
    pub warnings: Vec<String>,
}

/// Builds the `optimize` JSON of one search.
pub fn optimize_json(name: &str, design: &Design, result: &DesignResult, elapsed_s: f64) -> OptimizeJson {
    OptimizeJson {
        name: name.to_string(),
        objective: design.objective.name(),
        model: (&design.model).into(),
        problem: ProblemJson::of(design),
        best: DesignJson { probe: result.probe, ..DesignJson::of(design, &result.best) },
        candidates: result.candidates.iter().map(|e| DesignJson::of(design, e)).collect(),
        evaluations: result.evaluations,
        elapsed_s,
        feasible: result.best.feasible(),
        solver: SolverJson { settings: design.solver, status: result.status.clone() },
        warnings: design
            .warnings(&result.best)
            .iter()
            .map(ToString::to_string)
            .chain(result.probe.and_then(|p| p.warning()))
            .collect(),
    }
}

/// One point of `optimize --sweep --json`.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// The swept constraint's value.
    pub value: f64,
    pub objective: f64,
    pub feasible: bool,
    pub evaluations: usize,
    pub best: DesignJson,
}

/// The `optimize --sweep --json` document.
#[derive(Debug, Clone, Serialize)]
pub struct SweepJson {
    pub name: String,
    pub objective: &'static str,
    pub parameter: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<ProblemJson>,
    pub points: Vec<SweepPoint>,
    pub warnings: Vec<String>,
    pub elapsed_s: f64,
}

/// One candidate of `compare --json`.
#[derive(Debug, Clone, Serialize)]
pub struct ComparedJson {
    pub rank: usize,
    pub name: String,
    pub source: String,
    /// The value ranked by (lower is better).
    pub score: f64,
    /// False when the design's constraints are violated.
    pub feasible: bool,
    /// Total constraint violation (degrees) under the design, `null` without one.
    pub violation: Option<f64>,
    /// Under `design.robust`: the robust objective over the tolerance box.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robust_score: Option<f64>,
    /// Each violated constraint under the design (empty when feasible or without one).
    pub violations: Vec<ViolationJson>,
    /// Holding angles (elevations) in degrees, per contact.
    pub holding: Vec<f64>,
    /// Smallest angle between two contacts (degrees), `null` for one contact.
    pub min_separation: Option<f64>,
    pub layout: LayoutJson,
    pub summary: Summary,
}

/// The `compare --json` document.
#[derive(Debug, Clone, Serialize)]
pub struct ComparisonJson {
    pub ranked_by: &'static str,
    pub model: ModelJson,
    pub commands: usize,
    pub candidates: Vec<ComparedJson>,
}

/// Builds the `compare` JSON.
pub fn comparison_json(cmp: &Comparison, model: &Model) -> ComparisonJson {
    let finite = |x: f64| if x.is_finite() { x } else { f64::MAX };
    let candidates = cmp
        .entries
        .iter()
        .enumerate()
        .map(|(k, e)| ComparedJson {
            rank: k + 1,
            name: e.name.clone(),
            source: e.source.clone(),
            score: finite(e.score),
            feasible: e.feasible(),
            violation: e.violation.map(finite),
            robust_score: e.robust.map(finite),
            violations: e.violations.iter().map(ViolationJson::from).collect(),
            holding: e.layout.rollers.iter().map(|r| reported_degrees(r.elevation)).collect(),
            min_separation: e.layout.min_separation().map(reported_degrees),
            layout: (&e.layout).into(),
            summary: e.sim.summary.clone(),
        })
        .collect();
    ComparisonJson {
        ranked_by: cmp.ranked_by,
        model: model.into(),
        commands: cmp.entries.first().map_or(0, |e| e.sim.len()),
        candidates,
    }
}
