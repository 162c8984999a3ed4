//! Degenerate physics is an answer, not a crash: coincident contacts, omniwheels
//! whose axes do not span, zero weights, supports only, one roller, many rollers. Every run
//! succeeds, warns where ω is undetermined, and its JSON has no NaN: a null appears only in
//! the fields documented as optional.

use std::collections::BTreeSet;
use std::fs;

use assert_cmd::Command;
use serde_json::Value;

/// Fields that may be null: undefined ratios and directions, K = 0, undetermined ω.
const OPTIONAL: [&str; 9] = [
    "direction",
    "condition",
    "condition_stacked",
    "peak_slip_ratio",
    "mean_slip_ratio",
    "rms_slip_ratio",
    "min_transmission",
    "max_transmission",
    "max_heading_error",
];

fn null_keys(v: &Value, key: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Null => {
            out.insert(key.to_string());
        }
        Value::Array(a) => a.iter().for_each(|x| null_keys(x, key, out)),
        Value::Object(o) => o.iter().for_each(|(k, x)| null_keys(x, k, out)),
        _ => {}
    }
}

/// Runs `simulate --json` on the text; returns the JSON and stderr.
fn simulate(text: &str) -> (Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.yaml");
    fs::write(&f, text).unwrap();
    let out =
        Command::cargo_bin("spheredrive").unwrap().args(["simulate", f.to_str().unwrap(), "--json"]).output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut nulls = BTreeSet::new();
    null_keys(&v, "", &mut nulls);
    for k in &nulls {
        assert!(OPTIONAL.contains(&k.as_str()), "`{k}` is null in {text}");
    }
    (v, stderr)
}

#[test]
fn coincident_contacts() {
    // A problem file refuses them (bad input); the library answers them as physics.
    use spheredrive::commands::CommandSet;
    use spheredrive::{Kinematics, Layout, Model, Roller, Simulation};
    let r = |tilt: f64| Roller::new(0.0, 10f64.to_radians(), tilt.to_radians());
    let kin = Kinematics::new(&Layout::new(0.1, vec![r(0.0), r(0.0), r(30.0)]));
    let sim = Simulation::run(&kin, &CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 36), Model::default()).unwrap();
    // All contacts at one point: the spin about its normal is free.
    let warnings = spheredrive::report::warnings(&kin);
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("no torque along [0.9848, 0.0000, 0.1736]"), "{warnings:?}");
    assert!(sim.summary.peak_slip.is_finite() && (0..sim.len()).all(|k| sim.omega(k).iter().all(|x| x.is_finite())));
}

#[test]
fn omniwheels_whose_axes_do_not_span_under_dry_friction() {
    let (v, err) = simulate(
        "sphere: {radius: 0.1}\nmodel: {slip: coulomb}\ncommands: {headings: [0, 45, 90]}\nlayout:\n  rollers:\n    - {azimuth: 0, elevation: 0, kind: omni}\n    - {azimuth: 90, elevation: 0, kind: omni}\n    - {azimuth: 180, elevation: 0, kind: omni}\n",
    );
    assert!(err.contains("no torque along [0.0000, 0.0000, 1.0000]"), "{err}");
    // Minimum norm: no spin is invented along the free direction.
    for c in v["commands"].as_array().unwrap() {
        assert!(c["omega"][2].as_f64().unwrap().abs() < 1e-9, "{c}");
    }
}

#[test]
fn zero_weights_and_supports_only_give_rest_not_nan() {
    for text in [
        "sphere: {radius: 0.1}\nmodel: {slip: coulomb}\ncommands: {headings: [0, 90]}\nlayout:\n  rollers:\n    - {azimuth: 0, elevation: 0, weight: 0}\n    - {azimuth: 120, elevation: 0, weight: 0}\n",
        "sphere: {radius: 0.1}\nmodel: {drive: exact}\ncommands: {spin: free, headings: [0, 90]}\nlayout:\n  rollers:\n    - {azimuth: 0, elevation: 0, kind: support}\n",
    ] {
        let (v, err) = simulate(text);
        assert!(err.contains("undetermined in every direction"), "{err}");
        for c in v["commands"].as_array().unwrap() {
            assert_eq!(c["omega"], serde_json::json!([0.0, 0.0, 0.0]));
            assert!(c["direction"].is_null(), "a sphere at rest has no direction");
        }
    }
}

#[test]
fn one_roller_and_ten_thousand_rollers() {
    let (v, _) = simulate(
        "sphere: {radius: 0.1}\ncommands: {headings: [0, 90]}\nlayout: {rollers: [{azimuth: 0, elevation: 20, tilt: 10}]}\n",
    );
    assert_eq!(v["summary"]["rank"], 1);
    let (v, err) = simulate(
        "sphere: {radius: 0.1}\ncommands: {headings: {count: 4}}\nlayout: {symmetric: {count: 10000, elevation: 25, tilt: 10}}\n",
    );
    assert!(err.is_empty(), "{err}");
    assert_eq!(v["layout"]["rollers"].as_array().unwrap().len(), 10000);
    assert_eq!(v["commands"][0]["slip_speed"].as_array().unwrap().len(), 10000);
}

#[test]
fn all_contacts_on_a_great_circle() {
    // Four rollers on the equator. Axes along the equator (ψ = 0) drive the surface vertically:
    // ω stays horizontal, K has rank 2, and nothing is undetermined (no warning). Axes across it
    // (ψ = 90°) drive it along the equator: only a spin about z, rank 1.
    for (tilt, rank) in [(0, 2), (90, 1)] {
        let (v, err) = simulate(&format!(
            "sphere: {{radius: 0.1}}\ncommands: {{headings: {{count: 12}}}}\nlayout: {{symmetric: {{count: 4, elevation: 0, tilt: {tilt}}}}}\n"
        ));
        assert_eq!(v["summary"]["rank"], rank, "tilt {tilt}");
        assert!(v["warnings"].as_array().unwrap().is_empty() && err.is_empty(), "{err}");
        for c in v["commands"].as_array().unwrap() {
            assert!(c["omega"].as_array().unwrap().iter().all(|x| x.as_f64().unwrap().is_finite()));
            if rank == 2 {
                assert!(c["omega"][2].as_f64().unwrap().abs() < 1e-12, "no spin: {c}");
            }
        }
    }
}
