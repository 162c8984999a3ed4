//! Landscape maps (`spheredrive map`, src/landscape): the values are `simulate`'s, the grid's
//! optimum is the optimiser's, the infeasible cells are those the constraints reject, and bad
//! input is refused with a located one-line error.

mod common;

use assert_cmd::Command;
use spheredrive::design::Design;
use spheredrive::design::search::optimize;
use spheredrive::landscape::{Map, find};
use spheredrive::{Keyword, Kinematics, Simulation};

fn design_of(text: &str) -> Design {
    spheredrive::problem::parse(text).unwrap().design().unwrap().clone()
}

fn shipped(name: &str) -> Design {
    design_of(&std::fs::read_to_string(common::problem(name)).unwrap())
}

/// A holder whose elevation range reaches below `holding` (cells under 20° violate it) and
/// above 35.26°, where the contacts come closer than `min_separation` 90° (the closed form:
/// cos of their angle is sin²e − cos²e / 2).
const LOW_HOLDER: &str = "name: low holder
sphere: {radius: 0.1}
model: {slip: least-squares, drive: exact}
commands: {speed: 1.0, headings: {from: 0, to: 360, count: 72}}
design:
  symmetric: {count: 3, azimuth: 30, elevation: [0, 60], tilt: [-90, 90]}
  constraints: {holding: [20, 60], min_separation: 90}
  objective: peak-slip
";

#[test]
fn map_values_are_simulate_of_the_same_layout() {
    let design = shipped("design-paper-holder.yaml");
    let (x, y) = (find(&design, "elevation").unwrap().index, find(&design, "tilt").unwrap().index);
    let map = Map::new(&design, &[0.5, 0.1], x, y, 41, &|| {}).unwrap();
    let mut checked = 0;
    for k in map.indices().step_by(37) {
        let layout = design.layout(&map.params(k));
        let sim = Simulation::run(&Kinematics::new(&layout), &design.commands, design.model).unwrap();
        let want = sim.summary.peak_slip_ratio.unwrap();
        assert!((map.at(k).objective - want).abs() <= 1e-12, "{k:?}: map {} simulate {want}", map.at(k).objective);
        checked += 1;
    }
    assert!(checked >= 40);
}

#[test]
fn the_maps_optimum_is_the_optimisers_best_within_one_cell() {
    let design = shipped("design-paper-holder.yaml");
    let best = optimize(&design, &|_| {}).unwrap().best;
    let map = Map::new(&design, &best.params, 0, 1, 201, &|| {}).unwrap();
    let k = map.best().unwrap();
    let cell = map.params(k);
    let step = |axis: &spheredrive::landscape::Axis| axis.values[1] - axis.values[0];
    assert!((cell[0] - best.params[0]).abs() <= step(&map.x) + 1e-12, "{cell:?} vs {:?}", best.params);
    assert!((cell[1] - best.params[1]).abs() <= step(&map.y) + 1e-12, "{cell:?} vs {:?}", best.params);
    // The paper's closed form at the optimum (holding angle 20°, tilt 0): sin 20°.
    assert!((map.at(k).objective - 20f64.to_radians().sin()).abs() < 1e-9);
}

#[test]
fn infeasible_cells_are_exactly_those_the_constraints_reject() {
    let design = design_of(LOW_HOLDER);
    let map = Map::new(&design, &[0.0, 0.0], 0, 1, 31, &|| {}).unwrap();
    let (mut holding, mut separation) = (0, 0);
    for k in map.indices() {
        let p = map.params(k);
        let layout = design.layout(&p);
        let sim = Simulation::run(&Kinematics::new(&layout), &design.commands, design.model).unwrap();
        let low = p[0] < 20f64.to_radians();
        let close = p[0].sin().powi(2) - 0.5 * p[0].cos().powi(2) > 0.0;
        let cell = map.at(k);
        assert_eq!(cell.feasible, !low && !close && sim.summary.infeasible_commands == 0, "{k:?}");
        if low {
            assert_eq!(cell.violated.map(|c| c.name()), Some("holding"), "{k:?}");
            holding += 1;
        } else if close {
            assert_eq!(cell.violated.map(|c| c.name()), Some("min_separation"), "{k:?}");
            separation += 1;
        }
    }
    assert!(holding > 0 && separation > 0, "{holding} holding, {separation} separation");
    let names: Vec<&str> = map.violated().iter().map(|c| c.name()).collect();
    assert_eq!(names, ["holding", "min_separation"]);
}

fn bin() -> Command {
    Command::cargo_bin("spheredrive").unwrap()
}

/// Exit 2 and one line on stderr that names `what`.
fn refused(args: &[&str], what: &str) {
    let out = bin().args(args).output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(what), "{args:?}: {err}");
}

#[test]
fn bad_input_is_a_located_one_line_error() {
    let file = common::problem("design-paper-holder.yaml");
    let base = ["map", file.as_str(), "--x", "elevation", "--y", "tilt"];
    refused(&[&base[..], &["--resolution", "0"]].concat(), "--resolution 0");
    refused(&[&base[..], &["--resolution", "2002"]].concat(), "within 1..=2001");
    refused(&["map", &file, "--x", "height", "--y", "tilt"], "--x `height`: `height` is not a parameter");
    refused(&["map", &file, "--x", "elevation", "--y", "azimuth"], "is fixed in the design's template");
    refused(&["map", &file, "--x", "elevation", "--y", "elevation"], "both `elevation`");
    refused(&[&base[..], &["--at", "tilt=400"]].concat(), "outside its range");
}

#[test]
fn map_json_has_the_contracts_fields() {
    let file = common::problem("design-paper-holder.yaml");
    let dir = tempfile::tempdir().unwrap();
    let out = bin()
        .args(["map", &file, "--x", "elevation", "--y", "tilt", "--resolution", "21", "--json", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["x"]["name"], "elevation");
    assert_eq!(doc["y"]["values"].as_array().unwrap().len(), 21);
    assert_eq!(doc["objective"].as_array().unwrap().len(), 21);
    assert_eq!(doc["feasible"][3].as_array().unwrap().len(), 21);
    assert!((doc["best"]["objective"].as_f64().unwrap() - 20f64.to_radians().sin()).abs() < 1e-9);
    for name in ["map.json", "map.csv", "map.svg"] {
        assert!(dir.path().join(name).exists(), "{name}");
    }
    let svg = std::fs::read_to_string(dir.path().join("map.svg")).unwrap();
    roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(std::fs::read_to_string(dir.path().join("map.csv")).unwrap().lines().count(), 1 + 21 * 21);
}
