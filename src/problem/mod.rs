//! Problem files (docs/problem-files.md): YAML text → a validated [`Problem`], or a located
//! error. A problem holds layouts to evaluate, or a design to search, never neither.
//!
//! The library reads text, not files: the caller names the source in its messages.

mod design;
mod schema;

use std::fmt;

use serde_saphyr::Spanned;

use crate::commands::{CommandSet, Motions, WantedMotion};
use crate::design::Design;
use crate::geometry::{ContactKind, Layout, Roller, reported_degrees};
use crate::model::{Creep, DrivePolicy, Model, SlipKind, SlipLaw, SlipModel};
use crate::names::Keyword;
use schema::{CommandsSpec, FileSpec, HeadingsSpec, RollerSpec, SpinSpec, SymmetricSpec};

/// Most contacts a layout may have, and most commands a set may have.
pub const MAX_CONTACTS: usize = 100_000;
/// Most commands in one command set.
pub const MAX_COMMANDS: usize = 10_000_000;

/// A bad problem file: 1-based line and column, the field, and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ProblemError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// The dotted path of the field the message is about, as the message names it, e.g.
    /// `layout.rollers[0].elevation` (for an unknown key, the key as written); empty when
    /// the error is about no one field (malformed YAML, an empty file).
    pub field: String,
    /// What is wrong, naming the field.
    pub message: String,
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for ProblemError {}

/// One layout with the name it is reported under.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedLayout {
    /// Candidate name, or the problem name for a single `layout:`.
    pub name: String,
    /// The contacts.
    pub layout: Layout,
}

/// The layouts of a file, in file order: one `layout:` or the `candidates:` list, never empty.
#[derive(Debug, Clone, PartialEq)]
pub struct Layouts {
    first: NamedLayout,
    rest: Vec<NamedLayout>,
    /// True when the file gave `candidates:` rather than `layout:`.
    pub from_candidates: bool,
}

impl Layouts {
    /// The single `layout:` of a file.
    pub fn single(layout: NamedLayout) -> Self {
        Layouts { first: layout, rest: Vec::new(), from_candidates: false }
    }

    /// A `candidates:` list; `None` when it is empty.
    pub fn candidates(list: Vec<NamedLayout>) -> Option<Self> {
        let mut it = list.into_iter();
        let first = it.next()?;
        Some(Layouts { first, rest: it.collect(), from_candidates: true })
    }

    /// The first layout.
    pub fn first(&self) -> &NamedLayout {
        &self.first
    }

    /// Every layout, in file order.
    pub fn iter(&self) -> impl Iterator<Item = &NamedLayout> {
        std::iter::once(&self.first).chain(&self.rest)
    }

    /// Number of layouts (≥ 1).
    pub fn len(&self) -> usize {
        1 + self.rest.len()
    }

    /// Never true: a file's layouts are never empty.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The layout of that name.
    pub fn find(&self, name: &str) -> Option<&NamedLayout> {
        self.iter().find(|l| l.name == name)
    }
}

/// What a problem file asks about.
#[derive(Debug, Clone, PartialEq)]
pub enum Subject {
    /// Layouts to evaluate; a `design:` beside them gives the constraints and objective that
    /// `compare` scores them by, and what `optimize` searches.
    Layouts(Layouts, Option<Design>),
    /// A design to search: its layouts come from `spheredrive optimize`.
    Design(Design),
}

/// A validated problem: model, command set, and layouts or a design.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Free text, used in reports.
    pub name: String,
    /// Slip model and drive policy.
    pub model: Model,
    /// What the machine must do.
    pub commands: CommandSet,
    /// The layouts or the design.
    pub subject: Subject,
}

/// A command that needs layouts was given a file with only a `design:`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "the file has only a `design:` and no layout; run `spheredrive optimize FILE --out DIR` to find one, then use that layout"
)]
pub struct NoLayouts;

impl Problem {
    /// The layouts to evaluate, or [`NoLayouts`] for a design-only file.
    pub fn layouts(&self) -> Result<&Layouts, NoLayouts> {
        match &self.subject {
            Subject::Layouts(layouts, _) => Ok(layouts),
            Subject::Design(_) => Err(NoLayouts),
        }
    }

    /// The design problem of `design:`, if any.
    pub fn design(&self) -> Option<&Design> {
        match &self.subject {
            Subject::Layouts(_, design) => design.as_ref(),
            Subject::Design(design) => Some(design),
        }
    }
}

/// Parses and validates a problem file's text.
pub fn parse(text: &str) -> Result<Problem, ProblemError> {
    let mut path = String::new();
    let spec: FileSpec = serde_saphyr::with_deserializer_from_str(text, |de| {
        serde_path_to_error::deserialize(de).map_err(|e| {
            path = e.path().to_string();
            e.into_inner()
        })
    })
    .map_err(|e| yaml_error(&e, &path))?;
    validate(spec)
}

/// Parses and validates a problem file's bytes: [`parse`] once they are known to be UTF-8
/// text; otherwise an error at the first byte that is not.
pub fn parse_bytes(bytes: &[u8]) -> Result<Problem, ProblemError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let before = &bytes[..e.valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        ProblemError { line, column, field: String::new(), message: "the file is not UTF-8 text".into() }
    })?;
    parse(text)
}

/// A YAML/serde error with the field path it happened at.
fn yaml_error(e: &serde_saphyr::Error, path: &str) -> ProblemError {
    use serde_saphyr::MessageFormatter;
    let (line, column) = e.location().map_or((1, 1), |l| (l.line().max(1) as usize, l.column().max(1) as usize));
    let message = serde_saphyr::UserMessageFormatter.format_message(e.without_snippet()).replace('\n', " ");
    // `Spanned` adds a `value` step to the path; no field of the schema has that name.
    let path = path.replace(".value", "");
    let path: Vec<&str> = path.split('.').filter(|s| *s != "value" && *s != "?" && !s.is_empty()).collect();
    let mut field = path.join(".");
    let message = match unknown_field(&message) {
        Some((key, expected)) => {
            let at = path[..path.len().saturating_sub(1)].join(".");
            let hint = did_you_mean(key, &expected).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
            let place = if at.is_empty() { "top level".to_string() } else { format!("`{at}`") };
            field = if at.is_empty() { key.to_string() } else { format!("{at}.{key}") };
            format!("unknown field `{key}` in {place}{hint}; allowed: {}", expected.join(", "))
        }
        None if path.is_empty() => message,
        None => format!("{}: {message}", path.join(".")),
    };
    // "missing field `x`" is about the field that is not there.
    if let Some(missing) = message.split_once("missing field `").and_then(|(_, rest)| rest.split_once('`')) {
        field = if field.is_empty() { missing.0.to_string() } else { format!("{field}.{}", missing.0) };
    }
    ProblemError { line, column, field, message }
}

/// Splits serde's "unknown field `x`, expected one of a, b" into the field and the choices.
fn unknown_field(message: &str) -> Option<(&str, Vec<String>)> {
    let rest = message.strip_prefix("unknown field `")?;
    let (field, rest) = rest.split_once('`')?;
    let list = rest.split_once("expected ").map_or("", |(_, l)| l);
    let list = list.strip_prefix("one of ").unwrap_or(list);
    let expected = list.split(", ").map(|s| s.trim_matches('`').to_string()).filter(|s| !s.is_empty()).collect();
    Some((field, expected))
}

/// The closest allowed name, if it is close enough to be a typo.
fn did_you_mean<'a>(field: &str, expected: &'a [String]) -> Option<&'a str> {
    expected
        .iter()
        .map(|e| (strsim::jaro_winkler(field, e), e))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, e)| e.as_str())
}

/// An error at the value `s` of `field` (its dotted path).
pub(super) fn located<T>(s: &Spanned<T>, field: &str, message: String) -> ProblemError {
    located_at(s.referenced, field, message)
}

fn located_at(l: serde_saphyr::Location, field: &str, message: String) -> ProblemError {
    let (line, column) = (l.line().max(1) as usize, l.column().max(1) as usize);
    ProblemError { line, column, field: field.to_string(), message }
}

fn finite(s: &Spanned<f64>, field: &str) -> Result<f64, ProblemError> {
    if s.value.is_finite() {
        Ok(s.value)
    } else {
        Err(located(s, field, format!("{field} must be a finite number, found {}", s.value)))
    }
}

fn validate(spec: FileSpec) -> Result<Problem, ProblemError> {
    let radius = finite(&spec.sphere.value.radius, "sphere.radius")?;
    if radius <= 0.0 {
        return Err(located(
            &spec.sphere.value.radius,
            "sphere.radius",
            format!("sphere.radius must be > 0 m, found {radius}"),
        ));
    }
    let model = validate_model(spec.model.as_ref())?;
    let design = spec.design.as_ref().map(design::validate).transpose()?;
    let layouts = match (&spec.layout, &spec.candidates, &design) {
        (None, None, Some(_)) => None,
        _ => Some(validate_layouts(&spec, radius)?),
    };
    let n = layouts.as_ref().map_or_else(|| design.as_ref().map_or(0, |d| d.contacts()), |l| l.first().layout.len());
    let commands = match &spec.commands {
        Some(c) => validate_commands(c, n)?,
        None => CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360),
    };
    if let (CommandSet::Motions(m), Some(c)) = (&commands, &spec.commands)
        && m.free_spin
        && !model.slip.has_free_spin_inverse()
        && let Some(spin) = &c.value.spin
    {
        let message = format!(
            "commands.spin `free` is available under least-squares and coulomb, not {} (its inverse fixes the spin); give a spin in rad/s",
            model.slip.name()
        );
        return Err(located(spin, "commands.spin", message));
    }
    let design = design.map(|d| Design {
        radius,
        template: d.template,
        constraints: d.constraints,
        objective: d.objective,
        solver: d.solver,
        commands: commands.clone(),
        model,
    });
    let subject = match (layouts, design) {
        (Some(layouts), design) => Subject::Layouts(layouts, design),
        (None, Some(design)) => Subject::Design(design),
        (None, None) => {
            return Err(located(
                &spec.sphere,
                "layout",
                "the file needs a `layout:`, a `candidates:` list or a `design:`".into(),
            ));
        }
    };
    Ok(Problem { name: spec.name.clone().unwrap_or_else(|| "unnamed problem".to_string()), model, commands, subject })
}

/// A name from a closed set of choices, or a located error listing them (with a guess).
pub(super) fn keyword<T: Keyword>(s: &Spanned<String>, field: &str) -> Result<T, ProblemError> {
    T::from_name(&s.value).ok_or_else(|| {
        let names = T::names();
        let owned: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        let hint = did_you_mean(&s.value, &owned).map(|n| format!(" (did you mean `{n}`?)")).unwrap_or_default();
        located(s, field, format!("{field} `{}` is unknown{hint}; allowed: {}", s.value, names.join(", ")))
    })
}

fn validate_model(spec: Option<&schema::ModelSpec>) -> Result<Model, ProblemError> {
    let mut model = Model::default();
    let Some(spec) = spec else { return Ok(model) };
    if let Some(s) = &spec.slip {
        model.slip = match keyword::<SlipKind>(s, "model.slip")? {
            SlipKind::LeastSquares => SlipModel::LeastSquares,
            SlipKind::Coulomb => SlipModel::Coulomb,
            SlipKind::Creep => {
                let Some(c) = &spec.creep_speed else {
                    let message = "model.slip `creep` needs model.creep_speed (m/s, > 0), e.g. creep_speed: 0.01";
                    return Err(located(s, "model.creep_speed", message.into()));
                };
                let speed = finite(c, "model.creep_speed")?;
                let creep = Creep::new(speed).map_err(|_| {
                    located(c, "model.creep_speed", format!("model.creep_speed must be > 0 (m/s), found {speed}"))
                })?;
                SlipModel::Creep(creep)
            }
        };
    }
    if let Some(d) = &spec.drive {
        model.drive = keyword::<DrivePolicy>(d, "model.drive")?;
    }
    if let (Some(s), None) = (&spec.creep_speed, model.slip.creep_speed()) {
        return Err(located(s, "model.creep_speed", "model.creep_speed only applies to model.slip: creep".into()));
    }
    Ok(model)
}

fn validate_layouts(spec: &FileSpec, radius: f64) -> Result<Layouts, ProblemError> {
    let name = spec.name.clone().unwrap_or_else(|| "layout".to_string());
    match (&spec.layout, &spec.candidates) {
        (Some(_), Some(c)) => Err(located(c, "candidates", "give either `layout:` or `candidates:`, not both".into())),
        (None, None) => Err(located(
            &spec.sphere,
            "layout",
            "the file needs a `layout:`, a `candidates:` list or a `design:`".into(),
        )),
        (Some(l), None) => {
            let layout = validate_layout(&l.value.layout(), l, "layout", radius)?;
            Ok(Layouts::single(NamedLayout { name, layout }))
        }
        (None, Some(list)) => {
            if list.value.is_empty() {
                return Err(located(list, "candidates", "candidates must list at least one layout".into()));
            }
            let mut out: Vec<NamedLayout> = Vec::new();
            for (k, c) in list.value.iter().enumerate() {
                let field = format!("candidates[{k}]");
                let layout = validate_layout(&c.value.layout(), c, &field, radius)?;
                if let Some(first) = out.first().filter(|f| f.layout.len() != layout.len()) {
                    return Err(located(
                        c,
                        &field,
                        format!(
                            "{field} has {} contacts but the first candidate has {}; candidates share one command set, so they need the same count",
                            layout.len(),
                            first.layout.len()
                        ),
                    ));
                }
                let name = c.value.name.clone().unwrap_or_else(|| format!("candidate {}", k + 1));
                out.push(NamedLayout { name, layout });
            }
            Layouts::candidates(out)
                .ok_or_else(|| located(list, "candidates", "candidates must list at least one layout".into()))
        }
    }
}

type LayoutParts<'a> = (&'a Option<Spanned<Vec<Spanned<RollerSpec>>>>, &'a Option<Spanned<SymmetricSpec>>);

fn validate_layout<T>(parts: &LayoutParts, at: &Spanned<T>, field: &str, radius: f64) -> Result<Layout, ProblemError> {
    let layout = match parts {
        (Some(_), Some(s)) => {
            return Err(located(s, field, format!("{field}: give either `rollers:` or `symmetric:`, not both")));
        }
        (None, None) => {
            return Err(located(at, field, format!("{field} needs `rollers:` or `symmetric:`")));
        }
        (Some(rollers), None) => {
            if rollers.value.is_empty() {
                return Err(located(
                    rollers,
                    &format!("{field}.rollers"),
                    format!("{field}.rollers is empty; a layout needs at least one contact"),
                ));
            }
            if rollers.value.len() > MAX_CONTACTS {
                return Err(located(
                    rollers,
                    &format!("{field}.rollers"),
                    format!("{field}.rollers has more than {MAX_CONTACTS} contacts"),
                ));
            }
            let list = rollers.value.iter().enumerate().map(|(i, r)| roller(r, &format!("{field}.rollers[{i}]")));
            let layout = Layout::new(radius, list.collect::<Result<_, _>>()?);
            if let Some((i, j)) = coincident(&layout) {
                let r = &layout.rollers[i];
                let (az, el) = (reported_degrees(r.azimuth), reported_degrees(r.elevation));
                let message = format!(
                    "{field}.rollers[{j}] touches the sphere where {field}.rollers[{i}] does (azimuth {az}°, elevation {el}°): two contacts cannot share a point; remove the duplicate or move one"
                );
                return Err(located(&rollers.value[j], &format!("{field}.rollers[{j}]"), message));
            }
            layout
        }
        (None, Some(s)) => symmetric(s, &format!("{field}.symmetric"), radius)?,
    };
    Ok(layout)
}

/// The first pair (i < j) of contacts less than 1e-6 rad apart on the sphere.
fn coincident(layout: &Layout) -> Option<(usize, usize)> {
    let normals: Vec<_> = layout.rollers.iter().map(|r| r.frame().normal).collect();
    (0..normals.len()).find_map(|j| {
        (0..j)
            .find(|&i| normals[i].cross(&normals[j]).norm() < 1e-6 && normals[i].dot(&normals[j]) > 0.0)
            .map(|i| (i, j))
    })
}

pub(super) fn kind(s: &Option<Spanned<String>>, field: &str) -> Result<ContactKind, ProblemError> {
    s.as_ref().map_or(Ok(ContactKind::Roller), |k| keyword(k, &format!("{field}.kind")))
}

pub(super) fn weight(s: &Option<Spanned<f64>>, field: &str) -> Result<f64, ProblemError> {
    let Some(w) = s else { return Ok(1.0) };
    let x = finite(w, &format!("{field}.weight"))?;
    if x < 0.0 {
        return Err(located(
            w,
            &format!("{field}.weight"),
            format!("{field}.weight must be >= 0 (μN in newtons), found {x}"),
        ));
    }
    Ok(x)
}

/// A contact of `layout:` or `candidates:`: parsed as a design template that may not have ranges.
fn roller(spec: &Spanned<RollerSpec>, field: &str) -> Result<Roller, ProblemError> {
    design::roller(spec, field, false).map(|t| t.at_lower_bounds())
}

fn symmetric(spec: &Spanned<SymmetricSpec>, field: &str, radius: f64) -> Result<Layout, ProblemError> {
    let (count, first) = design::symmetric(spec, field, false)?;
    Ok(Layout::symmetric(radius, count, first.at_lower_bounds()))
}

fn validate_commands(spec: &Spanned<CommandsSpec>, rollers: usize) -> Result<CommandSet, ProblemError> {
    let c = &spec.value;
    if let Some(rows) = &c.roller_speeds {
        let motion = [
            c.speed.as_ref().map(|s| (s.referenced, "commands.speed")),
            c.headings.as_ref().map(|h| (h.referenced, "commands.headings")),
        ];
        let spin = c.spin.as_ref().map(|s| (s.referenced, "commands.spin"));
        if let Some((at, field)) = motion.into_iter().chain([spin]).flatten().next() {
            let message =
                "commands: give either `roller_speeds:` or wanted motions (`speed`, `spin`, `headings`), not both";
            return Err(located_at(at, field, message.into()));
        }
        return roller_speeds(rows, rollers);
    }
    let speed = match &c.speed {
        None => 1.0,
        Some(s) => {
            let x = finite(s, "commands.speed")?;
            if x < 0.0 {
                return Err(located(s, "commands.speed", format!("commands.speed must be >= 0 m/s, found {x}")));
            }
            x
        }
    };
    let spin = match &c.spin {
        None => 0.0,
        Some(s) => match s.value {
            SpinSpec::Value(x) if x.is_finite() => x,
            SpinSpec::Value(x) => {
                return Err(located(s, "commands.spin", format!("commands.spin must be finite, found {x}")));
            }
            SpinSpec::Free => 0.0,
        },
    };
    let headings = match &c.headings {
        None => sweep_headings(0.0, 360.0, 360),
        Some(h) => headings(h)?,
    };
    let free_spin = matches!(c.spin.as_ref().map(|s| &s.value), Some(SpinSpec::Free));
    let list = headings.into_iter().map(|h| WantedMotion::new(speed, h, spin)).collect();
    let mut motions = Motions::new(list);
    motions.free_spin = free_spin;
    motions.all_headings = matches!(c.headings.as_ref().map(|h| &h.value), Some(HeadingsSpec::All));
    Ok(CommandSet::Motions(motions))
}

fn sweep_headings(from: f64, to: f64, count: usize) -> Vec<f64> {
    let step = (to - from) / count as f64;
    (0..count).map(|k| from + step * k as f64).collect()
}

fn headings(h: &Spanned<HeadingsSpec>) -> Result<Vec<f64>, ProblemError> {
    match &h.value {
        HeadingsSpec::All => Ok(sweep_headings(0.0, 360.0, 360)),
        HeadingsSpec::List(list) => {
            if list.is_empty() {
                return Err(located(h, "commands.headings", "commands.headings is an empty list".into()));
            }
            if let Some(x) = list.iter().find(|x| !x.is_finite()) {
                return Err(located(
                    h,
                    "commands.headings",
                    format!("commands.headings must be finite degrees, found {x}"),
                ));
            }
            Ok(list.clone())
        }
        HeadingsSpec::Sweep(s) => {
            let from = s.from.as_ref().map_or(Ok(0.0), |f| finite(f, "commands.headings.from"))?;
            let to = s.to.as_ref().map_or(Ok(360.0), |t| finite(t, "commands.headings.to"))?;
            let count = s.count.value;
            if count < 1 || count as usize > MAX_COMMANDS {
                return Err(located(
                    &s.count,
                    "commands.headings.count",
                    format!("commands.headings.count must be within 1..={MAX_COMMANDS}, found {count}"),
                ));
            }
            Ok(sweep_headings(from, to, count as usize))
        }
    }
}

fn roller_speeds(rows: &Spanned<Vec<Spanned<Vec<Spanned<f64>>>>>, rollers: usize) -> Result<CommandSet, ProblemError> {
    if rows.value.is_empty() {
        return Err(located(rows, "commands.roller_speeds", "commands.roller_speeds has no rows".into()));
    }
    if rows.value.len() > MAX_COMMANDS {
        return Err(located(
            rows,
            "commands.roller_speeds",
            format!("commands.roller_speeds has more than {MAX_COMMANDS} rows"),
        ));
    }
    let mut speeds = Vec::with_capacity(rows.value.len() * rollers);
    for (k, row) in rows.value.iter().enumerate() {
        if row.value.len() != rollers {
            return Err(located(
                row,
                &format!("commands.roller_speeds[{k}]"),
                format!(
                    "commands.roller_speeds[{k}] has {} speeds but the layout has {rollers} contacts",
                    row.value.len()
                ),
            ));
        }
        for (i, v) in row.value.iter().enumerate() {
            speeds.push(finite(v, &format!("commands.roller_speeds[{k}][{i}]"))?);
        }
    }
    Ok(CommandSet::RollerSpeeds { rollers, speeds })
}

#[cfg(test)]
mod tests;
