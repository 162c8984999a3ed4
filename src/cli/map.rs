//! `spheredrive map`: the design's objective and feasibility over two free parameters (or
//! along one), through the best layout; `map.json`, `map.csv`, `map.svg` (docs/json.md, "map").

use std::path::Path;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use spheredrive::design::Design;
use spheredrive::landscape::{self, LandscapeError, Map, Slice, free_layout};
use spheredrive::report::map::{map_csv, map_json, map_svg, slice_csv, slice_figure, slice_json};
use spheredrive::report::text::fixed;
use spheredrive::{Keyword, Problem};

use super::io::{OutDir, load, out, to_json};
use super::{Failure, Output};

/// What `map` draws.
pub struct MapArgs<'a> {
    /// The problem file.
    pub file: &'a Path,
    /// Across.
    pub x: &'a str,
    /// Up (`None`: a 1-D slice along `x`).
    pub y: Option<&'a str>,
    /// Points per axis.
    pub resolution: usize,
    /// `NAME=DEGREES` values of the other free parameters.
    pub at: &'a [String],
}

/// Grids with more cells than this show a progress bar on a terminal.
const PROGRESS_CELLS: usize = 250_000;

/// The design a problem file describes, and the point a map passes through by default: the
/// `design:` and its best layout (searched unless `--at` gives every free parameter),
/// or a layout file's first layout with every angle free ([`free_layout`]).
pub fn subject(problem: &Problem, file: &Path, show: bool, given: &[usize]) -> Result<(Design, Vec<f64>), Failure> {
    match (problem.design(), problem.layouts()) {
        (Some(design), _) => {
            let n = design.bounds().len();
            let through = if (0..n).all(|k| given.contains(&k)) {
                design.bounds().iter().map(|b| b.0).collect()
            } else {
                super::optimize::search(design, show)?.0.best.params
            };
            Ok((design.clone(), through))
        }
        (None, Ok(layouts)) => Ok(free_layout(&layouts.first().layout, &problem.commands, problem.model)),
        (None, Err(e)) => Err(Failure::Input(format!("{}: {e}", file.display()))),
    }
}

/// `--at NAME=DEG,NAME=DEG` → (parameter index, radians).
fn parse_at(design: &Design, at: &[String]) -> Result<Vec<(usize, f64)>, Failure> {
    let mut list = Vec::new();
    for spec in at.iter().flat_map(|s| s.split(',')) {
        let bad = |what: String| Failure::Input(format!("--at `{spec}`: {what}"));
        let (name, value) = spec.split_once('=').ok_or_else(|| bad("expected NAME=DEGREES, e.g. tilt=10".into()))?;
        let p = landscape::find(design, name.trim()).map_err(|e| bad(e.to_string()))?;
        let deg: f64 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad(format!("`{value}` is not a finite number")))?;
        let (lo, hi) = (p.range.0.to_degrees(), p.range.1.to_degrees());
        if deg < lo - 1e-9 || deg > hi + 1e-9 {
            let e = LandscapeError::OutOfRange { name: p.name, value: deg, lo, hi };
            return Err(bad(e.to_string()));
        }
        list.push((p.index, deg.to_radians()));
    }
    Ok(list)
}

/// A progress bar over the grid's rows, drawn on a terminal for long grids only.
fn rows_bar(show: bool, rows: usize) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(rows as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} rows {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Runs `map`.
pub fn run(args: &MapArgs, output: &Output) -> Result<(), Failure> {
    if args.resolution == 0 || args.resolution > landscape::MAX_RESOLUTION {
        let e = LandscapeError::Resolution { found: args.resolution };
        return Err(Failure::Input(format!("--resolution {}: {e}", args.resolution)));
    }
    let problem = load(args.file)?;
    let terminal = !output.quiet && !output.json && std::io::IsTerminal::is_terminal(&std::io::stderr());
    // The names are checked against the design before any search.
    let probe = match problem.design() {
        Some(d) => d.clone(),
        None => subject(&problem, args.file, false, &[])?.0,
    };
    let located = |flag: &str, name: &str, e: LandscapeError| {
        Failure::Input(format!("{}: {flag} `{name}`: {e}", args.file.display()))
    };
    let x = landscape::find(&probe, args.x).map_err(|e| located("--x", args.x, e))?;
    let y = args.y.map(|n| landscape::find(&probe, n).map_err(|e| located("--y", n, e))).transpose()?;
    let at =
        parse_at(&probe, args.at).map_err(|e| Failure::Input(format!("{}: {}", args.file.display(), e.message())))?;
    let given: Vec<usize> = at.iter().map(|a| a.0).collect();
    let dir = OutDir::open(output)?;
    let (design, mut through) = subject(&problem, args.file, terminal, &given)?;
    for (k, v) in at {
        through[k] = v;
    }
    let n = args.resolution;
    match y {
        Some(y) => {
            let bar = rows_bar(terminal && n * n > PROGRESS_CELLS, n);
            let map = Map::new(&design, &through, x.index, y.index, n, &|| bar.inc(1))
                .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
            bar.finish_and_clear();
            let json = to_json(&map_json(&design, &map))?;
            if output.json {
                out(&format!("{json}\n"))?;
            } else {
                out(&map_text(&design, &map))?;
            }
            if let Some(dir) = dir {
                dir.write("map.json", &json)?;
                dir.write("map.csv", &map_csv(&map))?;
                dir.write("map.svg", &map_svg(&design, &map))?;
            }
        }
        None => {
            let slice = Slice::new(&design, &through, x.index, n)
                .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
            let doc = slice_json(&design, &slice);
            let json = to_json(&doc)?;
            if output.json {
                out(&format!("{json}\n"))?;
            } else {
                let best = doc.best.as_ref().map_or("no feasible value".into(), |b| {
                    format!("best {} at {} = {}°", fixed(b.objective, 6), slice.axis.parameter.name, fixed(b.x, 3))
                });
                let held = spheredrive::report::map::held(&design, &slice.through, &[x.index]);
                out(&format!(
                    "== {} along {} ({n} values); held: {held}\n   {best}\n",
                    design.objective.name(),
                    x.name
                ))?;
            }
            if let Some(dir) = dir {
                dir.write("slice.json", &json)?;
                dir.write("slice.csv", &slice_csv(&slice))?;
                dir.write("slice.svg", &slice_figure(&design, &slice).to_svg())?;
            }
        }
    }
    Ok(())
}

/// The map's text summary: grid, held values, best cell, runners-up, infeasible cells.
fn map_text(design: &Design, map: &Map) -> String {
    let (nx, ny) = (map.x.values.len(), map.y.values.len());
    let (xn, yn) = (&map.x.parameter.name, &map.y.parameter.name);
    let held = spheredrive::report::map::held(design, &map.through, &[map.x.parameter.index, map.y.parameter.index]);
    let mut text = format!("== {} over {xn} × {yn} ({nx} × {ny}); held: {held}\n", design.objective.name());
    let at = |(i, j): landscape::Index| {
        format!(
            "{} at {xn} = {}°, {yn} = {}°",
            fixed(map.at((i, j)).objective, 6),
            fixed(map.x.values[i].to_degrees(), 3),
            fixed(map.y.values[j].to_degrees(), 3)
        )
    };
    match map.best() {
        Some(k) => text.push_str(&format!("   best      {}\n", at(k))),
        None => text.push_str("   no feasible cell\n"),
    }
    for k in map.runners_up(spheredrive::report::map::RUNNERS_UP) {
        text.push_str(&format!("   runner-up {}\n", at(k)));
    }
    let infeasible = map.cells.iter().flatten().filter(|c| !c.feasible).count();
    if infeasible > 0 {
        let names: Vec<&str> = map.violated().iter().map(|c| c.name()).collect();
        text.push_str(&format!("   {infeasible} of {} cells infeasible ({})\n", nx * ny, names.join(", ")));
    }
    text
}
