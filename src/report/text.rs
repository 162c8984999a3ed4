//! Human-readable text: the tables `simulate`, `inverse`, `paper` and `optimize` print.

use std::fmt::Write as _;

use super::json::command_json;
use super::warnings;
use crate::design::Design;
use crate::design::search::{DesignResult, Phase, PolishStatus};
use crate::design::snap::SNAP_STEP_DEGREES;
use crate::geometry::Layout;
use crate::model::Kinematics;
use crate::names::Keyword;
use crate::noslip::slip_free;
use crate::paper::PatternResult;
use crate::simulation::Simulation;

/// `x` with `digits` decimals, `-` when there is none.
pub fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "-".to_string(), |v| fixed(v, digits))
}

/// `v` with `digits` decimals, without a sign when it prints as zero (never `-0.0000`).
pub fn fixed(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Which columns the per-command table of [`simulation_text`] shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandColumns {
    /// `simulate`: achieved direction, ω, ‖V‖ and the slip speeds.
    Motion,
    /// `inverse`: the roller speeds, ‖V‖, feasibility and the reason when infeasible.
    Speeds,
}

/// One line per contact: kind, angles in degrees, weight.
fn contact_lines(layout: &Layout) -> String {
    let mut out = String::new();
    for (i, r) in layout.rollers.iter().enumerate() {
        // Values that print as 0.000 print without a sign.
        let deg = |x: f64| fixed(x.to_degrees(), 3);
        let (a, e, t) = (deg(r.azimuth), deg(r.elevation), deg(r.tilt));
        let kind = r.kind.name();
        writeln!(
            out,
            "   contact {}: {kind:<7} azimuth {a:>8}°  elevation {e:>7}°  tilt {t:>8}°  weight {}",
            i + 1,
            r.weight
        )
        .unwrap();
    }
    out
}

/// A human-readable summary and command table of one simulation. At most `rows` commands
/// are listed (evenly spaced); `--json` or `--out` give all of them.
pub fn simulation_text(
    name: &str,
    layout: &Layout,
    kin: &Kinematics,
    sim: &Simulation,
    rows: usize,
    columns: CommandColumns,
) -> String {
    let mut out = String::new();
    let s = &sim.summary;
    writeln!(out, "== {name}: {} contacts, r = {} m", layout.len(), layout.radius).unwrap();
    out.push_str(&contact_lines(layout));
    let (p, m) = (s.peak_slip_ratio, s.mean_slip_ratio);
    let travel = [s.min_transmission, s.max_transmission, s.max_heading_error];
    write!(out, "   slip: peak {:.4} m/s, mean {:.4}, rms {:.4}", s.peak_slip, s.mean_slip, s.rms_slip).unwrap();
    if p.is_some() || m.is_some() {
        write!(out, "; slip ratio peak {}, mean {}", fmt_opt(p, 4), fmt_opt(m, 4)).unwrap();
    }
    write!(out, "\n   speed {:.4}..{:.4} m/s", s.min_speed, s.max_speed).unwrap();
    if travel.iter().any(Option::is_some) {
        let [lo, hi, heading] = travel;
        write!(
            out,
            ", transmission {}..{}, max heading error {}°",
            fmt_opt(lo, 4),
            fmt_opt(hi, 4),
            fmt_opt(heading, 3)
        )
        .unwrap();
    }
    if [p, m].iter().chain(&travel).all(Option::is_none) {
        // Measured roller speeds (docs/problem-files.md): no wanted motion to compare with.
        out.push_str(
            " (no slip ratio, transmission or heading error: the rows give roller speeds, not a wanted motion)",
        );
    }
    out.push('\n');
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
    out.push_str(&command_table(sim, rows, columns));
    out
}

/// Most contacts the per-command table has a column for.
const TABLE_CONTACTS: usize = 6;

fn command_table(sim: &Simulation, rows: usize, columns: CommandColumns) -> String {
    let mut out = String::new();
    if sim.is_empty() || rows == 0 {
        return out;
    }
    let n = sim.roller_speeds(0).len().min(TABLE_CONTACTS);
    let more = if sim.roller_speeds(0).len() > n {
        format!(", contacts 1-{n} of {}", sim.roller_speeds(0).len())
    } else {
        String::new()
    };
    let what = match columns {
        CommandColumns::Motion => {
            "heading φ and achieved direction in °, ω in rad/s, travel speed ‖V‖ and slip speeds ‖ζ_i‖ in m/s"
        }
        CommandColumns::Speeds => {
            "heading φ in °, roller speeds v_i and travel speed ‖V‖ in m/s, whether the wanted motion is produced"
        }
    };
    writeln!(out, "   per command ({what}{more}):").unwrap();
    let head =
        |out: &mut String, cell: fn(usize) -> String| (1..=n).for_each(|i| write!(out, " {:>9}", cell(i)).unwrap());
    match columns {
        CommandColumns::Motion => {
            write!(out, "   {:>8} {:>9} {:>9} {:>9} {:>9} {:>8}", "heading", "dir", "ω_x", "ω_y", "ω_z", "‖V‖")
                .unwrap();
            head(&mut out, |i| format!("‖ζ{i}‖"));
        }
        CommandColumns::Speeds => {
            write!(out, "   {:>8}", "heading").unwrap();
            head(&mut out, |i| format!("v{i}"));
            write!(out, " {:>8}  produced", "‖V‖").unwrap();
        }
    }
    out.push('\n');
    let step = sim.len().div_ceil(rows).max(1);
    for k in (0..sim.len()).step_by(step) {
        out.push_str(&command_row(&command_json(sim, k, true), n, columns));
    }
    if columns == CommandColumns::Motion && sim.sticking(0).is_some() {
        out.push_str("   (* the contact sticks)\n");
    }
    if step > 1 {
        writeln!(out, "   (1 in {step} of {} commands shown; --json or --out DIR for all)", sim.len()).unwrap();
    }
    out
}

fn command_row(c: &super::json::CommandJson, n: usize, columns: CommandColumns) -> String {
    let mut out = String::new();
    let num = |x: f64| fixed(x, 4);
    match columns {
        CommandColumns::Motion => {
            write!(out, "   {:>8} {:>9}", fmt_opt(c.heading, 2), fmt_opt(c.direction, 3)).unwrap();
            let [x, y, z] = c.omega;
            write!(out, " {:>9} {:>9} {:>9} {:>8}", num(x), num(y), num(z), num(c.speed)).unwrap();
            let sticks = c.sticking.clone().unwrap_or_default();
            for (i, sp) in c.slip_speed.iter().enumerate().take(n) {
                let mark = if sticks.get(i) == Some(&true) { "*" } else { " " };
                write!(out, " {:>8}{mark}", num(*sp)).unwrap();
            }
            if c.feasible == Some(false) {
                out.push_str("  infeasible");
            }
        }
        CommandColumns::Speeds => {
            write!(out, "   {:>8}", fmt_opt(c.heading, 2)).unwrap();
            c.roller_speeds.iter().take(n).for_each(|v| write!(out, " {:>9}", num(*v)).unwrap());
            let produced = match (c.feasible, &c.reason) {
                (Some(false), Some(reason)) => format!("no: {reason}"),
                (Some(false), None) => "no".into(),
                _ => "yes".into(),
            };
            write!(out, " {:>8}  {produced}", num(c.speed)).unwrap();
        }
    }
    format!("{}\n", out.trim_end())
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

/// A human-readable report of one search.
pub fn optimize_text(name: &str, design: &Design, result: &DesignResult, elapsed_s: f64) -> String {
    let mut out = String::new();
    let b = &result.best;
    let verdict = if b.feasible() { "best feasible layout" } else { "NO FEASIBLE LAYOUT FOUND; closest" };
    writeln!(out, "== {name}: {verdict}, {} {:.6}", design.objective.name(), b.objective).unwrap();
    if let (Some(robust), Some(r)) = (b.robust_objective, &design.robust) {
        writeln!(
            out,
            "   robust: {} {} {robust:.6} over the tolerance box ({} samples); the line above is the nominal layout's",
            r.statistic().name(),
            design.objective.name(),
            r.samples()
        )
        .unwrap();
    }
    writeln!(out, "   {} evaluations in {elapsed_s:.3} s; {}", result.evaluations, status_text(&result.status))
        .unwrap();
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
    for v in design.violations_of(b) {
        writeln!(out, "   violated: {v}").unwrap();
    }
    if let Some(p) = &result.probe {
        let verdict = if p.is_fragile() { "FRAGILE" } else { "robust" };
        writeln!(
            out,
            "   probe: ±{}° on every angle, {} layouts: worst peak slip {:.4e} m/s (nominal {:.4e}): {verdict}",
            p.deviation_deg, p.evaluations, p.worst_peak_slip, p.nominal_peak_slip
        )
        .unwrap();
    }
    if result.candidates.len() > 1 {
        let by = design.objective.name();
        writeln!(
            out,
            "   other distinct candidates (feasible ones by {by}, lower is better; then infeasible ones by violation):"
        )
        .unwrap();
        for c in &result.candidates[1..] {
            let worst = design.violations_of(c).into_iter().next();
            let state = worst.map_or(String::new(), |v| format!(" (infeasible: {v})"));
            let robust = c.robust_objective.map_or(String::new(), |r| format!(" (robust {r:.6})"));
            let t = fmt_opt(c.summary.as_ref().and_then(|s| s.min_transmission), 4);
            let params = parameters(design, &c.params);
            writeln!(out, "     {:.6}{robust}{state}  transmission {t}  {params}", c.objective).unwrap();
        }
    }
    out
}

/// The free parameters by name: `elevation 35.54°, tilt 37.53°`.
pub fn parameters(design: &Design, params: &[f64]) -> String {
    let names = design.parameter_names();
    let named = names.iter().zip(params).map(|(n, x)| format!("{n} {}°", fixed(x.to_degrees(), 2)));
    let list: Vec<String> = named.collect();
    if list.is_empty() { "no free parameter".into() } else { list.join(", ") }
}

/// A search's status in words (the `solver.status` of docs/json.md): its phases, `; ` apart.
pub fn status_text(status: &[Phase]) -> String {
    let words: Vec<String> = status.iter().map(phase_text).collect();
    words.join("; ")
}

fn phase_text(phase: &Phase) -> String {
    match phase {
        Phase::NoFreeParameter => "no free parameter".into(),
        // The swarm runs all its generations; the words are argmin's (`MaxItersReached`).
        Phase::Swarm => "particle swarm: Maximum number of iterations reached".into(),
        Phase::Polish(p) => polish_text(p),
        Phase::Snap { moved, of } => {
            format!(
                "snap: {moved} of {of} candidates moved to round values (multiples of {SNAP_STEP_DEGREES}° or a bound)"
            )
        }
    }
}

/// The polish's runs: how many converged, stopped at the limit or failed, and the restarts.
fn polish_text(p: &PolishStatus) -> String {
    let mut polish =
        format!("nelder-mead: {} runs, {} converged (spread of the simplex's costs below 1e-13)", p.runs, p.converged);
    if p.stopped > 0 {
        polish.push_str(&format!(", {} stopped at the limit of {} iterations", p.stopped, p.iterations));
    }
    if p.restarted > 0 {
        polish.push_str(&format!(
            ", counted after the restarts (the {} that stopped lowest restarted from their ends with a fresh \
             simplex, {} fresh simplices in all, at most {} a run)",
            p.restarted,
            p.fresh,
            crate::design::search::POLISH_RESTARTS
        ));
    }
    if p.failed > 0 {
        polish.push_str(&format!(", {} failed", p.failed));
    }
    polish
}
