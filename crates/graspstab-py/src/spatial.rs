//! `graspstab.SpatialGrasp` and `graspstab.SpatialAnalysis`: a format 2 (spatial) grasp
//! file in memory ([`SpatialGraspFile`]) and its analysis
//! ([`graspstab_core::spatial::report::SpatialReport::analyse`]) as NumPy arrays, with
//! `to_dict()` = the JSON of `graspstab eval` for the file.

use graspstab_core::analysis::Options;
use graspstab_core::file::spatial::{self, SpatialGraspFile};
use graspstab_core::spatial::report::SpatialReport;
use graspstab_core::spatial::SpatialAnalysis;
use nalgebra::{Matrix6, Vector6};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde_json::Value;

use crate::analysis::json_to_py;
use crate::arrays::{array, dmat, dvec};
use crate::errors::file_error;
use crate::grasp::{check_length, parse_terms};

/// A spatial grasp (grasp file format 2, described in docs/grasp-files.md of the
/// repository): fingers of revolute and prismatic joints with any axes, sphere fingertips,
/// rolling or sliding contacts, an object given by a solid (sphere, ellipsoid, cylinder) or
/// by its curvature at each contact; SI units, poses in the base frame.
///
/// `graspstab.load(path)` and `graspstab.loads(text)` return one for a file with
/// `format = 2` (a `Grasp` for format 1). `evaluate()` analyses it; `to_toml()` writes the
/// file back (it reads back to the same grasp, bit for bit).
#[pyclass(module = "graspstab", name = "SpatialGrasp", frozen)]
pub struct PySpatialGrasp {
    file: SpatialGraspFile,
}

impl PySpatialGrasp {
    /// Reads a format 2 file from its text (`origin` names it in errors).
    pub(crate) fn from_text(py: Python<'_>, text: &str, origin: &str) -> PyResult<Self> {
        let file = spatial::parse_str(text, origin).map_err(|e| file_error(py, &e))?;
        Ok(PySpatialGrasp { file })
    }
}

#[pymethods]
impl PySpatialGrasp {
    /// Analyses the grasp: G (6,), H (6, 6) in the chart "translation in the initial
    /// object frame, then rotation vector about the object origin", the feasible, blocked
    /// and neutral directions, the finger conditions and the verdict, with the margin's
    /// breakdown (`why`).
    ///
    /// length: the length L (m, > 0) of D = diag(1, 1, 1, 1/L, 1/L, 1/L) (`--length`),
    ///     overriding the file's `length`; default: the shape's size, else the largest
    ///     distance from the object origin to a contact.
    /// terms: `"full"` (the complete model) or `"structural"` (joint springs and
    ///     kinematics only).
    ///
    /// Raises `GraspError` naming the key when the grasp cannot be analysed. An unstable
    /// grasp is a result, not an error.
    #[pyo3(signature = (length = None, terms = "full"))]
    fn evaluate(
        &self,
        py: Python<'_>,
        length: Option<f64>,
        terms: &str,
    ) -> PyResult<PySpatialAnalysis> {
        check_length(length)?;
        let options = Options {
            terms: parse_terms(terms)?,
            length,
            ..Options::default()
        };
        let (analysis, report) = SpatialReport::analyse(&self.file.grasp, &options)
            .map_err(|e| file_error(py, &self.file.locate(&e)))?;
        let value = serde_json::to_value(&report)
            .map_err(|e| PyValueError::new_err(format!("the report cannot be written: {e}")))?;
        Ok(PySpatialAnalysis {
            analysis,
            report,
            value,
        })
    }

    /// The grasp file (TOML, format 2) of this grasp; `graspstab.loads` reads it back to
    /// the same grasp.
    fn to_toml(&self) -> String {
        self.file.to_toml()
    }

    /// The grasp's name (`""` when the file gives none).
    #[getter]
    fn name(&self) -> String {
        self.file.grasp.name.clone()
    }

    /// The fingers' names, in file order.
    #[getter]
    fn finger_names(&self) -> Vec<String> {
        self.file
            .grasp
            .fingers
            .iter()
            .map(|f| f.name.clone())
            .collect()
    }

    /// The file's own warnings (a unit vector or quaternion normalised from a norm off by
    /// more than 1e-9, a joint stiffness overridden by the full matrix), each as
    /// `file:line:column: key: reason`.
    #[getter]
    fn file_warnings(&self) -> Vec<String> {
        self.file.warnings.iter().map(|w| w.to_string()).collect()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let restore = py.import("graspstab._graspstab")?.getattr("loads")?;
        let args = (this.file.to_toml(), this.file.origin.clone()).into_pyobject(py)?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let g = &self.file.grasp;
        format!(
            "SpatialGrasp({:?}, fingers={:?}, object_mass={})",
            g.name,
            self.finger_names(),
            g.object.mass
        )
    }
}

/// 6-vectors as the columns of a (6, m) array.
fn columns<'py>(py: Python<'py>, vs: &[Vector6<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let m = vs.len();
    array(py, (0..6 * m).map(|i| vs[i % m][i / m]).collect(), &[6, m])
}

fn vec6<'py>(py: Python<'py>, v: &Vector6<f64>) -> PyResult<Bound<'py, PyAny>> {
    array(py, v.iter().copied().collect(), &[6])
}

fn mat6<'py>(py: Python<'py>, m: &Matrix6<f64>) -> PyResult<Bound<'py, PyAny>> {
    array(py, (0..36).map(|i| m[(i / 6, i % 6)]).collect(), &[6, 6])
}

/// The analysis of a spatial grasp (`SpatialGrasp.evaluate()`), in the initial object
/// frame Σ_bo for the displacement ε = (x, y, z, θ_x, θ_y, θ_z) (m, rad): translate in
/// Σ_bo, then rotate about the object origin by the rotation vector θ.
///
/// * `wrench` G (6,) (N, N·m) and `stiffness` H (6, 6): H on the feasible directions,
///   extended by zero on the blocked ones;
/// * `eigenvalues` and `scaled_eigenvalues` (of D H D, D = diag(1, 1, 1, 1/L, 1/L, 1/L),
///   N/m; the verdict is on these), `free_dimension` of them, ascending, of the form on the
///   feasible directions only; `eigenvectors` (6, m) in ε coordinates and
///   `scaled_eigenvectors` (6, m) D-scaled, as COLUMNS (`numpy.linalg.eigh`'s convention);
///   `to_dict()` lists them as rows, like the JSON of `graspstab eval`;
/// * `feasible_basis` (6, m) and `blocked_directions` (6, 6 − m): orthonormal D-scaled
///   bases as columns; `neutral_directions`, named where a rule applies;
/// * `stable`, `equilibrium`, `margin`, `reasons`, `warnings`, `why`, and per finger
///   `forces` (k, 3), `joint_torques` and `fingers`.
#[pyclass(module = "graspstab", name = "SpatialAnalysis", frozen)]
pub struct PySpatialAnalysis {
    analysis: SpatialAnalysis,
    report: SpatialReport,
    /// The report as JSON (what `graspstab eval` prints).
    value: Value,
}

#[pymethods]
impl PySpatialAnalysis {
    /// G (6,): the net wrench on the object (force N, moment N·m), Σ_bo.
    #[getter]
    fn wrench<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec6(py, &self.analysis.wrench)
    }

    /// H (6, 6): the stiffness on the feasible directions, zero on the blocked ones.
    #[getter]
    fn stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        mat6(py, &self.analysis.stiffness)
    }

    /// Eigenvalues of H's form on the feasible directions, ascending, (free_dimension,).
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = &self.analysis.eigenvalues;
        array(py, v.clone(), &[v.len()])
    }

    /// Their unit eigenvectors in ε coordinates, as the columns of a (6, free_dimension)
    /// array.
    #[getter]
    fn eigenvectors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        columns(py, &self.analysis.eigenvectors)
    }

    /// Eigenvalues of D H D's form on the feasible directions (N/m), ascending: the
    /// verdict's positivity test (1e-12 of the largest in magnitude) is on these.
    #[getter]
    fn scaled_eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = &self.analysis.scaled_eigenvalues;
        array(py, v.clone(), &[v.len()])
    }

    /// Their unit eigenvectors, D-scaled (x, y, z, Lθ_x, Lθ_y, Lθ_z), as columns.
    #[getter]
    fn scaled_eigenvectors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        columns(py, &self.analysis.scaled_eigenvectors)
    }

    /// The smallest scaled eigenvalue (N/m); +inf when the object is held rigidly.
    #[getter]
    fn margin(&self) -> f64 {
        self.analysis.margin()
    }

    /// The length L (m) of D.
    #[getter]
    fn length(&self) -> f64 {
        self.analysis.length
    }

    /// The dimension of the feasible subspace (the displacements the fingers can follow
    /// without slipping), ≤ 6.
    #[getter]
    fn free_dimension(&self) -> usize {
        self.analysis.free_dimension
    }

    /// An orthonormal basis of the feasible subspace, D-scaled, as the columns of a
    /// (6, free_dimension) array.
    #[getter]
    fn feasible_basis<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        columns(py, &self.analysis.feasible_basis)
    }

    /// An orthonormal basis of the blocked directions (held rigidly by the rolling
    /// contacts), D-scaled, as the columns of a (6, 6 − free_dimension) array.
    #[getter]
    fn blocked_directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        columns(py, &self.analysis.blocked_directions)
    }

    /// The directions of zero stiffness: a list of dicts with `direction` (6,) D-scaled,
    /// `scaled_eigenvalue` (N/m) and `name` (e.g. "rotation about the line through the
    /// contacts of thumb and index", else the direction in words).
    #[getter]
    fn neutral_directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let list = PyList::empty(py);
        for n in &self.report.neutral_directions {
            let d = PyDict::new(py);
            d.set_item("direction", array(py, n.direction.to_vec(), &[6])?)?;
            d.set_item("scaled_eigenvalue", n.scaled_eigenvalue)?;
            d.set_item("name", &n.name)?;
            list.append(d)?;
        }
        Ok(list.into_any())
    }

    /// True when the grasp is stable (no reasons against it).
    #[getter]
    fn stable(&self) -> bool {
        self.report.stable
    }

    /// True when G is zero within the tolerance (1e-9 of the force scale).
    #[getter]
    fn equilibrium(&self) -> bool {
        self.report.equilibrium
    }

    /// Why not stable: a list of dicts `{code, message}` (codes of format 1 plus
    /// `neutral_direction`).
    #[getter]
    fn reasons<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.value["reasons"], false)
    }

    /// The plausibility warnings (never errors): a list of dicts `{code, key, message}`
    /// (`required_friction` above `REQUIRED_FRICTION_WARNING` for a rolling contact
    /// without `friction`, `friction_ignored`, `joint_position_turns`,
    /// `gravity_magnitude`).
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.value["warnings"], false)
    }

    /// The margin split along its direction into `object_gravity` and per finger
    /// `joint_springs`, `link_gravity`, `contact_force_finger`, `contact_force_object`,
    /// `contact_curvature` and `rolling` (N/m), with their `total`; None when the object
    /// is held rigidly.
    #[getter]
    fn why<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.value.get("why") {
            Some(w) => json_to_py(py, w, false),
            None => Ok(py.None().into_bound(py)),
        }
    }

    /// The contact forces, (fingers, 3): the object's force on each finger in its contact
    /// frame Σ_Lfk (f_x < 0 presses).
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let fs = &self.analysis.fingers;
        let data = fs.iter().flat_map(|f| f.force.iter().copied()).collect();
        array(py, data, &[fs.len(), 3])
    }

    /// Per finger, the joint spring torques τ_s (n,) (N·m or N).
    #[getter]
    fn joint_torques<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        self.analysis
            .fingers
            .iter()
            .map(|f| dvec(py, &f.joint_torques))
            .collect()
    }

    /// Per finger, a dict: `name`, `contact`, `force` (3,), `joint_torques` (n,),
    /// `stability_condition` (m, m) (m the finger's free motions at a fixed object; (0, 0)
    /// for a three-joint rolling finger) and its `stability_condition_eigenvalues`,
    /// `stable`, `presses`, `wrench` G_k (6,), `stiffness` H_k (6, 6), `friction_ratio`
    /// (√(f_y² + f_z²)/(−f_x), None when it does not press), `friction` (None when not given).
    #[getter]
    fn fingers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let list = PyList::empty(py);
        for (f, a) in self.report.fingers.iter().zip(&self.analysis.fingers) {
            let d = PyDict::new(py);
            d.set_item("name", &f.name)?;
            d.set_item("contact", f.contact)?;
            d.set_item("force", array(py, f.force.to_vec(), &[3])?)?;
            d.set_item("joint_torques", dvec(py, &a.joint_torques)?)?;
            d.set_item("stability_condition", dmat(py, &a.stability_condition)?)?;
            let eig = &f.stability_condition_eigenvalues;
            d.set_item(
                "stability_condition_eigenvalues",
                array(py, eig.clone(), &[eig.len()])?,
            )?;
            d.set_item("stable", f.stable)?;
            d.set_item("presses", f.presses)?;
            d.set_item("wrench", vec6(py, &a.wrench)?)?;
            d.set_item("stiffness", mat6(py, &a.stiffness)?)?;
            d.set_item("friction_ratio", f.friction_ratio)?;
            d.set_item("friction", f.friction)?;
            list.append(d)?;
        }
        Ok(list.into_any())
    }

    /// The JSON report of `graspstab eval` for this grasp, as Python objects (lists, not
    /// arrays; `eigenvectors` and the bases as lists of rows).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.value, false)
    }

    /// The JSON text of `graspstab eval` for this grasp.
    #[pyo3(signature = (pretty = false))]
    fn to_json(&self, pretty: bool) -> PyResult<String> {
        let s = if pretty {
            serde_json::to_string_pretty(&self.value)
        } else {
            serde_json::to_string(&self.value)
        };
        s.map_err(|e| PyValueError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        let codes: Vec<&str> = self.report.reasons.iter().map(|r| r.code).collect();
        format!(
            "SpatialAnalysis(stable={}, margin={}, free_dimension={}, neutral={}, reasons={codes:?})",
            if self.report.stable { "True" } else { "False" },
            self.analysis.margin(),
            self.analysis.free_dimension,
            self.report.neutral_directions.len()
        )
    }
}
