//! `spheredrive compare`: candidates from problem files and optimisation results, side by side.

use std::collections::HashSet;
use std::path::PathBuf;

use spheredrive::compare::{Candidate, Ranking, compare_by};
use spheredrive::report::{self, pages};
use spheredrive::{CommandSet, Problem};

use super::io::{OutDir, is_result, load, out, to_json};
use super::{Failure, Output};

/// Runs `compare`; the command set, model and design come from the first problem file (YAML),
/// or, when there is none, the command set and model from the first result (which carries no
/// design); `by` ranks by the design's nominal or robust objective.
pub fn run(files: &[PathBuf], output: &Output, by: Ranking, wide: bool) -> Result<(), Failure> {
    let mut base: Option<(Problem, bool)> = None;
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut names = HashSet::new();
    for f in files {
        let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let p = load(f)?;
        let found: Vec<(String, spheredrive::Layout)> = match p.layouts() {
            Ok(list) => list.iter().map(|n| (n.name.clone(), n.layout.clone())).collect(),
            Err(_) => Vec::new(),
        };
        for (name, layout) in found {
            let name = if names.contains(&name) { format!("{stem}:{name}") } else { name };
            names.insert(name.clone());
            candidates.push((name, f.display().to_string(), layout));
        }
        let yaml = !is_result(f);
        if base.as_ref().is_none_or(|(_, from_yaml)| yaml && !from_yaml) {
            base = Some((p, yaml));
        }
    }
    let Some((base, _)) = base else { return Err(Failure::Input("compare needs at least one file".into())) };
    if candidates.is_empty() {
        let shown: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        let file = if let [one] = files { one.display().to_string() } else { "FILE".into() };
        return Err(Failure::Input(format!(
            "{}: no layouts to compare: the files have only a `design:`; run `spheredrive optimize {file} --out DIR` and compare `DIR/best.yaml`",
            shown.join(", ")
        )));
    }
    if let CommandSet::RollerSpeeds { rollers, .. } = &base.commands
        && let Some((name, source, layout)) = candidates.iter().find(|c| c.2.len() != *rollers)
    {
        return Err(Failure::Input(format!(
            "{source}: candidate `{name}` has {} contacts, but the commands give {rollers} roller speeds per row",
            layout.len()
        )));
    }
    if by == Ranking::Robust && base.design().is_none_or(|d| d.robust.is_none()) {
        return Err(Failure::Input(
            "--by robust needs `design.robust` (with `design.tolerances`) in the first YAML problem file; an optimize result carries no `design:`, so give the design's problem file first".into(),
        ));
    }
    let dir = OutDir::open(output)?;
    let cmp = compare_by(candidates, &base.commands, base.model, base.design(), by)
        .map_err(|e| Failure::Other(e.to_string()))?;
    let json = to_json(&report::comparison_json(&cmp, &base.model))?;
    if output.json {
        out(&format!("{json}\n"))?;
    } else {
        out(&format!("== {}: {} candidates, ranked by {}\n", base.name, cmp.entries.len(), cmp.ranked_by))?;
        out(&pages::comparison_table(&cmp, wide))?;
    }
    if let Some(dir) = &dir {
        dir.write("compare.json", &json)?;
        let entries: Vec<(&str, &spheredrive::Simulation)> =
            cmp.entries.iter().map(|e| (e.name.as_str(), &e.sim)).collect();
        dir.write("commands.csv", &report::commands_csv(&entries))?;
        let title = format!("Comparison: {}", base.name);
        dir.write_report(&pages::comparison_document(&title, &base.model, &cmp))?;
    }
    Ok(())
}
