//! What the CLI says on stdout and stderr: `check`'s verdicts, `export mjcf`'s choice of
//! candidate, the radians warning for design ranges.

use std::fs;

use assert_cmd::Command;

mod common;
use common::problem;

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::cargo_bin("spheredrive").unwrap().args(args).output().unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (out.status.success(), text(out.stdout), text(out.stderr))
}

#[test]
fn check_prints_ok_on_stdout_and_errors_on_stderr() {
    let paper = problem("paper.yaml");
    let (ok, stdout, stderr) = run(&["check", &paper]);
    assert!(ok);
    assert_eq!(stdout, format!("{paper}: ok (Paper patterns I-IV: 4 layout(s), 360 commands)\n"));
    assert!(stderr.is_empty(), "{stderr}");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.yaml");
    fs::write(&bad, "sphere: {radius: -1}\n").unwrap();
    let (ok, stdout, stderr) = run(&["check", &paper, bad.to_str().unwrap()]);
    assert!(!ok);
    assert_eq!(stdout.lines().count(), 1, "only the valid file's line: {stdout}");
    assert!(stderr.contains(&format!("{}:1:", bad.display())), "{stderr}");
}

#[test]
fn export_of_several_candidates_names_the_one_it_took() {
    let paper = problem("paper.yaml");
    let (ok, stdout, stderr) = run(&["export", "mjcf", &paper]);
    assert!(ok, "{stderr}");
    assert_eq!(
        stderr,
        format!("{paper}: 4 candidates; exporting the first, `I` (choose another with --candidate NAME)\n")
    );
    // The first candidate it names is the one exported: the same model as `--candidate I`.
    let (ok, named, quiet) = run(&["export", "mjcf", &paper, "--candidate", "I"]);
    assert!(ok && quiet.is_empty(), "{quiet}");
    assert_eq!(stdout, named);
    let (_, other, _) = run(&["export", "mjcf", &paper, "--candidate", "II"]);
    assert_ne!(stdout, other);
    // One layout: nothing to choose, nothing said.
    let (ok, _, stderr) = run(&["export", "mjcf", &problem("holder-exact.yaml")]);
    assert!(ok && stderr.is_empty(), "{stderr}");
}

#[test]
fn design_ranges_in_radians_get_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("radians.yaml");
    let design = fs::read_to_string(problem("design-paper-holder.yaml")).unwrap();
    let radians = design.replace("elevation: [20, 60]", "elevation: [0.35, 1.05]").replace("[20, 60]", "[0.35, 1.05]");
    assert_eq!(radians.matches("[0.35, 1.05]").count(), 2);
    fs::write(&f, radians).unwrap();
    let (ok, _, stderr) = run(&["check", f.to_str().unwrap()]);
    assert!(ok);
    let want = format!("warning: {}:", f.display());
    assert!(
        stderr.starts_with(&want) && stderr.contains("design: angles are degrees; these look like radians"),
        "{stderr}"
    );
}
