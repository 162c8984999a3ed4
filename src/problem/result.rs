//! Optimisation results read as problems (docs/json.md, "`optimize --json`"): the best
//! layout of an `optimize --json` result, or each point's best of `optimize --sweep --json`,
//! under the sphere, model and commands that the result embeds as `problem`. The result is
//! JSON, which is YAML, so its errors are located like a problem file's.

use serde::Deserialize;
use serde_saphyr::Spanned;

use super::schema::{CommandsSpec, ModelSpec, RollerList, SphereSpec};
use super::{
    Layouts, NamedLayout, Problem, ProblemError, Subject, deserialize, located_at, sphere_radius, validate_commands,
    validate_layout, validate_model,
};

/// The parts of a result document read here; every other field is left alone.
#[derive(Debug, Deserialize)]
struct ResultSpec {
    name: Option<String>,
    problem: Option<Spanned<EmbeddedSpec>>,
    best: Option<BestSpec>,
    parameter: Option<String>,
    points: Option<Vec<PointSpec>>,
}

/// `problem`: what the search ran under, in the problem file's form.
#[derive(Debug, Deserialize)]
struct EmbeddedSpec {
    sphere: Spanned<SphereSpec>,
    model: Option<ModelSpec>,
    commands: Option<Spanned<CommandsSpec>>,
}

#[derive(Debug, Deserialize)]
struct BestSpec {
    layout: Spanned<LayoutSpec>,
}

#[derive(Debug, Deserialize)]
struct LayoutSpec {
    rollers: Option<RollerList>,
}

#[derive(Debug, Deserialize)]
struct PointSpec {
    value: f64,
    best: BestSpec,
}

/// Parses an `optimize --json` (or `--sweep --json`) result into a problem whose layouts are
/// its best layouts, or a located error.
pub fn parse_result(text: &str) -> Result<Problem, ProblemError> {
    let spec: ResultSpec = deserialize(text)?;
    let start = serde_saphyr::Location::UNKNOWN;
    let Some(embedded) = &spec.problem else {
        let message = if spec.best.is_none() && spec.points.is_none() {
            "not an optimisation result: expected `best` (optimize --json) or `points` (optimize --sweep --json); a problem file is YAML (.yaml)"
        } else {
            "the result has no `problem` field (the sphere, model and commands it was searched under), so it cannot be run; results of older versions lack it: run `spheredrive optimize` again"
        };
        return Err(located_at(start, message.into()));
    };
    let e = &embedded.value;
    let radius = sphere_radius(&e.sphere)?;
    let model = validate_model(e.model.as_ref())?;
    let name = spec.name.clone().unwrap_or_else(|| "result".into());
    let layout = |best: &BestSpec, field: &str| {
        validate_layout(&(&best.layout.value.rollers, &None), &best.layout, field, radius)
    };
    let layouts = match (&spec.best, &spec.points) {
        (Some(best), _) => {
            Layouts::single(NamedLayout { name: name.clone(), layout: layout(best, "best.layout")?, tolerances: None })
        }
        (None, Some(points)) => {
            let parameter = spec.parameter.as_deref().unwrap_or("value");
            let named = points.iter().enumerate().map(|(k, p)| {
                let layout = layout(&p.best, &format!("points[{k}].best.layout"))?;
                Ok(NamedLayout { name: format!("{name} {parameter}={}", p.value), layout, tolerances: None })
            });
            let list = named.collect::<Result<Vec<_>, ProblemError>>()?;
            Layouts::candidates(list).ok_or_else(|| located_at(start, "the sweep result has no `points`".into()))?
        }
        (None, None) => {
            return Err(located_at(start, "not an optimisation result: no `best` and no `points`".into()));
        }
    };
    let counts: Vec<(String, usize)> = layouts.iter().map(|l| (l.name.clone(), l.layout.len())).collect();
    let commands = validate_commands(e.commands.as_ref(), &counts, &model)?;
    Ok(Problem { name, model, commands, subject: Subject::Layouts(layouts, None), warnings: Vec::new() })
}
