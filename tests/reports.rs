//! `--out DIR` reports and `compare`, end to end: every SVG parses and has the series it
//! should, the paper's slip-speed plot has its extrema where the paper's table says (read back
//! from the drawn points), the HTML is self-contained, compare ranks Patterns I-IV and agrees
//! with `simulate`, and reports are deterministic.

use std::fs;
use std::path::Path;

use assert_cmd::Command;
use serde_json::Value;

fn bin() -> Command {
    Command::cargo_bin("spheredrive").unwrap()
}

fn problem(name: &str) -> String {
    format!("{}/problems/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn run_ok(args: &[&str]) -> Vec<u8> {
    let out = bin().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

fn svg(dir: &Path, name: &str) -> String {
    fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Series names of every panel of an SVG plot (parsed as XML).
fn panels(text: &str) -> Vec<Vec<String>> {
    let doc = roxmltree::Document::parse(text).expect("the SVG is well-formed XML");
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("panel"))
        .map(|p| {
            p.descendants()
                .filter(|n| n.attribute("class") == Some("series"))
                .map(|s| s.attribute("data-name").unwrap().to_string())
                .collect()
        })
        .collect()
}

/// The data points of series `name` in panel `k`, mapped back from pixels to data units.
fn points(text: &str, k: usize, name: &str) -> Vec<[f64; 2]> {
    let doc = roxmltree::Document::parse(text).unwrap();
    let panel = doc.descendants().filter(|n| n.attribute("class") == Some("panel")).nth(k).unwrap();
    let nums = |a: &str| -> Vec<f64> { panel.attribute(a).unwrap().split(' ').map(|x| x.parse().unwrap()).collect() };
    let (xr, yr, bx) = (nums("data-x"), nums("data-y"), nums("data-box"));
    let series = panel.descendants().find(|n| n.attribute("data-name") == Some(name)).unwrap();
    let line = series.descendants().find(|n| n.has_tag_name("polyline")).unwrap();
    line.attribute("points")
        .unwrap()
        .split(' ')
        .map(|p| {
            let (px, py) = p.split_once(',').unwrap();
            let (px, py): (f64, f64) = (px.parse().unwrap(), py.parse().unwrap());
            let x = xr[0] + (px - bx[0]) / bx[2] * (xr[1] - xr[0]);
            let y = yr[0] + (bx[1] + bx[3] - py) / bx[3] * (yr[1] - yr[0]);
            [x, y]
        })
        .collect()
}

#[test]
fn paper_report_has_figures_4_to_9_with_the_papers_extrema() {
    let dir = tempfile::tempdir().unwrap();
    run_ok(&["paper", "--out", dir.path().to_str().unwrap()]);
    let four = vec!["I", "II", "III", "IV"];
    for name in ["omega.svg", "slip-1.svg", "slip-2.svg", "slip-3.svg"] {
        assert_eq!(panels(&svg(dir.path(), name)), vec![four.clone(); 3], "{name}");
    }
    assert_eq!(panels(&svg(dir.path(), "velocity.svg")), vec![four.clone()]);
    assert_eq!(panels(&svg(dir.path(), "slip-speed.svg")), vec![four.clone(); 3]);
    assert_eq!(panels(&svg(dir.path(), "peak-slip-polar.svg")), vec![four.clone()]);
    let layout = panels(&svg(dir.path(), "layout-4.svg"));
    assert_eq!(layout.len(), 2);
    assert_eq!(layout[0].len(), 6, "an axis segment and a contact dot per roller");
    // Paper table, Pattern IV: ‖ζ1‖ from 0.2000 (30°, 210°) to 0.4000 (120°, 300°). The
    // drawn points, read back from pixels (0.01 px resolution), must show that.
    let pts = points(&svg(dir.path(), "slip-speed.svg"), 0, "IV");
    assert_eq!(pts.len(), 360);
    let (min, max) = pts.iter().fold(([0.0, f64::MAX], [0.0, f64::MIN]), |(lo, hi), p| {
        (if p[1] < lo[1] { *p } else { lo }, if p[1] > hi[1] { *p } else { hi })
    });
    assert!((min[1] - 0.2).abs() < 1e-3 && (max[1] - 0.4).abs() < 1e-3, "{min:?} {max:?}");
    assert!([30.0, 210.0].iter().any(|h| (min[0] - h).abs() < 0.6), "min at {}", min[0]);
    assert!([120.0, 300.0].iter().any(|h| (max[0] - h).abs() < 0.6), "max at {}", max[0]);
    // Pattern I does not slip: its curve lies on zero.
    assert!(points(&svg(dir.path(), "slip-speed.svg"), 0, "I").iter().all(|p| p[1].abs() < 1e-3));
}

#[test]
fn html_report_is_self_contained_and_markdown_links_every_plot() {
    let dir = tempfile::tempdir().unwrap();
    run_ok(&["simulate", &problem("paper.yaml"), "--out", dir.path().to_str().unwrap()]);
    let html = fs::read_to_string(dir.path().join("report.html")).unwrap();
    for external in ["http:", "https:", "src=", "href=", "<script", "url(", "@import"] {
        assert!(!html.contains(external), "report.html contains {external}");
    }
    let md = fs::read_to_string(dir.path().join("report.md")).unwrap();
    let svgs: Vec<String> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    assert!(svgs.len() >= 10, "{svgs:?}");
    assert_eq!(html.matches("<svg").count(), svgs.len(), "one inline SVG per plot");
    for s in &svgs {
        assert!(md.contains(&format!("({s})")), "report.md links {s}");
    }
    // Every table value of the report is the summary's: Pattern IV peak slip 0.4000.
    assert!(md.contains("| IV | 0.4000 |"), "{md}");
}

#[test]
fn reports_are_deterministic_and_leave_other_files_alone() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    fs::write(a.path().join("notes.txt"), "mine").unwrap();
    for d in [&a, &b] {
        run_ok(&["compare", &problem("paper.yaml"), "--out", d.path().to_str().unwrap()]);
    }
    for entry in fs::read_dir(b.path()).unwrap() {
        let name = entry.unwrap().file_name();
        assert_eq!(fs::read(a.path().join(&name)).unwrap(), fs::read(b.path().join(&name)).unwrap(), "{name:?}");
    }
    assert_eq!(fs::read_to_string(a.path().join("notes.txt")).unwrap(), "mine");
    let leftovers = fs::read_dir(a.path())
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().contains(".tmp"))
        .count();
    assert_eq!(leftovers, 0);
}

#[test]
fn compare_ranks_the_paper_patterns_and_agrees_with_simulate() {
    let cmp: Value = serde_json::from_slice(&run_ok(&["compare", &problem("paper.yaml"), "--json"])).unwrap();
    let names: Vec<&str> = cmp["candidates"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["I", "II", "III", "IV"]);
    let sim: Value = serde_json::from_slice(&run_ok(&["simulate", &problem("paper.yaml"), "--json"])).unwrap();
    for c in cmp["candidates"].as_array().unwrap() {
        let s = sim["candidates"].as_array().unwrap().iter().find(|s| s["name"] == c["name"]).unwrap();
        assert_eq!(c["summary"], s["summary"], "{}", c["name"]);
    }
    let iv = &cmp["candidates"][3];
    assert_eq!(iv["holding"], serde_json::json!([30.0, 30.0, 30.0]));
    assert_eq!(iv["rank"], 4);
}

#[test]
fn compare_takes_optimisation_results_and_checks_the_design_constraints() {
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("best.json");
    fs::write(&result, run_ok(&["optimize", &problem("design-paper-holder.yaml"), "--json", "--quiet"])).unwrap();
    let v: Value = serde_json::from_slice(&run_ok(&[
        "compare",
        &problem("design-paper-holder.yaml"),
        result.to_str().unwrap(),
        "--json",
    ]))
    .unwrap();
    let c = v["candidates"].as_array().unwrap();
    // The optimum (sin 20° = 0.34202) beats the file's own starting layout, and meets the
    // holding constraint.
    assert_eq!(c[0]["source"], result.to_str().unwrap());
    assert!((c[0]["score"].as_f64().unwrap() - 20f64.to_radians().sin()).abs() < 1e-4, "{}", c[0]);
    assert_eq!(c[0]["feasible"], true);
    // JSON results alone give no command set.
    let out = bin().args(["compare", result.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("needs at least one problem file"));
}

#[test]
fn optimize_report_shows_convergence_and_the_trade_off() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    run_ok(&["optimize", &problem("design-paper-holder.yaml"), "--quiet", "--out", d]);
    let conv = svg(dir.path(), "convergence.svg");
    assert_eq!(panels(&conv), vec![vec!["best objective".to_string()]]);
    let best = points(&conv, 0, "best objective");
    assert!(best.windows(2).all(|w| w[1][0] > w[0][0] && w[1][1] <= w[0][1] + 1e-9), "best-so-far never rises");
    assert!((best.last().unwrap()[1] - 20f64.to_radians().sin()).abs() < 1e-3);
    run_ok(&[
        "optimize",
        &problem("design-paper-holder.yaml"),
        "--quiet",
        "--sweep",
        "holding.min=20:40:10",
        "--out",
        d,
    ]);
    let trade = points(&svg(dir.path(), "tradeoff.svg"), 0, "best layout");
    // The optimum holds at the lowest allowed elevation: peak slip ratio sin(holding.min).
    for p in &trade {
        assert!((p[1] - p[0].to_radians().sin()).abs() < 2e-3, "{p:?}");
    }
}

#[test]
fn a_missing_out_folder_is_an_error_before_any_work() {
    let out = bin().args(["compare", &problem("paper.yaml"), "--out", "/nonexistent/folder"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no such folder"));
}
