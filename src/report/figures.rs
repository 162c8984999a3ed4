//! The report's figures, built from simulations: the paper's Figures 4-9 for any layout
//! (trajectories of ω, V and every ζ_i, slip speed against heading), a polar plot of the
//! peak slip against heading, a drawing of the layout, and the optimiser's convergence and
//! trade-off curves. One series per candidate, in the palette's order.

use nalgebra::Vector3;

use super::svg::{Figure, Note, PALETTE, Panel, Polar, Series, Style};
use crate::design::INFEASIBLE;
use crate::geometry::{ContactKind, Layout};
use crate::simulation::Simulation;

/// One candidate's simulation, under its name.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    /// Candidate name (the legend).
    pub name: &'a str,
    /// Its layout.
    pub layout: &'a Layout,
    /// Its simulation over the command set.
    pub sim: &'a Simulation,
}

/// The colour of candidate `k` in every figure (the first candidate: the best layout).
pub fn color(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// The x value of command k: its heading in degrees, or its index for explicit speeds.
fn abscissa(sim: &Simulation, k: usize) -> f64 {
    sim.wanted(k).map_or(k as f64, |w| w.heading)
}

/// True when the commands sweep the whole circle evenly (so trajectories close).
fn full_circle(sim: &Simulation) -> bool {
    let n = sim.len();
    if n < 3 || sim.wanted(0).is_none() {
        return false;
    }
    let (first, second, last) = (abscissa(sim, 0), abscissa(sim, 1), abscissa(sim, n - 1));
    let step = (second - first).rem_euclid(360.0);
    ((first + 360.0 - last).rem_euclid(360.0) - step).abs() < 1e-6 * step.max(1e-9)
}

/// The endpoints of a vector per command, closed into a loop over a full heading sweep.
fn trajectory(sim: &Simulation, vector: impl Fn(usize) -> Vector3<f64>) -> Vec<Vector3<f64>> {
    let mut pts: Vec<Vector3<f64>> = (0..sim.len()).map(vector).collect();
    if full_circle(sim) {
        pts.push(pts[0]);
    }
    pts
}

/// Three projections (xy, yz, zx) of one vector's trajectory per run, for the runs that
/// `shown` keeps; each run keeps its colour (its place in `runs`).
fn projections(
    title: &str,
    symbol: &str,
    unit: &str,
    runs: &[Run],
    shown: impl Fn(&Run) -> bool,
    vector: impl Fn(&Simulation, usize) -> Vector3<f64>,
) -> Figure {
    let axes = [(0, 1, "x", "y"), (1, 2, "y", "z"), (2, 0, "z", "x")];
    let runs: Vec<(usize, &Run)> = runs.iter().enumerate().filter(|(_, r)| shown(r)).collect();
    let trajectories: Vec<Vec<Vector3<f64>>> =
        runs.iter().map(|(_, r)| trajectory(r.sim, |k| vector(r.sim, k))).collect();
    let panels = axes
        .iter()
        .map(|&(a, b, na, nb)| Panel {
            title: format!("{na}{nb} projection"),
            x_label: format!("{symbol}_{na} ({unit})"),
            y_label: format!("{symbol}_{nb} ({unit})"),
            series: runs
                .iter()
                .zip(&trajectories)
                .map(|((k, r), t)| Series::line(r.name, color(*k), t.iter().map(|v| [v[a], v[b]]).collect()))
                .collect(),
            equal_aspect: true,
            ..Panel::default()
        })
        .collect();
    Figure { title: title.into(), panels }
}

/// Paper Fig. 4: the trajectory of the endpoint of ω, in three projections.
pub fn omega_figure(runs: &[Run]) -> Figure {
    projections("Trajectory of the end point of ω", "ω", "rad/s", runs, |_| true, |s, k| s.omega(k))
}

/// Paper Fig. 5: the trajectory of the endpoint of the travel velocity V.
pub fn velocity_figure(runs: &[Run]) -> Figure {
    let series = runs
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let t = trajectory(r.sim, |c| {
                let v = r.sim.velocity(c);
                Vector3::new(v.x, v.y, 0.0)
            });
            Series::line(r.name, color(k), t.iter().map(|v| [v.x, v.y]).collect())
        })
        .collect();
    let panel = Panel {
        title: "travel velocity".into(),
        x_label: "V_x (m/s)".into(),
        y_label: "V_y (m/s)".into(),
        series,
        equal_aspect: true,
        ..Panel::default()
    };
    Figure { title: "Trajectory of the end point of V".into(), panels: vec![panel] }
}

/// Paper Figs. 6-8: the trajectory of the slip vector ζ_i of contact `i` (0-based).
pub fn slip_figure(runs: &[Run], i: usize) -> Figure {
    let title = format!("Trajectory of the slip vector ζ{} (contact {})", i + 1, i + 1);
    projections(&title, &format!("ζ{}", i + 1), "m/s", runs, |r| i < r.layout.len(), |s, k| s.slips(k)[i])
}

/// Paper Fig. 9: slip speed ‖ζ_i‖ against heading, one panel per contact (at most `max`).
pub fn slip_speed_figure(runs: &[Run], max: usize) -> Figure {
    let contacts = runs.iter().map(|r| r.layout.len()).max().unwrap_or(0).min(max);
    let headings = runs.iter().all(|r| r.sim.wanted(0).is_some());
    let panels = (0..contacts)
        .map(|i| Panel {
            title: format!("contact {}", i + 1),
            x_label: if headings { "heading φ (°)".into() } else { "command".into() },
            y_label: format!("‖ζ{}‖ (m/s)", i + 1),
            series: runs
                .iter()
                .enumerate()
                .filter(|(_, r)| i < r.layout.len())
                .map(|(k, r)| {
                    let pts = (0..r.sim.len()).map(|c| [abscissa(r.sim, c), r.sim.slips(c)[i].norm()]).collect();
                    Series::line(r.name, color(k), pts)
                })
                .collect(),
            x_range: headings.then_some([0.0, 360.0]),
            ..Panel::default()
        })
        .collect();
    Figure { title: "Slip speed against heading".into(), panels }
}

/// Peak slip speed over the contacts, max_i ‖ζ_i‖, against heading: one curve per run.
pub fn peak_polar(runs: &[Run]) -> Polar {
    let series = runs
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let mut pts: Vec<[f64; 2]> = (0..r.sim.len())
                .map(|c| [abscissa(r.sim, c), r.sim.slips(c).iter().map(|z| z.norm()).fold(0.0, f64::max)])
                .collect();
            if full_circle(r.sim) {
                pts.push([pts[0][0] + 360.0, pts[0][1]]);
            }
            Series::line(r.name, color(k), pts)
        })
        .collect();
    Polar { title: "Peak slip speed against heading".into(), r_label: "max_i ‖ζ_i‖ (m/s)".into(), series }
}

/// One view of the sphere (radius `r`, drawn as a circle, equal axes in metres) with the
/// given series; `names` are the two coordinate axes shown.
pub(super) fn sphere_view(title: &str, names: (&str, &str), r: f64, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: format!("{} (m)", names.0),
        y_label: format!("{} (m)", names.1),
        series,
        equal_aspect: true,
        circle: Some(r),
        ..Panel::default()
    }
}

/// A drawing of the layout in the candidate's colour `color`: top view (x, y, seen from +z)
/// and side view (x, z, seen from −y) of the sphere, each contact point numbered, and its
/// roller axis η_i as a segment through the contact (length r/2); a support has no axis.
/// A contact on the far side of the sphere (below the equator in the top view, at y > 0 in the
/// side view) is a ring with a dashed axis, so that mirrored contacts (azimuths 160° and 200°
/// in the side view) both show; contacts drawn at the same point share one label (`2, 3`).
pub fn layout_figure(name: &str, layout: &Layout, color: &str) -> Figure {
    let r = layout.radius;
    let frames: Vec<_> = layout.rollers.iter().map(|ro| ro.frame()).collect();
    // (first, second) axis and the depth axis with the sign that points away from the viewer.
    let view = |title: &str, a: usize, b: usize, (depth, away): (usize, f64), names: (&str, &str)| {
        let (mut hidden, mut front) = (Vec::new(), Vec::new());
        let mut labels: Vec<([f64; 2], Vec<usize>)> = Vec::new();
        for (i, f) in frames.iter().enumerate() {
            let q = f.normal * r;
            let half = f.axis * (0.25 * r);
            let behind = away * q[depth] > 1e-9 * r;
            let (list, dot, line, what) = if behind {
                (&mut hidden, Style::Hollow, Style::Dashed, "behind the sphere: ")
            } else {
                (&mut front, Style::Markers, Style::Segments, "")
            };
            if layout.rollers[i].kind != ContactKind::Support {
                let axis = vec![[q[a] - half[a], q[b] - half[b]], [q[a] + half[a], q[b] + half[b]]];
                list.push(Series::line(&format!("{what}roller axis η_i"), color, axis).styled(line));
            }
            list.push(Series::line(&format!("{what}contact point"), color, vec![[q[a], q[b]]]).styled(dot));
            let p = [q[a], q[b]];
            match labels.iter_mut().find(|(at, _)| (at[0] - p[0]).hypot(at[1] - p[1]) < 1e-6 * r) {
                Some((_, list)) => list.push(i + 1),
                None => labels.push((p, vec![i + 1])),
            }
        }
        let mut panel = sphere_view(title, names, r, [hidden, front].concat());
        // Each label just outside its point, away from the sphere's centre.
        panel.notes = labels
            .into_iter()
            .map(|(p, list)| {
                let out = p[0].hypot(p[1]).max(1e-300);
                let at = [p[0] + 0.16 * r * p[0] / out, p[1] + 0.16 * r * p[1] / out];
                let at = if out < 1e-6 * r { [p[0], p[1] + 0.16 * r] } else { at };
                let text: Vec<String> = list.iter().map(|i| i.to_string()).collect();
                note(at, &text.join(", "))
            })
            .collect();
        panel
    };
    let panels = vec![
        view("top view (from +z)", 0, 1, (2, -1.0), ("x", "y")),
        view("side view (from −y)", 0, 2, (1, 1.0), ("x", "z")),
    ];
    Figure { title: format!("Layout {name}: contact points (numbered) and roller axes η_i"), panels }
}

/// The optimiser's best objective of a feasible layout against the number of evaluations.
/// The history's costs of infeasible layouts (penalised by [`INFEASIBLE`]) are not values of
/// the objective: the evaluations before the first feasible layout are drawn as a band.
pub fn convergence_figure(history: &[(usize, f64)], objective: &str) -> Figure {
    let feasible: Vec<[f64; 2]> =
        history.iter().filter(|(_, v)| *v < INFEASIBLE).map(|&(n, v)| [n as f64, v]).collect();
    let last = history.last().map_or(0.0, |&(n, _)| n as f64);
    let first = feasible.first().map_or(last, |p| p[0]);
    let mut series = Vec::new();
    if history.first().is_some_and(|&(_, v)| v >= INFEASIBLE) {
        let band = vec![[0.0, f64::NAN], [first, f64::NAN]];
        series.push(Series::line("no feasible layout yet", "#e8a0a0", band).styled(Style::Band));
    }
    series.push(Series::line("best objective", color(2), feasible));
    let panel = Panel {
        title: "best so far".into(),
        x_label: "evaluations".into(),
        y_label: objective.into(),
        series,
        ..Panel::default()
    };
    Figure { title: "Convergence of the search".into(), panels: vec![panel] }
}

/// The best objective against a swept setting (`optimize --sweep`), over the swept range.
pub fn tradeoff_figure(setting: &str, objective: &str, range: [f64; 2], points: &[[f64; 2]]) -> Figure {
    let panel = Panel {
        title: format!("best {objective} against {setting}"),
        x_label: setting.into(),
        y_label: objective.into(),
        series: vec![
            Series::line("best layout", color(2), points.to_vec()),
            Series::line("best layout", color(2), points.to_vec()).styled(Style::Markers),
        ],
        x_range: (range[1] > range[0]).then_some(range),
        ..Panel::default()
    };
    Figure { title: "Trade-off".into(), panels: vec![panel] }
}

/// Segments of an arrow from `a` to `b` with a head of two strokes (for [`Style::Segments`]).
fn arrow(a: [f64; 2], b: [f64; 2]) -> Vec<[f64; 2]> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy).max(1e-12);
    let (ux, uy) = (dx / len, dy / len);
    let head = |side: f64| [b[0] - 0.09 * ux + side * 0.05 * uy, b[1] - 0.09 * uy - side * 0.05 * ux];
    vec![a, b, b, head(1.0), b, head(-1.0)]
}

/// An arc of radius `r` about the origin from angle `from` to `to` (radians).
fn arc(r: f64, from: f64, to: f64) -> Vec<[f64; 2]> {
    (0..=32).map(|k| from + (to - from) * k as f64 / 32.0).map(|t| [r * t.cos(), r * t.sin()]).collect()
}

fn note(at: [f64; 2], text: &str) -> Note {
    Note { at, text: text.into() }
}

/// The drawing of docs/conventions.md: one contact at azimuth θ1 = 40°, elevation θ2 = 30°,
/// tilt ψ = 25° on a unit sphere, in a top view (θ1 from +x counter-clockwise, heading 0 along
/// +x), a side view in the contact's meridian plane (θ2 above the equator) and the tangent
/// plane seen from outside (ψ from X_i towards Y_i; e_i = q̂_i × η_i).
pub fn conventions_figure() -> Figure {
    let (t1, t2, psi) = (40f64.to_radians(), 30f64.to_radians(), 25f64.to_radians());
    let axes = |a: [f64; 2], b: [f64; 2]| [arrow([0.0, 0.0], a), arrow([0.0, 0.0], b)].concat();
    let angle = |name: &str, c: usize, pts: Vec<[f64; 2]>| Series::line(name, color(c), pts);
    let dot = |p: [f64; 2]| Series::line("contact point q_i", color(1), vec![p]).styled(Style::Markers);
    let frame = |pts: Vec<[f64; 2]>| Series::line("axes", "#444", pts).styled(Style::Segments);
    let p = [t2.cos() * t1.cos(), t2.cos() * t1.sin()];
    let top = Panel {
        title: "top view (seen from +z)".into(),
        x_label: "x / r".into(),
        y_label: "y / r".into(),
        series: vec![
            frame(axes([1.3, 0.0], [0.0, 1.3])),
            Series::line("contact point q_i", color(1), vec![[0.0, 0.0], p]),
            dot(p),
            angle("azimuth θ1", 5, arc(0.4, 0.0, t1)),
        ],
        equal_aspect: true,
        circle: Some(1.0),
        notes: vec![
            note([1.42, 0.0], "x"),
            note([0.0, 1.42], "y"),
            note([0.55 * (t1 / 2.0).cos() + 0.1, 0.55 * (t1 / 2.0).sin()], "θ1"),
            note([p[0] + 0.12, p[1] + 0.1], "q_i"),
            note([0.0, -1.22], "heading φ: 0° along +x, 90° along +y"),
            note([0.0, -1.42], "spin ω_z > 0: counter-clockwise"),
        ],
        ..Panel::default()
    };
    let q = [t2.cos(), t2.sin()];
    let side = Panel {
        title: "side view (meridian plane of q_i)".into(),
        x_label: "horizontal, towards azimuth θ1 (/ r)".into(),
        y_label: "z / r (up)".into(),
        series: vec![
            frame([arrow([-1.3, 0.0], [1.3, 0.0]), arrow([0.0, -1.3], [0.0, 1.3])].concat()),
            Series::line("contact point q_i", color(1), vec![[0.0, 0.0], q]),
            dot(q),
            angle("elevation θ2", 2, arc(0.4, 0.0, t2)),
        ],
        equal_aspect: true,
        circle: Some(1.0),
        notes: vec![
            note([1.0, -0.12], "equator"),
            note([0.0, 1.42], "z"),
            note([0.55, 0.14], "θ2"),
            note([q[0] + 0.12, q[1] + 0.1], "q_i"),
            note([0.0, -1.42], "θ2 < 0: lower hemisphere"),
        ],
        ..Panel::default()
    };
    let eta = [psi.cos(), psi.sin()];
    let e = [-psi.sin(), psi.cos()];
    let tangent = Panel {
        title: "tangent plane at q_i (seen from outside)".into(),
        x_label: "along X_i (east)".into(),
        y_label: "along Y_i (north)".into(),
        series: vec![
            frame(axes([1.3, 0.0], [0.0, 1.3])),
            Series::line("roller axis η_i", color(0), vec![[-eta[0], -eta[1]], eta]).styled(Style::Segments),
            Series::line("surface direction e_i", color(4), arrow([0.0, 0.0], [0.9 * e[0], 0.9 * e[1]]))
                .styled(Style::Segments),
            angle("tilt ψ", 3, arc(0.4, 0.0, psi)),
        ],
        equal_aspect: true,
        notes: vec![
            note([1.2, -0.12], "X_i"),
            note([0.15, 1.35], "Y_i"),
            note([eta[0] + 0.1, eta[1] + 0.1], "η_i"),
            note([0.9 * e[0] - 0.3, 0.9 * e[1] + 0.12], "e_i = q̂_i × η_i"),
            note([0.55, 0.12], "ψ"),
            note([0.2, -0.75], "X_i × Y_i = q̂_i (out of the page)"),
        ],
        ..Panel::default()
    };
    Figure {
        title: "Angles of contact i: azimuth θ1 = 40°, elevation θ2 = 30°, tilt ψ = 25°".into(),
        panels: vec![top, side, tangent],
    }
}

/// Every figure of a simulation report, with its file stem: Figs. 4-9 (no slip trajectory
/// for a contact that is a support in every run), the polar plot and one drawing per layout.
pub fn simulation_figures(runs: &[Run]) -> Vec<(String, String)> {
    let names = legend_names(runs);
    let named: Vec<Run> = runs.iter().zip(&names).map(|(r, name)| Run { name, ..*r }).collect();
    let (drawn, runs) = (runs, named.as_slice());
    let mut out = vec![
        ("omega".to_string(), omega_figure(runs).to_svg()),
        ("velocity".to_string(), velocity_figure(runs).to_svg()),
    ];
    let contacts = runs.iter().map(|r| r.layout.len()).max().unwrap_or(0).min(MAX_CONTACT_FIGURES);
    // A contact that is a support in every run never slips: its trajectory is one point.
    let slips = |i: usize| runs.iter().any(|r| r.layout.rollers.get(i).is_some_and(|c| c.kind != ContactKind::Support));
    for i in (0..contacts).filter(|&i| slips(i)) {
        out.push((format!("slip-{}", i + 1), slip_figure(runs, i).to_svg()));
    }
    out.push(("slip-speed".to_string(), slip_speed_figure(runs, MAX_CONTACT_FIGURES).to_svg()));
    out.push(("peak-slip-polar".to_string(), peak_polar(runs).to_svg()));
    for (k, r) in drawn.iter().enumerate().take(MAX_CONTACT_FIGURES) {
        out.push((format!("layout-{}", k + 1), layout_figure(r.name, r.layout, color(k)).to_svg()));
    }
    out
}

/// The legend names of the runs: a run whose simulation is the same as an earlier one's (every
/// ω and ζ_i within 1e-12 of the largest) is drawn exactly over it, and its name says so.
fn legend_names(runs: &[Run]) -> Vec<String> {
    let same = |a: &Simulation, b: &Simulation| {
        let values = |s: &Simulation, k: usize| {
            let mut v: Vec<f64> = s.omega(k).iter().copied().collect();
            v.extend(s.slips(k).iter().flat_map(|z| z.iter().copied()));
            v
        };
        let n = a.len();
        n == b.len() && (0..n).all(|k| a.slips(k).len() == b.slips(k).len()) && {
            let scale = (0..n).flat_map(|k| values(a, k)).fold(f64::MIN_POSITIVE, |m, x| m.max(x.abs()));
            (0..n).all(|k| values(a, k).iter().zip(values(b, k)).all(|(x, y)| (x - y).abs() <= 1e-12 * scale))
        }
    };
    runs.iter()
        .enumerate()
        .map(|(k, r)| match runs[..k].iter().find(|e| same(e.sim, r.sim)) {
            Some(e) => format!("{} (identical to {}: drawn over it)", r.name, e.name),
            None => r.name.to_string(),
        })
        .collect()
}

/// Per-contact figures (and layout drawings) stop after this many.
pub const MAX_CONTACT_FIGURES: usize = 8;
