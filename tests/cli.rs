//! End-to-end tests of the `spheredrive` binary: output contract, files, exit codes.

use std::fs;

use serde_json::Value;

mod common;
use common::{bin, problem};

fn json_of(args: &[&str]) -> Value {
    let out = bin().args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

fn failure(args: &[&str]) -> (i32, String) {
    let out = bin().args(args).output().unwrap();
    assert!(out.stdout.is_empty(), "nothing on stdout for a failure");
    (out.status.code().unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn paper_prints_the_slip_table() {
    let out = bin().arg("paper").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Pattern IV"), "{text}");
    assert!(text.contains("max slip 0.4000 m/s at 120°, 300°"), "{text}");
    assert!(text.contains("min slip 0.0293 m/s at 90°, 270°"), "{text}");
}

#[test]
fn paper_json_has_the_contract_fields_and_values() {
    let v = json_of(&["paper", "--json"]);
    let p = &v["patterns"];
    assert_eq!(p.as_array().unwrap().len(), 4);
    assert_eq!(p[0]["name"], "I");
    assert_eq!(p[3]["elevation"], 30.0);
    let roller1 = &p[3]["rollers"][0];
    assert_eq!(roller1["min_at"], serde_json::json!([30.0, 210.0]));
    assert_eq!(roller1["max_at"], serde_json::json!([120.0, 300.0]));
    assert!((roller1["max_slip"].as_f64().unwrap() - 0.4).abs() < 1e-12);
    assert!((p[1]["speed"]["min"].as_f64().unwrap() - 1.0 / (1.0 + 10f64.to_radians().sin().powi(2))).abs() < 1e-12);
}

#[test]
fn simulate_json_follows_the_contract() {
    let v = json_of(&["simulate", &problem("paper.yaml"), "--json"]);
    let candidates = v["candidates"].as_array().unwrap();
    assert_eq!(candidates.len(), 4);
    let iv = &candidates[3];
    assert_eq!(iv["name"], "IV");
    assert_eq!(iv["layout"]["radius"], 0.1);
    assert_eq!(iv["layout"]["rollers"][1]["azimuth"], 150.0);
    for key in ["kind", "azimuth", "elevation", "tilt", "weight"] {
        assert!(iv["layout"]["rollers"][0].get(key).is_some(), "{key}");
    }
    let commands = iv["commands"].as_array().unwrap();
    assert_eq!(commands.len(), 360);
    for key in ["heading", "roller_speeds", "omega", "velocity", "speed", "direction", "slip", "slip_speed"] {
        assert!(commands[0].get(key).is_some(), "{key}");
    }
    // Heading 90°: v = (sin 330°, sin 210°, sin 90°) (paper §3 inputs), achieved speed 0.8.
    let c = &commands[90];
    assert_eq!(c["heading"], 90.0);
    let v3: Vec<f64> = c["roller_speeds"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((v3[0] + 0.5).abs() < 1e-12 && (v3[1] + 0.5).abs() < 1e-12 && (v3[2] - 1.0).abs() < 1e-12);
    assert!((c["speed"].as_f64().unwrap() - 0.8).abs() < 1e-12);
    assert!((c["direction"].as_f64().unwrap() - 90.0).abs() < 1e-9);
    let s = &iv["summary"];
    for key in ["peak_slip", "mean_slip", "rms_slip", "min_speed", "max_speed", "rank", "no_slip_dimension"] {
        assert!(s.get(key).is_some(), "{key}");
    }
    assert!((s["peak_slip"].as_f64().unwrap() - 0.4).abs() < 1e-12);
    assert_eq!(s["rank"], 2);
    assert_eq!(candidates[0]["summary"]["no_slip_dimension"], 2);
}

#[test]
fn simulate_single_layout_and_explicit_speeds() {
    let v = json_of(&["simulate", &problem("paper-measured.yaml"), "--json"]);
    assert_eq!(v["name"], "Pattern IV from measured roller speeds");
    let commands = v["commands"].as_array().unwrap();
    assert_eq!(commands.len(), 4);
    assert!(commands[0].get("heading").is_none(), "explicit speeds have no wanted heading");
    // Equal speeds on ψ = 0 rollers: no travel, so no direction, and all of it is slip.
    assert!(commands[3]["direction"].is_null());
    assert!((commands[3]["slip_speed"][0].as_f64().unwrap() - 0.3).abs() < 1e-12);
}

#[test]
fn simulate_text_and_out_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = bin().args(["simulate", &problem("paper.yaml"), "--out"]).arg(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("== IV") && text.contains("rank 2"), "{text}");
    let json: Value = serde_json::from_str(&fs::read_to_string(dir.path().join("simulate.json")).unwrap()).unwrap();
    assert_eq!(json["candidates"].as_array().unwrap().len(), 4);
    let csv = fs::read_to_string(dir.path().join("commands.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4 * 360);
    assert!(csv.lines().next().unwrap().starts_with("candidate,command,heading,v1,v2,v3,omega_x"));
    let names: Vec<String> =
        fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "no temporary files left: {names:?}");
    for want in ["simulate.json", "commands.csv", "report.md", "report.html", "omega.svg", "slip-speed.svg"] {
        assert!(names.iter().any(|n| n == want), "{want} missing: {names:?}");
    }
}

#[test]
fn check_accepts_every_shipped_problem() {
    let files: Vec<String> = fs::read_dir(format!("{}/problems", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
        .map(|e| e.unwrap().path().display().to_string())
        .collect();
    assert!(files.len() >= 5);
    bin().arg("check").args(&files).assert().success();
}

#[test]
fn a_bad_file_gives_a_located_error_and_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.yaml");
    fs::write(&bad, "sphere: {radius: 0.1}\nlayout:\n  rollers:\n    - {azimuth: 0, elevation: 100}\n").unwrap();
    let bad = bad.display().to_string();
    for args in [vec!["simulate", bad.as_str()], vec!["check", bad.as_str()]] {
        let (code, err) = failure(&args);
        assert_eq!(code, 2);
        assert!(err.contains(&format!("{bad}:4:31: layout.rollers[0].elevation must be within [-90, 90]")), "{err}");
    }
}

#[test]
fn missing_files_folders_and_bad_out_are_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = failure(&["simulate", "/nonexistent/p.yaml"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/p.yaml: cannot read"), "{err}");
    let (code, err) = failure(&["simulate", dir.path().to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("is a directory"), "{err}");
    let latin1 = dir.path().join("latin1.yaml");
    fs::write(&latin1, b"name: caf\xe9\n").unwrap();
    let (code, err) = failure(&["check", latin1.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains(":1:10: the file is not UTF-8"), "{err}");
    // `--out` under a plain file cannot be created.
    let plain = dir.path().join("plain");
    fs::write(&plain, "x").unwrap();
    let under = plain.join("out");
    let (code, err) = failure(&["simulate", &problem("paper.yaml"), "--out", under.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot create the folder"), "{err}");
    let (code, err) = failure(&["simulate", &problem("paper.yaml"), "--out", plain.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("exists and is not a folder"), "{err}");
    let (code, _) = failure(&["simulate"]);
    assert_eq!(code, 2, "a missing argument is a usage error");
}

#[test]
fn an_undetermined_rotation_is_a_warning_not_nan() {
    let dir = tempfile::tempdir().unwrap();
    let one = dir.path().join("one.yaml");
    fs::write(&one, "sphere: {radius: 0.1}\nlayout:\n  rollers:\n    - {azimuth: 0, elevation: 20, tilt: 10}\n")
        .unwrap();
    let out = bin().args(["simulate", one.to_str().unwrap(), "--json"]).output().unwrap();
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    // One roller cannot fix the spin about its own contact normal q̂ = (cos 20°, 0, sin 20°).
    assert!(
        stderr.contains("warning: layout: the contacts exert no torque along [0.9397, 0.0000, 0.3420]"),
        "{stderr}"
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains("NaN") && !text.contains("null,\n      \"slip\""), "finite output");
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["warnings"].as_array().unwrap().len(), 1);
}

#[test]
fn coulomb_simulation_reports_forces_and_sticking() {
    let v = json_of(&["simulate", &problem("paper-coulomb.yaml"), "--json"]);
    let iv = &v["candidates"][2];
    assert_eq!(iv["model"]["slip"], "coulomb");
    let c = &iv["commands"][0];
    let forces = c["friction_force"].as_array().unwrap();
    let sticking = c["sticking"].as_array().unwrap();
    assert_eq!((forces.len(), sticking.len()), (3, 3));
    assert!(sticking.iter().any(|s| s == true), "one roller sticks: {sticking:?}");
    assert!((c["speed"].as_f64().unwrap() - 1.0).abs() < 1e-6, "dry friction keeps 1 m/s");
}

#[test]
fn inverse_reports_speeds_and_feasibility() {
    let v = json_of(&["inverse", &problem("holder-exact.yaml"), "--json"]);
    let commands = v["commands"].as_array().unwrap();
    assert_eq!(commands.len(), 12);
    for c in commands {
        assert_eq!(c["feasible"], true);
        for key in ["heading", "roller_speeds", "omega", "speed", "slip_speed", "wanted_omega"] {
            assert!(c.get(key).is_some(), "{key}");
        }
        // Exact drive: the achieved rotation is the wanted one, so the speed is 1 m/s.
        assert!((c["speed"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    }
    // The paper's layout asked to spin: every command infeasible, with a reason.
    let dir = tempfile::tempdir().unwrap();
    let spin = dir.path().join("spin.yaml");
    fs::write(&spin, "sphere: {radius: 0.1}\ncommands: {speed: 1, spin: 2, headings: [0, 90]}\nlayout: {symmetric: {count: 3, azimuth: 30, elevation: 20}}\n").unwrap();
    let v = json_of(&["inverse", spin.to_str().unwrap(), "--json"]);
    for c in v["commands"].as_array().unwrap() {
        assert_eq!(c["feasible"], false);
        assert!(c["reason"].as_str().unwrap().contains("cannot produce"), "{c}");
    }
}

#[test]
fn inverse_needs_wanted_motions() {
    let (code, err) = failure(&["inverse", &problem("paper-measured.yaml")]);
    assert_eq!(code, 2);
    assert!(err.contains("needs wanted motions"), "{err}");
}

#[test]
fn inverse_under_dry_friction_reports_feasibility_per_heading() {
    // ψ = 0 rollers at spin 0 (paper-coulomb.yaml): held only where a roller has no sideways
    // slip, every 60° from 30°; 24 headings 15° apart give 6 feasible ones.
    let v = json_of(&["inverse", &problem("paper-coulomb.yaml"), "--json"]);
    for cand in v["candidates"].as_array().unwrap() {
        let commands = cand["commands"].as_array().unwrap();
        let feasible: Vec<f64> =
            commands.iter().filter(|c| c["feasible"] == true).map(|c| c["heading"].as_f64().unwrap()).collect();
        assert_eq!(feasible, [30.0, 90.0, 150.0, 210.0, 270.0, 330.0], "{}", cand["name"]);
        let c = &commands[0];
        assert!(c["reason"].as_str().unwrap().contains("no roller speeds found"), "{c}");
    }
    // With the spin free every heading is held at 1 m/s, with one roller sticking.
    let v = json_of(&["inverse", &problem("paper-dry-exact.yaml"), "--json"]);
    for cand in v["candidates"].as_array().unwrap() {
        for c in cand["commands"].as_array().unwrap() {
            assert_eq!(c["feasible"], true, "{c}");
            assert!((c["speed"].as_f64().unwrap() - 1.0).abs() < 1e-5, "{c}");
            assert!(c["sticking"].as_array().unwrap().iter().any(|s| s == true), "{c}");
        }
    }
}

/// The optimize JSON without its one run-dependent field, the wall time.
fn without_elapsed(mut v: Value) -> Value {
    v.as_object_mut().unwrap().remove("elapsed_s");
    v
}

#[test]
fn optimize_finds_the_closed_form_and_is_reproducible() {
    let file = problem("design-paper-holder.yaml");
    let a = json_of(&["optimize", &file, "--json"]);
    assert_eq!(a["feasible"], true);
    assert!((a["best"]["objective"].as_f64().unwrap() / 20f64.to_radians().sin() - 1.0).abs() < 1e-3);
    assert!((a["best"]["layout"]["rollers"][0]["elevation"].as_f64().unwrap() - 20.0).abs() < 0.01);
    // `headings: all` makes the peak exact, so the flat-but-not-zero tilt is pinned too.
    assert!(a["best"]["layout"]["rollers"][0]["tilt"].as_f64().unwrap().abs() < 0.01, "{}", a["best"]["layout"]);
    for key in ["name", "best", "evaluations", "elapsed_s", "feasible", "solver", "candidates"] {
        assert!(a.get(key).is_some(), "{key}");
    }
    let b = json_of(&["optimize", &file, "--json"]);
    assert_eq!(without_elapsed(a.clone()), without_elapsed(b), "same file and seed, same result");
    let c = json_of(&["optimize", &file, "--json", "--seed", "5"]);
    assert_eq!(c["solver"]["seed"], 5);
}

#[test]
fn optimize_without_a_feasible_layout_exits_1_with_the_closest() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("impossible.yaml");
    let roller = "    - {azimuth: [0, 360], elevation: [50, 60]}\n";
    fs::write(&f, format!("sphere: {{radius: 0.1}}\ndesign:\n  rollers:\n{roller}{roller}{roller}  constraints: {{holding: [50, 60], min_separation: 170}}\n  solver: {{iterations: 20, population: 10, restarts: 1}}\n")).unwrap();
    let out = bin().args(["optimize", f.to_str().unwrap(), "--json"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["feasible"], false);
    assert!(v["best"]["violation"].as_f64().unwrap() > 0.0);
    assert!(String::from_utf8_lossy(&out.stderr).contains("no feasible layout"));
}

#[test]
fn optimize_explains_a_missing_file_and_a_missing_design() {
    let (code, err) = failure(&["optimize"]);
    assert_eq!(code, 2);
    assert!(err.contains("needs a problem file with a `design:` section"), "{err}");
    let (code, err) = failure(&["optimize", &problem("paper.yaml")]);
    assert_eq!(code, 2);
    assert!(err.contains("no `design:` section"), "{err}");
}

#[test]
fn optimize_sweeps_the_holding_angle() {
    let dir = tempfile::tempdir().unwrap();
    let out = bin()
        .args(["optimize", &problem("design-paper-holder.yaml"), "--sweep", "holding.min=20:40:10", "--json", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    // Closed form: the best peak slip ratio is sin(holding.min).
    for p in points {
        let want = p["value"].as_f64().unwrap().to_radians().sin();
        assert!((p["objective"].as_f64().unwrap() / want - 1.0).abs() < 1e-3, "{p}");
    }
    assert!(dir.path().join("sweep.json").exists());
    for value in ["20", "30", "40"] {
        let best = dir.path().join(format!("best-{value}.yaml"));
        assert!(best.exists(), "{}", best.display());
    }
    let holder = problem("design-paper-holder.yaml");
    for (spec, words) in [
        ("holding.min=20", "FROM:TO:STEP must be three finite numbers"),
        ("holding.min", "expected NAME=FROM:TO:STEP"),
        ("holding.min=60:10:5", "FROM > TO (60 > 10)"),
        ("holding.min=0:60:0.0001", "STEP too small: 600001 points, at most 10001"),
        ("holding.min=0:60:0", "STEP must be > 0"),
        ("holding.min=0:100:10", "within [-90, 90]"),
        ("tilt=0:10:1", "`tilt` cannot be swept"),
    ] {
        let (code, err) = failure(&["optimize", &holder, "--sweep", spec]);
        assert_eq!(code, 2, "{spec}");
        assert!(err.contains(words), "{spec}: {err}");
    }
}

#[test]
fn sweep_warnings_name_inactive_values_and_failing_constraints() {
    // The template's elevations lie in [20, 60]: holding.min 10 is inactive.
    let out = bin()
        .args(["optimize", &problem("design-paper-holder.yaml"), "--quiet", "--sweep", "holding.min=10:30:10"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("warning: --sweep holding.min = 10: inactive: the template's elevations lie within [20, 60]"),
        "{stderr}"
    );
    // Above the template's range every layout violates holding: by 10° at 70.
    let out = bin()
        .args(["optimize", &problem("design-paper-holder.yaml"), "--sweep", "holding.min=60:70:10", "--json"])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let high = &v["points"][1];
    assert_eq!(high["feasible"], false);
    let violation = &high["best"]["violations"][0];
    assert_eq!((violation["constraint"].as_str(), violation["unit"].as_str()), (Some("holding"), Some("degrees")));
    assert!((violation["amount"].as_f64().unwrap() - 10.0).abs() < 1e-6, "{violation}");
    let text = bin()
        .args(["optimize", &problem("design-paper-holder.yaml"), "--sweep", "holding.min=60:70:10"])
        .output()
        .unwrap();
    // The sweep says beforehand which of its points no layout can meet (above the 60° range).
    let err = String::from_utf8_lossy(&text.stderr);
    assert!(
        err.contains("warning: --sweep holding.min = 70: no layout meets holding there: holding.min above 60°"),
        "{err}"
    );
    assert!(!err.contains("holding.min = 60"), "60 is reachable: {err}");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("no feasible layout: the closest violates holding: 3 contact(s) outside [70.00°, 60.00°]"),
        "{text}"
    );
    assert!(text.contains("is 10.00° outside"), "{text}");
}

#[test]
fn best_yaml_reproduces_the_best_summary_and_results_are_problems() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("new/folder");
    let out = bin()
        .args(["optimize", &problem("design-dribbler.yaml"), "--out", out_dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stderr = String::from_utf8_lossy(&out.stderr);
    for file in ["optimize.json", "best.yaml", "commands.csv", "report.html", "convergence.svg"] {
        assert!(stderr.contains(&format!("wrote {}", out_dir.join(file).display())), "{file}: {stderr}");
    }
    let result: Value = serde_json::from_str(&fs::read_to_string(out_dir.join("optimize.json")).unwrap()).unwrap();
    assert_eq!(result["problem"]["sphere"]["radius"], 0.1105);
    assert_eq!(result["problem"]["commands"]["headings"], serde_json::json!({"from": 0.0, "to": 360.0, "count": 72}));
    let yaml = fs::read_to_string(out_dir.join("best.yaml")).unwrap();
    assert!(yaml.starts_with("# The best layout that `spheredrive optimize` found for"), "{yaml}");
    assert!(
        yaml.contains("design-dribbler.yaml") && yaml.contains("(seed 1)") && yaml.contains("rms-slip ="),
        "{yaml}"
    );
    assert!(yaml.contains("kind: support"), "{yaml}");
    // Simulating best.yaml, or the result itself, gives the search's summary.
    assert_reproduced(&result, &out_dir);
    // Also where the heading error is 0 (exact drive): it is not lost to round-off.
    let holder = dir.path().join("holder");
    let out = bin().args(["optimize", &problem("design-paper-holder.yaml"), "--quiet", "--out"]).arg(&holder).output();
    assert!(out.unwrap().status.success());
    let result: Value = serde_json::from_str(&fs::read_to_string(holder.join("optimize.json")).unwrap()).unwrap();
    assert!(result["best"]["summary"]["max_heading_error"].as_f64().unwrap() < 1e-9, "{}", result["best"]["summary"]);
    assert_reproduced(&result, &holder);
    // inverse, export and compare take the result too.
    let result_file = out_dir.join("optimize.json");
    let f = result_file.to_str().unwrap();
    let inv = json_of(&["inverse", f, "--json"]);
    assert_eq!(inv["commands"].as_array().unwrap().len(), 72);
    let xml = bin().args(["export", "mjcf", f]).output().unwrap();
    assert!(xml.status.success() && String::from_utf8_lossy(&xml.stdout).contains("<mujoco"));
    let cmp = json_of(&["compare", f, "--json"]);
    assert_eq!(cmp["commands"], 72);
}

/// `simulate` of `DIR/best.yaml` and of `DIR/optimize.json` gives `best.summary` to 1e-9.
fn assert_reproduced(result: &Value, dir: &std::path::Path) {
    let want = &result["best"]["summary"];
    for file in [dir.join("best.yaml"), dir.join("optimize.json")] {
        let sim = json_of(&["simulate", file.to_str().unwrap(), "--json"]);
        for (key, w) in want.as_object().unwrap() {
            let got = &sim["summary"][key];
            match (w.as_f64(), got.as_f64()) {
                (Some(a), Some(b)) => {
                    assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{}: {key}: {a} vs {b}", file.display())
                }
                _ => assert_eq!(w, got, "{key}"),
            }
        }
    }
}

#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    use std::io::Read;
    use std::process::{Command as Process, Stdio};
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.yaml");
    fs::write(&big, "sphere: {radius: 0.1}\ncommands: {headings: {count: 150000}}\nlayout: {symmetric: {count: 3, azimuth: 30, elevation: 30}}\n").unwrap();
    let bin = assert_cmd::cargo::cargo_bin("spheredrive");
    // Held in memory, and streamed (more than 100,000 commands).
    for file in [problem("paper.yaml"), big.display().to_string()] {
        let mut child = Process::new(&bin)
            .args(["simulate", &file, "--json"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = [0u8; 10];
        child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then the pipe closes
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{file}: {stderr}");
        assert!(!stderr.contains("panicked") && stderr.is_empty(), "{file}: {stderr}");
    }
}

/// `2>&1 | head`: stderr closed before the files are announced. No panic, exit 0, and every
/// file of `--out` written (as many as with stderr open).
#[test]
fn a_closed_stderr_still_writes_every_file() {
    use std::process::{Command as Process, Stdio};
    let path = assert_cmd::cargo::cargo_bin("spheredrive");
    let (open, closed) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let file = problem("design-paper-holder.yaml");
    let status = bin().args(["optimize", &file, "--out", open.path().to_str().unwrap()]).output().unwrap().status;
    assert!(status.success());
    let mut child = Process::new(&path)
        .args(["optimize", &file, "--out", closed.path().to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take()); // the reader is gone before the first line
    assert_eq!(child.wait().unwrap().code(), Some(0));
    let count = |d: &tempfile::TempDir| fs::read_dir(d.path()).unwrap().count();
    assert!(count(&open) > 5, "report, JSON, best.yaml, figures");
    assert_eq!(count(&closed), count(&open));
}

#[test]
fn text_output_names_what_it_shows() {
    let out = bin().args(["optimize", &problem("design-paper-holder.yaml"), "--quiet"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("other distinct candidates (feasible ones by peak-slip, lower is better; then infeasible ones by violation):"),
        "{text}"
    );
    let runner = text.lines().find(|l| l.contains("elevation") && l.contains(", tilt ")).expect("runners-up by name");
    let fields: Vec<&str> = runner.trim_start().split("  ").collect();
    assert!(fields[1].starts_with("transmission 1.0000") && fields[2].starts_with("elevation "), "{runner}");
    assert!(text.contains("converged (spread of the simplex's costs below 1e-13)"), "{text}");
    let inv = bin().args(["inverse", &problem("holder-exact.yaml")]).output().unwrap();
    let inv = String::from_utf8_lossy(&inv.stdout);
    assert!(inv.contains("roller speeds v_i") && inv.contains("v1") && inv.contains("produced"), "{inv}");
    let sim = bin().args(["simulate", &problem("paper.yaml"), "--rows", "360"]).output().unwrap();
    let sim = String::from_utf8_lossy(&sim.stdout);
    assert!(sim.contains("per command (heading φ and achieved direction in °, ω in rad/s"), "{sim}");
    assert!(!sim.contains("-0.0000") && !sim.contains("-0.000°"), "no negative zero in tables");
}

#[test]
fn angles_that_look_like_radians_get_a_located_warning() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("radians.yaml");
    fs::write(&f, "sphere: {radius: 0.1}\nlayout: {symmetric: {count: 3, elevation: 0.5236}}\n").unwrap();
    let out = bin().args(["check", f.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let want = format!("warning: {}:2:43: layout: angles are degrees; these look like radians", f.display());
    assert!(stderr.contains(&want), "{stderr}");
}

#[test]
fn csv_numbers_are_shortest_round_trip_with_e_notation_for_tiny_ones() {
    let dir = tempfile::tempdir().unwrap();
    bin()
        .args(["simulate", &problem("paper.yaml"), "--quiet", "--out", dir.path().to_str().unwrap()])
        .assert()
        .success();
    let csv = fs::read_to_string(dir.path().join("commands.csv")).unwrap();
    let json: Value = serde_json::from_str(&fs::read_to_string(dir.path().join("simulate.json")).unwrap()).unwrap();
    assert!(csv.contains("e-17"), "tiny values in e-notation");
    for cell in csv.lines().skip(1).flat_map(|l| l.split(',').skip(2)) {
        assert!(!cell.starts_with("0.00000") && !cell.starts_with("-0.00000"), "{cell}");
    }
    // Every number reads back to the JSON's double: candidate IV, command 7, v2.
    let row = csv.lines().find(|l| l.starts_with("IV,7,")).unwrap();
    let v2: f64 = row.split(',').nth(4).unwrap().parse().unwrap();
    assert_eq!(v2, json["candidates"][3]["commands"][7]["roller_speeds"][1].as_f64().unwrap());
}

/// `summary.exact` in the JSON (docs/json.md): true for `headings: all` under least squares
/// (a fixed spin or `spin: free`), where the 360 per-command results are still written and
/// none exceeds the summary's peak slip nor falls below its least speed (the exact extrema
/// over the circle bound every sample); false for the same circle under `creep` and for
/// sampled headings.
#[test]
fn simulate_json_says_when_the_summary_is_over_every_heading() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, model: &str, commands: &str| {
        let path = dir.path().join(name);
        let text = format!(
            "name: exact flag\nsphere: {{radius: 0.1}}\nmodel: {model}\ncommands: {commands}\n\
             layout:\n  symmetric: {{count: 3, azimuth: 30, elevation: 30, tilt: 10}}\n"
        );
        fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let (lsq, all) = ("{slip: least-squares, drive: exact}", "{speed: 1.0, spin: 0.5, headings: all}");
    let cases = [
        ("lsq-all.yaml", lsq, all, true),
        ("lsq-tangent.yaml", "{slip: least-squares, drive: tangent}", all, true),
        // Free spin under `exact` is chosen per command (least peak slip): over the listed commands.
        ("lsq-free.yaml", lsq, "{speed: 1.0, spin: free, headings: all}", false),
        ("creep-all.yaml", "{slip: creep, creep_speed: 0.05}", all, false),
        ("lsq-sampled.yaml", lsq, "{speed: 1.0, spin: 0.5, headings: {from: 0, to: 360, count: 360}}", false),
    ];
    for (name, model, commands, exact) in cases {
        let doc = json_of(&["simulate", &write(name, model, commands), "--json"]);
        // One `layout:` gives one result document (no `candidates` list).
        let summary = &doc["summary"];
        assert_eq!(summary["exact"], Value::Bool(exact), "{name}: {summary}");
        let commands = doc["commands"].as_array().unwrap();
        assert_eq!(commands.len(), 360, "{name}");
        if exact {
            let (peak, least) = (summary["peak_slip"].as_f64().unwrap(), summary["min_speed"].as_f64().unwrap());
            let number = |v: &Value| v.as_f64().unwrap();
            let slips = commands.iter().flat_map(|k| k["slip_speed"].as_array().unwrap().iter().map(number));
            let speeds = commands.iter().map(|k| number(&k["speed"]));
            let (top, low) = (slips.fold(0.0, f64::max), speeds.fold(f64::INFINITY, f64::min));
            // Every sample inside the exact extrema, and 360 samples 1° apart close to them.
            assert!(top <= peak * (1.0 + 1e-12) && top >= peak * (1.0 - 1e-3), "{name}: samples' {top}, peak {peak}");
            assert!(low >= least * (1.0 - 1e-12) && low <= least * (1.0 + 1e-3), "{name}: samples' {low}, {least}");
        }
    }
}
