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
