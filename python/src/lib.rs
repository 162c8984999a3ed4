//! Python bindings of spheredrive: `import spheredrive`.
//!
//! A thin layer beside the command line, on top of the same library: problem files through
//! the same parser (`Problem`), the same JSON documents as `--json` (as dicts, with the
//! per-command fields as NumPy arrays), the layout matrix K and batched forward and inverse
//! kinematics (`Kinematics`), and the MuJoCo export. Every computation runs with the GIL
//! released (`Python::detach`, PyO3's name for `allow_threads`). The docstrings here are
//! what `help()` shows; `spheredrive.pyi` carries the same text with the types.

use std::borrow::Cow;
use std::path::PathBuf;
use std::time::Instant;

use nalgebra::Vector3;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayDyn, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::exceptions::{PyIndexError, PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

use spheredrive::export::mjcf::{MjcfSettings, Regime};
use spheredrive::export::problem::{ProblemExportError, problem_mjcf};
use spheredrive::geometry::{ContactKind, reported_degrees};
use spheredrive::report::tolerance::{self, ProblemAnalysis, ProblemAnalysisError};
use spheredrive::report::{self, CommandJson, LayoutJson, RunError, SimulateDocument, SimulationJson};
use spheredrive::tolerance::Settings;
use spheredrive::usecase::{self, Sweep};
use spheredrive::{DrivePolicy, Keyword, Roller};

pyo3::create_exception!(
    spheredrive,
    ProblemError,
    PyValueError,
    "A bad problem file: the same error, at the same place, as the command line's.\n\n\
     Attributes: ``line`` and ``column`` (1-based), ``field`` (the dotted path of the field the\n\
     message is about, e.g. ``layout.rollers[0].elevation``; ``None`` when it is about no one\n\
     field), and the one-line message as ``str(e)``."
);

fn problem_error(py: Python<'_>, e: spheredrive::ProblemError) -> PyErr {
    let err = ProblemError::new_err(e.message);
    let value = err.value(py);
    let field = (!e.field.is_empty()).then_some(e.field);
    // Setting attributes on a fresh exception instance does not fail.
    let _ = value.setattr("line", e.line);
    let _ = value.setattr("column", e.column);
    let _ = value.setattr("field", field);
    err
}

fn run_error(e: RunError) -> PyErr {
    match e {
        RunError::Failed { .. } => PyRuntimeError::new_err(e.to_string()),
        RunError::NoLayouts(_) | RunError::NeedsMotions => PyValueError::new_err(e.to_string()),
    }
}

/// A serde JSON value as plain Python objects (dict, list, float, int, str, bool, None).
fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_bound_py_any(py)?,
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_bound_py_any(py)?,
            (None, Some(u)) => u.into_bound_py_any(py)?,
            _ => n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?,
        },
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(a) => PyList::new(py, a.iter().map(|x| to_py(py, x)).collect::<PyResult<Vec<_>>>()?)?.into_any(),
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

fn settings_error(e: spheredrive::design::SettingsError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn json_error(e: serde_json::Error) -> PyErr {
    PyRuntimeError::new_err(format!("cannot encode the document: {e}"))
}

/// The per-command fields of a simulation stacked over its n commands (N contacts each).
struct Columns {
    float1: Vec<(&'static str, Array1<f64>)>,
    float2: Vec<(&'static str, Array2<f64>)>,
    float3: Vec<(&'static str, Array3<f64>)>,
    bool1: Vec<(&'static str, Array1<bool>)>,
    bool2: Vec<(&'static str, Array2<bool>)>,
    reason: Option<Vec<Option<String>>>,
}

impl Columns {
    /// A column is present when any command has the field; commands without it hold NaN.
    fn new(commands: &[CommandJson]) -> Self {
        let (n, m) = (commands.len(), commands.first().map_or(0, |c| c.roller_speeds.len()));
        let scalar = |get: &dyn Fn(&CommandJson) -> Option<f64>| -> Option<Array1<f64>> {
            commands
                .iter()
                .any(|c| get(c).is_some())
                .then(|| commands.iter().map(|c| get(c).unwrap_or(f64::NAN)).collect())
        };
        let vector = |width: usize, get: &dyn Fn(&CommandJson) -> Option<Vec<f64>>| -> Option<Array2<f64>> {
            if !commands.iter().any(|c| get(c).is_some()) {
                return None;
            }
            let flat: Vec<f64> = commands
                .iter()
                .flat_map(|c| get(c).filter(|v| v.len() == width).unwrap_or_else(|| vec![f64::NAN; width]))
                .collect();
            Array2::from_shape_vec((n, width), flat).ok()
        };
        let per_contact = |get: &dyn Fn(&CommandJson) -> Option<&Vec<[f64; 3]>>| -> Option<Array3<f64>> {
            if !commands.iter().any(|c| get(c).is_some()) {
                return None;
            }
            let flat: Vec<f64> = commands
                .iter()
                .flat_map(|c| match get(c).filter(|v| v.len() == m) {
                    Some(v) => v.iter().flatten().copied().collect::<Vec<_>>(),
                    None => vec![f64::NAN; 3 * m],
                })
                .collect();
            Array3::from_shape_vec((n, m, 3), flat).ok()
        };
        let mut c = Columns {
            float1: Vec::new(),
            float2: Vec::new(),
            float3: Vec::new(),
            bool1: Vec::new(),
            bool2: Vec::new(),
            reason: None,
        };
        let mut f1 = |name, col: Option<Array1<f64>>| c.float1.extend(col.map(|a| (name, a)));
        f1("heading", scalar(&|c| c.heading));
        f1("speed", scalar(&|c| Some(c.speed)));
        f1("direction", scalar(&|c| Some(c.direction.unwrap_or(f64::NAN))));
        let mut f2 = |name, col: Option<Array2<f64>>| c.float2.extend(col.map(|a| (name, a)));
        f2("wanted_omega", vector(3, &|c| c.wanted_omega.map(|w| w.to_vec())));
        f2("omega", vector(3, &|c| Some(c.omega.to_vec())));
        f2("velocity", vector(2, &|c| Some(c.velocity.to_vec())));
        f2("roller_speeds", vector(m, &|c| Some(c.roller_speeds.clone())));
        f2("slip_speed", vector(m, &|c| Some(c.slip_speed.clone())));
        let mut f3 = |name, col: Option<Array3<f64>>| c.float3.extend(col.map(|a| (name, a)));
        f3("slip", per_contact(&|c| Some(&c.slip)));
        f3("friction_force", per_contact(&|c| c.friction_force.as_ref()));
        if commands.iter().any(|c| c.sticking.is_some()) {
            let flat: Vec<bool> = commands
                .iter()
                .flat_map(|c| c.sticking.clone().filter(|s| s.len() == m).unwrap_or(vec![false; m]))
                .collect();
            c.bool2.extend(Array2::from_shape_vec((n, m), flat).ok().map(|a| ("sticking", a)));
        }
        if commands.iter().any(|c| c.feasible.is_some()) {
            c.bool1.push(("feasible", commands.iter().map(|c| c.feasible.unwrap_or(true)).collect()));
        }
        if commands.iter().any(|c| c.reason.is_some()) {
            c.reason = Some(commands.iter().map(|c| c.reason.clone()).collect());
        }
        c
    }

    fn into_py(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        for (name, a) in self.float1 {
            d.set_item(name, a.into_pyarray(py))?;
        }
        for (name, a) in self.float2 {
            d.set_item(name, a.into_pyarray(py))?;
        }
        for (name, a) in self.float3 {
            d.set_item(name, a.into_pyarray(py))?;
        }
        for (name, a) in self.bool1 {
            d.set_item(name, a.into_pyarray(py))?;
        }
        for (name, a) in self.bool2 {
            d.set_item(name, a.into_pyarray(py))?;
        }
        if let Some(r) = self.reason {
            d.set_item("reason", r)?;
        }
        Ok(d)
    }
}

/// One simulation object with its commands as columns, ready for Python (built detached).
struct SimulationParts {
    rest: Value,
    columns: Columns,
}

fn parts(mut s: SimulationJson) -> Result<SimulationParts, serde_json::Error> {
    let commands = std::mem::take(&mut s.commands);
    let columns = Columns::new(&commands);
    drop(commands);
    Ok(SimulationParts { rest: serde_json::to_value(&s)?, columns })
}

enum DocumentParts {
    Single(SimulationParts),
    Candidates(Vec<SimulationParts>),
}

fn document_parts(doc: SimulateDocument) -> Result<DocumentParts, serde_json::Error> {
    Ok(match doc {
        SimulateDocument::Single(s) => DocumentParts::Single(parts(*s)?),
        SimulateDocument::Candidates { candidates } => {
            DocumentParts::Candidates(candidates.into_iter().map(parts).collect::<Result<_, _>>()?)
        }
    })
}

fn simulation_py(py: Python<'_>, p: SimulationParts) -> PyResult<Bound<'_, PyAny>> {
    let d = to_py(py, &p.rest)?;
    d.set_item("commands", p.columns.into_py(py)?)?;
    Ok(d)
}

fn document_py(py: Python<'_>, doc: DocumentParts) -> PyResult<Bound<'_, PyAny>> {
    match doc {
        DocumentParts::Single(p) => simulation_py(py, p),
        DocumentParts::Candidates(list) => {
            let items = list.into_iter().map(|p| simulation_py(py, p)).collect::<PyResult<Vec<_>>>()?;
            let d = PyDict::new(py);
            d.set_item("candidates", PyList::new(py, items)?)?;
            Ok(d.into_any())
        }
    }
}

/// A validated problem file: model, command set, and layouts (`layout:` or `candidates:`)
/// or a design (`design:`), as in docs/problem-files.md.
///
/// Make one with ``Problem.from_file(path)`` or ``Problem.from_yaml(text)``; a bad file raises
/// ``ProblemError`` with the line, column, field and message the command line reports.
#[pyclass(module = "spheredrive", frozen)]
struct Problem {
    inner: spheredrive::Problem,
}

#[pymethods]
impl Problem {
    /// Reads and validates a problem file (YAML). Raises ``ProblemError`` for a bad file
    /// (also for bytes that are not UTF-8), ``OSError`` when it cannot be read.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let bytes = py.detach(|| std::fs::read(&path))?;
        let inner = py.detach(|| spheredrive::problem::parse_bytes(&bytes)).map_err(|e| problem_error(py, e))?;
        Ok(Problem { inner })
    }

    /// Parses and validates the text of a problem file. Raises ``ProblemError``.
    #[staticmethod]
    fn from_yaml(py: Python<'_>, text: String) -> PyResult<Self> {
        let inner = py.detach(|| spheredrive::problem::parse(&text)).map_err(|e| problem_error(py, e))?;
        Ok(Problem { inner })
    }

    /// The file's ``name``.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The file's layouts by name, in file order (empty for a design-only file): the problem
    /// name for ``layout:``, the candidate names for ``candidates:``; ``layouts["IV"]`` or by
    /// position, ``layouts[3]``.
    #[getter]
    fn layouts(&self) -> Layouts {
        let list: Vec<_> = self.inner.layouts().map(|l| l.iter().cloned().collect()).unwrap_or_default();
        Layouts {
            names: list.iter().map(|n: &spheredrive::problem::NamedLayout| n.name.clone()).collect(),
            layouts: list.into_iter().map(|n| n.layout).collect(),
        }
    }

    /// Number of commands of the file's command set.
    #[getter]
    fn command_count(&self) -> usize {
        self.inner.commands.len()
    }

    /// Forward kinematics of every layout over the file's commands under its model: the
    /// ``spheredrive simulate --json`` document (docs/json.md) as a dict, ``{"candidates":
    /// [...]}`` for a ``candidates:`` file.
    ///
    /// ``commands`` is a dict of NumPy arrays over the n commands (N contacts): ``omega``
    /// (n, 3), ``velocity`` (n, 2), ``speed`` (n,), ``direction`` (n,) (NaN where the JSON has
    /// null), ``roller_speeds`` (n, N), ``slip`` (n, N, 3) = Π_i ζ_i with ζ_i = ω × r q̂_i −
    /// v_i e_i, ``slip_speed`` (n, N); for wanted motions ``heading`` (n,) and
    /// ``wanted_omega`` (n, 3); under coulomb and creep ``friction_force`` (n, N, 3) and
    /// ``sticking`` (n, N) bool; under the exact drive ``feasible`` (n,) bool and, when a
    /// command is infeasible, ``reason`` (a list of str or None). Everything else is as in
    /// the JSON (plain dicts, lists and numbers).
    fn simulate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let doc = py.detach(|| report::simulate_document(&self.inner).map(document_parts)).map_err(run_error)?;
        document_py(py, doc.map_err(json_error)?)
    }

    /// The same as ``simulate()`` under the exact drive policy whatever the file says
    /// (``spheredrive inverse --json``): the roller speeds whose least-squares equilibrium is
    /// the wanted rotation, v_i = −r⟨η_i, (I + D⁺E) ω_d⟩ under least squares, with
    /// ``feasible`` per command. Needs wanted motions (raises ``ValueError`` for
    /// ``commands.roller_speeds``).
    fn inverse<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let doc = py.detach(|| report::inverse_document(&self.inner).map(document_parts)).map_err(run_error)?;
        document_py(py, doc.map_err(json_error)?)
    }

    /// Runs the file's ``design:`` search (``spheredrive optimize --json``): the layout that
    /// minimises the objective under the constraints, the best few candidates, the solver's
    /// status. ``seed`` overrides ``design.solver.seed``; the same seed gives the same result
    /// (only ``elapsed_s`` differs). ``progress`` writes the evaluation count to
    /// ``sys.stderr`` as the search runs. A search without a feasible layout returns the
    /// closest one with ``feasible`` False (the command line's exit code 1).
    ///
    /// ``sweep="NAME=FROM:TO:STEP"`` (e.g. ``"holding.min=25:50:5"``) re-solves for each value
    /// of one constraint instead, each point also started from its neighbours' optima, and
    /// returns the ``optimize --sweep --json`` document (``points``, ``warnings``); raises
    /// ``ValueError`` for a bad specification.
    #[pyo3(signature = (seed=None, progress=false, sweep=None))]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
        progress: bool,
        sweep: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let design = self.inner.design().ok_or_else(|| {
            PyValueError::new_err(
                "the problem has no `design:` section; the shipped design problems are problems/design-*.yaml",
            )
        })?;
        let sweep = sweep.map(Sweep::parse).transpose().map_err(|e| PyValueError::new_err(format!("sweep {e}")))?;
        let tick = move |n: usize| {
            if progress {
                Python::attach(|py| {
                    let line = format!("\roptimize: {n} evaluations");
                    if let Ok(err) = py.import("sys").and_then(|s| s.getattr("stderr")) {
                        let _ = err.call_method1("write", (line,));
                        let _ = err.call_method0("flush");
                    }
                });
            }
        };
        let name = &self.inner.name;
        let (doc, evaluations, elapsed) = match &sweep {
            None => {
                let run = py.detach(|| usecase::optimize(design, seed, &tick)).map_err(settings_error)?;
                (serde_json::to_value(run.json(name)), run.result.evaluations, run.elapsed_s)
            }
            Some(sweep) => {
                let swept = py.detach(|| usecase::sweep(design, sweep, seed, &tick)).map_err(settings_error)?;
                let evaluations = swept.results.iter().map(|r| r.evaluations).sum();
                (serde_json::to_value(swept.json(name)), evaluations, swept.elapsed_s)
            }
        };
        if progress {
            let line = format!("\roptimize: {evaluations} evaluations in {elapsed:.2} s\n");
            py.import("sys")?.getattr("stderr")?.call_method1("write", (line,))?;
        }
        to_py(py, &doc.map_err(json_error)?)
    }

    /// The tolerance analysis of every layout under its ``tolerances:`` box (``spheredrive
    /// tolerance --json``): the nominal summary, the spread of peak, mean and RMS slip over
    /// ``samples`` seeded deviation samples (mean, p50, p95, p99, max), the worst case over the
    /// box with the deviations that give it, and the sensitivities ∂(peak slip)/∂x by central
    /// differences, ranked by |∂P/∂x| × tolerance. The same ``seed`` gives the same document
    /// (but ``elapsed_s``). Raises ``ValueError`` without layouts or tolerances, or for
    /// ``samples`` outside 1..=1000000.
    #[pyo3(signature = (samples=1000, seed=1, progress=false))]
    fn tolerance<'py>(
        &self,
        py: Python<'py>,
        samples: usize,
        seed: u64,
        progress: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings =
            Settings::new(samples, seed, self.inner.model).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let tick = move |name: &str, n: usize| {
            if progress {
                Python::attach(|py| {
                    if let Ok(err) = py.import("sys").and_then(|s| s.getattr("stderr")) {
                        let _ = err.call_method1("write", (format!("\rtolerance: {name}: {n} evaluations"),));
                    }
                });
            }
        };
        let (run, elapsed) = py.detach(|| {
            let start = Instant::now();
            let run = ProblemAnalysis::run(&self.inner, settings, &tick);
            (run, start.elapsed().as_secs_f64())
        });
        let run = run.map_err(|e| match e {
            ProblemAnalysisError::Failed { .. } => PyRuntimeError::new_err(e.to_string()),
            _ => PyValueError::new_err(e.to_string()),
        })?;
        let doc = py.detach(|| {
            let analysed = run.analysed();
            serde_json::to_value(tolerance::tolerance_json(
                &self.inner.name,
                &self.inner.model,
                samples,
                seed,
                &analysed,
                elapsed,
            ))
        });
        to_py(py, &doc.map_err(json_error)?)
    }

    fn __repr__(&self) -> String {
        let what = match self.inner.layouts() {
            Ok(l) => format!("{} layout(s)", l.len()),
            Err(_) => "a design".to_string(),
        };
        format!("<spheredrive.Problem {:?}: {what}, {} commands>", self.inner.name, self.inner.commands.len())
    }
}

/// A sphere of radius r (m) and its contacts, angles in degrees (docs/conventions.md).
///
/// ``Layout(radius, rollers)`` takes a list of dicts with the keys of a problem file's
/// ``layout.rollers[]``: ``azimuth`` θ1 and ``elevation`` θ2 (the holding angle, within
/// [-90, 90]) in degrees, and optionally ``tilt`` ψ (degrees, 0), ``kind`` (``roller``,
/// ``omni`` or ``support``; ``roller``) and ``weight`` c_i = μ_i N_i (≥ 0; 1). Contact i
/// touches the sphere at q_i = r q̂_i, q̂ = [cos θ2 cos θ1, cos θ2 sin θ1, sin θ2], with its axis
/// η = X cos ψ + Y sin ψ, X = [−sin θ1, cos θ1, 0], Y = [−sin θ2 cos θ1, −sin θ2 sin θ1,
/// cos θ2], and its surface moving along e = q̂ × η at positive speed.
#[pyclass(module = "spheredrive", frozen)]
struct Layout {
    inner: spheredrive::Layout,
}

/// A problem file's layouts by name, in file order, as a read-only dict whose values can also
/// be taken by position: ``layouts["IV"]``, ``layouts[0]``, ``layouts[-1]``.
#[pyclass(module = "spheredrive", frozen)]
struct Layouts {
    names: Vec<String>,
    layouts: Vec<spheredrive::Layout>,
}

#[pymethods]
impl Layouts {
    fn __len__(&self) -> usize {
        self.names.len()
    }

    /// The layout named `key`, or at position `key` (an int; negative counts from the end).
    fn __getitem__(&self, key: &Bound<'_, PyAny>) -> PyResult<Layout> {
        let k = match key.extract::<isize>() {
            Ok(i) => {
                let n = self.names.len() as isize;
                let j = if i < 0 { i + n } else { i };
                if !(0..n).contains(&j) {
                    return Err(PyIndexError::new_err(format!("layout position {i} out of range: {n} layouts")));
                }
                j as usize
            }
            Err(_) => {
                let name: String = key.extract()?;
                self.names.iter().position(|m| *m == name).ok_or_else(|| PyKeyError::new_err(name))?
            }
        };
        Ok(Layout { inner: self.layouts[k].clone() })
    }

    fn __contains__(&self, key: &Bound<'_, PyAny>) -> bool {
        key.extract::<String>().is_ok_and(|name| self.names.contains(&name))
    }

    /// The names, in file order.
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyList::new(py, &self.names)?.call_method0("__iter__")
    }

    /// The names, in file order.
    fn keys(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The layouts, in file order.
    fn values(&self) -> Vec<Layout> {
        self.layouts.iter().map(|l| Layout { inner: l.clone() }).collect()
    }

    /// (name, layout) pairs, in file order.
    fn items(&self) -> Vec<(String, Layout)> {
        self.names.iter().cloned().zip(self.values()).collect()
    }

    fn __repr__(&self) -> String {
        format!("Layouts({:?})", self.names)
    }
}

fn finite(x: f64, what: &str) -> PyResult<f64> {
    if x.is_finite() { Ok(x) } else { Err(PyValueError::new_err(format!("{what} must be a finite number, found {x}"))) }
}

fn check_radius(radius: f64) -> PyResult<f64> {
    let r = finite(radius, "radius")?;
    if r <= 0.0 {
        return Err(PyValueError::new_err(format!("radius must be > 0 m, found {r}")));
    }
    Ok(r)
}

/// A contact from degrees, with the problem file's rules.
fn roller(azimuth: f64, elevation: f64, tilt: f64, kind: &str, weight: f64, field: &str) -> PyResult<Roller> {
    let azimuth = finite(azimuth, &format!("{field}.azimuth"))?;
    let elevation = finite(elevation, &format!("{field}.elevation"))?;
    if !(-90.0..=90.0).contains(&elevation) {
        return Err(PyValueError::new_err(format!(
            "{field}.elevation must be within [-90, 90] degrees, found {elevation}"
        )));
    }
    let tilt = finite(tilt, &format!("{field}.tilt"))?;
    let kind = ContactKind::from_name(kind).ok_or_else(|| {
        PyValueError::new_err(format!("{field}.kind `{kind}` is unknown; allowed: {}", ContactKind::names().join(", ")))
    })?;
    let weight = finite(weight, &format!("{field}.weight"))?;
    if weight < 0.0 {
        return Err(PyValueError::new_err(format!("{field}.weight must be >= 0 (μN in newtons), found {weight}")));
    }
    Ok(Roller::new(azimuth.to_radians(), elevation.to_radians(), tilt.to_radians()).with_kind(kind).with_weight(weight))
}

fn roller_from_dict(d: &Bound<'_, PyAny>, field: &str) -> PyResult<Roller> {
    let d = d.cast::<PyDict>().map_err(|_| PyValueError::new_err(format!("{field} must be a dict")))?;
    const KEYS: [&str; 5] = ["azimuth", "elevation", "tilt", "kind", "weight"];
    for (k, _) in d.iter() {
        let k: String = k.extract()?;
        if !KEYS.contains(&k.as_str()) {
            return Err(PyValueError::new_err(format!("unknown field `{k}` in {field}; allowed: {}", KEYS.join(", "))));
        }
    }
    let number = |key: &str, default: Option<f64>| -> PyResult<f64> {
        match (d.get_item(key)?, default) {
            (Some(v), _) => {
                v.extract::<f64>().map_err(|_| PyValueError::new_err(format!("{field}.{key} must be a number")))
            }
            (None, Some(x)) => Ok(x),
            (None, None) => Err(PyValueError::new_err(format!("{field}: missing field `{key}`"))),
        }
    };
    let kind: String = match d.get_item("kind")? {
        Some(k) => k.extract().map_err(|_| PyValueError::new_err(format!("{field}.kind must be a string")))?,
        None => "roller".into(),
    };
    roller(
        number("azimuth", None)?,
        number("elevation", None)?,
        number("tilt", Some(0.0))?,
        &kind,
        number("weight", Some(1.0))?,
        field,
    )
}

#[pymethods]
impl Layout {
    /// A layout from its radius (m) and a list of contacts as dicts (degrees), as in a problem
    /// file's ``layout.rollers``.
    #[new]
    fn new(radius: f64, rollers: Vec<Bound<'_, PyAny>>) -> PyResult<Self> {
        let radius = check_radius(radius)?;
        if rollers.is_empty() {
            return Err(PyValueError::new_err("rollers is empty; a layout needs at least one contact"));
        }
        let list = rollers.iter().enumerate().map(|(i, d)| roller_from_dict(d, &format!("rollers[{i}]")));
        Ok(Layout { inner: spheredrive::Layout::new(radius, list.collect::<PyResult<_>>()?) })
    }

    /// N-fold rotational symmetry, as ``symmetric:`` in a problem file: ``count`` contacts at
    /// azimuths θ1 + 360°·j/N, every other angle shared (degrees).
    #[staticmethod]
    #[pyo3(signature = (radius, count, azimuth, elevation, tilt=0.0, kind=String::from("roller"), weight=1.0))]
    fn symmetric(
        radius: f64,
        count: usize,
        azimuth: f64,
        elevation: f64,
        tilt: f64,
        kind: String,
        weight: f64,
    ) -> PyResult<Self> {
        let radius = check_radius(radius)?;
        if !(1..=spheredrive::problem::MAX_CONTACTS).contains(&count) {
            return Err(PyValueError::new_err(format!(
                "count must be within 1..={}, found {count}",
                spheredrive::problem::MAX_CONTACTS
            )));
        }
        let first = roller(azimuth, elevation, tilt, &kind, weight, "symmetric")?;
        Ok(Layout { inner: spheredrive::Layout::symmetric(radius, count, first) })
    }

    /// Sphere radius r (m).
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius
    }

    /// The contacts as dicts, in the order of the roller speeds: ``kind``, ``azimuth``,
    /// ``elevation``, ``tilt`` (degrees, rounded to 1e-9° as in the JSON) and ``weight``.
    #[getter]
    fn rollers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_value(LayoutJson::from(&self.inner)).map_err(json_error)?;
        to_py(py, &json["rollers"])
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        let rollers: Vec<String> = self
            .inner
            .rollers
            .iter()
            .map(|r| {
                format!(
                    "({}, {}°, {}°, {}°)",
                    r.kind.name(),
                    reported_degrees(r.azimuth),
                    reported_degrees(r.elevation),
                    reported_degrees(r.tilt)
                )
            })
            .collect();
        format!("<spheredrive.Layout r={} m, {}>", self.inner.radius, rollers.join(", "))
    }
}

/// A layout prepared for the least-squares (viscous, the paper's) slip law: the layout matrix
/// K and batched forward and inverse kinematics.
///
/// ω = argmin Σ c_i ‖Π_i ζ_i‖², ζ_i = ω × r q̂_i − v_i e_i (Π_i keeps the frictional part: all
/// of it for a roller, the part along e_i for an omniwheel, none for a support), has the closed
/// form ω = K v with K = −r G⁺ [c_1 η_1 … c_N η_N], G = Σ c_i r² (η_i η_iᵀ + e_i e_iᵀ) (omni:
/// η_i η_iᵀ only); K is computed once here (by a thin SVD of the stacked weighted system where
/// G is not well conditioned).
#[pyclass(module = "spheredrive", frozen)]
struct Kinematics {
    inner: spheredrive::Kinematics,
    exact: Vec<Vector3<f64>>,
    tangent: Vec<Vector3<f64>>,
}

/// The rows of a (…, width) array as one contiguous slice (copied only when not C-contiguous),
/// and whether it was one row (1-D).
fn rows<'a>(
    a: &'a PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    width: usize,
    what: &str,
) -> PyResult<(Cow<'a, [f64]>, bool)> {
    let shape = a.shape();
    let single = match shape {
        [w] if *w == width => true,
        [_, w] if *w == width => false,
        _ => {
            return Err(PyValueError::new_err(format!(
                "{what} must have shape ({width},) or (n, {width}), found {shape:?}"
            )));
        }
    };
    // `as_slice` also accepts Fortran order, whose memory is not row by row.
    let data = match a.as_slice() {
        Ok(s) if a.is_c_contiguous() => Cow::Borrowed(s),
        _ => Cow::Owned(a.as_array().iter().copied().collect()),
    };
    Ok((data, single))
}

impl Kinematics {
    /// v = H ω_d row by row, for speed rows h_i.
    fn speeds<'py>(
        &self,
        py: Python<'py>,
        rows_h: &[Vector3<f64>],
        omega: &PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (w, single) = rows(omega, 3, "omega")?;
        let n = self.inner.len();
        let count = w.len() / 3;
        let v = py.detach(|| {
            let mut v = vec![0.0; count * n];
            for (out, w) in v.chunks_exact_mut(n.max(1)).zip(w.chunks_exact(3)) {
                let w = Vector3::new(w[0], w[1], w[2]);
                for (x, h) in out.iter_mut().zip(rows_h) {
                    *x = h.dot(&w);
                }
            }
            v
        });
        Ok(if single { Array1::from(v).into_pyarray(py).into_any() } else { array2(py, v, count, n)? })
    }
}

/// `len` zeros for an output array. Large buffers ask Linux for transparent huge pages before
/// their first write (`calloc` memory is mapped lazily): 2 MiB page faults instead of 4 KiB
/// ones, which otherwise cost more than the kinematics for 10⁶ rows. Without THP, a no-op.
fn zeros(len: usize) -> Vec<f64> {
    let v = vec![0.0f64; len];
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let (start, end) = (v.as_ptr() as usize, v.as_ptr() as usize + len * size_of::<f64>());
        let (from, to) = (start.next_multiple_of(HUGE), end / HUGE * HUGE);
        if to > from {
            // SAFETY: madvise only advises the kernel about pages of this allocation, which
            // stays mapped and owned by `v`; MADV_HUGEPAGE changes no contents.
            unsafe { libc::madvise(from as *mut libc::c_void, to - from, libc::MADV_HUGEPAGE) };
        }
    }
    v
}

fn array2(py: Python<'_>, v: Vec<f64>, rows: usize, cols: usize) -> PyResult<Bound<'_, PyAny>> {
    let a = Array2::from_shape_vec((rows, cols), v).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// The `out=(omega, slip)` arrays of `Kinematics.forward`.
type OutArrays<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

#[pymethods]
impl Kinematics {
    /// Prepares ``layout``: builds K, the exact-drive rows and the tangent rows.
    #[new]
    fn new(py: Python<'_>, layout: &Layout) -> Self {
        let l = &layout.inner;
        py.detach(|| {
            let inner = spheredrive::Kinematics::new(l);
            let exact = inner.speed_rows(DrivePolicy::Exact);
            let tangent = inner.speed_rows(DrivePolicy::Tangent);
            Kinematics { inner, exact, tangent }
        })
    }

    /// Sphere radius r (m).
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius()
    }

    /// The layout matrix K as a (3, N) array: column i is the ω (rad/s) that unit speed
    /// (1 m/s) of roller i produces; ω = K v.
    fn matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let cols = self.inner.columns();
        let flat: Vec<f64> = (0..3).flat_map(|r| cols.iter().map(move |c| c[r])).collect();
        array2(py, flat, 3, cols.len())
    }

    /// Unit directions of ω that no contact's friction determines, as a (k, 3) array (k = 0
    /// for a regular layout); ω = K v is the minimum-norm solution along them.
    fn undetermined_directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let dirs = self.inner.undetermined_directions();
        array2(py, dirs.iter().flat_map(|d| [d.x, d.y, d.z]).collect(), dirs.len(), 3)
    }

    /// Forward kinematics under least squares for roller speeds ``v`` (m/s): one row of shape
    /// (N,) or n rows of shape (n, N). Returns ``(omega, slip)``: ω = K v, shape (3,) or
    /// (n, 3) in rad/s, and the slips Π_i ζ_i, ζ_i = ω × r q̂_i − v_i e_i, shape (N, 3) or
    /// (n, N, 3) in m/s. Vectorised in Rust over the rows (in parallel for many rows), with
    /// the GIL released (do not change ``v`` from another thread meanwhile).
    ///
    /// ``out=(omega, slip)`` writes into two C-contiguous float64 arrays of those shapes
    /// instead of allocating new ones (as NumPy's ``out=``), and returns them.
    #[pyo3(signature = (v, out=None))]
    fn forward<'py>(
        &self,
        py: Python<'py>,
        v: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        out: Option<OutArrays<'py>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let n = self.inner.len();
        let (speeds, single) = rows(&v, n, "v")?;
        let count = speeds.len() / n.max(1);
        if let Some((omega, slip)) = out {
            let (want_w, want_s) = if single { (vec![3], vec![n, 3]) } else { (vec![count, 3], vec![count, n, 3]) };
            for (a, want, what) in [(&omega, &want_w, "omega"), (&slip, &want_s, "slip")] {
                if a.shape() != want.as_slice() || !a.is_c_contiguous() {
                    return Err(PyValueError::new_err(format!(
                        "out {what} must be a C-contiguous float64 array of shape {want:?}, found shape {:?}",
                        a.shape()
                    )));
                }
            }
            let borrowed =
                |e: numpy::BorrowError| PyValueError::new_err(format!("out: {e} (give two distinct arrays, not v)"));
            let mut w = omega.try_readwrite().map_err(borrowed)?;
            let mut s = slip.try_readwrite().map_err(borrowed)?;
            let contiguous = |e: numpy::AsSliceError| PyValueError::new_err(format!("out: {e}"));
            let (ws, ss) = (w.as_slice_mut().map_err(contiguous)?, s.as_slice_mut().map_err(contiguous)?);
            py.detach(|| self.inner.forward_rows(&speeds, ws, ss));
            drop((w, s));
            return Ok((omega.into_any(), slip.into_any()));
        }
        let (omega, slips) = py.detach(|| {
            let (mut omega, mut slips) = (zeros(count * 3), zeros(count * n * 3));
            self.inner.forward_rows(&speeds, &mut omega, &mut slips);
            (omega, slips)
        });
        let err = |e: numpy::ndarray::ShapeError| PyRuntimeError::new_err(e.to_string());
        Ok(if single {
            (Array1::from(omega).into_pyarray(py).into_any(), array2(py, slips, n, 3)?)
        } else {
            let slips = Array3::from_shape_vec((count, n, 3), slips).map_err(err)?;
            (array2(py, omega, count, 3)?, slips.into_pyarray(py).into_any())
        })
    }

    /// The slip-aware inverse under least squares (the exact drive): roller speeds
    /// v_i = −r⟨η_i, (I + D⁺E) ω_d⟩, D = Σ c_i η_i η_iᵀ (driven contacts), E = Σ c_i e_i e_iᵀ
    /// (rollers), for which K v = ω_d with the least Σ c_i ‖Π_i ζ_i‖², for ω_d in the range
    /// of K. ``omega`` (rad/s) has shape (3,) or (n, 3); returns (N,) or (n, N) in m/s.
    fn exact_speeds<'py>(
        &self,
        py: Python<'py>,
        omega: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.speeds(py, &self.exact, &omega)
    }

    /// The tangent drive (the paper's inputs): v_i = −r⟨η_i, ω_d⟩, which cancels the drive slip
    /// if the sphere did turn at ω_d. Shapes as in ``exact_speeds``.
    fn tangent_speeds<'py>(
        &self,
        py: Python<'py>,
        omega: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.speeds(py, &self.tangent, &omega)
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        let (rank, condition) = self.inner.rank_and_condition();
        let condition = condition.map_or("none".to_string(), |c| format!("{c:.4}"));
        format!("<spheredrive.Kinematics N={}, rank {rank}, condition {condition}>", self.inner.len())
    }
}

/// A MuJoCo model (MJCF XML) of the problem's layout driven at command ``command`` (0-based, as
/// in the JSON ``commands``), ready for ``mujoco.MjModel.from_xml_string``: the sphere on a
/// ball joint, each roller a capsule pressed against it and spun by a velocity actuator at the
/// roller speed the file's model gives at that command (times ``speed_scale``). ``candidate``
/// picks a candidate by name (the first by default); ``regime`` is ``dry`` (hard contacts, close
/// to Coulomb friction) or ``viscous`` (MuJoCo's default soft contacts, close to least squares).
/// The same document as ``spheredrive export mjcf``.
#[pyfunction]
#[pyo3(signature = (problem, command=0, candidate=None, regime=String::from("dry"), speed_scale=1.0))]
fn export_mjcf(
    py: Python<'_>,
    problem: &Problem,
    command: usize,
    candidate: Option<String>,
    regime: String,
    speed_scale: f64,
) -> PyResult<String> {
    let regime = Regime::from_name(&regime).ok_or_else(|| {
        PyValueError::new_err(format!("regime `{regime}` is unknown; allowed: {}", Regime::names().join(", ")))
    })?;
    let settings = MjcfSettings { regime, ..MjcfSettings::default() };
    py.detach(|| problem_mjcf(&problem.inner, command, candidate.as_deref(), &settings, speed_scale)).map_err(|e| {
        match e {
            ProblemExportError::CommandOutOfRange { .. } => PyIndexError::new_err(e.to_string()),
            ProblemExportError::Simulation(_) => PyRuntimeError::new_err(e.to_string()),
            _ => PyValueError::new_err(e.to_string()),
        }
    })
}

/// spheredrive: friction rollers driving a sphere — forward kinematics with slip, slip-aware
/// drive, and arrangement design (ball holders, ballbots). The same library as the
/// ``spheredrive`` command line, with the same file and JSON names.
#[pymodule]
#[pyo3(name = "spheredrive")]
fn spheredrive_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ProblemError", m.py().get_type::<ProblemError>())?;
    m.add_class::<Problem>()?;
    m.add_class::<Layout>()?;
    m.add_class::<Layouts>()?;
    m.add_class::<Kinematics>()?;
    m.add_function(wrap_pyfunction!(export_mjcf, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
