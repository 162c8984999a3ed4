//! The documentation in `docs/` against the code: every key the parser accepts is documented
//! in docs/problem-files.md (the keys come from the parser itself, not from a list here), and
//! the drawing of docs/conventions.md is the one the project's SVG code makes today.

mod common;

use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

fn doc(name: &str) -> String {
    fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs").join(name)).unwrap()
}

/// The keys in the first column of each Markdown table (`| `key` | …`), one set per table.
fn tables(text: &str) -> Vec<BTreeSet<String>> {
    let mut out: Vec<BTreeSet<String>> = Vec::new();
    let mut current = BTreeSet::new();
    for line in text.lines().chain([""]) {
        let first = line.strip_prefix('|').and_then(|r| r.split('|').next()).map(str::trim);
        match first {
            Some(cell) => {
                if let Some(key) = cell.strip_prefix('`').and_then(|c| c.strip_suffix('`')) {
                    current.insert(key.to_string());
                }
            }
            None if !current.is_empty() => out.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    out
}

#[test]
fn the_probe_finds_the_schema() {
    let keys = common::accepted_keys();
    let at = |p: &str| keys.iter().find(|(path, _)| path == p).map(|(_, k)| k.clone());
    assert!(at("").unwrap().contains(&"sphere".to_string()), "{keys:?}");
    assert_eq!(at("layout.rollers[]").unwrap(), ["azimuth", "elevation", "tilt", "kind", "weight", "tolerances"]);
    assert_eq!(at("commands.headings").unwrap(), ["from", "to", "count"]);
    assert!(at("design.solver").is_some() && at("design.constraints").is_some(), "{keys:?}");
}

#[test]
fn every_key_the_parser_accepts_is_documented() {
    let text = doc("problem-files.md");
    let tables = tables(&text);
    let mut missing = Vec::new();
    for (path, keys) in common::accepted_keys() {
        let want: BTreeSet<String> = keys.iter().cloned().collect();
        if !tables.iter().any(|t| want.is_subset(t)) {
            let place = if path.is_empty() { "the top level".to_string() } else { format!("`{path}`") };
            missing.push(format!("{place}: no table of docs/problem-files.md lists every key of {want:?}"));
        }
    }
    assert!(missing.is_empty(), "\n{}", missing.join("\n"));
}

#[test]
fn the_conventions_drawing_is_up_to_date() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/conventions.svg");
    let svg = spheredrive::report::figures::conventions_figure().to_svg();
    if std::env::var_os("SPHEREDRIVE_REGENERATE_DOCS").is_some() {
        fs::write(&path, &svg).unwrap();
    }
    let committed = fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == svg,
        "docs/conventions.svg is not what the code draws; regenerate it with\n  SPHEREDRIVE_REGENERATE_DOCS=1 cargo test --test docs"
    );
    assert!(doc("conventions.md").contains("](conventions.svg)"), "conventions.md shows the drawing");
}

#[test]
fn the_docs_link_nothing_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut texts = vec![("README.md".to_string(), fs::read_to_string(root.join("README.md")).unwrap())];
    for e in fs::read_dir(root.join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            texts.push((p.display().to_string(), fs::read_to_string(&p).unwrap()));
        }
    }
    for (name, text) in texts {
        for (k, _) in text.match_indices("](") {
            let target = text[k + 2..].split(')').next().unwrap_or("");
            let file = target.split('#').next().unwrap_or("");
            assert!(!target.starts_with("..") && !target.contains("://"), "{name} links outside: {target}");
            if !file.is_empty() {
                let base = if name == "README.md" { root.to_path_buf() } else { root.join("docs") };
                assert!(base.join(file).exists(), "{name} links a missing file: {target}");
            }
        }
    }
}
