//! Very large command sets stream: `simulate` above 100,000 commands writes every
//! command as it goes and keeps only a sample in memory. Checked against the closed form of
//! Pattern IV (peak slip s/(1+s²) = 0.4, speed 1/(1+s²) = 0.8) and against the in-memory path.

use std::fs;

use assert_cmd::Command;
use serde_json::Value;
use spheredrive::commands::CommandSet;
use spheredrive::{Kinematics, Layout, Model, Roller, Simulation};

const PATTERN_IV: &str = "layout: {symmetric: {count: 3, azimuth: 30, elevation: 30}}\n";

fn run(dir: &std::path::Path, text: &str, args: &[&str]) -> Vec<u8> {
    let f = dir.join("p.yaml");
    fs::write(&f, text).unwrap();
    let out = Command::cargo_bin("spheredrive").unwrap().arg("simulate").arg(&f).args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

#[test]
fn a_hundred_thousand_headings_stream_as_one_json_document() {
    let dir = tempfile::tempdir().unwrap();
    let n = 100_001;
    let text = format!(
        "sphere: {{radius: 0.1}}\ncommands: {{speed: 1.0, headings: {{from: 0, to: 360, count: {n}}}}}\n{PATTERN_IV}"
    );
    let v: Value = serde_json::from_slice(&run(dir.path(), &text, &["--json"])).expect("one JSON document");
    let commands = v["commands"].as_array().unwrap();
    assert_eq!(commands.len(), n);
    assert!((v["summary"]["peak_slip"].as_f64().unwrap() - 0.4).abs() < 1e-12);
    assert!((v["summary"]["min_speed"].as_f64().unwrap() - 0.8).abs() < 1e-12);
    // A streamed command equals the same heading simulated in memory.
    let k = 12_345;
    let heading = commands[k]["heading"].as_f64().unwrap();
    let one = format!("sphere: {{radius: 0.1}}\ncommands: {{speed: 1.0, headings: [{heading}]}}\n{PATTERN_IV}");
    let w: Value = serde_json::from_slice(&run(dir.path(), &one, &["--json"])).unwrap();
    assert_eq!(commands[k], w["commands"][0]);
    assert_eq!(v["layout"], w["layout"]);
}

#[test]
fn streamed_files_hold_every_command_of_every_candidate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    fs::create_dir(&out).unwrap();
    let text = "sphere: {radius: 0.1}\ncommands: {speed: 1.0, headings: {count: 100001}}\ncandidates:\n  - {name: III, symmetric: {count: 3, azimuth: 30, elevation: 20}}\n  - {name: IV, symmetric: {count: 3, azimuth: 30, elevation: 30}}\n";
    let stdout = run(dir.path(), text, &["--out", out.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&stdout).contains("sample 1 in"), "the table says it is sampled");
    let csv = fs::read_to_string(out.join("commands.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 100_001);
    let v: Value = serde_json::from_str(&fs::read_to_string(out.join("simulate.json")).unwrap()).unwrap();
    let c = v["candidates"].as_array().unwrap();
    assert_eq!((c.len(), c[1]["commands"].as_array().unwrap().len()), (2, 100_001));
    assert!((c[0]["summary"]["min_speed"].as_f64().unwrap() - 0.8953).abs() < 1e-4, "Pattern III");
    let names: Vec<String> =
        fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "no temporary file left: {names:?}");
    assert!(names.iter().any(|n| n == "report.html"));
}

#[test]
fn sampled_storage_is_bounded_while_the_summary_covers_every_command() {
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
    let kin = Kinematics::new(&layout);
    let commands = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 1_000_000);
    let mut seen = 0usize;
    let sim = Simulation::run_with(&kin, &commands, Model::default(), 10_000, |_| seen += 1).unwrap();
    assert_eq!(seen, 1_000_000);
    assert_eq!(sim.len(), 100);
    assert!((sim.summary.peak_slip - 0.4).abs() < 1e-12 && (sim.summary.min_speed - 0.8).abs() < 1e-12);
}
