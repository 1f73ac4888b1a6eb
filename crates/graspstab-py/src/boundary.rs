//! `graspstab.boundaries`: where the verdict changes as one key varies
//! (`graspstab_core::boundary`), as the dict of `graspstab boundary`'s JSON.

use graspstab_core::boundary::{stability_boundaries, BoundaryOptions};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::analysis::json_to_py;
use crate::grasp::PyGrasp;

/// Finds the values of `key` between `lower` and `upper` at which the grasp changes
/// between stable, unstable and invalid: the heaviest object it holds
/// (`boundaries(g, "object.mass", 0, 2)`), the least grip that holds it
/// (`"forces.grip"`), the joint range over which it is stable.
///
/// The interval is sampled at `samples` evenly spaced values (both ends included), then
/// every change between neighbours is narrowed by bisection to `tolerance` times the
/// interval's width. Returns the dict of `graspstab boundary`'s JSON (without `file`):
/// `key`, `lower`, `upper`, `at_lower`, `at_upper` ("stable", "unstable" or "invalid"),
/// `boundaries` (each with `value`, and `below` / `above`: `value`, `state`,
/// `eigenvalues`, `scaled_eigenvalues`, `reasons`) and `evaluations`. Changes closer together than the sample
/// spacing can be missed: raise `samples`. The GIL is released while it runs.
// The keyword arguments are the Python API.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (grasp, key, lower, upper, *, samples = 65, tolerance = 1e-12, terms = "full"))]
pub(crate) fn boundaries<'py>(
    py: Python<'py>,
    grasp: &PyGrasp,
    key: &str,
    lower: f64,
    upper: f64,
    #[pyo3(from_py_with = "crate::counts::samples")] samples: usize,
    tolerance: f64,
    terms: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let options = BoundaryOptions {
        samples,
        tolerance,
        analysis: PyGrasp::options(terms)?,
    };
    let file = &grasp.file;
    let found = py
        .allow_threads(|| stability_boundaries(file, key, lower, upper, &options))
        .map_err(|e| grasp.error(py, e))?;
    let value = serde_json::to_value(&found).map_err(|e| PyValueError::new_err(e.to_string()))?;
    json_to_py(py, &value, false)
}
