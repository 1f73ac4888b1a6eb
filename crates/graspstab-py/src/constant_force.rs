//! `graspstab.constant_force`: the constant-force rotational stability of Svinin, Kaneko
//! and Tsuji ([`graspstab_core::constant_force`]). Arrays are written as the TOML input of
//! `graspstab forces` and analysed by [`analyse_toml`], so errors name the same keys
//! (`contact[2].point`, `internal.alpha`) and `to_dict()` is the same JSON.

use std::path::PathBuf;

use graspstab_core::constant_force::{analyse_toml, ConstantForceFileError, ConstantForceReport};
use graspstab_core::file::FileError;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use toml::Value;

use crate::analysis::json_to_py;
use crate::arrays::{dmat, dvec, float_input, shape, Expected};
use crate::build::PYTHON_ORIGIN;
use crate::errors::file_error;

fn error(py: Python<'_>, e: ConstantForceFileError, has_source: bool) -> PyErr {
    file_error(
        py,
        &FileError {
            file: e.file,
            line: e.line.filter(|_| has_source),
            column: e.column.filter(|_| has_source),
            key: e.key,
            reason: e.reason,
        },
    )
}

fn floats(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| Value::Float(*x)).collect())
}

/// The constant-force analysis of one body (`graspstab.constant_force`).
///
/// ρ_i are measured from the centre of mass, f_i act on the body (SI units). Planar
/// (dim = 2): K is the scalar of eq (6), given as a (1, 1) array; spatial (dim = 3): K is
/// 3×3 (eq 5). `eigenvectors` are columns (rotation axes); `to_dict()` is the JSON of
/// `graspstab forces` (where `eigenvectors[i]` is a row belonging to `eigenvalues[i]`).
#[pyclass(module = "graspstab", name = "ConstantForceAnalysis", frozen)]
pub struct PyConstantForce {
    report: ConstantForceReport,
}

impl PyConstantForce {
    fn value(&self) -> PyResult<serde_json::Value> {
        serde_json::to_value(&self.report)
            .map_err(|e| PyRuntimeError::new_err(format!("cannot serialise: {e}")))
    }
}

/// Analyses a body held by constant contact forces (Svinin et al.).
///
/// points: (n, dim) contact points ρ_i from the centre of mass (m), dim 2 or 3.
/// forces: (n, dim) forces f_i on the body (N); or give `alpha` instead.
/// alpha: virtual-spring parameters α_ij (N·m), one per pair, in the order (1,2), (1,3),
///     ..., (2,3), ... unless `pairs` (1-based index pairs) says otherwise; the forces are
///     then f = B_o⁺ Φ_o + A_o⁺ α (eq 15).
/// mass: body mass (kg), default 0; gravity: (dim,) m/s², required when mass ≠ 0.
///
/// Raises `GraspError` naming the key (`contact[2].point`, `internal.alpha`, ...) for
/// coincident points, too few contacts, gravity that the contacts cannot balance, ...
#[pyfunction]
#[pyo3(signature = (points, forces = None, *, alpha = None, pairs = None, mass = 0.0, gravity = None, name = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn constant_force(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    forces: Option<&Bound<'_, PyAny>>,
    alpha: Option<&Bound<'_, PyAny>>,
    pairs: Option<Vec<(i64, i64)>>,
    mass: f64,
    gravity: Option<&Bound<'_, PyAny>>,
    name: Option<String>,
) -> PyResult<PyConstantForce> {
    let shape = shape(py, points)?;
    let (n, dim) = match shape.as_slice() {
        [n, d @ (2 | 3)] => (*n, *d),
        _ => {
            return Err(PyValueError::new_err(format!(
                "points: expected shape (n, 2) or (n, 3) = (contacts, dim), got {shape:?}"
            )))
        }
    };
    let rows = |name: &'static str| Expected {
        name,
        dims: vec![("contacts", Some(n)), ("dim", Some(dim))],
    };
    let points = float_input(py, points, &rows("points"))?;
    let forces = forces
        .map(|f| float_input(py, f, &rows("forces")))
        .transpose()?;
    let mut top = toml::Table::new();
    top.insert("format".into(), Value::Integer(1));
    if let Some(name) = name {
        top.insert("name".into(), Value::String(name));
    }
    top.insert("dim".into(), Value::Integer(dim as i64));
    top.insert("mass".into(), Value::Float(mass));
    if let Some(g) = gravity {
        let g = float_input(
            py,
            g,
            &Expected {
                name: "gravity",
                dims: vec![("dim", Some(dim))],
            },
        )?;
        top.insert("gravity".into(), floats(&g));
    }
    let contacts = (0..n)
        .map(|i| {
            let mut c = toml::Table::new();
            c.insert("point".into(), floats(&points[i * dim..(i + 1) * dim]));
            if let Some(f) = &forces {
                c.insert("force".into(), floats(&f[i * dim..(i + 1) * dim]));
            }
            Value::Table(c)
        })
        .collect();
    top.insert("contact".into(), Value::Array(contacts));
    if alpha.is_some() || pairs.is_some() {
        let mut internal = toml::Table::new();
        if let Some(a) = alpha {
            let a = float_input(
                py,
                a,
                &Expected {
                    name: "alpha",
                    dims: vec![("pairs", None)],
                },
            )?;
            internal.insert("alpha".into(), floats(&a));
        }
        if let Some(p) = pairs {
            let p = p
                .iter()
                .map(|(i, j)| Value::Array(vec![Value::Integer(*i), Value::Integer(*j)]))
                .collect();
            internal.insert("pairs".into(), Value::Array(p));
        }
        top.insert("internal".into(), Value::Table(internal));
    }
    let text = toml::to_string(&top)
        .map_err(|e| PyRuntimeError::new_err(format!("cannot write the input as TOML: {e}")))?;
    let report = analyse_toml(&text, PYTHON_ORIGIN).map_err(|e| error(py, e, false))?;
    Ok(PyConstantForce { report })
}

/// Analyses the text of a constant-force TOML file (docs/constant-force.md); `origin`
/// names it in errors.
#[pyfunction]
#[pyo3(signature = (text, origin = "<string>"))]
pub(crate) fn constant_force_loads(
    py: Python<'_>,
    text: &str,
    origin: &str,
) -> PyResult<PyConstantForce> {
    let report = analyse_toml(text, origin).map_err(|e| error(py, e, true))?;
    Ok(PyConstantForce { report })
}

/// Reads and analyses a constant-force TOML file (what `graspstab forces FILE` prints).
#[pyfunction]
pub(crate) fn constant_force_load(py: Python<'_>, path: PathBuf) -> PyResult<PyConstantForce> {
    let origin = path.display().to_string();
    let text = graspstab_core::file::read_file_capped(&path).map_err(|e| file_error(py, &e))?;
    constant_force_loads(py, &text, &origin)
}

#[pymethods]
impl PyConstantForce {
    /// 2 (planar) or 3 (spatial).
    #[getter]
    fn dim(&self) -> usize {
        self.report.analysis.dim
    }

    /// K (N·m/rad): eq (6) as a (1, 1) array in the plane, eq (5) (3, 3) in space.
    #[getter]
    fn stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.report.analysis.stiffness)
    }

    /// Eigenvalues of the symmetric part of K, ascending.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dvec(py, &self.report.analysis.eigenvalues)
    }

    /// Unit eigenvectors (rotation axes) as COLUMNS matching `eigenvalues`.
    #[getter]
    fn eigenvectors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.report.analysis.eigenvectors)
    }

    /// (n, dim) the forces f_i on the body (N), solved from α when α was given.
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.report.analysis.forces)
    }

    /// (n, dim) f_G, the minimum-norm gravity-balancing part (eqs 12-13).
    #[getter]
    fn f_gravity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.report.analysis.f_gravity)
    }

    /// (n, dim) f_I = f − f_G, the internal part.
    #[getter]
    fn f_internal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.report.analysis.f_internal)
    }

    /// α_ij (eq 14), in the order of `pairs`.
    #[getter]
    fn alpha<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dvec(py, &self.report.analysis.alpha)
    }

    /// The 1-based contact pairs (i, j) of `alpha`.
    #[getter]
    fn pairs(&self) -> Vec<(usize, usize)> {
        self.report.analysis.pairs.clone()
    }

    /// K_G, the gravity-induced part of K (eqs 20-22).
    #[getter]
    fn k_gravity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.report.analysis.k_gravity)
    }

    /// K_I, the internal-force part of K (eqs 27-28).
    #[getter]
    fn k_internal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.report.analysis.k_internal)
    }

    /// λ₁ = (1/n) Σ α (eq 27).
    #[getter]
    fn lambda1(&self) -> f64 {
        self.report.analysis.lambda1
    }

    /// γ(α) (eq 30) when defined, else None.
    #[getter]
    fn gamma(&self) -> Option<f64> {
        self.report.analysis.gamma
    }

    /// In equilibrium and K positive definite (a strict minimum of Π, eq 4).
    #[getter]
    fn stable(&self) -> bool {
        self.report.analysis.verdict.stable
    }

    /// The static equations (2) hold within tolerance.
    #[getter]
    fn equilibrium(&self) -> bool {
        self.report.analysis.verdict.equilibrium
    }

    /// The verdict with the conditions (22), (27), (33) as a dict (as in the JSON).
    #[getter]
    fn verdict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.value()?["verdict"], true)
    }

    /// The JSON of `graspstab forces` as Python dicts and lists.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.value()?, false)
    }

    fn __repr__(&self) -> String {
        let a = &self.report.analysis;
        let ev: Vec<String> = a.eigenvalues.iter().map(|v| format!("{v:.6e}")).collect();
        format!(
            "ConstantForceAnalysis(dim={}, contacts={}, stable={}, equilibrium={}, eigenvalues=[{}], reasons={:?})",
            a.dim,
            a.n,
            if a.verdict.stable { "True" } else { "False" },
            if a.verdict.equilibrium { "True" } else { "False" },
            ev.join(", "),
            a.verdict.reasons
        )
    }
}
