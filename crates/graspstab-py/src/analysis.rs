//! `graspstab.Analysis` and `graspstab.FingerResult`: the results of
//! [`graspstab_core::analysis::analyse`] as NumPy arrays, and `to_dict()` = the JSON
//! report of `graspstab eval` ([`GraspReport`]).

use graspstab_core::analysis::advice::advise;
use graspstab_core::analysis::sensitivity::Sensitivity;
use graspstab_core::analysis::why::why;
use graspstab_core::analysis::{FingerAnalysis, GraspAnalysis, Options, Terms};
use graspstab_core::file::{grasp_to_toml, ForcesMode};
use graspstab_core::model::Grasp;
use graspstab_core::placement::grasp::PlacementRecord;
use graspstab_core::report::GraspReport;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde_json::Value;

use crate::arrays::{array, dmat, dvec, mat3, rows, vec3};

/// A JSON value as Python objects; with `arrays`, rectangular lists of numbers become
/// float64 NumPy arrays.
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    v: &Value,
    arrays: bool,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.is_f64()) {
            (Some(i), false) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => match numeric_shape(v) {
            Some(shape) if arrays && !items.is_empty() => {
                let mut flat = Vec::new();
                flatten(v, &mut flat);
                array(py, flat, &shape)?
            }
            _ => {
                let list = PyList::empty(py);
                for item in items {
                    list.append(json_to_py(py, item, arrays)?)?;
                }
                list.into_any()
            }
        },
        Value::Object(map) => {
            let d = PyDict::new(py);
            for (k, item) in map {
                d.set_item(k, json_to_py(py, item, arrays)?)?;
            }
            d.into_any()
        }
    })
}

/// The shape of a rectangular nested array of numbers.
fn numeric_shape(v: &Value) -> Option<Vec<usize>> {
    match v {
        Value::Number(_) => Some(Vec::new()),
        Value::Array(items) => {
            let first = numeric_shape(items.first()?)?;
            if items[1..]
                .iter()
                .all(|i| numeric_shape(i).as_ref() == Some(&first))
            {
                let mut shape = vec![items.len()];
                shape.extend(first);
                Some(shape)
            } else {
                None
            }
        }
        _ => None,
    }
}

fn flatten(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(n) => out.push(n.as_f64().unwrap_or(f64::NAN)),
        Value::Array(items) => items.iter().for_each(|i| flatten(i, out)),
        _ => {}
    }
}

/// The stability analysis of a grasp (`Grasp.evaluate()`).
///
/// Everything is expressed in the object frame Σ_bo for the displacement
/// ε_o = (x_o, y_o, ζ_o) applied as A_t([x_o, y_o]) A_r(ζ_o) (m, m, rad):
///
/// * `wrench` G (3,) in N, N, N·m and `stiffness` H (3, 3) (eq 40; N/m, N/rad, N·m/rad);
/// * `eigenvalues` (3,) of H ascending and `eigenvectors` (3, 3) whose COLUMNS are the
///   unit eigenvectors (`eigenvectors[:, i]` belongs to `eigenvalues[i]`, the
///   `numpy.linalg.eigh` convention), each signed so its largest component is positive.
///   `to_dict()["eigenvectors"]`, like the JSON of `graspstab eval`, lists them as ROWS;
/// * `stable`, `equilibrium`, `reasons` (why not stable), `fingers` (per-finger results).
#[pyclass(module = "graspstab", name = "Analysis", frozen)]
pub struct PyAnalysis {
    grasp: Grasp,
    analysis: GraspAnalysis,
    sensitivity: Option<Sensitivity>,
    terms: Terms,
    /// Per finger, the placement record of a placed finger (`[finger.place]`).
    placements: Vec<Option<PlacementRecord>>,
}

impl PyAnalysis {
    pub(crate) fn new(
        grasp: Grasp,
        analysis: GraspAnalysis,
        sensitivity: Option<Sensitivity>,
        terms: Terms,
    ) -> Self {
        PyAnalysis {
            grasp,
            analysis,
            sensitivity,
            terms,
            placements: Vec::new(),
        }
    }

    /// The same analysis with the placement records of the grasp's placed fingers.
    pub(crate) fn with_placements(mut self, placements: &[Option<PlacementRecord>]) -> Self {
        self.placements = placements.to_vec();
        self
    }

    fn report(&self) -> GraspReport {
        let mut r = GraspReport::new(&self.grasp, &self.analysis, self.sensitivity.as_ref())
            .with_placements(&self.placements);
        r.terms = self.terms.as_str();
        let options = Options {
            terms: self.terms,
            ..Options::default()
        };
        // As `graspstab eval`: the why-breakdown of the margin (it fails only where the
        // analysis itself would have).
        match why(&self.grasp, &self.analysis, &options) {
            Ok(w) => r.with_why(&self.grasp, &w),
            Err(_) => r,
        }
    }

    fn report_value(&self) -> PyResult<Value> {
        serde_json::to_value(self.report()).map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!("cannot serialise the report: {e}"))
        })
    }
}

/// `x` with `digits` significant digits, like Python's `g` format.
fn sig(x: f64, digits: usize) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if !(1e-4..1e6).contains(&a) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

fn fmt3(v: &nalgebra::Vector3<f64>) -> String {
    format!("[{}, {}, {}]", sig(v.x, 6), sig(v.y, 6), sig(v.z, 6))
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[pymethods]
impl PyAnalysis {
    /// Per finger (file order): the placement record of a finger placed on the object's
    /// outline (`[finger.place]` or `Grasp.place`): a dict with `joint_positions`,
    /// `tip_angle`, `contact_point` (object frame, m), `s`, `object_curvature` and
    /// `residual` (m), as the `placement` of `graspstab eval`; None for a finger that is
    /// not placed (an empty list for an analysis of no grasp file, e.g. a force optimum's).
    #[getter]
    fn placement(&self, py: Python<'_>) -> PyResult<Vec<Option<PyObject>>> {
        self.placements
            .iter()
            .map(|r| {
                r.as_ref()
                    .map(|r| crate::grasp::placement_dict(py, r).map(|d| d.into_any().unbind()))
                    .transpose()
            })
            .collect()
    }

    /// G = G_go + Σ G_k (eq 40), (3,) in Σ_bo: N, N, N·m.
    #[getter]
    fn wrench<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec3(py, &self.analysis.wrench)
    }

    /// H = H_go + Σ H_k (eq 40), (3, 3) in Σ_bo.
    #[getter]
    fn stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        mat3(py, &self.analysis.stiffness)
    }

    /// Eigenvalues of H, ascending, (3,).
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec3(py, &self.analysis.eigenvalues)
    }

    /// Unit eigenvectors of H as COLUMNS, (3, 3): `eigenvectors[:, i]` belongs to
    /// `eigenvalues[i]` (numpy.linalg.eigh convention; the JSON lists them as rows).
    #[getter]
    fn eigenvectors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        mat3(py, &self.analysis.eigenvectors)
    }

    /// The length L (m) of the scaled eigenvalues: the grasp's `length`, else the largest
    /// distance from the object-frame origin to a contact point.
    #[getter]
    fn length(&self) -> f64 {
        self.analysis.length
    }

    /// Eigenvalues of D H D, D = diag(1, 1, 1/L), ascending, (3,), all in N/m: the
    /// verdict's positivity test (1e-12 of the largest in magnitude) is on these.
    #[getter]
    fn scaled_eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec3(py, &self.analysis.scaled_eigenvalues)
    }

    /// The unit-free stability margin: the smallest scaled eigenvalue (N/m).
    #[getter]
    fn margin(&self) -> f64 {
        self.analysis.margin()
    }

    /// Why the margin is what it is, as the `why` object of the JSON: along the
    /// direction of the smallest scaled eigenvalue, `object_gravity` and per finger
    /// `joint_springs`, `link_gravity`, `contact_force`, `contact_curvature` and `total`
    /// (N/m); the parts add up to `margin`.
    #[getter]
    fn why<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.report_value()?["why"], false)
    }

    /// G_go: the object's weight as a wrench in Σ_bo (eq 39), (3,).
    #[getter]
    fn object_wrench<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec3(py, &self.analysis.object_wrench)
    }

    /// H_go (eq 39), (3, 3): nonzero when the centre of mass is away from the object frame.
    #[getter]
    fn object_stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        mat3(py, &self.analysis.object_stiffness)
    }

    /// True when G = 0 within the relative tolerance (1e-9).
    #[getter]
    fn equilibrium(&self) -> bool {
        self.analysis.equilibrium
    }

    /// In equilibrium, every scaled eigenvalue above 1e-12 of the largest, every finger
    /// condition positive definite, every finger pressing (−f_x > 1e-9 of the force
    /// scale) and inside its friction cone where a coefficient is given.
    #[getter]
    fn stable(&self) -> bool {
        self.analysis.stable()
    }

    /// Why the grasp is not stable: a list of `{"code": ..., "message": ...}` (empty when
    /// stable). Codes: those of `graspstab.REASONS` (`not_in_equilibrium`,
    /// `non_positive_eigenvalue`, `eigenvalue_below_tolerance`, `finger_condition_fails`,
    /// `finger_pulls`, `no_normal_force`, `outside_friction_cone`).
    #[getter]
    fn reasons<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let names: Vec<&str> = self.grasp.fingers.iter().map(|f| f.name.as_str()).collect();
        let list = PyList::empty(py);
        for r in &self.analysis.reasons {
            let d = PyDict::new(py);
            d.set_item("code", r.code())?;
            d.set_item("message", r.describe(&names))?;
            list.append(d)?;
        }
        Ok(list.into_any())
    }

    /// The plausibility warnings (never errors; the `warnings` list of the JSON): a list of
    /// `{"code": ..., "key": ..., "message": ...}`, each naming the file key it is about.
    /// Codes: `required_friction` (a rolling contact without `friction` needs
    /// |f_y|/(-f_x) > 1), `friction_ignored` (`friction` on a sliding contact),
    /// `joint_position_turns` (a revolute |q| > 2 pi: degrees?), `gravity_magnitude`
    /// (|g| outside 0.1-100 m/s^2), `tip_radius_size`, `link_length_size` (far from the
    /// grasp size L), `object_mass` (heavier than a cube of osmium of side 2L).
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let list = PyList::empty(py);
        for w in advise(&self.grasp, &self.analysis) {
            let d = PyDict::new(py);
            d.set_item("code", w.code)?;
            d.set_item("key", w.key)?;
            d.set_item("message", w.message)?;
            list.append(d)?;
        }
        Ok(list.into_any())
    }

    /// `"full"` or `"structural"`: the terms the stiffness was computed with.
    #[getter]
    fn terms(&self) -> &'static str {
        self.terms.as_str()
    }

    /// Per-finger results (`FingerResult`), in the order of the grasp's fingers.
    #[getter]
    fn fingers(&self) -> Vec<PyFingerResult> {
        self.grasp
            .fingers
            .iter()
            .zip(&self.analysis.fingers)
            .map(|(f, a)| PyFingerResult {
                name: f.name.clone(),
                analysis: a.clone(),
            })
            .collect()
    }

    /// The sensitivities (`evaluate(sensitivity=True)`), as the `sensitivity` object of the
    /// JSON with matrices as NumPy arrays; `None` when not computed.
    #[getter]
    fn sensitivity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.report().sensitivity {
            None => Ok(py.None().into_bound(py)),
            Some(s) => {
                let v = serde_json::to_value(s).map_err(|e| {
                    pyo3::exceptions::PyRuntimeError::new_err(format!("cannot serialise: {e}"))
                })?;
                json_to_py(py, &v, true)
            }
        }
    }

    /// The constant-force rotational stiffness of the contact forces (Svinin et al.: the
    /// fingers as ideal force sources) next to the spring model's H_ζζ, as the
    /// `constant_force` object of the JSON; None when it cannot be computed.
    #[getter]
    fn constant_force<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.report_value()?["constant_force"], false)
    }

    /// The same content as the JSON of `graspstab eval` (matrices as lists of rows,
    /// eigenvectors as rows), as plain Python dicts, lists, floats and strings.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.report_value()?, false)
    }

    /// The JSON text of `graspstab eval` for this analysis.
    #[pyo3(signature = (pretty = false))]
    fn to_json(&self, pretty: bool) -> PyResult<String> {
        let r = self.report();
        let s = if pretty {
            serde_json::to_string_pretty(&r)
        } else {
            serde_json::to_string(&r)
        };
        s.map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot serialise: {e}")))
    }

    /// Pickling (the results of Dask tasks, say): an analysis is stored as its grasp (a
    /// grasp file with the contact forces it was analysed with) and its options, and
    /// evaluated again on loading. The analysis is deterministic and the file round-trips
    /// bit for bit, so the copy has the same numbers.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let restore = py
            .import("graspstab._graspstab")?
            .getattr("_analysis_from_toml")?;
        let text = grasp_to_toml(&this.grasp, ForcesMode::Explicit);
        let args = (text, this.sensitivity.is_some(), this.terms.as_str()).into_pyobject(py)?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let a = &self.analysis;
        let names: Vec<&str> = self.grasp.fingers.iter().map(|f| f.name.as_str()).collect();
        let mut s = format!(
            "Analysis(stable={}, equilibrium={}, eigenvalues={}, fingers={}",
            if a.stable() { "True" } else { "False" },
            if a.equilibrium { "True" } else { "False" },
            fmt3(&a.eigenvalues),
            a.fingers.len()
        );
        if !a.reasons.is_empty() {
            let reasons: Vec<String> = a
                .reasons
                .iter()
                .map(|r| format!("{:?}", r.describe(&names)))
                .collect();
            s.push_str(&format!(", reasons=[{}]", reasons.join(", ")));
        }
        s.push(')');
        s
    }

    /// An HTML table for Jupyter: verdict, reasons, eigen-structure, H and the fingers.
    fn _repr_html_(&self) -> String {
        let a = &self.analysis;
        let names: Vec<&str> = self.grasp.fingers.iter().map(|f| f.name.as_str()).collect();
        let verdict = if a.stable() {
            "<b style=\"color:#1a7f37\">stable</b>".to_owned()
        } else {
            "<b style=\"color:#cf222e\">not stable</b>".to_owned()
        };
        let mut h = format!(
            "<div><p>graspstab.Analysis of <code>{}</code>: {verdict} (terms: {})</p>",
            html_escape(if self.grasp.name.is_empty() {
                "grasp"
            } else {
                &self.grasp.name
            }),
            self.terms.as_str()
        );
        if !a.reasons.is_empty() {
            h.push_str("<ul>");
            for r in &a.reasons {
                h.push_str(&format!("<li>{}</li>", html_escape(&r.describe(&names))));
            }
            h.push_str("</ul>");
        }
        h.push_str("<table><tr><th>i</th><th>eigenvalue of H</th><th>eigenvector (x<sub>o</sub>, y<sub>o</sub>, ζ<sub>o</sub>)</th></tr>");
        for i in 0..3 {
            let v = a.eigenvectors.column(i);
            h.push_str(&format!(
                "<tr><td>{}</td><td>{:.6e}</td><td>[{:.4}, {:.4}, {:.4}]</td></tr>",
                i + 1,
                a.eigenvalues[i],
                v[0],
                v[1],
                v[2]
            ));
        }
        h.push_str("</table><p>H (Σ<sub>bo</sub>):</p><table>");
        for r in 0..3 {
            h.push_str("<tr>");
            for c in 0..3 {
                h.push_str(&format!("<td>{:.6e}</td>", a.stiffness[(r, c)]));
            }
            h.push_str("</tr>");
        }
        h.push_str(&format!(
            "</table><p>G = {} (N, N, N·m), equilibrium: {}</p>",
            fmt3(&a.wrench),
            a.equilibrium
        ));
        h.push_str("<table><tr><th>finger</th><th>contact</th><th>force [f<sub>x</sub>, f<sub>y</sub>] (N)</th><th>joint torques τ<sub>s</sub></th><th>condition eigenvalues</th><th>stable</th></tr>");
        for (f, fa) in self.grasp.fingers.iter().zip(&a.fingers) {
            let torques: Vec<String> = fa.joint_torques.iter().map(|t| sig(*t, 4)).collect();
            let cond: Vec<String> = fa
                .condition
                .eigenvalues()
                .iter()
                .map(|t| format!("{t:.4e}"))
                .collect();
            h.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>[{}, {}]</td><td>[{}]</td><td>[{}]</td><td>{}</td></tr>",
                html_escape(&f.name),
                fa.model.as_str(),
                sig(fa.force.x, 4),
                sig(fa.force.y, 4),
                torques.join(", "),
                cond.join(", "),
                fa.is_stable()
            ));
        }
        h.push_str("</table></div>");
        h
    }
}

/// One finger's results (`Analysis.fingers[k]`); frames as in the grasp file.
#[pyclass(module = "graspstab", name = "FingerResult", frozen)]
#[derive(Clone)]
pub struct PyFingerResult {
    name: String,
    analysis: FingerAnalysis,
}

#[pymethods]
impl PyFingerResult {
    /// The finger's name.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// `"rolling"` or `"sliding"`.
    #[getter]
    fn contact(&self) -> &'static str {
        self.analysis.model.as_str()
    }

    /// Lfk f = [f_x, f_y] (N), the force of the object on the finger in Σ_Lfk.
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, vec![self.analysis.force.x, self.analysis.force.y], &[2])
    }

    /// τ_sk (eq 41), (joints,): the spring torques (N·m, or N for prismatic joints).
    #[getter]
    fn joint_torques<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dvec(py, &self.analysis.joint_torques)
    }

    /// U^r_αα (1, 1) for a rolling contact, U_αα (2, 2) for a sliding one (eqs 21, 30).
    #[getter]
    fn stability_condition<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows(py, &self.analysis.condition.as_rows())
    }

    /// Eigenvalues of the stability condition, ascending.
    #[getter]
    fn stability_condition_eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let e = self.analysis.condition.eigenvalues();
        let n = e.len();
        array(py, e, &[n])
    }

    /// f_x < 0: the finger presses on the object.
    #[getter]
    fn presses(&self) -> bool {
        self.analysis.presses
    }

    /// Presses and its stability condition is positive definite.
    #[getter]
    fn stable(&self) -> bool {
        self.analysis.is_stable()
    }

    /// G_k (3,) in Σ_bo.
    #[getter]
    fn wrench<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec3(py, &self.analysis.wrench)
    }

    /// H_k (3, 3) in Σ_bo.
    #[getter]
    fn stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        mat3(py, &self.analysis.stiffness)
    }

    /// Lfk J (eq 14), (3, joints).
    #[getter]
    fn jacobian<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.analysis.jacobian)
    }

    /// τ_gk (A2), (joints,).
    #[getter]
    fn gravity_torque<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dvec(py, &self.analysis.gravity_torque)
    }

    /// S_gk (A4), (joints, joints).
    #[getter]
    fn gravity_stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dmat(py, &self.analysis.gravity_stiffness)
    }

    /// q_ck = S_k⁻¹ τ_sk, (joints,).
    #[getter]
    fn spring_preload<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dvec(py, &self.analysis.spring_preload)
    }

    /// Σ_Lfk in the base frame as [x, y, angle] (m, m, rad).
    #[getter]
    fn contact_frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec3(py, &self.analysis.contact_frame.to_vector())
    }

    /// Σ_Lok in the object frame as [x, y, angle] (m, m, rad).
    #[getter]
    fn object_contact_frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec3(py, &self.analysis.object_contact_frame.to_vector())
    }

    /// κ_o, the object surface curvature at the contact (1/m).
    #[getter]
    fn kappa_o(&self) -> f64 {
        self.analysis.object_curvature
    }

    /// κ_f, the fingertip curvature at the contact (1/m).
    #[getter]
    fn kappa_f(&self) -> f64 {
        self.analysis.finger_curvature
    }

    fn __repr__(&self) -> String {
        let a = &self.analysis;
        format!(
            "FingerResult({:?}, contact={:?}, force=[{}, {}], stable={}, condition={:?})",
            self.name,
            a.model.as_str(),
            sig(a.force.x, 6),
            sig(a.force.y, 6),
            if a.is_stable() { "True" } else { "False" },
            a.condition.eigenvalues()
        )
    }
}

/// Loads a pickled [`PyAnalysis`]: the grasp file of `__reduce__`, evaluated again.
#[pyfunction]
pub(crate) fn _analysis_from_toml(
    py: Python<'_>,
    text: &str,
    sensitivity: bool,
    terms: &str,
) -> PyResult<PyAnalysis> {
    crate::grasp::PyGrasp::from_text(py, text, "<pickled analysis>", true)?.evaluate(
        py,
        sensitivity,
        terms,
        None,
    )
}
