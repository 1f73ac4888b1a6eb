//! Pictures ([`graspstab_core::draw`]): `Grasp.draw()` / `_repr_svg_` (the grasp as SVG)
//! and `graspstab.sweep_plot` (the panels of Figs 3c-h for one swept key).

use graspstab_core::analysis::analyse;
use graspstab_core::draw::{self, DrawOptions};
use graspstab_core::GraspError;
use pyo3::prelude::*;

use crate::grasp::PyGrasp;

/// The SVG picture of `grasp`: with its analysis when it can be analysed (the title then
/// gives the verdict); `stiffness` needs the analysis (its error is raised).
pub(crate) fn grasp_picture(
    py: Python<'_>,
    grasp: &PyGrasp,
    options: &DrawOptions,
) -> PyResult<String> {
    let g = &grasp.file.grasp;
    let analysis = match analyse(g, &Default::default()) {
        Ok(a) => Some(a),
        Err(e) if options.stiffness => return Err(grasp.core_error(py, &e)),
        Err(_) => None,
    };
    draw::grasp_svg(g, analysis.as_ref(), options).map_err(|e| grasp.core_error(py, &e))
}

/// Draws the quantities of `grasp` against the file key `key` set to each of `values`
/// (contact forces, joint torques, finger stability conditions, each eigenvalue of H),
/// with the zero line, the unstable range shaded and the stability boundary marked, like
/// the paper's Figures 3c-h. Returns the SVG text.
///
/// unit: the unit of the key for the axis label (e.g. `"kg"`); title: default `key`.
/// Raises `GraspError` for an unknown key or a value it cannot take; samples that cannot
/// be analysed are gaps in the curves.
#[pyfunction]
#[pyo3(signature = (grasp, key, values, *, unit = "", title = None, terms = "full"))]
pub(crate) fn sweep_plot(
    py: Python<'_>,
    grasp: &PyGrasp,
    key: &str,
    values: Vec<f64>,
    unit: &str,
    title: Option<String>,
    terms: &str,
) -> PyResult<String> {
    let options = PyGrasp::options(terms)?;
    let mut work = grasp.file.clone();
    work.get(key).map_err(|e| grasp.error(py, e))?;
    let title = title.unwrap_or_else(|| key.to_owned());
    let plot = draw::sweep(
        title,
        key,
        unit,
        values,
        |v| {
            work.set(key, v).map_err(|e| GraspError::OutOfRange {
                key: e.key,
                reason: format!("{} (sweep value {v})", e.reason),
            })?;
            Ok(work.grasp.clone())
        },
        &options,
    )
    .map_err(|e| grasp.core_error(py, &e))?;
    draw::sweep_svg(&plot).map_err(|e| grasp.core_error(py, &e))
}
