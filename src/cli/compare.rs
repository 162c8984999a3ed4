//! `spheredrive compare`: candidates from problem files and optimisation results, side by side.

use std::collections::HashSet;
use std::fs;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value;
use spheredrive::compare::{Candidate, Ranking, compare_by};
use spheredrive::report::document::text_table;
use spheredrive::report::{self, pages};
use spheredrive::{ContactKind, Keyword, Layout, Problem, Roller};

use super::io::{check_out_dir, load, to_json, write_atomic, write_report};
use super::{Failure, Output};

/// Runs `compare`; the command set and model come from the first problem file; `by` ranks
/// by the design's nominal or robust objective.
pub fn run(files: &[PathBuf], output: &Output, by: Ranking) -> Result<(), Failure> {
    check_out_dir(output.out.as_deref())?;
    let mut base: Option<Problem> = None;
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut names = HashSet::new();
    for f in files {
        let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let found: Vec<(String, Layout)> = if f.extension().is_some_and(|e| e == "json") {
            result_layouts(f)?
        } else {
            let p = load(f)?;
            let layouts = match p.layouts() {
                Ok(list) => list.iter().map(|n| (n.name.clone(), n.layout.clone())).collect(),
                Err(_) => Vec::new(),
            };
            base.get_or_insert(p);
            layouts
        };
        for (name, layout) in found {
            let name = if names.contains(&name) { format!("{stem}:{name}") } else { name };
            names.insert(name.clone());
            candidates.push((name, f.display().to_string(), layout));
        }
    }
    let base = base.ok_or_else(|| {
        Failure::Input(
            "compare needs at least one problem file (YAML): it gives the command set and model; result files (JSON) give only layouts"
                .into(),
        )
    })?;
    if by == Ranking::Robust && base.design().is_none_or(|d| d.robust.is_none()) {
        return Err(Failure::Input(
            "--by robust needs `design.robust` (with `design.tolerances`) in the first problem file".into(),
        ));
    }
    let cmp = compare_by(candidates, &base.commands, base.model, base.design(), by)
        .map_err(|e| Failure::Other(e.to_string()))?;
    let json = to_json(&report::comparison_json(&cmp, &base.model))?;
    if output.json {
        println!("{json}");
    } else {
        let head: Vec<String> = pages::CANDIDATE_COLUMNS.iter().map(|s| s.to_string()).collect();
        println!("== {}: {} candidates, ranked by {}", base.name, cmp.entries.len(), cmp.ranked_by);
        print!("{}", text_table(&head, &pages::comparison_rows(&cmp)));
    }
    if let Some(dir) = &output.out {
        write_atomic(&dir.join("compare.json"), &json)?;
        let entries: Vec<(&str, &spheredrive::Simulation)> =
            cmp.entries.iter().map(|e| (e.name.as_str(), &e.sim)).collect();
        write_atomic(&dir.join("commands.csv"), &report::commands_csv(&entries))?;
        let title = format!("Comparison: {}", base.name);
        write_report(dir, &pages::comparison_document(&title, &base.model, &cmp))?;
    }
    Ok(())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RollerIn {
    kind: String,
    azimuth: f64,
    elevation: f64,
    tilt: f64,
    weight: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutIn {
    radius: f64,
    rollers: Vec<RollerIn>,
}

/// The best layout(s) of an `optimize --json` result (`best`, or each sweep point's `best`).
fn result_layouts(path: &Path) -> Result<Vec<(String, Layout)>, Failure> {
    let shown = path.display();
    let text = fs::read_to_string(path).map_err(|e| Failure::Input(format!("{shown}: cannot read: {e}")))?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| Failure::Input(format!("{shown}:{}:{}: not valid JSON: {e}", e.line(), e.column())))?;
    let name = doc.get("name").and_then(Value::as_str).unwrap_or("result").to_string();
    let mut out = Vec::new();
    if let Some(best) = doc.get("best") {
        out.push((name.clone(), layout_at(path, best, "best.layout")?));
    } else if let Some(points) = doc.get("points").and_then(Value::as_array) {
        let parameter = doc.get("parameter").and_then(Value::as_str).unwrap_or("value");
        for (k, p) in points.iter().enumerate() {
            let value = p.get("value").and_then(Value::as_f64).unwrap_or(k as f64);
            out.push((
                format!("{name} {parameter}={value}"),
                layout_at(path, &p["best"], &format!("points[{k}].best.layout"))?,
            ));
        }
    }
    if out.is_empty() {
        return Err(Failure::Input(format!(
            "{shown}: not an optimisation result: expected `best` (optimize --json) or `points` (optimize --sweep --json)"
        )));
    }
    Ok(out)
}

fn layout_at(path: &Path, holder: &Value, field: &str) -> Result<Layout, Failure> {
    let bad = |what: String| Failure::Input(format!("{}: {field}{what}", path.display()));
    let value = holder.get("layout").ok_or_else(|| bad(": missing".into()))?;
    let spec: LayoutIn =
        serde_path_to_error::deserialize(value).map_err(|e| bad(format!(".{}: {}", e.path(), e.inner())))?;
    if !(spec.radius.is_finite() && spec.radius > 0.0) {
        return Err(bad(".radius: must be a positive number (m)".into()));
    }
    if spec.rollers.is_empty() {
        return Err(bad(".rollers: the layout has no contact".into()));
    }
    let mut rollers = Vec::new();
    for (k, r) in spec.rollers.iter().enumerate() {
        let kind = ContactKind::from_name(&r.kind).ok_or_else(|| {
            bad(format!(".rollers[{k}].kind: `{}` is unknown; allowed: {}", r.kind, ContactKind::names().join(", ")))
        })?;
        let angles = [r.azimuth, r.elevation, r.tilt];
        if !angles.iter().all(|a| a.is_finite()) || r.elevation.abs() > 90.0 {
            return Err(bad(format!(".rollers[{k}]: angles must be finite degrees, elevation within [-90, 90]")));
        }
        if !(r.weight.is_finite() && r.weight >= 0.0) {
            return Err(bad(format!(".rollers[{k}].weight: must be a number ≥ 0")));
        }
        let roller = Roller::new(r.azimuth.to_radians(), r.elevation.to_radians(), r.tilt.to_radians());
        rollers.push(roller.with_kind(kind).with_weight(r.weight));
    }
    Ok(Layout::new(spec.radius, rollers))
}
