//! Tolerance analysis and robust design against independent values: the closed forms of the
//! symmetric holder (peak sin θ2 under `exact`, s/(1 + s²) under `tangent`), brute-force grids
//! over the box, central differences of `Simulation::run` on layouts deviated by hand, the
//! convergence of the p95, reproducibility, and zero tolerances.

use assert_cmd::Command;
use serde_json::Value;
use spheredrive::design::search::optimize;
use spheredrive::problem::{self, NamedLayout, Problem};
use spheredrive::tolerance::{Analysis, Quantity, Settings, Tolerances, analyze};
use spheredrive::{Kinematics, Layout, Roller, Simulation};

const EXACT_ALL: &str =
    "sphere: {radius: 0.1}\nmodel: {slip: least-squares, drive: exact}\ncommands: {speed: 1.0, headings: all}\n";

fn parse(text: &str) -> Problem {
    problem::parse(text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn first(p: &Problem) -> NamedLayout {
    p.layouts().unwrap().first().clone()
}

fn run(p: &Problem, samples: usize, seed: u64) -> Analysis {
    let named = first(p);
    let t = named.tolerances.clone().expect("tolerances");
    analyze(&named.layout, &t, &p.commands, p.model, Settings::new(samples, seed, p.model).unwrap(), &|_| {}).unwrap()
}

/// The peak slip of a layout from the simulation itself (not the tolerance code).
fn simulated_peak(layout: &Layout, p: &Problem) -> f64 {
    Simulation::run(&Kinematics::new(layout), &p.commands, p.model).unwrap().summary.peak_slip
}

/// The holder at azimuths 30°, 150°, 270° with its own elevations and tilts (degrees).
fn holder(elevations: [f64; 3], tilts: [f64; 3]) -> Layout {
    let rollers = (0..3)
        .map(|i| {
            let az = (30.0 + 120.0 * i as f64).to_radians();
            Roller::new(az, elevations[i].to_radians(), tilts[i].to_radians())
        })
        .collect();
    Layout::new(0.1, rollers)
}

#[test]
fn common_mode_elevation_worst_case_is_the_top_of_the_box() {
    // Exact drive: peak slip = sin θ2 at every count; the worst of θ2 = 22° ± 2° is sin 24°.
    let p = parse(&format!(
        "{EXACT_ALL}layout: {{symmetric: {{count: 3, azimuth: 30, elevation: 22}}}}\ntolerances: {{elevation: 2, common: true}}\n"
    ));
    let a = run(&p, 500, 1);
    let (sin22, sin24) = (22f64.to_radians().sin(), 24f64.to_radians().sin());
    assert!((a.nominal.peak_slip - sin22).abs() < 1e-12, "{}", a.nominal.peak_slip);
    assert!((a.worst.summary.peak_slip - sin24).abs() < 1e-12, "{} vs {sin24}", a.worst.summary.peak_slip);
    assert!((a.worst.point[0].to_degrees() - 2.0).abs() < 1e-9, "{:?}", a.worst.point);
    let spread = a.spread.peak_slip.unwrap();
    assert!(spread.max <= sin24 + 1e-12 && spread.min >= 20f64.to_radians().sin() - 1e-12, "{spread:?}");
    // Uniform θ2 in [20°, 24°]: the sample p50 is near sin 22°.
    assert!((spread.p50 - sin22).abs() < 0.01, "{spread:?}");
}

#[test]
fn independent_worst_case_dominates_the_grid_the_samples_and_the_common_mode() {
    // Tangent drive, elevation ±2° per roller (3 dimensions) on a slightly irregular holder.
    let head = "sphere: {radius: 0.1}\ncommands: {speed: 1.0, headings: {count: 90}}\n";
    let rollers = "layout:\n  rollers:\n    - {azimuth: 30, elevation: 25, tilt: 5}\n    - {azimuth: 150, elevation: 30}\n    - {azimuth: 270, elevation: 35, tilt: -5}\n";
    let independent = parse(&format!("{head}{rollers}tolerances: {{elevation: 2}}\n"));
    let common = parse(&format!("{head}{rollers}tolerances: {{elevation: 2, common: true}}\n"));
    let a = run(&independent, 200, 7);
    let c = run(&common, 200, 7);
    let worst = a.worst.summary.peak_slip;
    // Brute force: 5 points per deviation, the layouts built here by hand.
    let steps = [-2.0, -1.0, 0.0, 1.0, 2.0];
    let mut grid: f64 = 0.0;
    for d0 in steps {
        for d1 in steps {
            for d2 in steps {
                let l = holder([25.0 + d0, 30.0 + d1, 35.0 + d2], [5.0, 0.0, -5.0]);
                grid = grid.max(simulated_peak(&l, &independent));
            }
        }
    }
    assert!(worst >= grid - 1e-12, "worst {worst} below the grid's {grid}");
    assert!(
        worst >= c.worst.summary.peak_slip - 1e-12,
        "worst {worst} below common mode {}",
        c.worst.summary.peak_slip
    );
    assert!(a.peaks.iter().all(|p| *p <= worst), "a sample beats the worst case");
    assert_eq!(a.vertices, 8);
    // The reported worst layout is what the simulation gives at the reported deviations.
    let d: Vec<f64> = a.worst.point.iter().map(|x| x.to_degrees()).collect();
    let l = holder([25.0 + d[0], 30.0 + d[1], 35.0 + d[2]], [5.0, 0.0, -5.0]);
    assert!((simulated_peak(&l, &independent) - worst).abs() < 1e-12);
}

#[test]
fn sensitivities_agree_with_central_differences_of_the_simulation() {
    let p = parse(
        "sphere: {radius: 0.1105}\ncommands: {speed: 1.0, headings: {count: 72}}\nlayout:\n  rollers:\n    - {azimuth: 30, elevation: 35, tilt: 25}\n    - {azimuth: 150, elevation: 20, tilt: -10, weight: 1.5}\n    - {azimuth: 270, elevation: 40, tilt: 40}\ntolerances: {azimuth: 1, elevation: 1, tilt: 2, weight: 0.2, radius: 0.01}\n",
    );
    let a = run(&p, 10, 1);
    let base = first(&p).layout;
    assert_eq!(a.sensitivities.len(), 13);
    for s in &a.sensitivities {
        // Central differences at 1e-4° (1e-6 relative), on layouts changed here by hand.
        let h = if s.axis.quantity.is_angle() { 1e-4f64.to_radians() } else { 1e-6 };
        let moved = |x: f64| {
            let mut l = base.clone();
            if s.axis.quantity == Quantity::Radius {
                l.radius *= 1.0 + x;
            }
            for (i, r) in l.rollers.iter_mut().enumerate() {
                if s.axis.roller != Some(i) {
                    continue;
                }
                match s.axis.quantity {
                    Quantity::Azimuth => r.azimuth += x,
                    Quantity::Elevation => r.elevation += x,
                    Quantity::Tilt => r.tilt += x,
                    Quantity::Weight => r.weight *= 1.0 + x,
                    Quantity::Radius => {}
                }
            }
            simulated_peak(&l, &p)
        };
        let reference = (moved(h) - moved(-h)) / (2.0 * h);
        let scale = reference.abs().max(1e-3);
        assert!((s.value - reference).abs() <= 1e-6 * scale, "{:?}: {} vs {reference}", s.axis, s.value);
        assert!((s.effect - s.value.abs() * s.axis.bound).abs() < 1e-15);
    }
    assert!(a.sensitivities.windows(2).all(|w| w[0].effect >= w[1].effect), "ranked by effect");
}

#[test]
fn common_elevation_sensitivity_is_the_closed_form() {
    // ψ = 0 tangent holder: peak = s/(1 + s²), so d/dθ2 = cos θ2 (1 − s²)/(1 + s²)².
    for theta in [10.0f64, 30.0, 45.0] {
        let p = parse(&format!(
            "sphere: {{radius: 0.1}}\ncommands: {{speed: 1.0, headings: all}}\nlayout: {{symmetric: {{count: 3, azimuth: 30, elevation: {theta}}}}}\ntolerances: {{elevation: 1, common: true}}\n"
        ));
        let a = run(&p, 4, 1);
        let s = a.sensitivities.iter().find(|s| s.axis.quantity == Quantity::Elevation).unwrap();
        let (sn, c) = theta.to_radians().sin_cos();
        let closed = c * (1.0 - sn * sn) / (1.0 + sn * sn).powi(2);
        assert!((s.value - closed).abs() < 1e-6 * closed, "θ2 = {theta}: {} vs {closed}", s.value);
        assert_eq!(s.axis.roller, None);
    }
}

#[test]
fn zero_tolerances_give_the_nominal_answers_exactly() {
    let p = parse(&format!(
        "{EXACT_ALL}layout: {{rollers: [{{azimuth: 30, elevation: 35, tilt: 25}}, {{azimuth: 150, elevation: 20, tilt: -10}}, {{azimuth: 270, elevation: 40, tilt: 40}}]}}\ntolerances: {{elevation: 0, distribution: normal}}\n"
    ));
    let a = run(&p, 50, 3);
    assert!(a.axes.is_empty());
    assert_eq!(a.worst.summary, a.nominal);
    assert_eq!(a.worst.layout, first(&p).layout);
    let n = &a.nominal;
    let pairs = [
        (a.spread.peak_slip, Some(n.peak_slip)),
        (a.spread.mean_slip, Some(n.mean_slip)),
        (a.spread.rms_slip, Some(n.rms_slip)),
        (a.spread.peak_slip_ratio, n.peak_slip_ratio),
        (a.spread.min_speed, Some(n.min_speed)),
    ];
    for (spread, value) in pairs {
        let (s, v) = (spread.unwrap(), value.unwrap());
        for x in [s.mean, s.p50, s.p95, s.p99, s.max, s.min] {
            assert_eq!(x, v);
        }
    }
}

#[test]
fn p95_converges_with_the_sample_count() {
    // Elevation and tilt per roller (6 dimensions), 8 headings: a cheap evaluation.
    let p = parse(
        "sphere: {radius: 0.1}\ncommands: {speed: 1.0, headings: {count: 8}}\nlayout:\n  rollers:\n    - {azimuth: 30, elevation: 35, tilt: 25}\n    - {azimuth: 150, elevation: 20, tilt: -10}\n    - {azimuth: 270, elevation: 40, tilt: 40}\ntolerances: {elevation: 2, tilt: 3, distribution: normal}\n",
    );
    let p95 = |n: usize| run(&p, n, 11).spread.peak_slip.unwrap().p95;
    let (small, large) = (p95(10_000), p95(100_000));
    assert!((small / large - 1.0).abs() < 0.01, "p95 {small} at 1e4, {large} at 1e5");
}

#[test]
fn per_roller_tolerances_override_the_section() {
    let p = parse(&format!(
        "{EXACT_ALL}layout:\n  rollers:\n    - {{azimuth: 30, elevation: 22}}\n    - {{azimuth: 150, elevation: 22, tolerances: {{elevation: 0.5, weight: 0.1}}}}\n    - {{azimuth: 270, elevation: 22}}\ntolerances: {{elevation: 1, tilt: 2}}\n"
    ));
    let t: Tolerances = first(&p).tolerances.unwrap();
    let deg = |x: f64| x.to_degrees();
    assert!((deg(t.roller(0).get(Quantity::Elevation)) - 1.0).abs() < 1e-12);
    assert!((deg(t.roller(1).get(Quantity::Elevation)) - 0.5).abs() < 1e-12);
    assert!((deg(t.roller(1).get(Quantity::Tilt)) - 2.0).abs() < 1e-12, "tilt comes from the section");
    assert_eq!(t.roller(1).get(Quantity::Weight), 0.1);
    assert_eq!(t.roller(2).get(Quantity::Weight), 0.0);
    assert_eq!(t.free_axes().len(), 3 + 3 + 1);
}

const ROBUST_HOLDER: &str = "design:\n  symmetric: {count: 3, azimuth: 30, elevation: [20, 60]}\n  constraints: {holding: [20, 60]}\n  solver: {method: particle-swarm, iterations: 30, population: 12, restarts: 2, seed: 1}\n";

#[test]
fn robust_worst_case_optimum_keeps_the_tolerance_inside_holding() {
    // Closed form: peak = sin θ2, worst case at θ2 + 2°, feasible when θ2 − 2° ≥ 20°.
    let p = parse(&format!(
        "{EXACT_ALL}{ROBUST_HOLDER}  tolerances: {{elevation: 2, common: true}}\n  robust: {{statistic: worst-case, samples: 32}}\n"
    ));
    let r = optimize(p.design().unwrap(), &|_| {}).unwrap();
    assert!(r.best.feasible());
    let elevation = r.best.layout.rollers[0].elevation.to_degrees();
    assert!((elevation - 22.0).abs() < 1e-3, "elevation {elevation}");
    let robust = r.best.robust_objective.unwrap();
    let (sin22, sin24) = (22f64.to_radians().sin(), 24f64.to_radians().sin());
    assert!((robust - sin24).abs() < 1e-4, "robust {robust} vs {sin24}");
    assert!((r.best.objective - sin22).abs() < 1e-4, "nominal {} vs {sin22}", r.best.objective);
    // Just below 22° each roller's tolerance leaves the holding range by 0.1°.
    let d = p.design().unwrap();
    let below = d.evaluate(&[21.9f64.to_radians()]);
    assert!(!below.feasible() && (below.violation - 0.3).abs() < 1e-9, "{}", below.violation);
}

#[test]
fn robust_statistics_and_zero_tolerances() {
    let d = |robust: &str| {
        let p = parse(&format!("{EXACT_ALL}{ROBUST_HOLDER}  tolerances: {{elevation: 2}}\n  robust: {robust}\n"));
        p.design().unwrap().clone()
    };
    let at = [30f64.to_radians()];
    let worst = d("{statistic: worst-case, samples: 64}").evaluate(&at);
    let p95 = d("{statistic: p95, samples: 64}").evaluate(&at);
    let mean = d("{statistic: mean, samples: 64}").evaluate(&at);
    let (w, q, m) = (worst.robust_objective.unwrap(), p95.robust_objective.unwrap(), mean.robust_objective.unwrap());
    assert!(w >= q && q >= m && m > 0.0, "{w} {q} {m}");
    assert_eq!(worst.objective, p95.objective);
    // The worst case includes the vertex with every elevation at +2°: sin 32°.
    assert!(w >= 32f64.to_radians().sin() - 1e-12, "{w}");
    let zero = parse(&format!("{EXACT_ALL}{ROBUST_HOLDER}  tolerances: {{elevation: 0}}\n  robust: {{samples: 8}}\n"));
    let e = zero.design().unwrap().evaluate(&at);
    assert_eq!(e.robust_objective, Some(e.objective));
}

fn bin() -> Command {
    Command::cargo_bin("spheredrive").unwrap()
}

fn tolerance_json(file: &str, seed: &str) -> Value {
    let out = bin().args(["tolerance", file, "--json", "--samples", "200", "--seed", seed]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut v: Value = serde_json::from_slice(&out.stdout).unwrap();
    v.as_object_mut().unwrap().remove("elapsed_s");
    v
}

#[test]
fn the_same_seed_gives_the_same_json() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("t.yaml");
    let text = format!(
        "{EXACT_ALL}candidates:\n  - {{name: A, symmetric: {{count: 3, azimuth: 30, elevation: 30, tilt: 20}}}}\n  - {{name: B, symmetric: {{count: 3, azimuth: 30, elevation: 40, tilt: 30}}}}\ntolerances: {{azimuth: 1, elevation: 1, tilt: 2, weight: 0.2}}\n"
    );
    std::fs::write(&f, text).unwrap();
    let f = f.to_str().unwrap();
    let a = tolerance_json(f, "4");
    assert_eq!(a, tolerance_json(f, "4"), "same seed, same document");
    assert_ne!(a, tolerance_json(f, "5"), "another seed, other samples");
    let c = &a["candidates"][0];
    for key in ["name", "nominal", "distribution", "worst_case", "sensitivities", "tolerances", "layout"] {
        assert!(c.get(key).is_some(), "{key}");
    }
    for key in ["mean", "p50", "p95", "p99", "max"] {
        assert!(c["distribution"]["peak_slip"][key].is_f64(), "{key}");
    }
    assert_eq!(c["worst_case"]["deviations"].as_array().unwrap().len(), 3);
    let worst = c["worst_case"]["peak_slip"].as_f64().unwrap();
    assert!(worst >= c["distribution"]["peak_slip"]["max"].as_f64().unwrap());
    let s = &c["sensitivities"][0];
    assert!(s["quantity"].is_string() && s["value"].is_f64() && s.get("roller").is_some());
}

#[test]
fn tolerance_needs_tolerances_and_valid_samples() {
    let f = format!("{}/problems/paper.yaml", env!("CARGO_MANIFEST_DIR"));
    let out = bin().args(["tolerance", &f]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("tolerances:"));
    let robust = format!("{}/problems/design-holder-robust.yaml", env!("CARGO_MANIFEST_DIR"));
    let out = bin().args(["tolerance", &robust]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "a design-only file has no layout");
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.yaml");
    std::fs::write(
        &t,
        format!("{EXACT_ALL}layout: {{symmetric: {{count: 3, elevation: 30}}}}\ntolerances: {{tilt: 1}}\n"),
    )
    .unwrap();
    for samples in ["0", "1000001"] {
        let out = bin().args(["tolerance", t.to_str().unwrap(), "--samples", samples]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "--samples {samples}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--samples"));
    }
}

#[test]
fn compare_ranks_by_the_nominal_or_the_robust_objective() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("c.yaml");
    let text = format!(
        "{EXACT_ALL}candidates:\n  - {{name: nominal, symmetric: {{count: 3, azimuth: 30, elevation: 20}}}}\n  - {{name: robust, symmetric: {{count: 3, azimuth: 30, elevation: 22}}}}\n{ROBUST_HOLDER}  tolerances: {{elevation: 2, common: true}}\n  robust: {{samples: 16}}\n"
    );
    std::fs::write(&f, text).unwrap();
    let json = |by: &str| -> Value {
        let out = bin().args(["compare", f.to_str().unwrap(), "--json", "--by", by]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let nominal = json("nominal");
    assert_eq!(nominal["ranked_by"], "peak-slip");
    assert_eq!(nominal["candidates"][0]["name"], "nominal");
    let robust = json("robust");
    assert_eq!(robust["ranked_by"], "robust");
    let best = &robust["candidates"][0];
    assert_eq!(best["name"], "robust");
    assert!((best["score"].as_f64().unwrap() - 24f64.to_radians().sin()).abs() < 1e-12, "{best}");
    assert_eq!(robust["candidates"][1]["feasible"], false, "20° ± 2° leaves the holding range");
    let out = bin()
        .args(["compare", &format!("{}/problems/paper.yaml", env!("CARGO_MANIFEST_DIR")), "--by", "robust"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "--by robust without design.robust");
}

/// The numbers after `key="` in an SVG element.
fn attr(element: &str, key: &str) -> Vec<f64> {
    let Some(start) = element.find(&format!(" {key}=\"")) else { return Vec::new() };
    let rest = &element[start + key.len() + 3..];
    rest[..rest.find('"').unwrap()].split([' ', ',']).filter_map(|x| x.parse().ok()).collect()
}

#[test]
fn the_report_has_its_figures_and_every_mark_inside_its_axes() {
    let dir = tempfile::tempdir().unwrap();
    let f = format!("{}/problems/holder-tolerances.yaml", env!("CARGO_MANIFEST_DIR"));
    let out =
        bin().args(["tolerance", &f, "--samples", "200", "--out", dir.path().to_str().unwrap()]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(!html.contains("http"), "no external resource");
    assert_eq!(html.matches("<svg").count(), 6, "three figures per layout, inline");
    for k in 1..=2 {
        for stem in ["histogram", "tornado", "worst-layout"] {
            let name = format!("{stem}-{k}.svg");
            let svg = std::fs::read_to_string(dir.path().join(&name)).unwrap();
            // Every mark of every panel lies within the panel's plot box.
            for panel in svg.split("<g class=\"panel\"").skip(1) {
                let b = attr(panel, "data-box");
                let (x0, y0, x1, y1) = (b[0] - 0.6, b[1] - 0.6, b[0] + b[2] + 0.6, b[1] + b[3] + 0.6);
                let body = &panel[..panel.find("<g class=\"legend\"").unwrap_or(panel.len())];
                for element in body
                    .split('<')
                    .filter(|e| e.starts_with("polyline") || e.starts_with("line x1") || e.starts_with("circle cx"))
                {
                    if element.contains("stroke=\"#eee\"") || element.contains("fill=\"#f4f4f4\"") {
                        continue; // grid lines and the sphere
                    }
                    let pts = attr(element, "points");
                    let coords: Vec<(f64, f64)> = if pts.is_empty() {
                        let (x, y) = (["x1", "x2", "cx"], ["y1", "y2", "cy"]);
                        x.iter().zip(y).flat_map(|(a, b)| attr(element, a).into_iter().zip(attr(element, b))).collect()
                    } else {
                        pts.chunks(2).map(|c| (c[0], c[1])).collect()
                    };
                    assert!(!coords.is_empty(), "{name}: a mark without coordinates: {element}");
                    for (x, y) in coords {
                        assert!(
                            x >= x0 && x <= x1 && y >= y0 && y <= y1,
                            "{name}: ({x}, {y}) outside the box {b:?}: {element}"
                        );
                    }
                }
            }
        }
    }
}

/// The warning that the sensitivities do not describe the worst case stands exactly where the
/// JSON's own numbers say so (worst − nominal > 10 Σ effect and > 10 % of nominal): on the
/// `exact` holder at ψ = 0 (K of rank 2), not on the robust optimum.
#[test]
fn the_sensitivities_are_flagged_where_the_worst_case_outgrows_them() {
    let f = format!("{}/problems/holder-tolerances.yaml", env!("CARGO_MANIFEST_DIR"));
    let out = bin().args(["tolerance", &f, "--samples", "200", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut flagged = Vec::new();
    for c in v["candidates"].as_array().unwrap() {
        let bound: f64 = c["sensitivities"].as_array().unwrap().iter().map(|s| s["effect"].as_f64().unwrap()).sum();
        let nominal = c["nominal"]["peak_slip"].as_f64().unwrap();
        let growth = c["worst_case"]["peak_slip"].as_f64().unwrap() - nominal;
        let warnings = c["warnings"].as_array().unwrap();
        assert_eq!(
            !warnings.is_empty(),
            growth > 10.0 * bound && growth > 0.1 * nominal && growth > 1e-12,
            "{}",
            c["name"]
        );
        if !warnings.is_empty() {
            flagged.push(c["name"].as_str().unwrap().to_string());
            assert!(warnings[0].as_str().unwrap().contains("K has rank 2 there"), "{warnings:?}");
        }
    }
    assert_eq!(flagged, ["nominal optimum"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("warning: ") && stderr.contains("nominal optimum: the worst case is"), "{stderr}");
}
