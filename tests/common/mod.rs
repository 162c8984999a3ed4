//! Helpers shared by the test crates: random contacts for property tests, and paths.
#![allow(dead_code)] // each test crate uses a part

use std::ops::Range;

use proptest::prelude::*;
use spheredrive::{ContactKind, Roller};

/// A random contact: azimuth in ±180°, elevation in ±`elevation`°, tilt in ±180°, a kind drawn
/// from `kind`, weight in `weight`.
pub fn roller(
    kind: impl Strategy<Value = ContactKind>,
    elevation: f64,
    weight: Range<f64>,
) -> impl Strategy<Value = Roller> {
    (-180.0f64..180.0, -elevation..elevation, -180.0f64..180.0, kind, weight).prop_map(|(a, e, t, k, w)| {
        Roller::new(a.to_radians(), e.to_radians(), t.to_radians()).with_kind(k).with_weight(w)
    })
}

/// Constraint rollers and omniwheels, `rollers` : `omnis`.
pub fn driven(rollers: u32, omnis: u32) -> impl Strategy<Value = ContactKind> {
    prop_oneof![rollers => Just(ContactKind::Roller), omnis => Just(ContactKind::Omni)]
}

/// The `spheredrive` binary of this build.
pub fn bin() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("spheredrive").unwrap()
}

/// The design of a problem file's text.
pub fn design(text: &str) -> spheredrive::Design {
    spheredrive::problem::parse(text).unwrap().design().cloned().unwrap()
}

/// The design of a shipped problem file.
pub fn shipped_design(name: &str) -> spheredrive::Design {
    design(&std::fs::read_to_string(problem(name)).unwrap())
}

/// A shipped problem file's path.
pub fn problem(name: &str) -> String {
    format!("{}/problems/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Every shipped problem file, sorted.
pub fn shipped_problems() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("problems/ is readable")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    files
}

/// Every map of a problem file with the keys the parser accepts in it, found by asking the
/// parser: a map holding an unknown key is refused with the list of keys allowed there.
/// Paths name lists with `[]` (`layout.rollers[]`); the top level is `""`.
pub fn accepted_keys() -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    probe("", &|m: &str| m.to_string(), &mut out);
    out
}

const PROBE: &str = "zz_probe";

/// The keys allowed in the map where `wrap` puts its argument, if it is a map of the schema.
fn allowed(doc: &str) -> Option<Vec<String>> {
    let e = spheredrive::problem::parse(doc).err()?;
    if !e.message.contains(&format!("unknown field `{PROBE}`")) {
        return None;
    }
    let list = e.message.split("; allowed: ").nth(1)?;
    Some(list.split(", ").map(String::from).collect())
}

fn probe(path: &str, wrap: &dyn Fn(&str) -> String, out: &mut Vec<(String, Vec<String>)>) {
    let Some(keys) = allowed(&wrap(&format!("{{{PROBE}: 1}}"))) else { return };
    out.push((path.to_string(), keys.clone()));
    for k in keys {
        let child = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
        let as_map = |m: &str| wrap(&format!("{{{k}: {m}}}"));
        let as_list = |m: &str| wrap(&format!("{{{k}: [{m}]}}"));
        if allowed(&as_map(&format!("{{{PROBE}: 1}}"))).is_some() {
            probe(&child, &as_map, out);
        } else if allowed(&as_list(&format!("{{{PROBE}: 1}}"))).is_some() {
            probe(&format!("{child}[]"), &as_list, out);
        }
    }
}

/// A problem file with `value` at the key path of [`accepted_keys`] (lists as one element).
pub fn with_value_at(path: &str, value: &str) -> String {
    let mut doc = value.to_string();
    for part in path.rsplit('.') {
        doc = match part.strip_suffix("[]") {
            Some(list) => format!("{{{list}: [{doc}]}}"),
            None => format!("{{{part}: {doc}}}"),
        };
    }
    doc
}
