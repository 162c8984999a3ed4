//! Result documents: JSON with the contract's field names (DESIGN §6), CSV, and text tables.
//! Everything here builds strings or serde values; writing them is the caller's business.

pub mod document;
pub mod pages;

use std::fmt::Write as _;

use serde::Serialize;

use crate::contact::SlipModel;
use crate::design::search::DesignResult;
use crate::design::{Design, Evaluation, SolverSettings};
use crate::drive::DrivePolicy;
use crate::dry_drive::Infeasibility;
use crate::geometry::{Layout, reported_degrees};
use crate::kinematics::Kinematics;
use crate::metrics::Summary;
use crate::noslip::{SlipFree, no_slip_basis, slip_free};
use crate::paper::PatternResult;
use crate::simulation::Simulation;
use crate::simulation::{Miss, Model, Outcome};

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
        let creep_speed = if let SlipModel::Creep { speed } = m.slip { Some(speed) } else { None };
        ModelJson { slip: m.slip.name(), drive: m.drive.name(), creep_speed }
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
    let (n, d) = (m.by.norm(), m.by.normalize());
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
        warnings: warnings(kin),
    }
}

/// What a user should know about a layout before trusting its numbers.
pub fn warnings(kin: &Kinematics) -> Vec<String> {
    let dirs = kin.undetermined_directions();
    match dirs.len() {
        0 => Vec::new(),
        3 => vec!["no contact exerts friction: ω is undetermined in every direction; ω = 0 is reported".into()],
        _ => {
            let list: Vec<String> = dirs.iter().map(|d| format!("[{:.4}, {:.4}, {:.4}]", d.x, d.y, d.z)).collect();
            vec![format!(
                "the contacts exert no torque along {}: ω is undetermined there; the minimum-norm ω is reported",
                list.join(" and ")
            )]
        }
    }
}

/// Per-command data of several simulations as CSV, one row per (candidate, command).
pub fn commands_csv(entries: &[(&str, &Simulation)]) -> String {
    let n = entries.first().map_or(0, |(_, s)| if s.is_empty() { 0 } else { s.roller_speeds(0).len() });
    let mut out = csv_header(n);
    for (name, sim) in entries {
        for k in 0..sim.len() {
            out.push_str(&csv_row(name, k, &command_json(sim, k, false)));
        }
    }
    out
}

/// The CSV header line for `n` contacts.
pub fn csv_header(n: usize) -> String {
    let mut out = String::from("candidate,command,heading");
    for i in 1..=n {
        write!(out, ",v{i}").unwrap();
    }
    out.push_str(",omega_x,omega_y,omega_z,velocity_x,velocity_y,speed,direction");
    for i in 1..=n {
        write!(out, ",slip{i}_x,slip{i}_y,slip{i}_z,slip_speed{i}").unwrap();
    }
    out.push('\n');
    out
}

/// One CSV line: candidate `name`, command index `k`, its JSON values.
pub fn csv_row(name: &str, k: usize, c: &CommandJson) -> String {
    let mut out = String::new();
    write!(out, "{},{k},{}", csv_field(name), opt(c.heading)).unwrap();
    c.roller_speeds.iter().for_each(|v| write!(out, ",{v}").unwrap());
    let [wx, wy, wz] = c.omega;
    let [vx, vy] = c.velocity;
    write!(out, ",{wx},{wy},{wz},{vx},{vy},{},{}", c.speed, opt(c.direction)).unwrap();
    for (s, sp) in c.slip.iter().zip(&c.slip_speed) {
        write!(out, ",{},{},{},{sp}", s[0], s[1], s[2]).unwrap();
    }
    out.push('\n');
    out
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
}

/// One line per contact: kind, angles in degrees, weight.
fn contact_lines(layout: &Layout) -> String {
    let mut out = String::new();
    for (i, r) in layout.rollers.iter().enumerate() {
        // Values that print as 0.000 print without a sign.
        let shown = |x: f64| if x.abs() < 5e-4 { 0.0 } else { x };
        let (a, e, t) = (shown(r.azimuth.to_degrees()), shown(r.elevation.to_degrees()), shown(r.tilt.to_degrees()));
        let kind = r.kind.name();
        writeln!(
            out,
            "   contact {}: {kind:<7} azimuth {a:8.3}°  elevation {e:7.3}°  tilt {t:8.3}°  weight {}",
            i + 1,
            r.weight
        )
        .unwrap();
    }
    out
}

/// A human-readable summary and command table of one simulation. At most `rows` commands
/// are listed (evenly spaced); `--json` or `--out` give all of them.
pub fn simulation_text(name: &str, layout: &Layout, kin: &Kinematics, sim: &Simulation, rows: usize) -> String {
    let mut out = String::new();
    let s = &sim.summary;
    writeln!(out, "== {name}: {} contacts, r = {} m", layout.len(), layout.radius).unwrap();
    out.push_str(&contact_lines(layout));
    writeln!(
        out,
        "   slip: peak {:.4} m/s, mean {:.4}, rms {:.4}; slip ratio peak {}, mean {}",
        s.peak_slip,
        s.mean_slip,
        s.rms_slip,
        fmt_opt(s.peak_slip_ratio, 4),
        fmt_opt(s.mean_slip_ratio, 4)
    )
    .unwrap();
    writeln!(
        out,
        "   speed {:.4}..{:.4} m/s, transmission {}..{}, max heading error {}°",
        s.min_speed,
        s.max_speed,
        fmt_opt(s.min_transmission, 4),
        fmt_opt(s.max_transmission, 4),
        fmt_opt(s.max_heading_error, 3)
    )
    .unwrap();
    writeln!(
        out,
        "   K: rank {}, condition {}; no-slip input space dimension {}",
        s.rank,
        fmt_opt(s.condition, 4),
        s.no_slip_dimension
    )
    .unwrap();
    let free = slip_free(kin);
    let headings = if free.all_headings {
        "every heading".to_string()
    } else if free.headings.is_empty() {
        "none".to_string()
    } else {
        headings_list(&free.headings)
    };
    writeln!(out, "   slip-free travel directions: {headings}").unwrap();
    if s.infeasible_commands > 0 {
        writeln!(
            out,
            "   {} wanted motions cannot be produced by this layout (marked infeasible)",
            s.infeasible_commands
        )
        .unwrap();
    }
    for w in warnings(kin) {
        writeln!(out, "   warning: {w}").unwrap();
    }
    out.push_str(&command_table(sim, rows));
    out
}

fn command_table(sim: &Simulation, rows: usize) -> String {
    let mut out = String::new();
    if sim.is_empty() || rows == 0 {
        return out;
    }
    let n = sim.roller_speeds(0).len();
    write!(out, "   {:>8} {:>9}", "heading", "dir").unwrap();
    write!(out, " {:>9} {:>9} {:>9} {:>8}", "ω_x", "ω_y", "ω_z", "‖V‖").unwrap();
    for i in 1..=n.min(6) {
        write!(out, " {:>9}", format!("‖ζ{i}‖")).unwrap();
    }
    out.push('\n');
    let step = sim.len().div_ceil(rows).max(1);
    for k in (0..sim.len()).step_by(step) {
        let c = command_json(sim, k, true);
        write!(out, "   {:>8} {:>9}", fmt_opt(c.heading, 2), fmt_opt(c.direction, 3)).unwrap();
        write!(out, " {:>9.4} {:>9.4} {:>9.4} {:>8.4}", c.omega[0], c.omega[1], c.omega[2], c.speed).unwrap();
        let sticks = c.sticking.clone().unwrap_or_default();
        for (i, sp) in c.slip_speed.iter().enumerate().take(6) {
            let mark = if sticks.get(i) == Some(&true) { "*" } else { " " };
            write!(out, " {sp:>8.4}{mark}").unwrap();
        }
        if c.feasible == Some(false) {
            out.push_str("  infeasible");
        }
        out.push('\n');
    }
    if sim.sticking(0).is_some() {
        out.push_str("   (* the contact sticks)\n");
    }
    if step > 1 {
        writeln!(out, "   (1 in {step} of {} commands shown; --json or --out DIR for all)", sim.len()).unwrap();
    }
    out
}

/// The paper's slip table (paper §3) as text.
pub fn paper_text(patterns: &[PatternResult]) -> String {
    let mut out = String::from(
        "Paper §3: three constraint rollers at azimuths 30°, 150°, 270°, ψ = 0, 1 m/s over 360 headings\n",
    );
    for p in patterns {
        writeln!(
            out,
            "Pattern {:<4} elevation {:>4.1}°   travel speed {:.4}..{:.4} m/s",
            p.name, p.elevation, p.speed.min, p.speed.max
        )
        .unwrap();
        for (i, r) in p.rollers.iter().enumerate() {
            writeln!(
                out,
                "   roller {}: min slip {:.4} m/s at {}   max slip {:.4} m/s at {}",
                i + 1,
                r.min_slip,
                headings_list(&r.min_at),
                r.max_slip,
                headings_list(&r.max_at)
            )
            .unwrap();
        }
    }
    out
}

fn headings_list(at: &[f64]) -> String {
    if at.len() > 8 {
        return format!("every heading ({} samples)", at.len());
    }
    let degrees = |h: f64| if (h - h.round()).abs() < 1e-9 { format!("{}°", h.round()) } else { format!("{h:.3}°") };
    let list: Vec<String> = at.iter().map(|h| degrees(*h)).collect();
    list.join(", ")
}

/// One design as written in JSON (`best`, `candidates[]`).
#[derive(Debug, Clone, Serialize)]
pub struct DesignJson {
    pub layout: LayoutJson,
    pub objective: f64,
    pub feasible: bool,
    /// Total constraint violation (degrees; 0 when feasible).
    pub violation: f64,
    pub summary: Option<Summary>,
}

impl From<&Evaluation> for DesignJson {
    fn from(e: &Evaluation) -> Self {
        let finite = |x: f64| if x.is_finite() { x } else { f64::MAX };
        DesignJson {
            layout: (&e.layout).into(),
            objective: finite(e.objective),
            feasible: e.feasible(),
            violation: finite(e.violation),
            summary: e.summary.clone(),
        }
    }
}

/// Solver settings and status as written in JSON.
#[derive(Debug, Clone, Serialize)]
pub struct SolverJson {
    #[serde(flatten)]
    pub settings: SolverSettings,
    pub status: String,
}

/// The `optimize --json` document.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeJson {
    pub name: String,
    pub objective: &'static str,
    pub model: ModelJson,
    pub best: DesignJson,
    pub candidates: Vec<DesignJson>,
    pub evaluations: usize,
    pub elapsed_s: f64,
    pub feasible: bool,
    pub solver: SolverJson,
}

/// Builds the `optimize` JSON of one search.
pub fn optimize_json(name: &str, design: &Design, result: &DesignResult, elapsed_s: f64) -> OptimizeJson {
    OptimizeJson {
        name: name.to_string(),
        objective: design.objective.name(),
        model: (&design.model).into(),
        best: (&result.best).into(),
        candidates: result.candidates.iter().map(DesignJson::from).collect(),
        evaluations: result.evaluations,
        elapsed_s,
        feasible: result.best.feasible(),
        solver: SolverJson { settings: design.solver, status: result.status.clone() },
    }
}

/// A human-readable report of one search.
pub fn optimize_text(name: &str, design: &Design, result: &DesignResult, elapsed_s: f64) -> String {
    let mut out = String::new();
    let b = &result.best;
    let verdict = if b.feasible() { "best feasible layout" } else { "NO FEASIBLE LAYOUT FOUND; closest" };
    writeln!(out, "== {name}: {verdict}, {} {:.6}", design.objective.name(), b.objective).unwrap();
    writeln!(out, "   {} evaluations in {elapsed_s:.3} s; {}", result.evaluations, result.status).unwrap();
    out.push_str(&contact_lines(&b.layout));
    if let Some(s) = &b.summary {
        writeln!(
            out,
            "   slip ratio peak {}, mean {}, rms {}; transmission {}..{}; separation {}°",
            fmt_opt(s.peak_slip_ratio, 4),
            fmt_opt(s.mean_slip_ratio, 4),
            fmt_opt(s.rms_slip_ratio, 4),
            fmt_opt(s.min_transmission, 4),
            fmt_opt(s.max_transmission, 4),
            fmt_opt(b.layout.min_separation().map(f64::to_degrees), 2)
        )
        .unwrap();
    }
    if !b.feasible() {
        writeln!(out, "   constraint violation {:.4}", b.violation).unwrap();
    }
    if result.candidates.len() > 1 {
        writeln!(out, "   other distinct candidates:").unwrap();
        for c in &result.candidates[1..] {
            let angles: Vec<String> = c.params.iter().map(|x| format!("{:.2}°", x.to_degrees())).collect();
            let state = if c.feasible() { "" } else { " (infeasible)" };
            writeln!(out, "     {:.6}{state}  [{}]", c.objective, angles.join(", ")).unwrap();
        }
    }
    out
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
pub fn comparison_json(cmp: &crate::compare::Comparison, model: &Model) -> ComparisonJson {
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
