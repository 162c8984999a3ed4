//! Problem files (docs/problem-files.md): YAML text → a validated [`Problem`], or a located
//! error. A problem holds layouts to evaluate, or a design to search, never neither.
//!
//! The library reads text, not files: the caller names the source in its messages.

mod design;
mod result;
mod schema;
mod tolerances;
mod words;

use std::fmt;

use serde_saphyr::Spanned;

use crate::commands::{CommandSet, Headings, MotionSpec, Motions, Spin};
use crate::design::{Design, RollerTemplate};
use crate::geometry::{ContactKind, Layout, Roller, reported_degrees};
use crate::model::{Creep, DrivePolicy, Model, SlipKind, SlipLaw, SlipModel};
use crate::names::Keyword;
use crate::tolerance::Tolerances;
use schema::{AngleSpec, CommandsSpec, FileSpec, HeadingsSpec, LayoutParts, RollerSpec, SpinSpec, SymmetricSpec};

pub use result::parse_result;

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
    /// the error is about no one field (malformed YAML at the top, an empty file).
    pub field: String,
    /// What is wrong, naming the field.
    pub message: String,
}

impl ProblemError {
    /// An error at `line`:`column` whose message starts with the field it is about (every
    /// message of the parser does: `layout.rollers[0].elevation must be …`, `` `sphere` must
    /// be …``, `commands: give either …`), which becomes [`ProblemError::field`].
    fn at(line: usize, column: usize, message: String) -> Self {
        let field = field_named(&message).to_string();
        ProblemError { line, column, field, message }
    }
}

/// The field path a message starts with, or "" when it starts with none.
fn field_named(message: &str) -> &str {
    const TOP: [&str; 8] = ["name", "sphere", "model", "commands", "layout", "candidates", "design", "tolerances"];
    let first = message.split_whitespace().next().unwrap_or("");
    let token = first.trim_matches('`').trim_end_matches(':').trim_end_matches('`');
    let path_like = token.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '[' | ']'));
    let top = token.split(['.', '[']).next().unwrap_or("");
    if path_like && TOP.contains(&top) { token } else { "" }
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for ProblemError {}

/// Something in a valid problem file that is probably not what its author meant: 1-based
/// line and column, and what looks wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ProblemWarning {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What looks wrong, naming the field.
    pub message: String,
}

impl fmt::Display for ProblemWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

/// One layout with the name it is reported under.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedLayout {
    /// Candidate name, or the problem name for a single `layout:`.
    pub name: String,
    /// The contacts.
    pub layout: Layout,
    /// Its tolerance box: the file's `tolerances:` with each contact's own; `None` without
    /// either.
    pub tolerances: Option<Tolerances>,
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
    /// What looks like a mistake although the file is valid (angles that look like radians).
    pub warnings: Vec<ProblemWarning>,
}

/// A command that needs layouts was given a file with only a `design:`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "the file has only a `design:` and no layout; run `spheredrive optimize FILE --out DIR` to find one, then use `DIR/best.yaml`"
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
    validate(deserialize(text)?)
}

/// The schema's view of a YAML text (JSON is YAML too), or a located error.
fn deserialize<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, ProblemError> {
    let mut path = String::new();
    serde_saphyr::with_deserializer_from_str(text, |de| {
        serde_path_to_error::deserialize(de).map_err(|e| {
            path = e.path().to_string();
            e.into_inner()
        })
    })
    .map_err(|e| yaml_error(&e, &path, text))
}

/// Parses and validates a problem file's bytes: [`parse`] once they are known to be UTF-8
/// text ([`text_of`]).
pub fn parse_bytes(bytes: &[u8]) -> Result<Problem, ProblemError> {
    parse(text_of(bytes)?)
}

/// The bytes of a file as UTF-8 text, or an error at the first byte that is not.
pub fn text_of(bytes: &[u8]) -> Result<&str, ProblemError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let before = &bytes[..e.valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        ProblemError { line, column, field: String::new(), message: "the file is not UTF-8 text".into() }
    })
}

/// A YAML/serde error with the field path it happened at, in the user's words where the
/// value has the wrong type (`text` is the file, to quote the value found).
fn yaml_error(e: &serde_saphyr::Error, path: &str, text: &str) -> ProblemError {
    use serde_saphyr::MessageFormatter;
    let (line, column) = e.location().map_or((1, 1), |l| (l.line().max(1) as usize, l.column().max(1) as usize));
    let message = serde_saphyr::UserMessageFormatter.format_message(e.without_snippet()).replace('\n', " ");
    // `Spanned` adds a `value` step to the path; no field of the schema has that name.
    let path = path.replace(".value", "");
    let path: Vec<&str> = path.split('.').filter(|s| *s != "value" && *s != "?" && !s.is_empty()).collect();
    let mut field = path.join(".");
    let blank = |l: &str| matches!(l.trim(), "" | "---" | "...") || l.trim_start().starts_with('#');
    if text.lines().all(blank) {
        let message = "the file has no keys: a problem needs `sphere:` and one of `layout:`, `candidates:` or `design:` (docs/problem-files.md)";
        return ProblemError { line, column, field: String::new(), message: message.into() };
    }
    if words::is_type_error(e)
        && let Some(message) = words::wrong_type(&path, text, line, column)
    {
        return ProblemError { line, column, field, message };
    }
    // "missing field `x`" is about the field that is not there.
    if let Some((missing, _)) = message.split_once("missing field `").and_then(|(_, rest)| rest.split_once('`')) {
        field = if field.is_empty() { missing.to_string() } else { format!("{field}.{missing}") };
    }
    let message = match unknown_field(&message) {
        Some((key, expected)) => {
            let at = path[..path.len().saturating_sub(1)].join(".");
            field = if at.is_empty() { key.to_string() } else { format!("{at}.{key}") };
            let hint = did_you_mean(key, &expected).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
            let place = if at.is_empty() { "top level".to_string() } else { format!("`{at}`") };
            format!("unknown field `{key}` in {place}{hint}; allowed: {}", expected.join(", "))
        }
        None if path.is_empty() => message,
        None if message.starts_with(words::MUST_BE) => format!("`{}` {message}", path.join(".")),
        None => format!("{}: {message}", path.join(".")),
    };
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

pub(super) fn located<T>(s: &Spanned<T>, message: String) -> ProblemError {
    located_at(s.referenced, message)
}

pub(super) fn located_at(l: serde_saphyr::Location, message: String) -> ProblemError {
    ProblemError::at(l.line().max(1) as usize, l.column().max(1) as usize, message)
}

fn finite(s: &Spanned<f64>, field: &str) -> Result<f64, ProblemError> {
    if s.value.is_finite() {
        Ok(s.value)
    } else {
        Err(located(s, format!("{field} must be a finite number, found {}", s.value)))
    }
}

fn validate(spec: FileSpec) -> Result<Problem, ProblemError> {
    let radius = sphere_radius(&spec.sphere)?;
    let model = validate_model(spec.model.as_ref())?;
    let design = spec.design.as_ref().map(design::validate).transpose()?;
    let section = spec.tolerances.as_ref().map(|t| tolerances::section(t, "tolerances")).transpose()?;
    let layouts = match (&spec.layout, &spec.candidates, &design) {
        (None, None, Some(_)) => None,
        _ => Some(validate_layouts(&spec, radius, section.as_ref())?),
    };
    let mut counts = layouts.as_ref().map_or_else(Vec::new, contact_counts);
    counts.extend(design.as_ref().map(|d| ("the design template".to_string(), d.contacts())));
    let commands = validate_commands(spec.commands.as_ref(), &counts, &model)?;
    let design = design.map(|d| Design {
        radius,
        template: d.template,
        constraints: d.constraints,
        objective: d.objective,
        solver: d.solver,
        commands: commands.clone(),
        model,
        robust: d.robust,
    });
    let subject = match (layouts, design) {
        (Some(layouts), design) => Subject::Layouts(layouts, design),
        (None, Some(design)) => Subject::Design(design),
        (None, None) => {
            return Err(located(
                &spec.sphere,
                "the file needs a `layout:`, a `candidates:` list or a `design:`".into(),
            ));
        }
    };
    let name = spec.name.clone().unwrap_or_else(|| "unnamed problem".to_string());
    Ok(Problem { name, model, commands, subject, warnings: radian_warnings(&spec) })
}

pub(super) fn sphere_radius(sphere: &Spanned<schema::SphereSpec>) -> Result<f64, ProblemError> {
    let radius = finite(&sphere.value.radius, "sphere.radius")?;
    if radius <= 0.0 {
        return Err(located(&sphere.value.radius, format!("sphere.radius must be > 0 m, found {radius}")));
    }
    Ok(radius)
}

/// Each layout's contact count, under the name an error gives it.
fn contact_counts(layouts: &Layouts) -> Vec<(String, usize)> {
    let name = |k: usize| if layouts.from_candidates { format!("candidates[{k}]") } else { "the layout".into() };
    layouts.iter().enumerate().map(|(k, l)| (name(k), l.layout.len())).collect()
}

/// The command set of `commands:` (or the default), checked against the model and against the
/// contact counts of every layout.
pub(super) fn validate_commands(
    spec: Option<&Spanned<CommandsSpec>>,
    counts: &[(String, usize)],
    model: &Model,
) -> Result<CommandSet, ProblemError> {
    let Some(spec) = spec else { return Ok(CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360)) };
    let c = &spec.value;
    if let Some(rows) = &c.roller_speeds {
        let motion = [c.speed.as_ref().map(|s| s.referenced), c.headings.as_ref().map(|h| h.referenced)];
        let spin = c.spin.as_ref().map(|s| s.referenced);
        if let Some(at) = motion.into_iter().chain([spin]).flatten().next() {
            let message =
                "commands: give either `roller_speeds:` or wanted motions (`speed`, `spin`, `headings`), not both";
            return Err(located_at(at, message.into()));
        }
        return roller_speeds(rows, counts);
    }
    if let Some(spin) = &c.spin
        && matches!(spin.value, SpinSpec::Free)
        && !model.slip.has_free_spin_inverse()
    {
        let message = format!(
            "commands.spin `free` is available under least-squares and coulomb, not {} (its inverse fixes the spin); give a spin in rad/s",
            model.slip.name()
        );
        return Err(located(spin, message));
    }
    Ok(CommandSet::Motions(Motions::from_spec(motion_spec(c)?)))
}

fn motion_spec(c: &CommandsSpec) -> Result<MotionSpec, ProblemError> {
    let speed = match &c.speed {
        None => 1.0,
        Some(s) => {
            let x = finite(s, "commands.speed")?;
            if x < 0.0 {
                return Err(located(s, format!("commands.speed must be >= 0 m/s, found {x}")));
            }
            x
        }
    };
    let headings = match &c.headings {
        None => Headings::Sweep { from: 0.0, to: 360.0, count: 360 },
        Some(h) => headings(h)?,
    };
    let spin = match &c.spin {
        None => Spin::Fixed(0.0),
        Some(s) => match &s.value {
            SpinSpec::Value(x) if x.is_finite() => Spin::Fixed(*x),
            SpinSpec::Value(x) => {
                return Err(located(s, format!("commands.spin must be finite, found {x}")));
            }
            SpinSpec::List(list) => Spin::List(spin_list(s, list, headings.count())?),
            SpinSpec::Free => Spin::Free,
        },
    };
    Ok(MotionSpec { speed, spin, headings })
}

/// `commands.spin` as a list: not empty, every entry finite (an error points at the entry),
/// and no more than [`MAX_COMMANDS`] commands with `headings` headings at each spin.
fn spin_list(at: &Spanned<SpinSpec>, list: &[Spanned<f64>], headings: usize) -> Result<Vec<f64>, ProblemError> {
    if list.is_empty() {
        return Err(located(at, "commands.spin is an empty list".into()));
    }
    for (k, x) in list.iter().enumerate() {
        finite(x, &format!("commands.spin[{k}]"))?;
    }
    if list.len().saturating_mul(headings) > MAX_COMMANDS {
        let message =
            format!("commands.spin: {} spins × {headings} headings is more than {MAX_COMMANDS} commands", list.len());
        return Err(located(at, message));
    }
    Ok(list.iter().map(|x| x.value).collect())
}

/// A name from a closed set of choices, or a located error listing them (with a guess).
pub(super) fn keyword<T: Keyword>(s: &Spanned<String>, field: &str) -> Result<T, ProblemError> {
    T::from_name(&s.value).ok_or_else(|| {
        let names = T::names();
        let owned: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        let hint = did_you_mean(&s.value, &owned).map(|n| format!(" (did you mean `{n}`?)")).unwrap_or_default();
        located(s, format!("{field} `{}` is unknown{hint}; allowed: {}", s.value, names.join(", ")))
    })
}

pub(super) fn validate_model(spec: Option<&schema::ModelSpec>) -> Result<Model, ProblemError> {
    let mut model = Model::default();
    let Some(spec) = spec else { return Ok(model) };
    if let Some(s) = &spec.slip {
        model.slip = match keyword::<SlipKind>(s, "model.slip")? {
            SlipKind::LeastSquares => SlipModel::LeastSquares,
            SlipKind::Coulomb => SlipModel::Coulomb,
            SlipKind::Creep => {
                let Some(c) = &spec.creep_speed else {
                    let message = "model.slip `creep` needs model.creep_speed (m/s, > 0), e.g. creep_speed: 0.01";
                    return Err(located(s, message.into()));
                };
                let speed = finite(c, "model.creep_speed")?;
                let creep = Creep::new(speed)
                    .map_err(|_| located(c, format!("model.creep_speed must be > 0 (m/s), found {speed}")))?;
                SlipModel::Creep(creep)
            }
        };
    }
    if let Some(d) = &spec.drive {
        model.drive = keyword::<DrivePolicy>(d, "model.drive")?;
    }
    if let (Some(s), None) = (&spec.creep_speed, model.slip.creep_speed()) {
        return Err(located(s, "model.creep_speed only applies to model.slip: creep".into()));
    }
    Ok(model)
}

/// The tolerance box of one layout from the file's `tolerances:` and its contacts' own.
fn layout_tolerances(
    section: Option<&tolerances::Section>,
    parts: &LayoutParts,
    count: usize,
    field: &str,
) -> Result<Option<Tolerances>, ProblemError> {
    let rollers: Vec<&Spanned<RollerSpec>> = parts.0.as_ref().map_or(Vec::new(), |l| l.value.iter().collect());
    Ok(tolerances::for_layout(section, &rollers, count, field)?.map(|(t, _)| t))
}

fn validate_layouts(
    spec: &FileSpec,
    radius: f64,
    section: Option<&tolerances::Section>,
) -> Result<Layouts, ProblemError> {
    let name = spec.name.clone().unwrap_or_else(|| "layout".to_string());
    match (&spec.layout, &spec.candidates) {
        (Some(_), Some(c)) => Err(located(c, "give either `layout:` or `candidates:`, not both".into())),
        (None, None) => {
            Err(located(&spec.sphere, "the file needs a `layout:`, a `candidates:` list or a `design:`".into()))
        }
        (Some(l), None) => {
            let layout = validate_layout(&l.value.layout(), l, "layout", radius)?;
            let tolerances = layout_tolerances(section, &l.value.layout(), layout.len(), "layout")?;
            Ok(Layouts::single(NamedLayout { name, layout, tolerances }))
        }
        (None, Some(list)) => {
            if list.value.is_empty() {
                return Err(located(list, "candidates must list at least one layout".into()));
            }
            let mut out: Vec<NamedLayout> = Vec::new();
            for (k, c) in list.value.iter().enumerate() {
                let field = format!("candidates[{k}]");
                let layout = validate_layout(&c.value.layout(), c, &field, radius)?;
                let name = c.value.name.clone().unwrap_or_else(|| format!("candidate {}", k + 1));
                let tolerances = layout_tolerances(section, &c.value.layout(), layout.len(), &field)?;
                out.push(NamedLayout { name, layout, tolerances });
            }
            Layouts::candidates(out).ok_or_else(|| located(list, "candidates must list at least one layout".into()))
        }
    }
}

pub(super) fn validate_layout<T>(
    parts: &LayoutParts,
    at: &Spanned<T>,
    field: &str,
    radius: f64,
) -> Result<Layout, ProblemError> {
    let layout = match parts {
        (Some(_), Some(s)) => {
            return Err(located(s, format!("{field}: give either `rollers:` or `symmetric:`, not both")));
        }
        (None, None) => {
            return Err(located(at, format!("{field} needs `rollers:` or `symmetric:`")));
        }
        (Some(rollers), None) => {
            if rollers.value.is_empty() {
                return Err(located(rollers, format!("{field}.rollers is empty; a layout needs at least one contact")));
            }
            if rollers.value.len() > MAX_CONTACTS {
                return Err(located(rollers, format!("{field}.rollers has more than {MAX_CONTACTS} contacts")));
            }
            let list = rollers.value.iter().enumerate().map(|(i, r)| roller(r, &format!("{field}.rollers[{i}]")));
            let layout = Layout::new(radius, list.collect::<Result<_, _>>()?);
            if let Some((i, j)) = coincident(&layout) {
                let r = &layout.rollers[i];
                let (az, el) = (reported_degrees(r.azimuth), reported_degrees(r.elevation));
                let message = format!(
                    "{field}.rollers[{j}] touches the sphere where {field}.rollers[{i}] does (azimuth {az}°, elevation {el}°): two contacts cannot share a point; remove the duplicate or move one"
                );
                return Err(located(&rollers.value[j], message));
            }
            layout
        }
        (None, Some(s)) => symmetric(s, &format!("{field}.symmetric"), radius)?,
    };
    Ok(layout)
}

/// The first pair (i < j) of contacts less than 1e-6 rad apart on the sphere.
fn coincident(layout: &Layout) -> Option<(usize, usize)> {
    let r = &layout.rollers;
    (0..r.len()).find_map(|j| (0..j).find(|&i| same_point(&r[i], &r[j])).map(|i| (i, j)))
}

/// True when two contacts touch the sphere less than 1e-6 rad apart.
pub(super) fn same_point(a: &Roller, b: &Roller) -> bool {
    let (p, q) = (a.frame().normal, b.frame().normal);
    p.cross(&q).norm() < 1e-6 && p.dot(&q) > 0.0
}

/// The error for a `symmetric:` layout (or template) whose neighbouring contacts, the closest
/// pair, touch the sphere at one point: all of its contacts share it.
pub(super) fn symmetric_coincident(
    spec: &Spanned<SymmetricSpec>,
    field: &str,
    count: usize,
    first: &RollerTemplate,
) -> Result<(), ProblemError> {
    let first = first.at_lower_bounds();
    let step = std::f64::consts::TAU / count as f64;
    if count < 2 || !same_point(&first, &Roller { azimuth: first.azimuth + step, ..first }) {
        return Ok(());
    }
    let message = format!(
        "{field}: its {count} contacts touch the sphere at one point (elevation {}°): two contacts cannot share a point; move them off the pole or use count: 1",
        reported_degrees(first.elevation)
    );
    Err(located(&spec.value.elevation, message))
}

pub(super) fn kind(s: &Option<Spanned<String>>, field: &str) -> Result<ContactKind, ProblemError> {
    s.as_ref().map_or(Ok(ContactKind::Roller), |k| keyword(k, &format!("{field}.kind")))
}

pub(super) fn weight(s: &Option<Spanned<f64>>, field: &str) -> Result<f64, ProblemError> {
    let Some(w) = s else { return Ok(1.0) };
    let x = finite(w, &format!("{field}.weight"))?;
    if x < 0.0 {
        return Err(located(w, format!("{field}.weight must be >= 0 (μN in newtons), found {x}")));
    }
    Ok(x)
}

/// A contact of `layout:` or `candidates:`: parsed as a design template that may not have ranges.
fn roller(spec: &Spanned<RollerSpec>, field: &str) -> Result<Roller, ProblemError> {
    design::roller(spec, field, false).map(|t| t.at_lower_bounds())
}

fn symmetric(spec: &Spanned<SymmetricSpec>, field: &str, radius: f64) -> Result<Layout, ProblemError> {
    let (count, first) = design::symmetric(spec, field, false)?;
    symmetric_coincident(spec, field, count, &first)?;
    Ok(Layout::symmetric(radius, count, first.at_lower_bounds()))
}

fn headings(h: &Spanned<HeadingsSpec>) -> Result<Headings, ProblemError> {
    match &h.value {
        HeadingsSpec::All => Ok(Headings::All),
        HeadingsSpec::List(list) => {
            if list.is_empty() {
                return Err(located(h, "commands.headings is an empty list".into()));
            }
            if let Some(x) = list.iter().find(|x| !x.is_finite()) {
                return Err(located(h, format!("commands.headings must be finite degrees, found {x}")));
            }
            Ok(Headings::List(list.clone()))
        }
        HeadingsSpec::Sweep(s) => {
            let from = s.from.as_ref().map_or(Ok(0.0), |f| finite(f, "commands.headings.from"))?;
            let to = s.to.as_ref().map_or(Ok(360.0), |t| finite(t, "commands.headings.to"))?;
            let count = s.count.value;
            if count < 1 || count as usize > MAX_COMMANDS {
                return Err(located(
                    &s.count,
                    format!("commands.headings.count must be within 1..={MAX_COMMANDS}, found {count}"),
                ));
            }
            Ok(Headings::Sweep { from, to, count: count as usize })
        }
    }
}

/// Explicit roller speeds: every row needs one speed per contact of every layout (`counts`).
fn roller_speeds(rows: &schema::SpeedRows, counts: &[(String, usize)]) -> Result<CommandSet, ProblemError> {
    if rows.value.is_empty() {
        return Err(located(rows, "commands.roller_speeds has no rows".into()));
    }
    if rows.value.len() > MAX_COMMANDS {
        return Err(located(rows, format!("commands.roller_speeds has more than {MAX_COMMANDS} rows")));
    }
    let rollers = counts.first().map_or(0, |c| c.1);
    let mut speeds = Vec::with_capacity(rows.value.len() * rollers);
    for (k, row) in rows.value.iter().enumerate() {
        if let Some((name, n)) = counts.iter().find(|(_, n)| *n != row.value.len()) {
            let message = format!(
                "commands.roller_speeds[{k}] has {} speeds but {name} has {n} contacts; every row needs one speed per contact of every layout",
                row.value.len()
            );
            return Err(located(row, message));
        }
        for (i, v) in row.value.iter().enumerate() {
            speeds.push(finite(v, &format!("commands.roller_speeds[{k}][{i}]"))?);
        }
    }
    Ok(CommandSet::RollerSpeeds { rollers, speeds })
}

/// Warnings for layouts whose angles look like radians: every angle written lies within
/// ±2π and some are not whole numbers, or (under `design:`) a range or the holding
/// constraint has both ends within ±2π and not both whole (a search over a few degrees with
/// fractional bounds is radians). One warning per layout, at its first such angle.
fn radian_warnings(spec: &FileSpec) -> Vec<ProblemWarning> {
    let mut out = Vec::new();
    let mut check = |field: String, angles: Vec<WrittenAngle>| {
        if let Some(w) = looks_like_radians(&field, &angles) {
            out.push(w);
        }
    };
    if let Some(l) = &spec.layout {
        check("layout".into(), written_angles(l.value.layout()));
    }
    for (k, c) in spec.candidates.iter().flat_map(|c| c.value.iter()).enumerate() {
        check(format!("candidates[{k}]"), written_angles(c.value.layout()));
    }
    if let Some(d) = &spec.design {
        let mut angles = written_angles(d.value.layout());
        if let Some(c) = &d.value.constraints {
            angles.extend(c.holding.iter().map(|h| (h.referenced, h.value)));
            angles.extend(c.min_separation.iter().map(|m| (m.referenced, AngleSpec::Fixed(m.value))));
        }
        check("design".into(), angles);
    }
    out
}

/// An angle as written in the file (degrees, or a design range) and where.
type WrittenAngle = (serde_saphyr::Location, AngleSpec);

fn written_angles(parts: LayoutParts) -> Vec<WrittenAngle> {
    let mut angles: Vec<&Spanned<AngleSpec>> = Vec::new();
    for r in parts.0.iter().flat_map(|l| l.value.iter()) {
        angles.extend([Some(&r.value.azimuth), Some(&r.value.elevation), r.value.tilt.as_ref()].into_iter().flatten());
    }
    if let Some(s) = parts.1 {
        angles
            .extend([s.value.azimuth.as_ref(), Some(&s.value.elevation), s.value.tilt.as_ref()].into_iter().flatten());
    }
    angles.into_iter().map(|a| (a.referenced, a.value)).collect()
}

fn looks_like_radians(field: &str, angles: &[WrittenAngle]) -> Option<ProblemWarning> {
    let values = |a: &AngleSpec| match *a {
        AngleSpec::Fixed(x) => [x, x],
        AngleSpec::Range(lo, hi) => [lo, hi],
    };
    let tau = std::f64::consts::TAU;
    let within = |a: &AngleSpec| values(a).iter().all(|x| x.abs() <= tau);
    let fractional = |a: &AngleSpec| values(a).into_iter().find(|x| x.fract() != 0.0);
    let every = angles.iter().all(|(_, a)| within(a));
    let suspect = |a: &AngleSpec| every || (matches!(a, AngleSpec::Range(..)) && within(a));
    let (at, x) = angles.iter().filter(|(_, a)| suspect(a)).find_map(|(at, a)| fractional(a).map(|x| (at, x)))?;
    let message = format!(
        "{field}: angles are degrees; these look like radians: {} within ±2π and {x} is not a whole number ({x} rad would be {:.4}°)",
        if every { "every angle lies" } else { "a range lies" },
        x.to_degrees()
    );
    let w = located_at(*at, message);
    Some(ProblemWarning { line: w.line, column: w.column, message: w.message })
}

#[cfg(test)]
mod tests;
