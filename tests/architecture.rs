//! The crate's map in `src/lib.rs` is checked here: every library module imports only from
//! modules on a lower floor (no import runs upward, no two modules import each other), and
//! the library never prints, reads files or looks at a terminal.

use std::fs;
use std::path::{Path, PathBuf};

/// The floors of `src/lib.rs`, ground floor first. Modules on one floor do not import each other.
const FLOORS: &[&[&str]] = &[
    &["names", "inline"],
    &["geometry", "linalg"],
    &["commands"],
    &["model"],
    &["noslip"],
    &["metrics"],
    &["evaluator"],
    &["simulation"],
    &["tolerance"],
    &["design"],
    &["problem"],
    &["compare", "paper"],
    &["report"],
    &["export"],
];

fn floor(module: &str) -> Option<usize> {
    FLOORS.iter().position(|f| f.contains(&module))
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The library's source files with the top-level module each belongs to.
fn library() -> Vec<(String, PathBuf)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    files
        .into_iter()
        .filter_map(|p| {
            let rel = p.strip_prefix(&src).unwrap();
            let top = rel.components().next()?.as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
            (top != "cli" && top != "main" && top != "lib").then_some((top, p))
        })
        .collect()
}

/// The top-level modules a file names as `crate::X` or inside `crate::{X, Y::…}`.
fn imported(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut add = |name: &str| {
        let name: String = name.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        if !name.is_empty() && !out.contains(&name) {
            out.push(name);
        }
    };
    for (k, _) in text.match_indices("crate::") {
        let rest = &text[k + 7..];
        match rest.strip_prefix('{') {
            // Top-level names of a group: split at commas outside nested braces.
            Some(group) => {
                let mut depth = 0;
                let mut start = 0;
                for (i, c) in group.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => {
                            add(&group[start..i]);
                            break;
                        }
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            add(&group[start..i]);
                            start = i + 1;
                        }
                        _ => {}
                    }
                }
            }
            None => add(rest),
        }
    }
    out
}

#[test]
fn the_import_scanner_sees_paths_and_groups() {
    let text = "use crate::model::Kinematics;\nuse crate::{geometry::{Layout, Roller}, names};\nlet x = crate::metrics::lanes::f();";
    assert_eq!(imported(text), vec!["model", "geometry", "names", "metrics"]);
}

#[test]
fn every_module_is_on_the_map() {
    for (module, path) in library() {
        assert!(floor(&module).is_some(), "{}: module `{module}` is not on the map of src/lib.rs", path.display());
    }
}

#[test]
fn imports_only_run_downward() {
    let mut wrong = Vec::new();
    for (module, path) in library() {
        let text = fs::read_to_string(&path).unwrap();
        let here = floor(&module).unwrap_or(usize::MAX);
        for other in imported(&text) {
            if other == module {
                continue;
            }
            match floor(&other) {
                Some(there) if there < here => {}
                _ => wrong.push(format!("{}: `{module}` imports `crate::{other}`", path.display())),
            }
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn the_library_never_prints_or_touches_files() {
    let banned = [
        "println!",
        "eprintln!",
        "print!(",
        "eprint!(",
        "std::fs",
        "File::",
        "stdout(",
        "stderr(",
        "stdin(",
        "is_terminal",
    ];
    let mut wrong = Vec::new();
    for (_, path) in library() {
        let text = fs::read_to_string(&path).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if let Some(b) = banned.iter().find(|b| code.contains(*b)) {
                wrong.push(format!("{}:{}: {b}", path.display(), n + 1));
            }
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}
