//! `graspstab.Grasp`: a grasp file held in memory ([`GraspFile`]), read, written, changed
//! key by key and evaluated.

use std::path::PathBuf;

use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::analysis::{analyse, Options, Terms};
use graspstab_core::draw::DrawOptions;
use graspstab_core::export::{to_mjcf, MjcfOptions};
use graspstab_core::file::{self, FileError, ForcesMode, GraspFile};
use graspstab_core::model::{Finger, Fingertip, Grasp};
use graspstab_core::GraspError;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::analysis::PyAnalysis;
use crate::arrays::{array, float_input, Expected};
use crate::build::{toml_text, PYTHON_ORIGIN};
use crate::draw::grasp_picture;
use crate::errors::{bad_option, file_error, key_error};
use crate::spatial::PySpatialGrasp;

/// Parses `terms="full" | "structural"`.
pub(crate) fn parse_terms(terms: &str) -> PyResult<Terms> {
    match terms {
        "full" => Ok(Terms::Full),
        "structural" => Ok(Terms::Structural),
        other => Err(bad_option("terms", other, &["full", "structural"])),
    }
}

/// Checks `length=` of `evaluate`: a finite number > 0 (metres) when given.
pub(crate) fn check_length(length: Option<f64>) -> PyResult<()> {
    match length {
        Some(l) if !(l > 0.0 && l.is_finite()) => Err(PyValueError::new_err(format!(
            "length must be a finite number > 0 (metres), got {l}"
        ))),
        _ => Ok(()),
    }
}

/// Drops the line and column of an error about text the user did not write (the TOML
/// generated for a grasp built from Python objects).
fn positioned(mut e: FileError, has_source: bool) -> FileError {
    if !has_source {
        e.line = None;
        e.column = None;
    }
    e
}

/// A planar grasp (Yamada et al. 2015): an object held by spring-loaded fingers under
/// gravity, as described by a grasp file (format 1, described in docs/grasp-files.md of the repository).
///
/// Build it with `graspstab.load(path)`, `graspstab.loads(text)`, or
/// `Grasp(fingers=[Finger(...), ...], gravity=(0.0, -9.8), object=Object(mass=0.5),
/// grip=10.0)`; SI units throughout (m, kg, N, rad), poses in the base frame Σ_b.
#[pyclass(module = "graspstab", name = "Grasp")]
#[derive(Clone)]
pub struct PyGrasp {
    pub(crate) file: GraspFile,
    /// True when file positions (line, column) refer to text the user wrote.
    pub(crate) has_source: bool,
}

impl PyGrasp {
    /// A `GraspError` for a file error of this grasp (positions dropped for built grasps).
    pub(crate) fn error(&self, py: Python<'_>, e: FileError) -> PyErr {
        file_error(py, &self.clean(e))
    }

    fn clean(&self, e: FileError) -> FileError {
        positioned(e, self.has_source)
    }

    /// A `GraspError` for an error of the analysis, located at its key in the file.
    pub(crate) fn core_error(&self, py: Python<'_>, e: &GraspError) -> PyErr {
        self.error(py, self.file.locate(e))
    }

    pub(crate) fn options(terms: &str) -> PyResult<Options> {
        Ok(Options {
            terms: parse_terms(terms)?,
            ..Options::default()
        })
    }

    /// Sets several keys together: all or nothing.
    fn set_all(&mut self, py: Python<'_>, pairs: &[(String, f64)]) -> PyResult<()> {
        let pairs: Vec<(&str, f64)> = pairs.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        self.file.set_many(&pairs).map_err(|e| self.error(py, e))?;
        Ok(())
    }

    fn joint_counts(&self) -> Vec<usize> {
        self.file
            .grasp
            .fingers
            .iter()
            .map(|f| f.joints.len())
            .collect()
    }

    /// The common joint count of every finger (per-joint arrays need one).
    fn uniform_joints(&self, what: &str) -> PyResult<usize> {
        let counts = self.joint_counts();
        match counts.first() {
            Some(&n) if counts.iter().all(|&c| c == n) => Ok(n),
            _ => Err(PyValueError::new_err(format!(
                "{what}: the fingers have different joint counts {counts:?}; use grasp.get/set with `finger[k].joint[l]...` keys"
            ))),
        }
    }

    /// Per-joint values as a (fingers, joints) array.
    fn per_joint(
        &self,
        py: Python<'_>,
        what: &str,
        f: impl Fn(usize, usize) -> f64,
    ) -> PyResult<PyObject> {
        let j = self.uniform_joints(what)?;
        let n = self.file.grasp.fingers.len();
        let data = (0..n * j).map(|i| f(i / j, i % j)).collect();
        Ok(array(py, data, &[n, j])?.unbind())
    }

    /// One value per finger as a (fingers,) array.
    fn per_finger(&self, py: Python<'_>, f: impl Fn(&Finger) -> f64) -> PyResult<PyObject> {
        let v: Vec<f64> = self.file.grasp.fingers.iter().map(f).collect();
        let n = v.len();
        Ok(array(py, v, &[n])?.unbind())
    }

    /// Sets per-joint values from a (fingers, joints) array through `key(k, l)`.
    fn set_per_joint(
        &mut self,
        py: Python<'_>,
        what: &str,
        values: &Bound<'_, PyAny>,
        key: impl Fn(usize, usize) -> String,
    ) -> PyResult<()> {
        let j = self.uniform_joints(what)?;
        let n = self.file.grasp.fingers.len();
        let data = float_input(
            py,
            values,
            &Expected {
                name: what,
                dims: vec![("fingers", Some(n)), ("joints", Some(j))],
            },
        )?;
        let pairs: Vec<(String, f64)> = (0..n * j)
            .map(|i| (key(i / j + 1, i % j + 1), data[i]))
            .collect();
        self.set_all(py, &pairs)
    }

    /// Sets one value per finger from an (fingers,) array through `key(k)`.
    fn set_per_finger(
        &mut self,
        py: Python<'_>,
        what: &str,
        values: &Bound<'_, PyAny>,
        key: impl Fn(usize) -> String,
    ) -> PyResult<()> {
        let n = self.file.grasp.fingers.len();
        let data = float_input(
            py,
            values,
            &Expected {
                name: what,
                dims: vec![("fingers", Some(n))],
            },
        )?;
        let pairs: Vec<(String, f64)> = data
            .iter()
            .enumerate()
            .map(|(k, &v)| (key(k + 1), v))
            .collect();
        self.set_all(py, &pairs)
    }

    /// Reads a format 1 file from its text; `has_source`: its positions are the user's.
    pub(crate) fn from_text(
        py: Python<'_>,
        text: &str,
        origin: &str,
        has_source: bool,
    ) -> PyResult<Self> {
        let file = file::parse_str(text, origin)
            .map_err(|e| file_error(py, &positioned(e, has_source)))?;
        Ok(PyGrasp { file, has_source })
    }
}

/// Reads a grasp file (TOML) from `path`: a `Grasp` for format 1, a `SpatialGrasp` for
/// format 2 (`format = 2`).
///
/// Raises `GraspError` (a `ValueError`) naming the file, line, column, key and reason when
/// the file is invalid, and when it cannot be read. At most 16 MiB are read (the read
/// itself stops there, so `/dev/zero` is refused at once); a grasp has at most 64
/// fingers of at most 64 joints.
#[pyfunction]
pub(crate) fn load(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let text = file::read_file_capped(&path).map_err(|e| file_error(py, &e))?;
    let origin = path.display().to_string();
    if file::spatial::format_of(&text) == Some(2) {
        return Ok(PySpatialGrasp::from_text(py, &text, &origin)?
            .into_pyobject(py)?
            .into_any());
    }
    let grasp = PyGrasp::from_text(py, &text, &origin, true)?;
    Ok(grasp.into_pyobject(py)?.into_any())
}

/// Reads a grasp file from its text (a `Grasp` for format 1, a `SpatialGrasp` for format
/// 2); `origin` names it in errors (default `"<string>"`). A text longer than 16 MiB is
/// refused (`GraspError`) before it is parsed.
#[pyfunction]
#[pyo3(signature = (text, origin = "<string>"))]
pub(crate) fn loads<'py>(py: Python<'py>, text: &str, origin: &str) -> PyResult<Bound<'py, PyAny>> {
    if file::spatial::format_of(text) == Some(2) {
        return Ok(PySpatialGrasp::from_text(py, text, origin)?
            .into_pyobject(py)?
            .into_any());
    }
    // Text written by `to_toml` of a built grasp (pickles) keeps its positions hidden.
    let grasp = PyGrasp::from_text(py, text, origin, origin != PYTHON_ORIGIN)?;
    Ok(grasp.into_pyobject(py)?.into_any())
}

/// A grasp from a dict with the tables and keys of the grasp file (`format` defaults to 1;
/// `None` values are left out so that the file format's defaults apply).
#[pyfunction]
pub(crate) fn from_dict(py: Python<'_>, table: &Bound<'_, PyDict>) -> PyResult<PyGrasp> {
    let text = toml_text(table)?;
    PyGrasp::from_text(py, &text, PYTHON_ORIGIN, false)
}

#[pymethods]
impl PyGrasp {
    /// Builds a grasp from Python objects, with the grasp file's keys and defaults.
    ///
    /// fingers: a list of `Finger` (or dicts with the keys of a `[[finger]]` table).
    /// gravity: gravity acceleration [g_x, g_y] in the base frame (m/s²).
    /// object: an `Object` (or a dict with the keys of `[object]`).
    /// grip: the squeezing force (N); given, the contact forces are solved
    ///     (`forces.mode = "balance"`); omitted, every contact gives `force` ("explicit").
    /// name: echoed in reports.
    ///
    /// Raises `GraspError` naming the key path (e.g. `finger[2].joint[1].stiffness`).
    #[new]
    #[pyo3(signature = (fingers, *, gravity, object, grip = None, name = None))]
    fn new(
        py: Python<'_>,
        fingers: &Bound<'_, PyAny>,
        gravity: &Bound<'_, PyAny>,
        object: &Bound<'_, PyAny>,
        grip: Option<f64>,
        name: Option<String>,
    ) -> PyResult<Self> {
        let d = PyDict::new(py);
        d.set_item("format", 1)?;
        if let Some(name) = name {
            d.set_item("name", name)?;
        }
        d.set_item("gravity", gravity)?;
        d.set_item("object", object)?;
        if let Some(grip) = grip {
            let forces = PyDict::new(py);
            forces.set_item("mode", "balance")?;
            forces.set_item("grip", grip)?;
            d.set_item("forces", forces)?;
        }
        d.set_item("finger", fingers)?;
        from_dict(py, &d)
    }

    /// The grasp file (TOML, format 1) of this grasp; `graspstab.loads` reads it back to
    /// the same grasp (poses written as `{ x, y, angle }`, forces as the file gave them).
    fn to_toml(&self) -> String {
        self.file.to_toml()
    }

    /// The values of every number matching `key` (file key paths, 1-based `finger[k]` and
    /// `joint[l]`, 0-based array elements, `[*]` for all), in file order, as a 1-D array.
    ///
    /// Examples: `"object.mass"`, `"forces.grip"`, `"finger[*].joint[*].position"`,
    /// `"finger[2].contact.force[0]"`, `"finger[1].tip.contact_angle_deg"`.
    fn get(&self, py: Python<'_>, key: &str) -> PyResult<PyObject> {
        let values = self.file.get(key).map_err(|e| self.error(py, e))?;
        let n = values.len();
        Ok(array(py, values, &[n])?.unbind())
    }

    /// Sets every number matching `key` (see `get`) to `value`; returns how many were set.
    ///
    /// In balance mode the contact forces are solved again; the object frame stays where it
    /// is. The grasp is validated again; on an error (`GraspError`) nothing changes.
    fn set(&mut self, py: Python<'_>, key: &str, value: f64) -> PyResult<usize> {
        let mut next = self.file.clone();
        let n = next.set(key, value).map_err(|e| self.error(py, e))?;
        self.file = next;
        Ok(n)
    }

    /// Every concrete numeric key of this grasp, in file order.
    fn keys(&self) -> Vec<String> {
        self.file.keys()
    }

    /// Analyses the grasp: wrench G, stiffness H (eq 40) in the object frame Σ_bo, their
    /// eigen-decomposition, the finger conditions and the verdict.
    ///
    /// sensitivity: also compute ∂H/∂κ, H_rolling − H_sliding, ∂H/∂m (as `--sensitivity`).
    /// terms: `"full"` (the complete model) or `"structural"` (joint springs and kinematics
    ///     only, no force- or gravity-dependent terms).
    ///
    /// length: the length L (m, > 0) of the scaled eigenvalues (`--length`), overriding
    ///     the grasp's own `length`; default: the largest contact distance.
    ///
    /// Raises `GraspError` naming the finger's key when the grasp cannot be analysed (a
    /// singular finger Jacobian, ...). An unstable grasp is a result, not an error.
    #[pyo3(signature = (sensitivity = false, terms = "full", length = None))]
    pub(crate) fn evaluate(
        &self,
        py: Python<'_>,
        sensitivity: bool,
        terms: &str,
        length: Option<f64>,
    ) -> PyResult<PyAnalysis> {
        let options = Self::options(terms)?;
        let with_length;
        let mut grasp = &self.file.grasp;
        check_length(length)?;
        if let Some(l) = length {
            // Kept in the grasp the analysis stores, so a pickled copy has it too.
            with_length = Grasp {
                length: Some(l),
                ..grasp.clone()
            };
            grasp = &with_length;
        }
        let analysis = analyse(grasp, &options).map_err(|e| self.core_error(py, &e))?;
        let sens = if sensitivity {
            Some(self::sensitivity(grasp, &analysis).map_err(|e| self.core_error(py, &e))?)
        } else {
            None
        };
        Ok(
            PyAnalysis::new(grasp.clone(), analysis, sens, options.terms)
                .with_placements(self.file.placements()),
        )
    }

    /// The contact forces that make this grasp most stable, its configuration fixed.
    ///
    /// Maximises the stability margin (the smallest eigenvalue of D H D, D = diag(1, 1,
    /// 1/length), N/m) subject to object equilibrium under gravity, no tangential force at
    /// sliding contacts, f_min <= -f_x <= f_max at every finger, the friction cones
    /// |f_y| <= mu (-f_x) of rolling contacts (mu = `contact.friction`, else the `mu`
    /// argument), |joint torque| <= `torque_limit` where given, and the
    /// finger stability conditions (a semidefinite program). With `min_grip` = MARGIN it
    /// instead minimises the total normal force with a margin >= MARGIN.
    ///
    /// f_min, f_max: the normal-force bounds (N; defaults 1 and 100).
    /// mu: the friction coefficient of rolling contacts without `friction` (default 0.5,
    ///     `graspstab.DEFAULT_FRICTION`; `float("inf")`: no cone there).
    /// length: the margin's length L (m; default the file's `length`, else the largest
    ///     distance from the object frame to a contact).
    ///
    /// Returns a `ForceOptimum`. Raises `GraspError` naming the binding constraint when no
    /// forces are feasible (e.g. "torque limit of finger-2 joint 1"), `ValueError` for bad
    /// options.
    #[pyo3(signature = (*, f_min = graspstab_core::optimize::DEFAULT_F_MIN, f_max = graspstab_core::optimize::DEFAULT_F_MAX, min_grip = None, length = None, mu = graspstab_core::model::DEFAULT_FRICTION))]
    fn optimize(
        &self,
        py: Python<'_>,
        f_min: f64,
        f_max: f64,
        min_grip: Option<f64>,
        length: Option<f64>,
        mu: f64,
    ) -> PyResult<crate::optimize::PyForceOptimum> {
        let options = graspstab_core::optimize::OptimizeOptions {
            f_min,
            f_max,
            length,
            objective: min_grip.map_or(graspstab_core::optimize::Objective::MaxMargin, |margin| {
                graspstab_core::optimize::Objective::MinGrip { margin }
            }),
            friction: mu,
        };
        crate::optimize::optimize_grasp(py, self, &options)
    }

    /// The grasp as an SVG picture (text): palm, links, joints (revolute as circles,
    /// prismatic as sliders), fingertips, the object surface at each contact, contact
    /// frames, contact-force arrows with a scale legend, the centre of mass and gravity, in
    /// metres in the base frame.
    ///
    /// stiffness: also draw the translational stiffness ellipse and the eigen-directions
    ///     (an unstable direction in a warning colour); raises `GraspError` when the grasp
    ///     cannot be analysed.
    /// width, height: pixels. labels: finger names, force magnitudes, frame axes.
    /// title: default the grasp's name and its verdict.
    /// force_scale: metres of arrow per newton (default: the largest force is drawn 0.6
    ///     times the largest contact-to-object distance).
    /// font_size: of the labels and legend, in pixels (the title is 1.3 times larger).
    /// zoom: the inset that shows the object region magnified (the object, the contacts
    ///     with their frames, forces and labels, the centre of mass and gravity, with a
    ///     scale bar), as `graspstab draw --zoom`: `"auto"` draws it when it magnifies at
    ///     least 2 times, `"on"` always, `"off"` never. Raises `ValueError` for another
    ///     value.
    #[pyo3(signature = (*, stiffness = false, width = 1000, height = 680, labels = true, title = None, force_scale = None, font_size = 16, zoom = "auto"))]
    #[allow(clippy::too_many_arguments)]
    fn draw(
        &self,
        py: Python<'_>,
        stiffness: bool,
        #[pyo3(from_py_with = "crate::counts::width")] width: u32,
        #[pyo3(from_py_with = "crate::counts::height")] height: u32,
        labels: bool,
        title: Option<String>,
        force_scale: Option<f64>,
        #[pyo3(from_py_with = "crate::counts::font_size")] font_size: u32,
        zoom: &str,
    ) -> PyResult<String> {
        let zoom = zoom
            .parse()
            .map_err(|_| bad_option("zoom", zoom, &["auto", "on", "off"]))?;
        let options = DrawOptions {
            stiffness,
            width,
            height,
            labels,
            title,
            force_scale,
            font_size,
            zoom,
            ..DrawOptions::default()
        };
        grasp_picture(py, self, &options)
    }

    /// The grasp as a MuJoCo model (MJCF XML text) that starts in this grasp's equilibrium:
    /// planar in MuJoCo's x-z plane, `qpos` = 0 at the file's configuration, the object a
    /// body `object` with the joints `object_x`, `object_y`, `object_zeta` (its `qpos` is
    /// the displacement (x_o, y_o, zeta_o), so the model's static stiffness is H), joint
    /// springs holding the analysis's joint torques, rolling contacts sticking and sliding
    /// contacts frictionless, each contact starting at its equilibrium depth; with an
    /// object shape the object is its outline (docs/mujoco.md).
    ///
    /// damping: joint damping as a fraction of each joint spring's critical damping
    ///     (default 0.5). contact_stiffness: K of the contacts' solref = (-K, -B), MuJoCo's
    ///     direct stiffness per unit effective mass in 1/s^2 (default 1e7). timestep:
    ///     seconds (default 0.2/sqrt(K)). mu: the friction coefficient of rolling contacts
    ///     without `friction` (default 0.5, `graspstab.DEFAULT_FRICTION`).
    /// Raises `GraspError` for what cannot be exported (a concave fingertip, a concave
    /// object patch without an object shape, a grasp out of equilibrium, a rolling contact
    /// whose force needs more friction than its mu) or analysed.
    ///
    /// Example: `mujoco.MjModel.from_xml_string(gs.load("grasp.toml").to_mjcf())`.
    #[pyo3(signature = (*, damping = None, contact_stiffness = None, timestep = None, mu = None))]
    fn to_mjcf(
        &self,
        py: Python<'_>,
        damping: Option<f64>,
        contact_stiffness: Option<f64>,
        timestep: Option<f64>,
        mu: Option<f64>,
    ) -> PyResult<String> {
        let defaults = MjcfOptions::default();
        let options = MjcfOptions {
            damping_ratio: damping.unwrap_or(defaults.damping_ratio),
            contact_stiffness: contact_stiffness.unwrap_or(defaults.contact_stiffness),
            timestep: timestep.or(defaults.timestep),
            friction: mu.unwrap_or(defaults.friction),
            ..defaults
        };
        to_mjcf(&self.file.grasp, &options).map_err(|e| self.core_error(py, &e))
    }

    // ---- Finger placement (issue 13) ----
    /// A copy with finger `finger` (1-based, as `finger[k]` in keys) placed on the object's
    /// outline (`[object.shape]` needed): at the polar angle `angle` (rad) or `angle_deg`
    /// of the ray from the object-frame origin, or at the perimeter fraction `s` in
    /// [0, 1) (exactly one of them), with the round tip's angle θ_k = `tip_angle` (rad) or
    /// solved when None. The joint positions are solved from this grasp's (the posture
    /// nearest them), as a file's `[finger.place]` is; `placements` gives the records.
    ///
    /// Raises `GraspError` naming the key (`finger[k].place.at.s`, ...) when the finger
    /// cannot be placed there (no shape, a ray crossing twice, unreachable), `ValueError`
    /// for a bad finger number or not exactly one position.
    #[pyo3(signature = (finger, *, angle = None, angle_deg = None, s = None, tip_angle = None))]
    fn place(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = "crate::counts::finger")] finger: usize,
        angle: Option<f64>,
        angle_deg: Option<f64>,
        s: Option<f64>,
        tip_angle: Option<f64>,
    ) -> PyResult<Self> {
        use graspstab_core::placement::grasp::FingerPlace;
        use graspstab_core::placement::outline::OutlineAt;
        let n = self.file.grasp.fingers.len();
        if finger == 0 || finger > n {
            return Err(PyValueError::new_err(format!(
                "finger must be 1..={n} (the grasp has {n} fingers), got {finger}"
            )));
        }
        let at = match (angle, angle_deg, s) {
            (Some(a), None, None) => OutlineAt::Angle(a),
            (None, Some(d), None) => OutlineAt::Angle(d.to_radians()),
            (None, None, Some(s)) => OutlineAt::S(s),
            _ => {
                return Err(PyValueError::new_err(
                    "give exactly one of angle, angle_deg and s",
                ))
            }
        };
        let mut next = self.clone();
        next.file
            .set_place(finger - 1, Some(FingerPlace { at, tip_angle }))
            .map_err(|e| self.error(py, e))?;
        Ok(next)
    }

    /// Per finger (file order): its placement record (a dict with `joint_positions`,
    /// `tip_angle`, `contact_point`, `s`, `object_curvature`, `residual`, as the
    /// `placement` of `graspstab eval`), or None for a finger that is not placed.
    #[getter]
    fn placements(&self, py: Python<'_>) -> PyResult<Vec<Option<PyObject>>> {
        placement_dicts(py, self.file.placements())
    }

    /// The picture of `draw()` for Jupyter; None when the grasp cannot be drawn.
    fn _repr_svg_(&self, py: Python<'_>) -> Option<String> {
        grasp_picture(py, self, &DrawOptions::default()).ok()
    }

    /// A copy that can be changed independently.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    #[pyo3(signature = (_memo = None))]
    fn __deepcopy__(&self, _memo: Option<&Bound<'_, PyAny>>) -> Self {
        self.clone()
    }

    /// Pickling goes through the grasp file text (`to_toml`).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let loads = py.import("graspstab")?.getattr("loads")?;
        PyTuple::new(
            py,
            [
                loads.into_any(),
                PyTuple::new(py, [this.file.to_toml(), this.file.origin.clone()])?.into_any(),
            ],
        )
    }

    /// Grasps are equal when their files are equal (same grasp, same forces mode).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.downcast::<PyGrasp>() {
            Ok(o) => {
                let o = o.borrow();
                o.file.grasp == self.file.grasp && o.file.forces == self.file.forces
            }
            Err(_) => false,
        }
    }

    fn __repr__(&self) -> String {
        let g = &self.file.grasp;
        let forces = match self.file.forces {
            ForcesMode::Explicit => "explicit".to_owned(),
            ForcesMode::Balance { grip } => format!("balance, grip={grip} N"),
        };
        let name = if g.name.is_empty() {
            String::new()
        } else {
            format!("{:?}, ", g.name)
        };
        format!(
            "Grasp({name}fingers={}, joints={:?}, object_mass={} kg, forces={forces})",
            g.fingers.len(),
            self.joint_counts(),
            g.object.mass
        )
    }

    /// The grasp's name (empty when the file gives none).
    #[getter]
    fn name(&self) -> String {
        self.file.grasp.name.clone()
    }

    /// The file name used in errors (`"<python>"` for grasps built from objects).
    #[getter]
    fn origin(&self) -> String {
        self.file.origin.clone()
    }

    /// `"explicit"` or `"balance"` (`forces.mode`).
    #[getter]
    fn forces_mode(&self) -> &'static str {
        match self.file.forces {
            ForcesMode::Explicit => "explicit",
            ForcesMode::Balance { .. } => "balance",
        }
    }

    /// The finger names, in file order.
    #[getter]
    fn finger_names(&self) -> Vec<String> {
        self.file
            .grasp
            .fingers
            .iter()
            .map(|f| f.name.clone())
            .collect()
    }

    /// The number of joints of each finger.
    #[getter]
    fn n_joints(&self) -> Vec<usize> {
        self.joint_counts()
    }

    /// Gravity acceleration [g_x, g_y] in the base frame (m/s²).
    #[getter]
    fn gravity(&self, py: Python<'_>) -> PyResult<PyObject> {
        let g = self.file.grasp.gravity;
        Ok(array(py, vec![g.x, g.y], &[2])?.unbind())
    }

    #[setter]
    fn set_gravity(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let g = float_input(
            py,
            value,
            &Expected {
                name: "gravity",
                dims: vec![("xy", Some(2))],
            },
        )?;
        self.set_all(
            py,
            &[("gravity[0]".into(), g[0]), ("gravity[1]".into(), g[1])],
        )
    }

    /// The object's mass m_o (kg); setting it re-solves the forces in balance mode.
    #[getter]
    fn object_mass(&self) -> f64 {
        self.file.grasp.object.mass
    }

    #[setter]
    fn set_object_mass(&mut self, py: Python<'_>, value: f64) -> PyResult<()> {
        self.set_all(py, &[("object.mass".into(), value)])
    }

    /// The grip (N) of `forces.mode = "balance"`; `None` with explicit forces (setting it
    /// then raises `GraspError`).
    #[getter]
    fn grip(&self) -> Option<f64> {
        match self.file.forces {
            ForcesMode::Balance { grip } => Some(grip),
            ForcesMode::Explicit => None,
        }
    }

    #[setter]
    fn set_grip(&mut self, py: Python<'_>, value: f64) -> PyResult<()> {
        self.set_all(py, &[("forces.grip".into(), value)])
    }

    /// Joint positions q as a (fingers, joints) array (rad, or m for prismatic joints).
    #[getter]
    fn joint_positions(&self, py: Python<'_>) -> PyResult<PyObject> {
        let g = &self.file.grasp;
        self.per_joint(py, "joint_positions", |k, l| {
            g.fingers[k].joints[l].position
        })
    }

    #[setter]
    fn set_joint_positions(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_per_joint(py, "joint_positions", value, |k, l| {
            format!("finger[{k}].joint[{l}].position")
        })
    }

    /// Link masses m_kl as a (fingers, joints) array (kg).
    #[getter]
    fn link_masses(&self, py: Python<'_>) -> PyResult<PyObject> {
        let g = &self.file.grasp;
        self.per_joint(py, "link_masses", |k, l| g.fingers[k].joints[l].mass)
    }

    #[setter]
    fn set_link_masses(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_per_joint(py, "link_masses", value, |k, l| {
            format!("finger[{k}].joint[{l}].mass")
        })
    }

    /// Contact forces Lfk f = [f_x, f_y] (N) as a (fingers, 2) array: the force the object
    /// exerts on finger k in its contact frame Σ_Lfk (f_x < 0 presses). Solved in balance
    /// mode (setting them then raises `GraspError`).
    #[getter]
    fn forces(&self, py: Python<'_>) -> PyResult<PyObject> {
        let fs: Vec<f64> = self
            .file
            .grasp
            .fingers
            .iter()
            .flat_map(|f| [f.contact.force.x, f.contact.force.y])
            .collect();
        let n = fs.len() / 2;
        Ok(array(py, fs, &[n, 2])?.unbind())
    }

    #[setter]
    fn set_forces(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.file.grasp.fingers.len();
        let data = float_input(
            py,
            value,
            &Expected {
                name: "forces",
                dims: vec![("fingers", Some(n)), ("xy", Some(2))],
            },
        )?;
        let pairs: Vec<(String, f64)> = (0..2 * n)
            .map(|i| {
                (
                    format!("finger[{}].contact.force[{}]", i / 2 + 1, i % 2),
                    data[i],
                )
            })
            .collect();
        self.set_all(py, &pairs)
    }

    /// Object surface curvatures κ_ok at the contacts (1/m), a (fingers,) array.
    #[getter]
    fn object_curvatures(&self, py: Python<'_>) -> PyResult<PyObject> {
        self.per_finger(py, |f| f.contact.object_curvature)
    }

    #[setter]
    fn set_object_curvatures(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_per_finger(py, "object_curvatures", value, |k| {
            format!("finger[{k}].contact.object_curvature")
        })
    }

    /// Fingertip curvatures κ_fk (1/m), a (fingers,) array: 1/radius for round tips, the
    /// `curvature` key for tips given by their frame. Setting a round tip's curvature sets
    /// its `radius` to 1/κ_f (κ_f must then be > 0).
    #[getter]
    fn finger_curvatures(&self, py: Python<'_>) -> PyResult<PyObject> {
        self.per_finger(py, Finger::tip_curvature)
    }

    #[setter]
    fn set_finger_curvatures(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.file.grasp.fingers.len();
        let data = float_input(
            py,
            value,
            &Expected {
                name: "finger_curvatures",
                dims: vec![("fingers", Some(n))],
            },
        )?;
        let mut pairs = Vec::with_capacity(n);
        for (k, (finger, &kappa)) in self.file.grasp.fingers.iter().zip(&data).enumerate() {
            match finger.tip {
                Fingertip::Frame { .. } => {
                    pairs.push((format!("finger[{}].tip.curvature", k + 1), kappa))
                }
                Fingertip::Round { .. } => {
                    if !(kappa > 0.0) {
                        return Err(key_error(
                            py,
                            &self.file.origin,
                            &format!("finger[{}].tip.radius", k + 1),
                            format!("a round fingertip has curvature 1/radius > 0 (got κ_f = {kappa}); give the tip a `frame` and `curvature` for flat or concave tips"),
                        ));
                    }
                    pairs.push((format!("finger[{}].tip.radius", k + 1), 1.0 / kappa));
                }
            }
        }
        self.set_all(py, &pairs)
    }
}

// ---- Finger placement (issue 13): `Grasp.place`, `Grasp.placements` ----

/// Per finger its placement record as a dict ([`placement_dict`]), None for a finger
/// that is not placed.
pub(crate) fn placement_dicts(
    py: Python<'_>,
    records: &[Option<graspstab_core::placement::grasp::PlacementRecord>],
) -> PyResult<Vec<Option<PyObject>>> {
    records
        .iter()
        .map(|r| {
            r.as_ref()
                .map(|r| placement_dict(py, r).map(|d| d.into_any().unbind()))
                .transpose()
        })
        .collect()
}

/// A placement record as a dict: `joint_positions` (array), `tip_angle` (rad or None),
/// `contact_point` ((2,) array, object frame), `s`, `object_curvature`, `residual`.
pub(crate) fn placement_dict<'py>(
    py: Python<'py>,
    r: &graspstab_core::placement::grasp::PlacementRecord,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = r.joint_positions.len();
    d.set_item(
        "joint_positions",
        array(py, r.joint_positions.clone(), &[n])?,
    )?;
    d.set_item("tip_angle", r.tip_angle)?;
    d.set_item(
        "contact_point",
        array(py, vec![r.contact_point.x, r.contact_point.y], &[2])?,
    )?;
    d.set_item("s", r.s)?;
    d.set_item("object_curvature", r.object_curvature)?;
    d.set_item("residual", r.residual)?;
    Ok(d)
}
