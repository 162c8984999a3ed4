//! Every command of the binary on every shipped problem file: it ends with exit code 0, 1 or 2
//! and never panics, whatever the file holds (layouts, candidates, a design, roller speeds).

mod common;

use assert_cmd::Command;

/// Runs `spheredrive ARGS` and returns a line describing what went wrong, if anything.
fn misbehaves(args: &[&str]) -> Option<String> {
    let out = Command::cargo_bin("spheredrive").unwrap().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let code = out.status.code();
    let ok = matches!(code, Some(0..=2)) && !stderr.contains("panicked");
    (!ok).then(|| format!("{}: exit {code:?}: {}", args.join(" "), stderr.lines().next().unwrap_or("")))
}

#[test]
fn every_command_on_every_shipped_problem_exits_cleanly() {
    let mut wrong = Vec::new();
    wrong.extend(misbehaves(&["paper"]));
    wrong.extend(misbehaves(&["paper", "--json"]));
    // Results of `optimize --json` (one search and a sweep) are inputs too.
    let dir = tempfile::tempdir().unwrap();
    let mut files = common::shipped_problems();
    for (name, extra) in [("result.json", vec![]), ("sweep.json", vec!["--sweep", "holding.min=20:30:10"])] {
        let holder = common::problem("design-paper-holder.yaml");
        let out = Command::cargo_bin("spheredrive")
            .unwrap()
            .args(["optimize", &holder, "--json"])
            .args(extra)
            .output()
            .unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, out.stdout).unwrap();
        files.push(path);
    }
    for path in files {
        let f = path.to_str().unwrap();
        for args in [
            vec!["check", f],
            vec!["simulate", f],
            vec!["simulate", f, "--json"],
            vec!["inverse", f],
            vec!["inverse", f, "--json"],
            vec!["compare", f],
            vec!["compare", f, "--json"],
            vec!["export", "mjcf", f],
            vec!["optimize", f, "--json", "--quiet"],
            vec!["tolerance", f, "--json", "--quiet", "--samples", "20"],
        ] {
            wrong.extend(misbehaves(&args));
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn a_design_only_file_says_how_to_get_a_layout() {
    let f = common::problem("design-paper-holder.yaml");
    for command in [vec!["simulate"], vec!["inverse"], vec!["export", "mjcf"], vec!["tolerance"]] {
        let out = Command::cargo_bin("spheredrive").unwrap().args(&command).arg(&f).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{command:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{command:?}: one line: {stderr}");
        assert!(stderr.contains(&f) && stderr.contains("spheredrive optimize"), "{command:?}: {stderr}");
    }
}
