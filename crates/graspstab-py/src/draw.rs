//! Pictures ([`graspstab_core::draw`]): `Grasp.draw()` / `_repr_svg_` (the grasp as SVG)
//! and `graspstab.sweep_plot` (the panels of Figs 3c-h for one swept key).

use graspstab_core::analysis::analyse;
use graspstab_core::draw::{self, DrawOptions};
use graspstab_core::file::{sweep_title, unit_of};
use graspstab_core::GraspError;
use pyo3::prelude::*;

use crate::arrays::{float_input, Expected};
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
/// values: a sequence or 1-D numpy array of floats. unit: the key's unit for the axis
/// label; default: inferred from the key, as `graspstab sweep --plot` does (`"kg"` for
/// `object.mass`, `"rad"` or `"m"` for a joint position by the joint's kind). title:
/// default `"NAME: KEY varied"`. font_size: of the labels, in pixels.
/// Raises `GraspError` for an unknown key or a value it cannot take; samples that cannot
/// be analysed are gaps in the curves, hatched, with the reason in a legend line.
#[pyfunction]
#[pyo3(signature = (grasp, key, values, *, unit = None, title = None, terms = "full", font_size = 15))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep_plot(
    py: Python<'_>,
    grasp: &PyGrasp,
    key: &str,
    values: &Bound<'_, PyAny>,
    unit: Option<String>,
    title: Option<String>,
    terms: &str,
    #[pyo3(from_py_with = "crate::counts::font_size")] font_size: u32,
) -> PyResult<String> {
    let options = PyGrasp::options(terms)?;
    let values = float_input(
        py,
        values,
        &Expected {
            name: "values",
            dims: vec![("N", None)],
        },
    )?;
    let mut work = grasp.file.clone();
    work.get(key).map_err(|e| grasp.error(py, e))?;
    let unit = unit.unwrap_or_else(|| unit_of(&grasp.file, key));
    let title = title.unwrap_or_else(|| sweep_title(&grasp.file, key));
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
    let plot_options = draw::PlotOptions {
        font_size,
        ..Default::default()
    };
    draw::sweep_svg_with(&plot, &plot_options).map_err(|e| grasp.core_error(py, &e))
}
