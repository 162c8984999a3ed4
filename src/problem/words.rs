//! Type errors in the user's words (docs/problem-files.md, "Rules the parser enforces"):
//! "`commands.speed` must be a number in m/s, found `fast`" instead of the YAML parser's
//! "invalid floating point". What each key holds is written once, here, by key name.

use crate::design::{Method, Objective};
use crate::geometry::ContactKind;
use crate::model::{DrivePolicy, SlipKind};
use crate::names::Keyword;
use crate::tolerance::{Distribution, Statistic};

/// True for the parser's "the value has the wrong type" errors.
pub fn is_type_error(e: &serde_saphyr::Error) -> bool {
    use serde_saphyr::Error as E;
    matches!(
        e.without_snippet(),
        E::Unexpected { .. }
            | E::InvalidScalar { .. }
            | E::SerdeInvalidType { .. }
            | E::SerdeInvalidValue { .. }
            | E::NullIntoString { .. }
    )
}

/// "`PATH` must be WHAT, found VALUE" for a wrong-typed value at `line`:`column` of `text`;
/// `None` when the key is not one the schema knows.
pub fn wrong_type(path: &[&str], text: &str, line: usize, column: usize) -> Option<String> {
    let last = path.last()?;
    let in_tolerances = path.len() >= 2 && path[path.len() - 2].starts_with("tolerances");
    let what = if in_tolerances { tolerance_bound(last) } else { None }.or_else(|| what(last))?;
    let key = last.split('[').next().unwrap_or(last);
    let found = found_at(text, line, column, key);
    Some(format!("`{}` must be {what}, found {found}", path.join(".")))
}

/// "must be WHAT, found `WORD`" for a word where `key` takes something else (the caller's
/// error gets the field path in front).
pub fn must_be(key: &str, word: &str) -> String {
    format!("{MUST_BE}{}, found `{word}`", what(key).unwrap_or_default())
}

/// How [`must_be`] messages start.
pub const MUST_BE: &str = "must be ";

/// What a key of a `tolerances:` section holds, where it differs from the same key elsewhere.
fn tolerance_bound(key: &str) -> Option<String> {
    let text = match key {
        "azimuth" | "elevation" | "tilt" => "a bound in ± degrees such as 1",
        "weight" | "radius" => "a relative bound such as 0.2 (±20 %)",
        _ => return None,
    };
    Some(text.to_string())
}

/// What the key (with its list indices, e.g. `roller_speeds[0][1]`) holds, with its unit.
pub fn what(segment: &str) -> Option<String> {
    let key = segment.split('[').next().unwrap_or(segment);
    let depth = segment.matches('[').count();
    let one_of = |names: Vec<&str>| format!("one of {}", names.join(", "));
    let text = match (key, depth) {
        ("name", 0) => "text",
        ("sphere", 0) => "a map such as `{radius: 0.1}`",
        ("radius", 0) => "a number in m",
        ("model", 0) => "a map such as `{slip: least-squares, drive: tangent}`",
        ("slip", 0) => return Some(one_of(SlipKind::names())),
        ("drive", 0) => return Some(one_of(DrivePolicy::names())),
        ("creep_speed" | "speed", 0) => "a number in m/s",
        ("commands", 0) => "a map such as `{speed: 1.0, spin: 0, headings: all}`",
        ("spin", 0) => "a number in rad/s, a list of them such as `[-4, 0, 4]`, or `free`",
        ("spin", 1) => "a number in rad/s",
        ("headings", 0) => {
            "`all`, a list of degrees such as `[0, 90]` or a map such as `{from: 0, to: 360, count: 36}`"
        }
        ("headings", 1) | ("from" | "to", 0) => "a number in degrees",
        ("count" | "iterations" | "population" | "restarts" | "seed" | "samples", 0) => {
            "a whole number written in digits"
        }
        ("roller_speeds", 0) => "a list of rows such as `[[0.5, -0.5, 0.0]]`, one row per command",
        ("roller_speeds", 1) => "a row of roller speeds in m/s such as `[0.5, -0.5, 0.0]`",
        ("roller_speeds", 2) => "a number in m/s",
        ("layout", 0) => "a map with `rollers:` or `symmetric:`",
        ("candidates", 0) => "a list of layouts such as `[{name: a, symmetric: {count: 3, elevation: 20}}]`",
        ("candidates", 1) => "a layout such as `{name: a, symmetric: {count: 3, elevation: 20}}`",
        ("rollers", 0) => "a list of contacts such as `[{azimuth: 0, elevation: 20}]`",
        ("rollers", 1) => "a contact such as `{azimuth: 0, elevation: 20, tilt: 0}`",
        ("symmetric", 0) => "a map such as `{count: 3, elevation: 20}`",
        ("azimuth" | "elevation" | "tilt", _) => "a number in degrees (or a range `[lo, hi]` under `design:`)",
        ("kind", 0) => return Some(one_of(ContactKind::names())),
        ("weight", 0) => "a number in N (μN)",
        ("design", 0) => "a map with `rollers:` or `symmetric:`, and `constraints`, `objective`, `solver`",
        ("constraints", 0) => "a map such as `{holding: [20, 60], min_separation: 30}`",
        ("holding", _) => "a range `[min, max]` in degrees",
        ("min_separation", 0) => "a number in degrees",
        ("min_transmission", 0) => "a number (achieved / commanded speed)",
        ("max_roller_speed_ratio", 0) => "a number (roller speed / commanded surface speed; 0 = off)",
        ("max_condition", 0) => "a number >= 1 (condition number of K)",
        ("objective", 0) => return Some(one_of(Objective::names())),
        ("solver", 0) => "a map such as `{method: particle-swarm, iterations: 200, seed: 1}`",
        ("method", 0) => return Some(one_of(Method::names())),
        ("tolerances", 0) => "a map of ± bounds such as `{elevation: 1, tilt: 2, weight: 0.2}`",
        ("distribution", 0) => return Some(one_of(Distribution::names())),
        ("common", 0) => "`true` or `false`",
        ("robust", 0) => "a map such as `{statistic: worst-case, samples: 256}`",
        ("statistic", 0) => return Some(one_of(Statistic::names())),
        _ => return None,
    };
    Some(text.to_string())
}

/// The value written at `line`:`column` (1-based), as a user would name it: a number or a
/// word quoted, or "a map", "a list", "nothing". A location at `key:` means its value.
fn found_at(text: &str, line: usize, column: usize, key: &str) -> String {
    let Some(row) = text.lines().nth(line.saturating_sub(1)) else { return "nothing".into() };
    let rest: String = row.chars().skip(column.saturating_sub(1)).collect();
    let rest = rest.trim_start();
    let rest = rest.strip_prefix(key).and_then(|r| r.trim_start().strip_prefix(':')).map_or(rest, str::trim_start);
    if rest.starts_with('{') {
        return "a map".into();
    }
    if rest.starts_with('[') || rest.starts_with("- ") || rest == "-" {
        return "a list".into();
    }
    let word: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '-').collect();
    if !word.is_empty() && rest[word.len()..].trim_start().starts_with(':') {
        return "a map".into(); // a block map starts on this line
    }
    let token = match rest.chars().next() {
        Some(q @ ('"' | '\'')) => rest[1..].split(q).next().unwrap_or(""),
        _ => rest.split([',', '}', ']', '#']).next().unwrap_or("").trim(),
    };
    match token {
        "" | "~" | "null" => "nothing".into(),
        t if t.parse::<f64>().is_ok() => t.to_string(),
        t => format!("`{t}`"),
    }
}
