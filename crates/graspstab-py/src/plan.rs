//! `graspstab.plan`, `graspstab.Planner` and their results: the grasp planner
//! ([`graspstab_core::plan`]) from Python.
//!
//! The search space is the core's: a plan file read by
//! [`graspstab_core::file::parse_plan_str_with`], or a `Grasp` with placed fingers given
//! to [`PlanFile::from_file`], both with the `ranges` of the call by key (the same keys
//! and checks as the file's ranges). The plan runs without the GIL, on all cores.
//! `PlanResult.to_dict()` is [`PlanReport`], the JSON of `graspstab plan`.
//!
//! Results pickle (Dask returns them from workers that way) as the plan's inputs and
//! landscape: on loading, the planner is built again from the same inputs and
//! [`Planner::finish`] ranks and refines the landscape again (`top` × `refine`
//! candidate evaluations, not the whole sampling), which gives the same result.

use std::path::PathBuf;
use std::sync::Arc;

use graspstab_core::analysis::Terms;
use graspstab_core::file::{
    self, grasp_to_toml, parse_plan_str_with, read_file_capped, FileError, ForcesMode, PlanFile,
};
use graspstab_core::plan::report::{PlanReport, SamplingReport};
use graspstab_core::plan::{
    Metrics, PlanError, PlanOptions, PlanResult, PlanSamples, PlannedGrasp, Planner, Rank,
    Rejection, Sampling, Span,
};
use pyo3::exceptions::{PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyMapping, PyString, PyTuple};

use crate::analysis::{json_to_py, PyAnalysis};
use crate::arrays::{array, float_input, Expected};
use crate::build::PYTHON_ORIGIN;
use crate::errors::{bad_option, file_error, key_error, type_name};
use crate::grasp::{placement_dicts, PyGrasp};

/// Where the plan's grasp came from (kept to pickle the plan).
#[derive(Clone)]
enum Source {
    /// A plan file's text and its name.
    File { text: String, origin: String },
    /// A `Grasp` with placed fingers.
    Grasp(Box<PyGrasp>),
}

/// The options of a plan as the call gave them.
#[derive(Clone, Copy)]
struct Args {
    samples: usize,
    top: usize,
    seed: u64,
    length: Option<f64>,
    mu: f64,
    rank: Rank,
    refine: usize,
    distinct: f64,
    sampling: Sampling,
}

impl Args {
    fn options(&self) -> PlanOptions {
        PlanOptions {
            samples: self.samples,
            top: self.top,
            seed: self.seed,
            sampling: self.sampling,
            length: self.length,
            mu: self.mu,
            rank: self.rank,
            refine_evaluations: self.refine,
            distinct: self.distinct,
            ..PlanOptions::default()
        }
    }
}

const SAMPLINGS: [&str; 3] = ["auto", "grid", "kronecker"];

fn sampling_name(s: Sampling) -> &'static str {
    match s {
        Sampling::Auto => "auto",
        Sampling::Grid => "grid",
        Sampling::Kronecker => "kronecker",
    }
}

/// A validated plan: the core planner and what it was made from.
struct Built {
    planner: Planner,
    name: String,
    source: Source,
    ranges: Vec<(String, Span)>,
    args: Args,
}

/// An optional count argument: `None` (or no argument) is `default`, anything else goes
/// through [`crate::counts::count`] (at most `u64::MAX`).
fn int_arg(name: &str, obj: Option<&Bound<'_, PyAny>>, default: u64) -> PyResult<u64> {
    match obj.filter(|o| !o.is_none()) {
        Some(obj) => crate::counts::count(obj, name, u64::MAX),
        None => Ok(default),
    }
}

/// [`int_arg`] as a `usize`.
fn count_arg(name: &str, obj: Option<&Bound<'_, PyAny>>, default: usize) -> PyResult<usize> {
    match obj.filter(|o| !o.is_none()) {
        // Lossless: usize is at most 64 bits wide, and the value at most usize::MAX.
        Some(obj) => crate::counts::count(obj, name, usize::MAX as u64).map(|v| v as usize),
        None => Ok(default),
    }
}

/// The `ranges` mapping as (key, span) pairs, in its order.
fn parse_ranges(
    py: Python<'_>,
    ranges: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<(String, Span)>> {
    let Some(ranges) = ranges.filter(|r| !r.is_none()) else {
        return Ok(Vec::new());
    };
    let mapping = ranges.downcast::<PyMapping>().map_err(|_| {
        PyTypeError::new_err(format!(
            "ranges must be a mapping of keys to (low, high) or a number, got {}",
            type_name(ranges)
        ))
    })?;
    let mut out = Vec::new();
    for item in mapping.items()?.iter() {
        let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
        let key: String = key
            .downcast::<PyString>()
            .map(|s| s.to_string())
            .map_err(|_| {
                PyTypeError::new_err(format!(
                    "ranges: the keys are strings such as 'finger[1].place.tip_angle_deg', got {}",
                    type_name(&key)
                ))
            })?;
        let span = span_of(py, &key, &value)?;
        out.push((key, span));
    }
    Ok(out)
}

/// A number (not a bool, not a string).
fn number(obj: &Bound<'_, PyAny>) -> Option<f64> {
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyString>() {
        return None;
    }
    obj.extract::<f64>().ok()
}

/// One value of `ranges`: a number (fixed) or two numbers (low, high).
fn span_of(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<Span> {
    if let Some(v) = number(value) {
        return Ok(Span::Fixed(v));
    }
    let wrong = || {
        PyTypeError::new_err(format!(
            "ranges[{key:?}]: expected a number or (low, high), got {}",
            type_name(value)
        ))
    };
    if value.is_instance_of::<PyString>() {
        return Err(wrong());
    }
    let items: Vec<Bound<'_, PyAny>> = value.extract().map_err(|_| wrong())?;
    match items.as_slice() {
        [lo, hi] => match (number(lo), number(hi)) {
            (Some(lo), Some(hi)) => Ok(Span::Range { lo, hi }),
            _ => Err(wrong()),
        },
        _ => Err(key_error(
            py,
            PYTHON_ORIGIN,
            key,
            format!(
                "a range is two numbers (low, high), not {} values",
                items.len()
            ),
        )),
    }
}

impl Built {
    fn new(
        py: Python<'_>,
        source: Source,
        ranges: Vec<(String, Span)>,
        args: Args,
    ) -> PyResult<Self> {
        let (plan, has_source) = match &source {
            Source::File { text, origin } => (
                parse_plan_str_with(text, origin, &ranges).map_err(|e| file_error(py, &e))?,
                true,
            ),
            Source::Grasp(g) => (
                PlanFile::from_file(g.file.clone(), &ranges).map_err(|e| g.error(py, e))?,
                g.has_source,
            ),
        };
        let planner = Planner::new(&plan.template, &plan.space, args.options()).map_err(|e| {
            let mut e = match e {
                PlanError::Invalid { key, reason } => {
                    let pos = plan.file.position(&key);
                    FileError {
                        file: plan.file.origin.clone(),
                        line: pos.map(|p| p.0),
                        column: pos.map(|p| p.1),
                        key,
                        reason,
                    }
                }
                PlanError::Grasp(g) => plan.file.locate(&g),
                other => FileError {
                    file: plan.file.origin.clone(),
                    line: None,
                    column: None,
                    key: String::new(),
                    reason: other.to_string(),
                },
            };
            if !has_source {
                e.line = None;
                e.column = None;
            }
            file_error(py, &e)
        })?;
        Ok(Built {
            planner,
            name: plan.file.grasp.name.clone(),
            source,
            ranges,
            args,
        })
    }

    /// The inputs as a dict (what `_planner_from_state` reads back).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match &self.source {
            Source::File { text, origin } => {
                d.set_item("text", text)?;
                d.set_item("origin", origin)?;
            }
            Source::Grasp(g) => d.set_item("grasp", Py::new(py, (**g).clone())?)?,
        }
        let ranges = PyList::empty(py);
        for (key, span) in &self.ranges {
            match *span {
                Span::Fixed(v) => ranges.append((key, v, py.None()))?,
                Span::Range { lo, hi } => ranges.append((key, lo, hi))?,
            }
        }
        d.set_item("ranges", ranges)?;
        let a = &self.args;
        d.set_item("samples", a.samples)?;
        d.set_item("top", a.top)?;
        d.set_item("seed", a.seed)?;
        d.set_item("length", a.length)?;
        d.set_item("mu", a.mu)?;
        d.set_item("rank", a.rank.as_str())?;
        d.set_item("refine", a.refine)?;
        d.set_item("distinct", a.distinct)?;
        d.set_item("sampling", sampling_name(a.sampling))?;
        Ok(d)
    }

    /// A plan from the dict of [`Built::state`].
    fn from_state(py: Python<'_>, state: &Bound<'_, PyDict>) -> PyResult<Self> {
        let get = |name: &str| -> PyResult<Bound<'_, PyAny>> {
            state.get_item(name)?.ok_or_else(|| {
                pyo3::exceptions::PyKeyError::new_err(format!("plan state without `{name}`"))
            })
        };
        let source = match state.get_item("grasp")? {
            Some(g) => Source::Grasp(Box::new(g.extract::<PyGrasp>()?)),
            None => Source::File {
                text: get("text")?.extract()?,
                origin: get("origin")?.extract()?,
            },
        };
        let mut ranges = Vec::new();
        for item in get("ranges")?.downcast::<PyList>()?.iter() {
            let (key, lo, hi): (String, f64, Option<f64>) = item.extract()?;
            ranges.push((key, hi.map_or(Span::Fixed(lo), |hi| Span::Range { lo, hi })));
        }
        let rank: String = get("rank")?.extract()?;
        let sampling: String = get("sampling")?.extract()?;
        let args = Args {
            samples: get("samples")?.extract()?,
            top: get("top")?.extract()?,
            seed: get("seed")?.extract()?,
            length: get("length")?.extract()?,
            mu: get("mu")?.extract()?,
            rank: parse_rank(&rank)?,
            refine: get("refine")?.extract()?,
            distinct: match state.get_item("distinct")? {
                Some(d) => d.extract()?,
                None => PlanOptions::default().distinct,
            },
            sampling: parse_sampling(&sampling)?,
        };
        Built::new(py, source, ranges, args)
    }
}

fn parse_rank(rank: &str) -> PyResult<Rank> {
    Rank::from_name(rank).ok_or_else(|| {
        let names: Vec<&str> = Rank::ALL.iter().map(Rank::as_str).collect();
        bad_option("rank", rank, &names)
    })
}

fn parse_sampling(sampling: &str) -> PyResult<Sampling> {
    match sampling {
        "auto" => Ok(Sampling::Auto),
        "grid" => Ok(Sampling::Grid),
        "kronecker" => Ok(Sampling::Kronecker),
        other => Err(bad_option("sampling", other, &SAMPLINGS)),
    }
}

/// The arguments shared by `plan` and `Planner`, checked and converted.
#[allow(clippy::too_many_arguments)]
fn build(
    py: Python<'_>,
    grasp: &Bound<'_, PyAny>,
    ranges: Option<&Bound<'_, PyAny>>,
    samples: Option<&Bound<'_, PyAny>>,
    top: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    length: Option<f64>,
    mu: f64,
    rank: &str,
    refine: Option<&Bound<'_, PyAny>>,
    distinct: f64,
    sampling: &str,
) -> PyResult<Built> {
    let source = if let Ok(g) = grasp.downcast::<PyGrasp>() {
        Source::Grasp(Box::new(g.borrow().clone()))
    } else if let Ok(path) = grasp.extract::<PathBuf>() {
        let text = read_file_capped(&path).map_err(|e| file_error(py, &e))?;
        Source::File {
            text,
            origin: path.display().to_string(),
        }
    } else {
        return Err(PyTypeError::new_err(format!(
            "grasp must be a graspstab.Grasp (with placed fingers) or the path of a plan file, got {}",
            type_name(grasp)
        )));
    };
    let defaults = PlanOptions::default();
    let args = Args {
        samples: count_arg("samples", samples, defaults.samples)?,
        top: count_arg("top", top, defaults.top)?,
        seed: int_arg("seed", seed, defaults.seed)?,
        length,
        mu,
        rank: parse_rank(rank)?,
        refine: count_arg("refine", refine, defaults.refine_evaluations)?,
        distinct,
        sampling: parse_sampling(sampling)?,
    };
    let ranges = parse_ranges(py, ranges)?;
    Built::new(py, source, ranges, args)
}

/// The names of the metric arrays and how each is read from [`Metrics`].
/// How one metric is read from [`Metrics`].
type MetricOf = fn(&Metrics) -> f64;

const METRICS: [(&str, MetricOf); 4] = [
    ("margin", |m| m.margin),
    ("finger_margin", |m| m.finger_margin),
    ("epsilon", |m| m.epsilon),
    ("sigma_min", |m| m.sigma_min),
];

/// The array names of a landscape, as pickled.
fn landscape_names() -> impl Iterator<Item = &'static str> {
    ["values", "rejection"]
        .into_iter()
        .chain(METRICS.iter().map(|(name, _)| *name))
}

/// The rejection codes of the `rejection` arrays: 0 accepted, i + 1 for `REJECTIONS[i]`.
fn rejection_codes(rejections: &[Option<Rejection>]) -> Vec<u8> {
    rejections
        .iter()
        .map(|r| r.map_or(0, |r| r.index() as u8 + 1))
        .collect()
}

/// A `ValueError` listing the rejection codes, for an unknown one.
fn rejection_of(code: &str) -> PyResult<Rejection> {
    Rejection::ALL
        .into_iter()
        .find(|r| r.code() == code)
        .ok_or_else(|| {
            let codes: Vec<&str> = Rejection::ALL.iter().map(Rejection::code).collect();
            bad_option("code", code, &codes)
        })
}

fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("margin", m.margin)?;
    d.set_item("finger_margin", m.finger_margin)?;
    d.set_item("epsilon", m.epsilon)?;
    d.set_item("sigma_min", m.sigma_min)?;
    Ok(d)
}

fn sampling_dict<'py>(py: Python<'py>, planner: &Planner) -> PyResult<Bound<'py, PyDict>> {
    let s = SamplingReport::from(planner.sampling());
    let d = PyDict::new(py);
    d.set_item("kind", s.kind)?;
    d.set_item("per_axis", s.per_axis)?;
    d.set_item("seed", s.seed)?;
    Ok(d)
}

/// The searched parameters' keys, one per column of `values`.
fn dim_keys(planner: &Planner) -> Vec<String> {
    planner.dims().map(|p| p.kind.key()).collect()
}

fn parameters_list<'py>(py: Python<'py>, planner: &Planner) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for p in planner.dims() {
        let (low, high) = p.span.bounds();
        let d = PyDict::new(py);
        d.set_item("key", p.kind.key())?;
        d.set_item("low", low)?;
        d.set_item("high", high)?;
        list.append(d)?;
    }
    Ok(list)
}

/// A grid or sequence of candidate grasps to search: `graspstab.plan` in steps, to split
/// a search over processes or machines (Dask, say).
///
/// `Planner(grasp, ranges, ...)` takes the arguments of `graspstab.plan` and checks them;
/// `sample(start, stop)` evaluates the candidates with indices start..stop (a
/// `PlanSamples`, no ranking, no refinement); `finish(parts)` puts parts that cover every
/// candidate once (in any order) together, ranks and refines: the result equals `run()`,
/// and `graspstab.plan(...)` with the same arguments, whatever the split. A `Planner`
/// pickles (as its inputs) and so do `PlanSamples`.
#[pyclass(module = "graspstab", name = "Planner", frozen)]
pub struct PyPlanner {
    built: Arc<Built>,
}

#[pymethods]
impl PyPlanner {
    #[new]
    #[pyo3(
        signature = (grasp, ranges = None, *, samples = None, top = None, seed = None, length = None, mu = graspstab_core::model::DEFAULT_FRICTION, rank = "margin", refine = None, distinct = 0.05, sampling = "auto"),
        text_signature = "(grasp, ranges=None, *, samples=4096, top=5, seed=0, length=None, mu=0.5, rank='margin', refine=1000, distinct=0.05, sampling='auto')"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        grasp: &Bound<'_, PyAny>,
        ranges: Option<&Bound<'_, PyAny>>,
        samples: Option<&Bound<'_, PyAny>>,
        top: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        length: Option<f64>,
        mu: f64,
        rank: &str,
        refine: Option<&Bound<'_, PyAny>>,
        distinct: f64,
        sampling: &str,
    ) -> PyResult<Self> {
        let built = build(
            py, grasp, ranges, samples, top, seed, length, mu, rank, refine, distinct, sampling,
        )?;
        Ok(PyPlanner {
            built: Arc::new(built),
        })
    }

    /// The number of candidates (a grid takes the largest n**d not above `samples`).
    #[getter]
    fn candidates(&self) -> usize {
        self.built.planner.candidates()
    }

    /// The searched parameters' keys, one per column of `values` (rad, N).
    #[getter]
    fn keys(&self) -> Vec<String> {
        dim_keys(&self.built.planner)
    }

    /// The searched parameters: dicts with `key`, `low` and `high` (rad, N).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        parameters_list(py, &self.built.planner)
    }

    /// How the candidates are drawn: `{"kind": "single" | "grid" | "kronecker",
    /// "per_axis": grid points per dimension or None, "seed": the sequence's seed or None}`.
    #[getter]
    fn sampling<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        sampling_dict(py, &self.built.planner)
    }

    /// The length L (m) of every margin, ε and σ_min of the plan.
    #[getter]
    fn length(&self) -> f64 {
        self.built.planner.length()
    }

    /// Evaluates the candidates start..stop (stop None: to the last; both clamped to
    /// 0..candidates) on all cores without the GIL: a `PlanSamples`.
    #[pyo3(signature = (start = None, stop = None), text_signature = "($self, start=0, stop=None)")]
    fn sample(
        &self,
        py: Python<'_>,
        start: Option<&Bound<'_, PyAny>>,
        stop: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyPlanSamples> {
        let start = count_arg("start", start, 0)?;
        let stop = count_arg("stop", stop, usize::MAX)?;
        let built = &self.built;
        let samples = py.allow_threads(|| built.planner.sample(start..stop));
        Ok(PyPlanSamples {
            samples,
            dims: built.planner.dims().count(),
        })
    }

    /// The plan of `parts` (`PlanSamples` of this plan covering every candidate once, in
    /// any order): ranked and refined, equal to `run()`. Raises `GraspError` (key
    /// `parts`) when they leave out or repeat candidates.
    fn finish(
        &self,
        py: Python<'_>,
        parts: Vec<PyRef<'_, PyPlanSamples>>,
    ) -> PyResult<PyPlanResult> {
        let parts: Vec<PlanSamples> = parts.iter().map(|p| p.samples.clone()).collect();
        let built = &self.built;
        let result = py
            .allow_threads(|| built.planner.finish(parts))
            .map_err(|e| match e {
                PlanError::Invalid { key, reason } => key_error(py, PYTHON_ORIGIN, &key, reason),
                other => PyRuntimeError::new_err(other.to_string()),
            })?;
        PyPlanResult::new(py, self.built.clone(), result)
    }

    /// The whole plan: `graspstab.plan` with this planner's arguments.
    fn run(&self, py: Python<'_>) -> PyResult<PyPlanResult> {
        let built = &self.built;
        let result = py.allow_threads(|| built.planner.run());
        PyPlanResult::new(py, self.built.clone(), result)
    }

    /// Pickling (to send a planner to Dask workers): its inputs, checked again on loading.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py
            .import("graspstab._graspstab")?
            .getattr("_planner_from_state")?;
        let args = PyTuple::new(py, [self.built.state(py)?])?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let p = &self.built.planner;
        format!(
            "Planner({:?}, candidates={}, sampling={:?}, keys={:?})",
            self.built.name,
            p.candidates(),
            p.sampling().as_str(),
            dim_keys(p)
        )
    }
}

/// Loads a pickled [`PyPlanner`] from the dict of its `__reduce__`.
#[pyfunction]
pub(crate) fn _planner_from_state(
    py: Python<'_>,
    state: &Bound<'_, PyDict>,
) -> PyResult<PyPlanner> {
    Ok(PyPlanner {
        built: Arc::new(Built::from_state(py, state)?),
    })
}

/// Candidates start..stop of a plan, evaluated (`Planner.sample`): a part of the
/// landscape, to give to `Planner.finish`. Arrays as in `PlanResult` (rows = its
/// candidates); pickles.
#[pyclass(module = "graspstab", name = "PlanSamples", frozen)]
pub struct PyPlanSamples {
    samples: PlanSamples,
    /// The number of searched parameters d (the columns of `values`).
    dims: usize,
}

impl PyPlanSamples {
    fn metric<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyAny>> {
        let n = self.samples.rejections.len();
        let column = self.samples.metrics.iter().map(METRICS[i].1).collect();
        array(py, column, &[n])
    }
}

#[pymethods]
impl PyPlanSamples {
    /// The index of the first candidate.
    #[getter]
    fn start(&self) -> usize {
        self.samples.first
    }

    /// One past the index of the last candidate.
    #[getter]
    fn stop(&self) -> usize {
        self.samples.first + self.samples.rejections.len()
    }

    fn __len__(&self) -> usize {
        self.samples.rejections.len()
    }

    /// (n, d) float64: the searched parameters' values of each candidate.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.samples.rejections.len();
        array(py, self.samples.values.clone(), &[n, self.dims])
    }

    /// (n,) uint8: 0 for a stable grasp, i + 1 for rejection `REJECTIONS[i]`.
    #[getter]
    fn rejection<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let codes = rejection_codes(&self.samples.rejections);
        let n = codes.len();
        array(py, codes, &[n])
    }

    /// (n,) float64: the stability margin (N/m), NaN for a rejected candidate.
    #[getter]
    fn margin<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.metric(py, 0)
    }

    /// (n,) float64: the smallest finger stability-condition margin, NaN if rejected.
    #[getter]
    fn finger_margin<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.metric(py, 1)
    }

    /// (n,) float64: the Ferrari-Canny ε (N), NaN if rejected.
    #[getter]
    fn epsilon<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.metric(py, 2)
    }

    /// (n,) float64: σ_min of the grasp matrix (N), NaN if rejected.
    #[getter]
    fn sigma_min<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.metric(py, 3)
    }

    /// Pickling: the start and the arrays.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let d = PyDict::new(py);
        d.set_item("start", slf.get().samples.first)?;
        for name in landscape_names() {
            d.set_item(name, slf.getattr(name)?)?;
        }
        let restore = py
            .import("graspstab._graspstab")?
            .getattr("_plan_samples_from_state")?;
        let args = PyTuple::new(py, [d])?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let accepted = self
            .samples
            .rejections
            .iter()
            .filter(|r| r.is_none())
            .count();
        format!(
            "PlanSamples(start={}, stop={}, accepted={accepted})",
            self.start(),
            self.stop()
        )
    }
}

/// Loads pickled [`PyPlanSamples`] from the dict of its `__reduce__`.
#[pyfunction]
pub(crate) fn _plan_samples_from_state(
    py: Python<'_>,
    state: &Bound<'_, PyDict>,
) -> PyResult<PyPlanSamples> {
    let get = |name: &str| -> PyResult<Bound<'_, PyAny>> {
        state.get_item(name)?.ok_or_else(|| {
            pyo3::exceptions::PyKeyError::new_err(format!("PlanSamples state without `{name}`"))
        })
    };
    let codes: Vec<u8> = get("rejection")?.call_method0("tolist")?.extract()?;
    let n = codes.len();
    let column = |name: &str| {
        float_input(
            py,
            &get(name)?,
            &Expected {
                name,
                dims: vec![("n", Some(n))],
            },
        )
    };
    let values = get("values")?;
    let d = crate::arrays::shape(py, &values)?
        .get(1)
        .copied()
        .unwrap_or(0);
    let values = float_input(
        py,
        &values,
        &Expected {
            name: "values",
            dims: vec![("n", Some(n)), ("d", Some(d))],
        },
    )?;
    let columns = [
        column("margin")?,
        column("finger_margin")?,
        column("epsilon")?,
        column("sigma_min")?,
    ];
    let mut rejections = Vec::with_capacity(n);
    for c in codes {
        rejections.push(match c {
            0 => None,
            c => Some(*Rejection::ALL.get(usize::from(c) - 1).ok_or_else(|| {
                pyo3::exceptions::PyValueError::new_err(format!(
                    "rejection code {c} is not one of 0..=7"
                ))
            })?),
        });
    }
    let metrics = (0..n)
        .map(|i| Metrics {
            margin: columns[0][i],
            finger_margin: columns[1][i],
            epsilon: columns[2][i],
            sigma_min: columns[3][i],
        })
        .collect();
    Ok(PyPlanSamples {
        samples: PlanSamples {
            first: get("start")?.extract()?,
            values,
            rejections,
            metrics,
        },
        dims: d,
    })
}

/// A NumPy array made read-only (`PlanResult`'s arrays are the plan's, shared by every
/// access and pickled as they are).
fn read_only(array: Bound<'_, PyAny>) -> PyResult<PyObject> {
    let kwargs = PyDict::new(array.py());
    kwargs.set_item("write", false)?;
    array.call_method("setflags", (), Some(&kwargs))?;
    Ok(array.unbind())
}

/// One of the best grasps of a plan (`PlanResult.top[i]`).
#[pyclass(module = "graspstab", name = "PlannedGrasp", frozen)]
pub struct PyPlannedGrasp {
    rank: usize,
    planned: PlannedGrasp,
    keys: Vec<String>,
    gain: f64,
    grasp: PyGrasp,
}

#[pymethods]
impl PyPlannedGrasp {
    /// 1 for the best.
    #[getter]
    fn rank(&self) -> usize {
        self.rank
    }

    /// The index of the candidate it was refined from (a row of `PlanResult.values`).
    #[getter]
    fn sample(&self) -> usize {
        self.planned.sample
    }

    /// Every parameter's value by key (fixed ones included; rad, N), after refinement.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (key, value) in self.keys.iter().zip(&self.planned.values) {
            d.set_item(key, value)?;
        }
        Ok(d)
    }

    /// Its metrics after refinement: `margin` (N/m), `finger_margin`, `epsilon` (N),
    /// `sigma_min` (N).
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.planned.metrics)
    }

    /// The metrics of the sampled candidate, before refinement.
    #[getter]
    fn sampled<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.planned.sampled)
    }

    /// What the refinement gained in the ranking metric (refined minus sampled).
    #[getter]
    fn gain(&self) -> f64 {
        self.gain
    }

    /// The candidate evaluations the refinement made (0 without refinement).
    #[getter]
    fn evaluations(&self) -> usize {
        self.planned.evaluations
    }

    /// Whether the refinement converged: its step fell below 1e-6 of the ranges' widths
    /// (a local optimum to that precision) within its budget (`refine`); False without
    /// refinement (`refine=0`).
    #[getter]
    fn converged(&self) -> bool {
        self.planned.converged
    }

    /// The searched parameters at a bound of their range (within 0.1 % of its width):
    /// dicts `{"key", "bound": "low" | "high", "value"}` (rad, N). A grasp at a bound may
    /// be bettered outside the range.
    #[getter]
    fn at_bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for b in &self.planned.at_bounds {
            let d = PyDict::new(py);
            d.set_item("key", &self.keys[b.param])?;
            d.set_item("bound", b.bound.as_str())?;
            d.set_item("value", self.planned.values[b.param])?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The fragile contacts: κ_o·L above 10 (κ_o the object's curvature at the contact,
    /// L the plan's length): dicts `{"finger", "object_curvature" (1/m),
    /// "curvature_length"}`, the finger by name.
    #[getter]
    fn fragile<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for f in &self.planned.fragile {
            let d = PyDict::new(py);
            d.set_item("finger", &self.planned.grasp.fingers[f.finger].name)?;
            d.set_item("object_curvature", f.object_curvature)?;
            d.set_item("curvature_length", f.curvature_length)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The grasp, explicit: the fingers at their placed joint positions, the balancing
    /// forces as `contact.force`, `length` = the plan's L (the file `graspstab plan --out`
    /// writes as `rank-K.toml`); its `evaluate()` reproduces `metrics["margin"]`.
    #[getter]
    fn grasp(&self) -> PyGrasp {
        self.grasp.clone()
    }

    /// Its analysis, with the placement record of each placed finger.
    #[getter]
    fn analysis(&self) -> PyAnalysis {
        PyAnalysis::new(
            self.planned.grasp.clone(),
            self.planned.analysis.clone(),
            None,
            Terms::Full,
        )
        .with_placements(&self.planned.placements)
    }

    /// Per finger its placement record (a dict as `Grasp.placements` gives), None for a
    /// finger that is not placed.
    #[getter]
    fn placements(&self, py: Python<'_>) -> PyResult<Vec<Option<PyObject>>> {
        placement_dicts(py, &self.planned.placements)
    }

    fn __repr__(&self) -> String {
        let m = &self.planned.metrics;
        format!(
            "PlannedGrasp(rank={}, sample={}, margin={:.6e}, epsilon={:.6e}, sigma_min={:.6e})",
            self.rank, self.planned.sample, m.margin, m.epsilon, m.sigma_min
        )
    }
}

/// The outcome of a plan (`graspstab.plan`): the whole landscape of candidates as NumPy
/// arrays (N candidates, d searched parameters) and the best grasps.
///
/// `values` (N, d) float64, columns `keys` (rad, N); `rejection` (N,) uint8, 0 for a
/// stable grasp and i + 1 for reason `REJECTIONS[i]` (`rejected(code)` is one reason as a
/// bool array, `stable` the accepted ones); `margin`, `finger_margin`, `epsilon`,
/// `sigma_min` (N,) float64, NaN for rejected candidates; `counts` the candidates
/// rejected for each reason of `REJECTIONS`; `top` the best grasps, best first
/// (`PlannedGrasp`). The arrays are read-only (copy them to change them). `to_dict()` is
/// the JSON of `graspstab plan` with the same options.
#[pyclass(module = "graspstab", name = "PlanResult", frozen)]
pub struct PyPlanResult {
    built: Arc<Built>,
    /// The result without its values and metrics (moved into the arrays).
    result: PlanResult,
    /// (N, d) values.
    #[pyo3(get)]
    values: PyObject,
    /// (N,) uint8 rejection codes: 0 accepted, i + 1 for `REJECTIONS[i]`.
    #[pyo3(get)]
    rejection: PyObject,
    /// (N,) float64 stability margin (N/m), NaN for rejected candidates.
    #[pyo3(get)]
    margin: PyObject,
    /// (N,) float64 smallest finger stability-condition margin, NaN if rejected.
    #[pyo3(get)]
    finger_margin: PyObject,
    /// (N,) float64 Ferrari-Canny ε (N), NaN if rejected.
    #[pyo3(get)]
    epsilon: PyObject,
    /// (N,) float64 σ_min of the grasp matrix (N), NaN if rejected.
    #[pyo3(get)]
    sigma_min: PyObject,
    top: Vec<Py<PyPlannedGrasp>>,
}

impl PyPlanResult {
    fn new(py: Python<'_>, built: Arc<Built>, mut result: PlanResult) -> PyResult<Self> {
        let n = result.candidates;
        let d = result.dims.len();
        let values = read_only(array(py, std::mem::take(&mut result.values), &[n, d])?)?;
        let [margin, finger_margin, epsilon, sigma_min] = METRICS.map(|(_, of)| {
            let column: Vec<f64> = result.metrics.iter().map(of).collect();
            column
        });
        result.metrics = Vec::new();
        let rejection = read_only(array(py, rejection_codes(&result.rejections), &[n])?)?;
        let rank = built.args.rank;
        let keys: Vec<String> = built
            .planner
            .params()
            .iter()
            .map(|p| p.kind.key())
            .collect();
        let mut top = Vec::with_capacity(result.top.len());
        for (i, g) in result.top.iter().enumerate() {
            let text = grasp_to_toml(&g.grasp, ForcesMode::Explicit);
            let origin = format!("<plan rank {}>", i + 1);
            let file = file::parse_str(&text, &origin).map_err(|e| file_error(py, &e))?;
            top.push(Py::new(
                py,
                PyPlannedGrasp {
                    rank: i + 1,
                    planned: g.clone(),
                    keys: keys.clone(),
                    gain: rank.value(&g.metrics) - rank.value(&g.sampled),
                    grasp: PyGrasp {
                        file,
                        has_source: false,
                    },
                },
            )?);
        }
        Ok(PyPlanResult {
            built,
            result,
            values,
            rejection,
            margin: read_only(array(py, margin, &[n])?)?,
            finger_margin: read_only(array(py, finger_margin, &[n])?)?,
            epsilon: read_only(array(py, epsilon, &[n])?)?,
            sigma_min: read_only(array(py, sigma_min, &[n])?)?,
            top,
        })
    }

    fn report(&self) -> PlanReport {
        PlanReport::new(&self.built.name, &self.built.planner, &self.result)
    }
}

#[pymethods]
impl PyPlanResult {
    /// The number of candidates N.
    #[getter]
    fn candidates(&self) -> usize {
        self.result.candidates
    }

    /// The number of stable candidates.
    #[getter]
    fn accepted(&self) -> usize {
        self.result.accepted()
    }

    fn __len__(&self) -> usize {
        self.result.candidates
    }

    /// How the candidates were drawn: `{"kind": "single" | "grid" | "kronecker",
    /// "per_axis": grid points per dimension or None, "seed": the sequence's seed or None}`.
    #[getter]
    fn sampling<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        sampling_dict(py, &self.built.planner)
    }

    /// The length L (m) of every margin, ε and σ_min.
    #[getter]
    fn length(&self) -> f64 {
        self.result.length
    }

    /// The metric that ranks the candidates: `margin`, `finger_margin`, `epsilon` or
    /// `sigma_min`.
    #[getter]
    fn rank(&self) -> &'static str {
        self.built.args.rank.as_str()
    }

    /// μ of the linearised friction cones of ε at rolling contacts without `friction`.
    #[getter]
    fn mu(&self) -> f64 {
        self.built.args.mu
    }

    /// The searched parameters' keys, one per column of `values` (rad, N).
    #[getter]
    fn keys(&self) -> Vec<String> {
        dim_keys(&self.built.planner)
    }

    /// The searched parameters: dicts with `key`, `low` and `high` (rad, N).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        parameters_list(py, &self.built.planner)
    }

    /// (N,) bool: the stable candidates (`rejection == 0`).
    #[getter]
    fn stable<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let ok: Vec<bool> = self.result.rejections.iter().map(Option::is_none).collect();
        array(py, ok, &[self.result.candidates])
    }

    /// (N,) bool: the candidates rejected for `code` (one of `REJECTIONS`, e.g.
    /// `"unreachable"`). An unknown code raises `ValueError` listing the codes.
    fn rejected<'py>(&self, py: Python<'py>, code: &str) -> PyResult<Bound<'py, PyAny>> {
        let reason = rejection_of(code)?;
        let mask: Vec<bool> = self
            .result
            .rejections
            .iter()
            .map(|r| *r == Some(reason))
            .collect();
        array(py, mask, &[self.result.candidates])
    }

    /// `{code: candidates}` for each of the seven codes of `REJECTIONS`.
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for r in Rejection::ALL {
            d.set_item(r.code(), self.result.count(r))?;
        }
        Ok(d)
    }

    /// The best grasps, best first.
    #[getter]
    fn top(&self, py: Python<'_>) -> Vec<Py<PyPlannedGrasp>> {
        self.top.iter().map(|g| g.clone_ref(py)).collect()
    }

    /// The content of the JSON of `graspstab plan` (with the same options) as Python
    /// dicts, lists, numbers and strings.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value = serde_json::to_value(self.report())
            .map_err(|e| PyRuntimeError::new_err(format!("cannot serialise the plan: {e}")))?;
        json_to_py(py, &value, false)
    }

    /// The JSON text of `graspstab plan` for this plan.
    #[pyo3(signature = (pretty = false))]
    fn to_json(&self, pretty: bool) -> PyResult<String> {
        let r = self.report();
        let s = if pretty {
            serde_json::to_string_pretty(&r)
        } else {
            serde_json::to_string(&r)
        };
        s.map_err(|e| PyRuntimeError::new_err(format!("cannot serialise the plan: {e}")))
    }

    /// Pickling: the plan's inputs and its landscape; loading builds the planner again
    /// and ranks and refines the landscape again (`Planner.finish`), with the same result.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let samples = PyDict::new(py);
        samples.set_item("start", 0)?;
        for name in landscape_names() {
            samples.set_item(name, slf.getattr(name)?)?;
        }
        let restore = py
            .import("graspstab._graspstab")?
            .getattr("_plan_result_from_state")?;
        let args = PyTuple::new(py, [this.built.state(py)?, samples])?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let best = self
            .result
            .top
            .first()
            .map(|g| {
                format!(
                    ", best {}={:.6e}",
                    self.rank(),
                    self.built.args.rank.value(&g.metrics)
                )
            })
            .unwrap_or_default();
        format!(
            "PlanResult({:?}, candidates={}, accepted={}, sampling={:?}{best})",
            self.built.name,
            self.result.candidates,
            self.result.accepted(),
            self.result.sampling.as_str()
        )
    }
}

/// Loads a pickled [`PyPlanResult`]: the planner from its inputs, the landscape finished.
#[pyfunction]
pub(crate) fn _plan_result_from_state(
    py: Python<'_>,
    plan: &Bound<'_, PyDict>,
    samples: &Bound<'_, PyDict>,
) -> PyResult<PyPlanResult> {
    let planner = _planner_from_state(py, plan)?;
    let part = Py::new(py, _plan_samples_from_state(py, samples)?)?;
    planner.finish(py, vec![part.borrow(py)])
}

/// Searches where to put the fingers: samples the placements and grips of a grasp's
/// search space, keeps the stable grasps, ranks them and refines the best (the planner of
/// `graspstab plan`, on all cores, without the GIL).
///
/// grasp: a `Grasp` whose object has a shape and whose fingers are placed on its outline
///     (`[finger.place]` or `Grasp.place`), or the path (str or os.PathLike) of a plan
///     file (a grasp file with ranges, as `graspstab plan` reads).
/// ranges: a mapping of keys to `(low, high)` (searched) or a number (fixed), adding to
///     or replacing the file's: `finger[k].place.at.angle` / `at.angle_deg` / `at.s`,
///     `finger[k].place.tip_angle` / `tip_angle_deg` (k from 1; `_deg` in degrees),
///     `forces.grip` (N). A position key replaces the finger's position, whichever key
///     the file used.
/// samples: the most candidates (a grid takes the largest n**d not above it); top: how
///     many of the best to return; seed: the Kronecker sequence's seed; length: the
///     length L (m) of the margins, ε and σ_min (default: the grasp's `length`, else R of
///     the shape); mu: μ of rolling contacts without `friction` (default 0.5,
///     `graspstab.DEFAULT_FRICTION`): candidates outside its cone are rejected
///     (`outside_friction_cone`), and ε's cones use it; rank: `"margin"`,
///     `"finger_margin"`, `"epsilon"` or `"sigma_min"`; refine: the evaluations of each
///     refinement, which stops earlier once converged (0: none); distinct: the top
///     grasps are at least this far apart (a fraction of each searched range's width,
///     the distance the largest |difference| / width over the searched keys); sampling: `"auto"` (a grid up to two dimensions, else the
///     Kronecker sequence), `"grid"` or `"kronecker"`.
///
/// Returns a `PlanResult`. Raises `GraspError` (a `ValueError`, with `key`) for a bad
/// key, range or option value (`samples`, `top`, `seed`, `mu`, `length`, ...), a grasp
/// without a shape or a file that cannot be read; `TypeError` for values of the wrong
/// type; `ValueError` for an unknown `rank` or `sampling`.
#[pyfunction]
#[pyo3(
    signature = (grasp, ranges = None, *, samples = None, top = None, seed = None, length = None, mu = graspstab_core::model::DEFAULT_FRICTION, rank = "margin", refine = None, distinct = 0.05, sampling = "auto"),
    text_signature = "(grasp, ranges=None, *, samples=4096, top=5, seed=0, length=None, mu=0.5, rank='margin', refine=1000, distinct=0.05, sampling='auto')"
)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan(
    py: Python<'_>,
    grasp: &Bound<'_, PyAny>,
    ranges: Option<&Bound<'_, PyAny>>,
    samples: Option<&Bound<'_, PyAny>>,
    top: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    length: Option<f64>,
    mu: f64,
    rank: &str,
    refine: Option<&Bound<'_, PyAny>>,
    distinct: f64,
    sampling: &str,
) -> PyResult<PyPlanResult> {
    let planner = PyPlanner::new(
        py, grasp, ranges, samples, top, seed, length, mu, rank, refine, distinct, sampling,
    )?;
    planner.run(py)
}
