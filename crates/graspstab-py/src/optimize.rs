//! `Grasp.optimize(...)` and its result `graspstab.ForceOptimum`
//! ([`graspstab_core::optimize`]).

use graspstab_core::file::ForcesMode;
use graspstab_core::optimize::{
    margin_at_own_forces, optimize, ForceOptimum, OptimizeError, OptimizeOptions,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::analysis::PyAnalysis;
use crate::arrays::array;
use crate::errors::key_error;
use crate::grasp::PyGrasp;

/// The contact forces that make a grasp most stable (`Grasp.optimize`), with what they
/// give. `forces` is an (n, 2) array of `[f_x, f_y]` per finger (the `contact.force`
/// convention: f_x < 0 presses); `margin` (N/m) the smallest eigenvalue of D H D at them,
/// D = diag(1, 1, 1/length); `active` the constraints that hold with equality.
#[pyclass(module = "graspstab", name = "ForceOptimum", frozen)]
pub struct PyForceOptimum {
    optimum: ForceOptimum,
    grasp: PyGrasp,
    file_margin: Option<f64>,
    friction: f64,
}

#[pymethods]
impl PyForceOptimum {
    /// The optimal contact forces, one row `[f_x, f_y]` per finger (N).
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self
            .optimum
            .forces
            .iter()
            .flat_map(|f| [f.x, f.y])
            .collect();
        array(py, flat, &[self.optimum.forces.len(), 2])
    }

    /// The stability margin at the optimal forces, by the analysis (N/m).
    #[getter]
    fn margin(&self) -> f64 {
        self.optimum.margin
    }

    /// The solver's margin t (N/m); None for the least squeeze (no matrix inequality).
    #[getter]
    fn solver_margin(&self) -> Option<f64> {
        self.optimum
            .solver_margin
            .is_finite()
            .then_some(self.optimum.solver_margin)
    }

    /// The length L of the margin (m).
    #[getter]
    fn length(&self) -> f64 {
        self.optimum.length
    }

    /// The total normal force Σ(−f_x) (N).
    #[getter]
    fn total_normal_force(&self) -> f64 {
        self.optimum.total_normal_force
    }

    /// The margin at the grasp's own forces (N/m), None if they cannot be analysed.
    #[getter]
    fn file_margin(&self) -> Option<f64> {
        self.file_margin
    }

    /// min_grip only: True when the least squeeze already has the required margin.
    #[getter]
    fn least_squeeze(&self) -> bool {
        self.optimum.least_squeeze
    }

    /// The active constraints: dicts with `code` (`min_force`, `max_force`,
    /// `friction_cone`, `torque_limit`, `margin`), `finger` (name or None), `joint`
    /// (1-based or None), `side` (±1 or None) and `message`.
    #[getter]
    fn active<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let g = &self.optimum.grasp;
        self.optimum
            .active
            .iter()
            .map(|a| {
                let d = PyDict::new(py);
                d.set_item("code", a.code())?;
                d.set_item("finger", a.finger().map(|k| g.fingers[k].name.clone()))?;
                d.set_item("joint", a.joint_number())?;
                d.set_item("side", a.side())?;
                d.set_item("message", a.describe(g))?;
                Ok(d)
            })
            .collect()
    }

    /// The friction coefficient assumed at rolling contacts without `friction` (the `mu`
    /// argument; `inf`: no cone there).
    #[getter]
    fn mu(&self) -> f64 {
        self.friction
    }

    /// Per finger on a force bound at the optimum: dicts `{"finger": name, "bound":
    /// "min_force" | "max_force" | "friction_cone"}`.
    #[getter]
    fn binding<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let g = &self.optimum.grasp;
        self.optimum
            .finger_bounds()
            .iter()
            .flatten()
            .map(|a| {
                let d = PyDict::new(py);
                d.set_item("finger", a.finger().map(|k| g.fingers[k].name.clone()))?;
                d.set_item("bound", a.code())?;
                Ok(d)
            })
            .collect()
    }

    /// A sentence when every finger sits on a force bound, so that the bounds decide the
    /// answer (e.g. all at f_min: "the margin rises as the squeeze falls, so your f_min
    /// decides"); None when some finger's force is inside its bounds.
    #[getter]
    fn bounds_decide(&self) -> Option<String> {
        self.optimum.bounds_decide(&self.optimum.grasp)
    }

    /// The solver's report: `{"status": ..., "iterations": ...}`.
    #[getter]
    fn solver<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("status", self.optimum.solver.status)?;
        d.set_item("iterations", self.optimum.solver.iterations)?;
        Ok(d)
    }

    /// A copy of the grasp with the optimal forces (explicit forces).
    #[getter]
    fn grasp(&self) -> PyGrasp {
        self.grasp.clone()
    }

    /// The analysis at the optimal forces.
    #[getter]
    fn analysis(&self) -> PyAnalysis {
        PyAnalysis::new(
            self.optimum.grasp.clone(),
            self.optimum.analysis.clone(),
            None,
            graspstab_core::Terms::Full,
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "ForceOptimum(margin={:.6e} N/m, total_normal_force={:.6} N, active={:?})",
            self.optimum.margin,
            self.optimum.total_normal_force,
            self.optimum
                .active
                .iter()
                .map(|a| a.code())
                .collect::<Vec<_>>()
        )
    }
}

/// `Grasp.optimize`: see the method's docstring in `grasp.rs`.
pub(crate) fn optimize_grasp(
    py: Python<'_>,
    grasp: &PyGrasp,
    options: &OptimizeOptions,
) -> PyResult<PyForceOptimum> {
    let core = &grasp.file.grasp;
    let optimum = py
        .allow_threads(|| optimize(core, options))
        .map_err(|e| match e {
            OptimizeError::Grasp(g) => grasp.core_error(py, &g),
            OptimizeError::InvalidOption { .. } => PyValueError::new_err(e.to_string()),
            other => key_error(py, &grasp.file.origin, "", other.to_string()),
        })?;
    let file_margin = margin_at_own_forces(core, optimum.length).ok();
    let mut copy = grasp.clone();
    copy.file.grasp = optimum.grasp.clone();
    copy.file.forces = ForcesMode::Explicit;
    Ok(PyForceOptimum {
        optimum,
        grasp: copy,
        file_margin,
        friction: options.friction,
    })
}
