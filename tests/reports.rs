//! `--out DIR` reports and `compare`, end to end: every SVG parses and has the series it
//! should, the paper's slip-speed plot has its extrema where the paper's table says (read back
//! from the drawn points), the HTML is self-contained, compare ranks Patterns I-IV and agrees
//! with `simulate`, and reports are deterministic.

use std::fs;
use std::path::Path;

use serde_json::Value;

mod common;
use common::{bin, problem};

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
    // A result alone brings its own command set and model.
    let alone: Value = serde_json::from_slice(&run_ok(&["compare", result.to_str().unwrap(), "--json"])).unwrap();
    assert_eq!(alone["model"]["drive"], "exact");
    assert_eq!(alone["commands"], 360);
    // ... but no design: nothing to rank robustly by, and the message says what to give.
    let out = bin().args(["compare", result.to_str().unwrap(), "--by", "robust"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("an optimize result carries no `design:`"), "{err}");
    // Design-only files have nothing to compare.
    let out = bin().args(["compare", &problem("design-paper-holder.yaml")]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no layouts to compare"));
}

#[test]
fn compare_ranks_holders_of_any_roller_count_by_the_closed_form() {
    // Symmetric constraint rollers, ψ = 0, exact drive at 1 m/s over every heading: the peak
    // slip ratio is sin θ2 whatever the count (docs/models.md, "Design optimisation").
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("counts.yaml");
    fs::write(
        &f,
        "sphere: {radius: 0.1}\nmodel: {drive: exact}\ncommands: {speed: 1, headings: all}\ncandidates:\n  - {name: four at 30, symmetric: {count: 4, elevation: 30}}\n  - {name: three at 10, symmetric: {count: 3, azimuth: 30, elevation: 10}}\n  - {name: five at 20, symmetric: {count: 5, elevation: 20}}\n",
    )
    .unwrap();
    let v: Value = serde_json::from_slice(&run_ok(&["compare", f.to_str().unwrap(), "--json"])).unwrap();
    let c = v["candidates"].as_array().unwrap();
    let names: Vec<&str> = c.iter().map(|x| x["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["three at 10", "five at 20", "four at 30"]);
    for (x, elevation) in c.iter().zip([10f64, 20.0, 30.0]) {
        assert!((x["score"].as_f64().unwrap() - elevation.to_radians().sin()).abs() < 1e-9, "{x}");
    }
    // The report and its CSV hold every candidate with its own contacts.
    run_ok(&["compare", f.to_str().unwrap(), "--out", dir.path().to_str().unwrap()]);
    let csv = fs::read_to_string(dir.path().join("commands.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains(",v5,") && csv.lines().count() == 1 + 3 * 360);
    let three = csv.lines().find(|l| l.starts_with("three at 10,")).unwrap();
    assert_eq!(three.split(',').count(), csv.lines().next().unwrap().split(',').count(), "padded to five contacts");
    assert_eq!(panels(&svg(dir.path(), "slip-5.svg"))[0], vec!["five at 20".to_string()]);
    // A candidate keeps its colour in a figure that leaves the others out.
    let stroke = |file: &str| {
        let text = svg(dir.path(), file);
        let doc = roxmltree::Document::parse(&text).unwrap();
        let series = doc.descendants().find(|n| n.attribute("data-name") == Some("five at 20")).unwrap();
        series.descendants().find_map(|n| n.attribute("stroke")).unwrap().to_string()
    };
    assert_eq!(stroke("slip-5.svg"), stroke("omega.svg"));
    let text = String::from_utf8(run_ok(&["simulate", f.to_str().unwrap()])).unwrap();
    assert!(text.contains("== four at 30: 4 contacts") && text.contains("== five at 20: 5 contacts"), "{text}");
}

#[test]
fn compare_fits_120_columns_and_names_each_violated_constraint_with_units() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("judged.yaml");
    fs::write(
        &f,
        "sphere: {radius: 0.1}\ncandidates:\n  - {name: a candidate with a very long descriptive name indeed, symmetric: {count: 4, elevation: 10, tilt: 5}}\n  - {name: b, symmetric: {count: 3, elevation: 40}}\ndesign:\n  symmetric: {count: 3, elevation: [20, 60]}\n  constraints: {holding: [20, 60], min_separation: 100}\n",
    )
    .unwrap();
    let text = String::from_utf8(run_ok(&["compare", f.to_str().unwrap()])).unwrap();
    for line in text.lines() {
        assert!(line.chars().count() <= 120, "{} columns: {line}", line.chars().count());
    }
    assert!(
        text.contains("violates holding: 4 contact(s) outside [20.00°, 60.00°]; contact 1 at 10.00° is 10.00° outside"),
        "{text}"
    );
    assert!(
        text.contains("violates min_separation: 4 pair(s) closer than 100.00°; contacts 1 and 2 are 88.27° apart"),
        "{text}"
    );
    let wide = String::from_utf8(run_ok(&["compare", f.to_str().unwrap(), "--wide"])).unwrap();
    assert!(
        wide.lines().any(|l| l.chars().count() > 120) && wide.contains("holding by 10.00°; min_separation by 11.73°"),
        "{wide}"
    );
    let v: Value = serde_json::from_slice(&run_ok(&["compare", f.to_str().unwrap(), "--json"])).unwrap();
    let bad = v["candidates"].as_array().unwrap().iter().find(|c| c["feasible"] == false).unwrap();
    let units: Vec<(&str, &str)> = bad["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| (x["constraint"].as_str().unwrap(), x["unit"].as_str().unwrap()))
        .collect();
    assert_eq!(units, [("holding", "degrees"), ("min_separation", "degrees")]);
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

/// The Markdown tables of a report: header cells and rows of cells.
fn md_tables(md: &str) -> Vec<(Vec<String>, Vec<Vec<String>>)> {
    let cells = |l: &str| l.trim().trim_matches('|').split(" | ").map(|c| c.trim().to_string()).collect::<Vec<_>>();
    let lines: Vec<&str> = md.lines().collect();
    let mut tables = Vec::new();
    let mut k = 0;
    while k + 1 < lines.len() {
        if lines[k].starts_with('|') && lines[k + 1].starts_with("|---") {
            let rows: Vec<Vec<String>> =
                lines[k + 2..].iter().take_while(|l| l.starts_with('|')).map(|l| cells(l)).collect();
            k += 2 + rows.len();
            tables.push((cells(lines[k - 2 - rows.len()]), rows));
        } else {
            k += 1;
        }
    }
    tables
}

#[test]
fn sweep_report_has_one_row_per_point_in_order_and_says_which_point_the_figures_show() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let spec = "holding.min=25:45:10";
    run_ok(&["optimize", &problem("design-paper-holder.yaml"), "--quiet", "--sweep", spec, "--out", d]);
    let json: Value = serde_json::from_str(&fs::read_to_string(dir.path().join("sweep.json")).unwrap()).unwrap();
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 3, "25, 35, 45");
    let md = fs::read_to_string(dir.path().join("report.md")).unwrap();
    let html = fs::read_to_string(dir.path().join("report.html")).unwrap();
    // The table: the swept value first, one row per point in the JSON's order, no rank.
    let tables = md_tables(&md);
    assert_eq!(tables.len(), 1);
    let (head, rows) = &tables[0];
    assert_eq!(head[0], "holding.min");
    assert!(!head.iter().any(|h| h == "rank"), "{head:?}");
    assert_eq!(rows.len(), points.len());
    for (row, p) in rows.iter().zip(points) {
        assert_eq!(row[0].parse::<f64>().unwrap(), p["value"].as_f64().unwrap());
    }
    // Its caption says what the rows are, not "best first".
    let caption = md.lines().find(|l| l.starts_with("Objective")).unwrap();
    assert!(caption.contains("One row per sweep point") && caption.contains("holding.min"), "{caption}");
    assert!(!md.contains("runners-up") && !html.contains("runners-up"));
    // The figures show the feasible point of least objective, and every caption but the
    // trade-off's (which has every point) names it.
    let best = points
        .iter()
        .filter(|p| p["feasible"].as_bool().unwrap())
        .min_by(|a, b| a["objective"].as_f64().unwrap().total_cmp(&b["objective"].as_f64().unwrap()))
        .unwrap();
    let name = format!("holding.min={}", best["value"].as_f64().unwrap());
    let shown = format!("Shown: {name}");
    let captions: Vec<&str> = md.lines().filter(|l| l.starts_with('*') && l.ends_with('*')).collect();
    let figures = fs::read_dir(dir.path())
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "svg"))
        .count();
    assert_eq!(captions.len(), figures);
    for c in &captions {
        assert!(c.contains("trade-off") || c.contains(&shown), "{c} lacks {shown}");
    }
    assert_eq!(captions.iter().filter(|c| c.contains(&shown)).count(), figures - 1);
    assert_eq!(panels(&svg(dir.path(), "omega.svg"))[0], vec![name]);
    // The single search's figures say they show the best layout.
    run_ok(&["optimize", &problem("design-paper-holder.yaml"), "--quiet", "--out", d]);
    let md = fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        md.contains(
            "*Trajectory of the end point of the travel velocity V (paper Fig. 5). Shown: #1, the best layout*"
        )
    );
}

#[test]
fn an_out_folder_is_created_and_each_file_announced() {
    let dir = tempfile::tempdir().unwrap();
    let deep = dir.path().join("a/b");
    let out = bin().args(["compare", &problem("paper.yaml"), "--out"]).arg(&deep).output().unwrap();
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains(&format!("wrote {}", deep.join("report.html").display())), "{stderr}");
    assert_eq!(stderr.lines().count(), fs::read_dir(&deep).unwrap().count(), "one line per file: {stderr}");
    for quiet in [["--quiet"], ["--json"]] {
        let out = bin().args(["compare", &problem("paper.yaml"), "--out"]).arg(&deep).args(quiet).output().unwrap();
        assert!(out.status.success() && out.stderr.is_empty(), "{quiet:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn plots_frame_their_data_with_nice_ranges() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    // Where the dribbler's search starts infeasible (its history says so), a band, never the
    // 1e6 penalty; x from 0.
    run_ok(&["optimize", &problem("design-dribbler.yaml"), "--quiet", "--out", d]);
    let conv = svg(dir.path(), "convergence.svg");
    let history = spheredrive::optimize(&common::shipped_design("design-dribbler.yaml"), &|_| {}).unwrap().history;
    let mut series = vec!["best objective".to_string()];
    if history[0].1 >= spheredrive::design::INFEASIBLE {
        series.insert(0, "no feasible layout yet".to_string());
    }
    assert_eq!(panels(&conv), vec![series]);
    let (x, y) = ranges(&conv, 0);
    let best = points(&conv, 0, "best objective");
    assert!(x[0] == 0.0 && y[1] < 1.0 && y[0] >= 0.0, "x {x:?} y {y:?}");
    assert!(best.iter().all(|p| p[0] >= x[0] && p[0] <= x[1] && p[1] >= y[0] && p[1] <= y[1]));
    // The support of the dribbler is a dot without an axis: three contacts, two axes per view.
    let layout = svg(dir.path(), "layout-1.svg");
    let doc = roxmltree::Document::parse(&layout).unwrap();
    let styles: Vec<&str> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("series"))
        .map(|n| n.attribute("data-style").unwrap())
        .collect();
    let count = |of: &[&str]| styles.iter().filter(|s| of.contains(s)).count();
    assert_eq!(
        (count(&["Markers", "Hollow"]), count(&["Segments", "Dashed"])),
        (6, 4),
        "top and side view: {styles:?}"
    );
    // The trade-off's x axis is the swept range.
    run_ok(&[
        "optimize",
        &problem("design-paper-holder.yaml"),
        "--quiet",
        "--sweep",
        "holding.min=20:40:10",
        "--out",
        d,
    ]);
    let (x, _) = ranges(&svg(dir.path(), "tradeoff.svg"), 0);
    assert_eq!(x, [20.0, 40.0]);
}

/// The data ranges (x, y) of panel `k`.
fn ranges(text: &str, k: usize) -> ([f64; 2], [f64; 2]) {
    let doc = roxmltree::Document::parse(text).unwrap();
    let panel = doc.descendants().filter(|n| n.attribute("class") == Some("panel")).nth(k).unwrap();
    let pair = |a: &str| {
        let v: Vec<f64> = panel.attribute(a).unwrap().split(' ').map(|x| x.parse().unwrap()).collect();
        [v[0], v[1]]
    };
    (pair("data-x"), pair("data-y"))
}
