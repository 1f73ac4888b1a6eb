//! `graspstab.evaluate_batch` and `graspstab.sweep`: many evaluations of one grasp with
//! rows of changed values, on all cores with the GIL released, stacked into arrays.
//!
//! `evaluate_batch` is [`graspstab_core::batch::evaluate_batch_into_slices`] (into fresh
//! arrays, or with `out=` into those of an earlier result). `sweep` (any file key,
//! set by [`GraspFile::set`]) and a batch with per-row contact forces (not an input of the
//! core's batch) run here the same way: the rows are cut into chunks; each chunk (one
//! rayon task) owns a copy of the grasp and an [`Evaluator`], writes the row's values into
//! its copy, re-solves the balance forces ([`graspstab_core::forces::balance`]) and
//! evaluates. Results are in row order.

use graspstab_core::analysis::{Evaluator, GraspAnalysis, Options, ReasonCodes};
use graspstab_core::batch::{BatchInputs, BatchSlices};
use graspstab_core::file::{FileError, ForcesMode, GraspFile};
use numpy::{Element, PyArrayDyn, PyArrayMethods, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rayon::prelude::*;

use crate::arrays::{array, float_array, float_input, leading_len, ndim, Expected};
use crate::errors::{bad_option, file_error, key_error};
use crate::grasp::PyGrasp;

/// Rows per rayon task: large enough to amortise the grasp copy, small enough to balance.
const CHUNK_ROWS: usize = 512;

/// The stacked results, flat in row-major order.
struct Outputs {
    stiffness: Vec<f64>,
    wrench: Vec<f64>,
    eigenvalues: Vec<f64>,
    eigenvectors: Vec<f64>,
    stable: Vec<bool>,
    equilibrium: Vec<bool>,
    reason_flags: Vec<u8>,
    ok: Vec<bool>,
    joint_torques: Vec<f64>,
    condition_min_eigenvalue: Vec<f64>,
    forces: Vec<f64>,
}

/// One chunk's rows of every output, the first being row `first_row` of the batch.
struct OutChunk<'a> {
    first_row: usize,
    rows: OutViews<'a>,
}

/// Sizes of one row: fingers and the largest joint count (shorter fingers are padded).
#[derive(Clone, Copy, PartialEq)]
struct Dims {
    fingers: usize,
    joints: usize,
}

impl Dims {
    fn of(g: &graspstab_core::model::Grasp) -> Self {
        Dims {
            fingers: g.fingers.len(),
            joints: g.fingers.iter().map(|f| f.joints.len()).max().unwrap_or(0),
        }
    }
}

impl Outputs {
    /// Zeroed buffers (fresh zero pages, not written until used): every row is then
    /// written, by [`OutChunk::write`] or [`OutChunk::fail`].
    fn new(rows: usize, d: Dims) -> Self {
        let zeros = |k: usize| fresh(rows * k);
        Outputs {
            stiffness: zeros(9),
            wrench: zeros(3),
            eigenvalues: zeros(3),
            eigenvectors: zeros(9),
            stable: vec![false; rows],
            equilibrium: vec![false; rows],
            reason_flags: vec![0; rows],
            ok: vec![false; rows],
            joint_torques: zeros(d.fingers * d.joints),
            condition_min_eigenvalue: zeros(d.fingers),
            forces: zeros(d.fingers * 2),
        }
    }

    /// Every buffer, borrowed.
    fn views(&mut self) -> OutViews<'_> {
        OutViews {
            slices: BatchSlices {
                stiffness: &mut self.stiffness,
                wrench: &mut self.wrench,
                eigenvalues: &mut self.eigenvalues,
                eigenvectors: &mut self.eigenvectors,
                stable: &mut self.stable,
                equilibrium: &mut self.equilibrium,
                reasons: &mut self.reason_flags,
                joint_torques: &mut self.joint_torques,
                finger_condition_min: &mut self.condition_min_eigenvalue,
                forces: &mut self.forces,
            },
            ok: &mut self.ok,
        }
    }
}

/// `len` zeros, in memory the kernel may back with 2 MB pages where it supports them
/// (Linux's transparent huge pages in `madvise` mode): the arrays of a batch of 10⁶ rows
/// are ~300 MB, fresh per call (NumPy owns them after), and faulting them in 4 kB pages
/// took about a third of the call's time (issue "Speed, second round",
/// docs/performance.md). Only a hint: where it is refused nothing changes.
fn fresh(len: usize) -> Vec<f64> {
    // Zeroed by calloc: a large block is fresh pages from mmap, not yet touched.
    let v = vec![0.0; len];
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let bytes = len * std::mem::size_of::<f64>();
        if bytes >= 2 * HUGE {
            let start = v.as_ptr() as usize;
            let first = start.next_multiple_of(HUGE);
            let end = (start + bytes) / HUGE * HUGE;
            if end > first {
                // SAFETY: [first, end) lies inside `v`'s allocation; MADV_HUGEPAGE only
                // changes how the kernel backs those pages, never their contents.
                unsafe {
                    libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
                }
            }
        }
    }
    v
}

/// The outputs as flat row-major slices: of fresh [`Outputs`], or of the arrays of an
/// earlier `BatchResult` given as `out=` (see [`OutArrays`]). The core's slices (its
/// `reasons` are `reason_flags`, its `finger_condition_min` `condition_min_eigenvalue`),
/// and `ok`.
struct OutViews<'a> {
    slices: BatchSlices<'a>,
    ok: &'a mut [bool],
}

impl<'a> OutViews<'a> {
    fn chunks(self, d: Dims) -> Vec<OutChunk<'a>> {
        let c = CHUNK_ROWS;
        let (f, j) = (d.fingers, d.joints);
        let v = self.slices;
        let mut s = v.stiffness.chunks_mut(9 * c);
        let mut w = v.wrench.chunks_mut(3 * c);
        let mut ev = v.eigenvalues.chunks_mut(3 * c);
        let mut evec = v.eigenvectors.chunks_mut(9 * c);
        let mut st = v.stable.chunks_mut(c);
        let mut eq = v.equilibrium.chunks_mut(c);
        let mut rf = v.reasons.chunks_mut(c);
        let mut ok = self.ok.chunks_mut(c);
        let mut jt = v.joint_torques.chunks_mut((f * j).max(1) * c);
        let mut cm = v.finger_condition_min.chunks_mut(f.max(1) * c);
        let mut fo = v.forces.chunks_mut(2 * f.max(1) * c);
        let mut out = Vec::new();
        let mut first_row = 0;
        while let (Some(stiffness), Some(stable)) = (s.next(), st.next()) {
            let rows = stable.len();
            let slices = BatchSlices {
                stiffness,
                wrench: w.next().unwrap_or_default(),
                eigenvalues: ev.next().unwrap_or_default(),
                eigenvectors: evec.next().unwrap_or_default(),
                stable,
                equilibrium: eq.next().unwrap_or_default(),
                reasons: rf.next().unwrap_or_default(),
                joint_torques: jt.next().unwrap_or_default(),
                finger_condition_min: cm.next().unwrap_or_default(),
                forces: fo.next().unwrap_or_default(),
            };
            out.push(OutChunk {
                first_row,
                rows: OutViews {
                    slices,
                    ok: ok.next().unwrap_or_default(),
                },
            });
            first_row += rows;
        }
        out
    }
}

impl OutChunk<'_> {
    /// Writes the analysis of local row `r`.
    fn write(&mut self, r: usize, a: &GraspAnalysis, d: Dims) {
        let (v, ok) = (&mut self.rows.slices, &mut self.rows.ok);
        for i in 0..9 {
            v.stiffness[9 * r + i] = a.stiffness[(i / 3, i % 3)];
            v.eigenvectors[9 * r + i] = a.eigenvectors[(i / 3, i % 3)];
        }
        for i in 0..3 {
            v.wrench[3 * r + i] = a.wrench[i];
            v.eigenvalues[3 * r + i] = a.eigenvalues[i];
        }
        v.stable[r] = a.stable();
        v.equilibrium[r] = a.equilibrium;
        v.reasons[r] = a.reason_codes().bits();
        ok[r] = true;
        for (k, fa) in a.fingers.iter().enumerate() {
            let row_f = r * d.fingers + k;
            let torques = &mut v.joint_torques[row_f * d.joints..(row_f + 1) * d.joints];
            for (l, out) in torques.iter_mut().enumerate() {
                // Fingers with fewer joints than the longest are padded with NaN.
                *out = fa.joint_torques.get(l).copied().unwrap_or(f64::NAN);
            }
            v.finger_condition_min[row_f] = fa.condition.min_eigenvalue();
            v.forces[2 * row_f..2 * row_f + 2].copy_from_slice(fa.force.as_slice());
        }
    }

    /// Marks local row `r` as not evaluated: NaN in every number, false in every flag.
    fn fail(&mut self, r: usize, d: Dims) {
        let (v, ok) = (&mut self.rows.slices, &mut self.rows.ok);
        let nan = |s: &mut [f64], per_row: usize| s[r * per_row..(r + 1) * per_row].fill(f64::NAN);
        nan(v.stiffness, 9);
        nan(v.eigenvectors, 9);
        nan(v.wrench, 3);
        nan(v.eigenvalues, 3);
        nan(v.joint_torques, d.fingers * d.joints);
        nan(v.finger_condition_min, d.fingers);
        nan(v.forces, 2 * d.fingers);
        v.stable[r] = false;
        v.equilibrium[r] = false;
        v.reasons[r] = 0;
        ok[r] = false;
    }
}

/// Evaluates `rows` rows: `prepare(work, row)` turns the chunk's copy of the file into
/// that row's grasp. Returns the outputs and the failing rows with their errors.
fn run<P>(
    base: &GraspFile,
    rows: usize,
    options: &Options,
    prepare: P,
) -> (Outputs, Vec<(usize, FileError)>)
where
    P: Fn(&mut GraspFile, usize) -> Result<(), FileError> + Sync,
{
    let d = Dims::of(&base.grasp);
    let mut out = Outputs::new(rows, d);
    let errors = run_into(base, options, out.views(), prepare);
    (out, errors)
}

/// [`run`] into `views`, which hold the rows to evaluate.
fn run_into<P>(
    base: &GraspFile,
    options: &Options,
    views: OutViews<'_>,
    prepare: P,
) -> Vec<(usize, FileError)>
where
    P: Fn(&mut GraspFile, usize) -> Result<(), FileError> + Sync,
{
    let d = Dims::of(&base.grasp);
    views
        .chunks(d)
        .into_par_iter()
        .flat_map_iter(|mut chunk| {
            let mut work = base.clone();
            let mut ev = Evaluator::new(*options);
            let mut errors = Vec::new();
            for r in 0..chunk.rows.ok.len() {
                let row = chunk.first_row + r;
                let result = prepare(&mut work, row)
                    .and_then(|()| ev.evaluate(&work.grasp).map_err(|e| base.locate(&e)));
                match result {
                    Ok(a) => chunk.write(r, a, d),
                    Err(e) => {
                        chunk.fail(r, d);
                        errors.push((row, e));
                    }
                }
            }
            errors
        })
        .collect()
}

/// Stacked results of `evaluate_batch` / `sweep`: row i is the grasp of input row i.
///
/// Arrays (N = rows, F = fingers, J = the largest joint count; frames as in `Analysis`):
/// `stiffness` (N, 3, 3) H in Σ_bo; `wrench` (N, 3) G; `eigenvalues` (N, 3) ascending;
/// `eigenvectors` (N, 3, 3) with eigenvectors as COLUMNS (`eigenvectors[i, :, j]` belongs
/// to `eigenvalues[i, j]`); `stable`, `ok` (N,) bool; `joint_torques` (N, F, J) τ_s
/// (fingers with fewer joints padded with NaN); `condition_min_eigenvalue` (N, F) the
/// smallest eigenvalue of each finger's stability condition; `forces` (N, F, 2) each
/// finger's contact force Lfk f in its contact frame (as given, or as re-balanced). These
/// are the outputs of the core's batch (`graspstab_core::batch`). `equilibrium` (N,) bool
/// says G = 0 within the tolerance; `reason_flags` (N,) uint8 holds the kinds of reason
/// each row's verdict gives, bit i for `REASONS[i]` (0 when stable); `reason(code)` is
/// one of them as a bool array, `reason_counts()` counts them all. Rows that could not be
/// evaluated (`on_error="mask"`) have `ok = False`, NaN in the float arrays, False and 0
/// in the flags, and are listed in `errors` as `(row, key, reason)`. `sweep` adds `key`
/// and `parameter` (N,). For the numbers behind a row's reasons, evaluate its grasp.
#[pyclass(module = "graspstab", name = "BatchResult", frozen)]
pub struct PyBatchResult {
    /// (N, 3, 3) H (eq 40) in Σ_bo.
    #[pyo3(get)]
    stiffness: PyObject,
    /// (N, 3) G (eq 40) in Σ_bo: N, N, N·m.
    #[pyo3(get)]
    wrench: PyObject,
    /// (N, 3) eigenvalues of H, ascending.
    #[pyo3(get)]
    eigenvalues: PyObject,
    /// (N, 3, 3) unit eigenvectors as columns: `eigenvectors[i, :, j]` belongs to `eigenvalues[i, j]`.
    #[pyo3(get)]
    eigenvectors: PyObject,
    /// (N,) bool: the verdict of each row.
    #[pyo3(get)]
    stable: PyObject,
    /// (N,) bool: G = 0 within the relative tolerance (1e-9), as `Analysis.equilibrium`.
    #[pyo3(get)]
    equilibrium: PyObject,
    /// (N,) uint8: bit i set when the row's verdict gives reason `REASONS[i]`
    /// (`not_in_equilibrium`, `non_positive_eigenvalue`, `finger_condition_fails`,
    /// `finger_pulls`); 0 for a stable row and for a row that failed.
    #[pyo3(get)]
    reason_flags: PyObject,
    /// (N,) bool: the row was evaluated (False: see `errors`).
    #[pyo3(get)]
    ok: PyObject,
    /// (N, F, J) τ_s (eq 41); fingers with fewer joints padded with NaN.
    #[pyo3(get)]
    joint_torques: PyObject,
    /// (N, F) smallest eigenvalue of each finger's stability condition.
    #[pyo3(get)]
    condition_min_eigenvalue: PyObject,
    /// (N, F, 2) Lfk f, each finger's contact force in its contact frame Σ_fk (N): as
    /// given, or as re-balanced in balance mode.
    #[pyo3(get)]
    forces: PyObject,
    /// `(row, key, reason)` of every row that could not be evaluated.
    #[pyo3(get)]
    errors: PyObject,
    /// The swept key (`sweep`), else None.
    #[pyo3(get)]
    key: Option<String>,
    /// (N,) the swept values (`sweep`), else None.
    #[pyo3(get)]
    parameter: PyObject,
    rows: usize,
}

const FIELDS: [&str; 11] = [
    "stiffness",
    "wrench",
    "eigenvalues",
    "eigenvectors",
    "stable",
    "equilibrium",
    "reason_flags",
    "ok",
    "joint_torques",
    "condition_min_eigenvalue",
    "forces",
];

#[pymethods]
impl PyBatchResult {
    fn __len__(&self) -> usize {
        self.rows
    }

    /// (N,) bool: the rows whose verdict gives reason `code` (one of `REASONS`, the codes
    /// of `Analysis.reasons`), e.g. `r.reason("finger_pulls")`. An unknown code raises
    /// `ValueError` listing the codes.
    fn reason<'py>(&self, py: Python<'py>, code: &str) -> PyResult<Bound<'py, PyAny>> {
        let flag = reason_flag(code)?;
        let flags = self.reason_flags.bind(py);
        flags
            .call_method1("__and__", (flag.bits(),))?
            .call_method1("astype", ("bool",))
    }

    /// `{code: rows}` for every code of `REASONS`: how many rows give each reason (a row
    /// may give several).
    fn reason_counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        for code in ReasonCodes::CODES {
            let rows: usize = self.reason(py, code)?.call_method0("sum")?.extract()?;
            d.set_item(code, rows)?;
        }
        Ok(d)
    }

    /// The arrays by name (plus `parameter` for a sweep), e.g. for `pandas` or `numpy.savez`.
    fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(slf.py());
        for name in FIELDS {
            d.set_item(name, slf.getattr(name)?)?;
        }
        if slf.get().key.is_some() {
            d.set_item("parameter", slf.getattr("parameter")?)?;
        }
        Ok(d)
    }

    /// Pickling (the results of Dask tasks, say): the arrays, errors, sweep key and
    /// parameter as they are, in a dict.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let py = slf.py();
        let b = slf.get();
        let state = Self::to_dict(slf)?;
        state.set_item("parameter", b.parameter.bind(py))?;
        state.set_item("errors", b.errors.bind(py))?;
        state.set_item("key", &b.key)?;
        state.set_item("rows", b.rows)?;
        let restore = py
            .import("graspstab._graspstab")?
            .getattr("_batch_result_from_state")?;
        let args = pyo3::types::PyTuple::new(py, [state])?;
        pyo3::types::PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let stable: usize = self.stable.bind(py).call_method0("sum")?.extract()?;
        let ok: usize = self.ok.bind(py).call_method0("sum")?.extract()?;
        let key = self
            .key
            .as_ref()
            .map(|k| format!(", key={k:?}"))
            .unwrap_or_default();
        Ok(format!(
            "BatchResult(rows={}{key}, evaluated={ok}, stable={stable})",
            self.rows
        ))
    }
}

/// Loads a pickled [`PyBatchResult`] from the dict of its `__reduce__`.
#[pyfunction]
pub(crate) fn _batch_result_from_state(
    state: &Bound<'_, pyo3::types::PyDict>,
) -> PyResult<PyBatchResult> {
    let get = |name: &str| -> PyResult<Bound<'_, PyAny>> {
        state.get_item(name)?.ok_or_else(|| {
            pyo3::exceptions::PyKeyError::new_err(format!("BatchResult state without `{name}`"))
        })
    };
    let array = |name: &str| get(name).map(Bound::unbind);
    Ok(PyBatchResult {
        stiffness: array("stiffness")?,
        wrench: array("wrench")?,
        eigenvalues: array("eigenvalues")?,
        eigenvectors: array("eigenvectors")?,
        stable: array("stable")?,
        equilibrium: array("equilibrium")?,
        reason_flags: array("reason_flags")?,
        ok: array("ok")?,
        joint_torques: array("joint_torques")?,
        condition_min_eigenvalue: array("condition_min_eigenvalue")?,
        forces: array("forces")?,
        errors: array("errors")?,
        key: get("key")?.extract()?,
        parameter: array("parameter")?,
        rows: get("rows")?.extract()?,
    })
}

/// The flag of a reason code, or a `ValueError` naming the codes.
fn reason_flag(code: &str) -> PyResult<ReasonCodes> {
    ReasonCodes::from_code(code).ok_or_else(|| bad_option("code", code, &ReasonCodes::CODES))
}

enum OnError {
    Raise,
    Mask,
}

fn on_error(s: &str) -> PyResult<OnError> {
    match s {
        "raise" => Ok(OnError::Raise),
        "mask" => Ok(OnError::Mask),
        other => Err(bad_option("on_error", other, &["raise", "mask"])),
    }
}

/// Packs the outputs into a `BatchResult` (or raises the first row's error).
fn finish(
    py: Python<'_>,
    grasp: &PyGrasp,
    rows: usize,
    (out, mut errors): (Outputs, Vec<(usize, FileError)>),
    policy: OnError,
    sweep: Option<(String, Vec<f64>)>,
) -> PyResult<PyBatchResult> {
    errors.sort_by_key(|(row, _)| *row);
    if let (OnError::Raise, Some((row, e))) = (&policy, errors.first()) {
        let mut e = e.clone();
        e.reason = format!("row {row}: {}", e.reason);
        return Err(grasp.error(py, e));
    }
    let g = &grasp.file.grasp;
    let f = g.fingers.len();
    let j = g.fingers.iter().map(|f| f.joints.len()).max().unwrap_or(0);
    let error_list = PyList::empty(py);
    for (row, e) in &errors {
        error_list.append((row, &e.key, &e.reason))?;
    }
    let (key, parameter) = match sweep {
        Some((key, values)) => (Some(key), array(py, values, &[rows])?.unbind()),
        None => (None, py.None()),
    };
    Ok(PyBatchResult {
        stiffness: array(py, out.stiffness, &[rows, 3, 3])?.unbind(),
        wrench: array(py, out.wrench, &[rows, 3])?.unbind(),
        eigenvalues: array(py, out.eigenvalues, &[rows, 3])?.unbind(),
        eigenvectors: array(py, out.eigenvectors, &[rows, 3, 3])?.unbind(),
        stable: array(py, out.stable, &[rows])?.unbind(),
        equilibrium: array(py, out.equilibrium, &[rows])?.unbind(),
        reason_flags: array(py, out.reason_flags, &[rows])?.unbind(),
        ok: array(py, out.ok, &[rows])?.unbind(),
        joint_torques: array(py, out.joint_torques, &[rows, f, j])?.unbind(),
        condition_min_eigenvalue: array(py, out.condition_min_eigenvalue, &[rows, f])?.unbind(),
        forces: array(py, out.forces, &[rows, f, 2])?.unbind(),
        errors: error_list.into_any().unbind(),
        key,
        parameter,
        rows,
    })
}

/// Link masses per row: one value for every link, or one per (finger, joint).
enum LinkMasses<'a> {
    All(&'a [f64]),
    PerLink(&'a [f64]),
}

/// The validated batch inputs, flat in C order.
struct Inputs<'a> {
    joint_positions: Option<&'a [f64]>,
    object_mass: Option<&'a [f64]>,
    link_masses: Option<LinkMasses<'a>>,
    grip: Option<&'a [f64]>,
    forces: Option<&'a [f64]>,
}

impl Inputs<'_> {
    /// Writes row `i` into `work` and re-solves the balance forces.
    /// Writes row `i` (explicit forces: nothing is re-balanced) into `work`.
    fn prepare_explicit(&self, work: &mut GraspFile, i: usize, joints: usize) {
        let g = &mut work.grasp;
        let f = g.fingers.len();
        if let Some(q) = &self.joint_positions {
            for (k, finger) in g.fingers.iter_mut().enumerate() {
                for (l, joint) in finger.joints.iter_mut().enumerate() {
                    joint.position = q[(i * f + k) * joints + l];
                }
            }
        }
        if let Some(m) = &self.object_mass {
            g.object.mass = m[i];
        }
        match &self.link_masses {
            Some(LinkMasses::All(m)) => g
                .fingers
                .iter_mut()
                .flat_map(|f| f.joints.iter_mut())
                .for_each(|j| j.mass = m[i]),
            Some(LinkMasses::PerLink(m)) => {
                for (k, finger) in g.fingers.iter_mut().enumerate() {
                    for (l, joint) in finger.joints.iter_mut().enumerate() {
                        joint.mass = m[(i * f + k) * joints + l];
                    }
                }
            }
            None => {}
        }
        if let Some(fs) = &self.forces {
            for (k, finger) in g.fingers.iter_mut().enumerate() {
                finger.contact.force.x = fs[2 * (i * f + k)];
                finger.contact.force.y = fs[2 * (i * f + k) + 1];
            }
        }
    }
}

/// Evaluates many variants of `grasp` at once, on all cores, without the GIL.
///
/// Row i of the batch is `grasp` with every given input replaced by its row i (any input
/// left as None keeps the grasp's value); in balance mode the contact forces of each row
/// are solved again. Equal, row by row, to setting the same values on a copy of the grasp
/// and calling `evaluate` (tested); C-contiguous float64 inputs are read in place, so the
/// time is that of the Rust evaluation plus the output arrays.
///
/// joint_positions: (N, F, J) joint positions q (rad, or m for prismatic joints); every
///     finger must have J joints.
/// object_mass: (N,) object mass m_o (kg).
/// link_masses: (N,) one mass for every link, or (N, F, J) per link (kg).
/// grip: (N,) squeezing force (N), only for `forces.mode = "balance"`.
/// forces: (N, F, 2) contact forces Lfk f (N), only for explicit forces.
/// terms: `"full"` or `"structural"`.
/// on_error: `"raise"` (default: a `GraspError` for the first failing row, naming the row
///     and the key) or `"mask"` (failing rows get `ok = False` and are listed in `errors`).
/// out: a `BatchResult` of an earlier `evaluate_batch` of the same grasp with as many
///     rows: its arrays are overwritten with this batch's rows, its `errors` list is
///     refilled, and it is returned. A batch repeated with new inputs then writes no new
///     memory (for 10**6 rows, about 300 MB less to allocate and fault in per call).
///     Arrays you hold from it change with it (copy them to keep them).
///
/// Returns a `BatchResult` (`out` when given). Wrong shapes raise `ValueError`, non-real
/// dtypes `TypeError`, both naming the expected shape.
#[pyfunction]
#[pyo3(signature = (grasp, *, joint_positions = None, object_mass = None, link_masses = None, grip = None, forces = None, terms = "full", on_error = "raise", out = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn evaluate_batch(
    py: Python<'_>,
    grasp: &PyGrasp,
    joint_positions: Option<&Bound<'_, PyAny>>,
    object_mass: Option<&Bound<'_, PyAny>>,
    link_masses: Option<&Bound<'_, PyAny>>,
    grip: Option<&Bound<'_, PyAny>>,
    forces: Option<&Bound<'_, PyAny>>,
    terms: &str,
    on_error: &str,
    out: Option<Bound<'_, PyBatchResult>>,
) -> PyResult<Py<PyBatchResult>> {
    let options = PyGrasp::options(terms)?;
    let policy = self::on_error(on_error)?;
    let base = &grasp.file;
    let g = &base.grasp;
    let f = g.fingers.len();
    let counts: Vec<usize> = g.fingers.iter().map(|f| f.joints.len()).collect();
    let j = counts.iter().copied().max().unwrap_or(0);
    let given = [
        ("joint_positions", joint_positions),
        ("object_mass", object_mass),
        ("link_masses", link_masses),
        ("grip", grip),
        ("forces", forces),
    ];
    let mut rows = None;
    for (name, a) in given.iter().filter_map(|(n, a)| a.map(|a| (*n, a))) {
        match leading_len(py, a)? {
            Some(len) => rows = rows.or(Some(len)),
            // A scalar or a non-array: let the input check say what was expected.
            None => {
                float_input(
                    py,
                    a,
                    &Expected {
                        name,
                        dims: vec![("N", None)],
                    },
                )?;
            }
        }
    }
    let Some(rows) = rows else {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "evaluate_batch: give at least one of joint_positions, object_mass, link_masses, grip, forces (each with N rows)",
        ));
    };
    let n = Some(rows);
    let per_joint = |name: &'static str| Expected {
        name,
        dims: vec![("N", n), ("fingers", Some(f)), ("joints", Some(j))],
    };
    let per_row = |name: &'static str| Expected {
        name,
        dims: vec![("N", n)],
    };
    let uniform = counts.iter().all(|&c| c == j);
    let need_uniform = |what: &str| {
        if uniform {
            Ok(())
        } else {
            Err(pyo3::exceptions::PyValueError::new_err(format!(
                "{what}: the fingers have different joint counts {counts:?}; a (N, fingers, joints) array needs equal counts"
            )))
        }
    };
    // The arrays are borrowed (no copy) when they are C-contiguous float64 already.
    let joint_positions = match joint_positions {
        Some(a) => {
            need_uniform("joint_positions")?;
            Some(float_array(py, a, &per_joint("joint_positions"))?)
        }
        None => None,
    };
    let link_masses = match link_masses {
        Some(a) if ndim(py, a)? == 1 => Some((true, float_array(py, a, &per_row("link_masses"))?)),
        Some(a) => {
            need_uniform("link_masses")?;
            Some((false, float_array(py, a, &per_joint("link_masses"))?))
        }
        None => None,
    };
    let object_mass = object_mass
        .map(|a| float_array(py, a, &per_row("object_mass")))
        .transpose()?;
    let balance_mode = matches!(base.forces, ForcesMode::Balance { .. });
    if grip.is_some() && !balance_mode {
        return Err(key_error(py, &base.origin, "forces.grip", "a grip applies only with forces.mode = \"balance\"; this grasp gives explicit forces (use `forces=`)"));
    }
    if forces.is_some() && balance_mode {
        return Err(key_error(py, &base.origin, "finger[*].contact.force", "the contact forces are solved in balance mode; change `grip` or `object_mass` instead of `forces=`"));
    }
    let grip = grip
        .map(|a| float_array(py, a, &per_row("grip")))
        .transpose()?;
    let forces = match forces {
        Some(a) => Some(float_array(
            py,
            a,
            &Expected {
                name: "forces",
                dims: vec![("N", n), ("fingers", Some(f)), ("xy", Some(2))],
            },
        )?),
        None => None,
    };
    let inputs = Inputs {
        joint_positions: joint_positions.as_ref().map(|a| a.as_slice()).transpose()?,
        object_mass: object_mass.as_ref().map(|a| a.as_slice()).transpose()?,
        link_masses: match &link_masses {
            Some((true, a)) => Some(LinkMasses::All(a.as_slice()?)),
            Some((false, a)) => Some(LinkMasses::PerLink(a.as_slice()?)),
            None => None,
        },
        grip: grip.as_ref().map(|a| a.as_slice()).transpose()?,
        forces: forces.as_ref().map(|a| a.as_slice()).transpose()?,
    };
    // Per-row contact forces (explicit mode only) are not an input of the core's batch:
    // each row is evaluated with the core's Evaluator here (same outputs).
    let explicit = |work: &mut GraspFile, i: usize| {
        inputs.prepare_explicit(work, i, j);
        Ok(())
    };
    if let Some(out) = out {
        let mut arrays = OutArrays::borrow(py, out.get(), rows, Dims::of(g))?;
        let views = arrays.views()?;
        let errors = if inputs.forces.is_some() {
            py.allow_threads(|| run_into(base, &options, views, explicit))
        } else {
            core_batch_into(py, base, &inputs, rows, &options, views)?
        };
        drop(arrays);
        refill_errors(py, grasp, &out, errors, policy)?;
        return Ok(out.unbind());
    }
    let result = if inputs.forces.is_some() {
        py.allow_threads(|| run(base, rows, &options, explicit))
    } else {
        core_batch(py, base, &inputs, rows, &options)?
    };
    Py::new(py, finish(py, grasp, rows, result, policy, None)?)
}

/// The `errors` of `out` (written in place by `evaluate_batch(..., out=out)`) replaced by
/// `errors`; then, with `on_error="raise"`, the first of them raised.
fn refill_errors(
    py: Python<'_>,
    grasp: &PyGrasp,
    out: &Bound<'_, PyBatchResult>,
    mut errors: Vec<(usize, FileError)>,
    policy: OnError,
) -> PyResult<()> {
    errors.sort_by_key(|(row, _)| *row);
    let list = out.get().errors.bind(py).downcast::<PyList>()?.clone();
    list.call_method0("clear")?;
    for (row, e) in &errors {
        list.append((row, &e.key, &e.reason))?;
    }
    match (policy, errors.into_iter().next()) {
        (OnError::Raise, Some((row, mut e))) => {
            e.reason = format!("row {row}: {}", e.reason);
            Err(grasp.error(py, e))
        }
        _ => Ok(()),
    }
}

/// Calls `f` with the core's batch inputs for `inputs`: one link mass for every link
/// spread over the links; in balance mode without `grip`, the file's grip on every row.
fn with_core_inputs<R>(
    base: &GraspFile,
    inputs: &Inputs<'_>,
    rows: usize,
    f: impl FnOnce(&BatchInputs<'_>) -> R,
) -> R {
    let total: usize = base.grasp.fingers.iter().map(|f| f.joints.len()).sum();
    let all_links: Option<Vec<f64>> = match inputs.link_masses {
        Some(LinkMasses::All(m)) => Some(
            m.iter()
                .flat_map(|&v| std::iter::repeat_n(v, total))
                .collect(),
        ),
        _ => None,
    };
    let file_grip: Option<Vec<f64>> = match (base.forces, inputs.grip) {
        (ForcesMode::Balance { grip }, None) => Some(vec![grip; rows]),
        _ => None,
    };
    f(&BatchInputs {
        joint_positions: inputs.joint_positions,
        object_mass: inputs.object_mass,
        link_masses: match inputs.link_masses {
            Some(LinkMasses::PerLink(m)) => Some(m),
            _ => all_links.as_deref(),
        },
        grip: inputs.grip.or(file_grip.as_deref()),
    })
}

/// The core lists each row's joint torques finger after finger (`counts` joints each);
/// `padded` has room for the longest finger's count per finger, NaN where a shorter one
/// has no joint.
fn pad_joint_torques(compact: &[f64], counts: &[usize], padded: &mut [f64]) {
    let joints = counts.iter().copied().max().unwrap_or(0);
    let total: usize = counts.iter().sum();
    padded.fill(f64::NAN);
    for (i, row) in compact.chunks_exact(total.max(1)).enumerate() {
        let mut from = 0;
        for (k, &c) in counts.iter().enumerate() {
            let to = (i * counts.len() + k) * joints;
            padded[to..to + c].copy_from_slice(&row[from..from + c]);
            from += c;
        }
    }
}

/// The batch by the core's [`graspstab_core::batch::evaluate_batch_into_slices`] into
/// fresh outputs, without the GIL. In balance mode every row is re-balanced (with the
/// file's grip unless `grip` is given), as `Grasp.set` does; explicit forces are kept.
/// (Not `evaluate_batch`: its per-row error slots and reason codes would be memory to
/// fill and convert, beside the arrays handed to NumPy.)
fn core_batch(
    py: Python<'_>,
    base: &GraspFile,
    inputs: &Inputs<'_>,
    rows: usize,
    options: &Options,
) -> PyResult<(Outputs, Vec<(usize, FileError)>)> {
    let mut out = Outputs::new(rows, Dims::of(&base.grasp));
    let errors = core_batch_into(py, base, inputs, rows, options, out.views())?;
    Ok((out, errors))
}

/// The core's batch into the arrays of `views`
/// ([`graspstab_core::batch::evaluate_batch_into_slices`]: no new output memory).
fn core_batch_into(
    py: Python<'_>,
    base: &GraspFile,
    inputs: &Inputs<'_>,
    rows: usize,
    options: &Options,
    views: OutViews<'_>,
) -> PyResult<Vec<(usize, FileError)>> {
    let g = &base.grasp;
    let counts: Vec<usize> = g.fingers.iter().map(|f| f.joints.len()).collect();
    let joints = counts.iter().copied().max().unwrap_or(0);
    let uniform = counts.iter().all(|&c| c == joints);
    let mut compact = if uniform {
        Vec::new()
    } else {
        vec![0.0; rows * counts.iter().sum::<usize>()]
    };
    let OutViews { slices, ok } = views;
    // Shorter fingers: the core writes the compact rows, padded into the array after.
    let target = slices.joint_torques;
    let (into_core, padded) = if uniform {
        (target, None)
    } else {
        (&mut compact[..], Some(target))
    };
    let slices = BatchSlices {
        joint_torques: into_core,
        ..slices
    };
    let failed = with_core_inputs(base, inputs, rows, |core_inputs| {
        py.allow_threads(|| {
            graspstab_core::batch::evaluate_batch_into_slices(g, core_inputs, options, slices)
        })
    })
    .map_err(|e| file_error(py, &base.locate(&e)))?;
    if let Some(joint_torques) = padded {
        pad_joint_torques(&compact, &counts, joint_torques);
    }
    ok.fill(true);
    for (row, _) in &failed {
        ok[*row] = false;
    }
    Ok(failed
        .into_iter()
        .map(|(row, e)| (row, base.locate(&e)))
        .collect())
}

/// The arrays of a `BatchResult` given as `out=`, borrowed for writing: each must have
/// its dtype, this batch's shape and be C-contiguous and writeable; rust-numpy's borrow
/// checking refuses arrays that overlap each other or an input of the call.
struct OutArrays<'py> {
    stiffness: PyReadwriteArrayDyn<'py, f64>,
    wrench: PyReadwriteArrayDyn<'py, f64>,
    eigenvalues: PyReadwriteArrayDyn<'py, f64>,
    eigenvectors: PyReadwriteArrayDyn<'py, f64>,
    stable: PyReadwriteArrayDyn<'py, bool>,
    equilibrium: PyReadwriteArrayDyn<'py, bool>,
    reason_flags: PyReadwriteArrayDyn<'py, u8>,
    ok: PyReadwriteArrayDyn<'py, bool>,
    joint_torques: PyReadwriteArrayDyn<'py, f64>,
    condition_min_eigenvalue: PyReadwriteArrayDyn<'py, f64>,
    forces: PyReadwriteArrayDyn<'py, f64>,
}

/// `out.NAME` as a writeable array of `shape`.
fn writeable<'py, T: Element>(
    py: Python<'py>,
    array: &PyObject,
    name: &str,
    shape: &[usize],
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    let bound = array.bind(py);
    let typed = bound.downcast::<PyArrayDyn<T>>().map_err(|_| {
        PyTypeError::new_err(format!(
            "out.{name} is not a NumPy array of the dtype evaluate_batch writes"
        ))
    })?;
    if typed.shape() != shape {
        // As NumPy writes shapes: (8, 3, 3), (8,).
        let tuple = |s: &[usize]| match s {
            [n] => format!("({n},)"),
            _ => format!(
                "({})",
                s.iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        return Err(PyValueError::new_err(format!(
            "out.{name} has shape {}; this batch needs {} (out= takes a BatchResult of the same grasp and number of rows)",
            tuple(typed.shape()),
            tuple(shape)
        )));
    }
    if !typed.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "out.{name} is not C-contiguous"
        )));
    }
    typed.try_readwrite().map_err(|e| {
        PyValueError::new_err(format!(
            "out.{name} cannot be written: {e} (not writeable, or it shares memory with another array of this call)"
        ))
    })
}

impl<'py> OutArrays<'py> {
    fn borrow(py: Python<'py>, out: &PyBatchResult, rows: usize, d: Dims) -> PyResult<Self> {
        if let Some(key) = &out.key {
            return Err(PyValueError::new_err(format!(
                "out= takes a BatchResult of evaluate_batch; this one is a sweep of {key:?}"
            )));
        }
        let (f, j) = (d.fingers, d.joints);
        Ok(OutArrays {
            stiffness: writeable(py, &out.stiffness, "stiffness", &[rows, 3, 3])?,
            wrench: writeable(py, &out.wrench, "wrench", &[rows, 3])?,
            eigenvalues: writeable(py, &out.eigenvalues, "eigenvalues", &[rows, 3])?,
            eigenvectors: writeable(py, &out.eigenvectors, "eigenvectors", &[rows, 3, 3])?,
            stable: writeable(py, &out.stable, "stable", &[rows])?,
            equilibrium: writeable(py, &out.equilibrium, "equilibrium", &[rows])?,
            reason_flags: writeable(py, &out.reason_flags, "reason_flags", &[rows])?,
            ok: writeable(py, &out.ok, "ok", &[rows])?,
            joint_torques: writeable(py, &out.joint_torques, "joint_torques", &[rows, f, j])?,
            condition_min_eigenvalue: writeable(
                py,
                &out.condition_min_eigenvalue,
                "condition_min_eigenvalue",
                &[rows, f],
            )?,
            forces: writeable(py, &out.forces, "forces", &[rows, f, 2])?,
        })
    }

    fn views(&mut self) -> PyResult<OutViews<'_>> {
        let contiguous = |e: numpy::NotContiguousError| PyValueError::new_err(e.to_string());
        Ok(OutViews {
            slices: BatchSlices {
                stiffness: self.stiffness.as_slice_mut().map_err(contiguous)?,
                wrench: self.wrench.as_slice_mut().map_err(contiguous)?,
                eigenvalues: self.eigenvalues.as_slice_mut().map_err(contiguous)?,
                eigenvectors: self.eigenvectors.as_slice_mut().map_err(contiguous)?,
                stable: self.stable.as_slice_mut().map_err(contiguous)?,
                equilibrium: self.equilibrium.as_slice_mut().map_err(contiguous)?,
                reasons: self.reason_flags.as_slice_mut().map_err(contiguous)?,
                joint_torques: self.joint_torques.as_slice_mut().map_err(contiguous)?,
                finger_condition_min: self
                    .condition_min_eigenvalue
                    .as_slice_mut()
                    .map_err(contiguous)?,
                forces: self.forces.as_slice_mut().map_err(contiguous)?,
            },
            ok: self.ok.as_slice_mut().map_err(contiguous)?,
        })
    }
}

/// Evaluates `grasp` with the file key `key` set to each of `values` (as `Grasp.set`,
/// `*` wildcards allowed, forces re-solved in balance mode), on all cores without the GIL.
///
/// Like the paper's Figures 3-8: `sweep(g, "object.mass", numpy.linspace(0, 1, 101))`.
/// Returns a `BatchResult` with `key` and `parameter` (the values); `on_error` as in
/// `evaluate_batch` (a value the key cannot take, e.g. a negative mass, is a row error).
#[pyfunction]
#[pyo3(signature = (grasp, key, values, *, terms = "full", on_error = "raise"))]
pub(crate) fn sweep(
    py: Python<'_>,
    grasp: &PyGrasp,
    key: &str,
    values: &Bound<'_, PyAny>,
    terms: &str,
    on_error: &str,
) -> PyResult<PyBatchResult> {
    let options = PyGrasp::options(terms)?;
    let policy = self::on_error(on_error)?;
    let base = &grasp.file;
    // Check the key once, so that a typo is one clear error (with "did you mean").
    base.get(key).map_err(|e| grasp.error(py, e))?;
    let values = float_input(
        py,
        values,
        &Expected {
            name: "values",
            dims: vec![("N", None)],
        },
    )?;
    let rows = values.len();
    let result = py.allow_threads(|| {
        run(base, rows, &options, |work, i| {
            work.set(key, values[i]).map(|_| ())
        })
    });
    finish(
        py,
        grasp,
        rows,
        result,
        policy,
        Some((key.to_owned(), values)),
    )
}
