//! Python bindings of graspstab: `import graspstab`.
//!
//! Thin glue over `graspstab-core`: grasp files are read, written and changed by
//! [`graspstab_core::file`], analysed by [`graspstab_core::analysis`], reported by
//! [`graspstab_core::report`]; this crate only converts between Python/NumPy and Rust
//! values, maps errors to `graspstab.GraspError`, and runs batches and plans without the
//! GIL.
//!
//! The compiled module is `graspstab._graspstab`; the Python package `graspstab`
//! (`python/graspstab/__init__.py`) re-exports it with the builder classes and stubs.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod analysis;
mod arrays;
mod batch;
mod boundary;
mod build;
mod constant_force;
mod counts;
mod draw;
mod errors;
mod grasp;
mod optimize;
mod plan;
mod shape;
mod spatial;

use pyo3::prelude::*;

/// The compiled part of the `graspstab` package.
#[pymodule]
fn _graspstab(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<grasp::PyGrasp>()?;
    m.add_class::<analysis::PyAnalysis>()?;
    m.add_class::<optimize::PyForceOptimum>()?;
    m.add_class::<analysis::PyFingerResult>()?;
    m.add_class::<batch::PyBatchResult>()?;
    m.add_class::<constant_force::PyConstantForce>()?;
    m.add_class::<shape::PyShape>()?;
    m.add_class::<spatial::PySpatialGrasp>()?;
    m.add_class::<spatial::PySpatialAnalysis>()?;
    m.add_class::<plan::PyPlanner>()?;
    m.add_class::<plan::PyPlanSamples>()?;
    m.add_class::<plan::PyPlannedGrasp>()?;
    m.add_class::<plan::PyPlanResult>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_planner_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_plan_samples_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_plan_result_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(grasp::load, m)?)?;
    m.add_function(wrap_pyfunction!(grasp::loads, m)?)?;
    m.add_function(wrap_pyfunction!(grasp::from_dict, m)?)?;
    m.add_function(wrap_pyfunction!(batch::evaluate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(boundary::boundaries, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_batch_result_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::_analysis_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(draw::sweep_plot, m)?)?;
    m.add_function(wrap_pyfunction!(constant_force::constant_force, m)?)?;
    m.add_function(wrap_pyfunction!(constant_force::constant_force_loads, m)?)?;
    m.add_function(wrap_pyfunction!(constant_force::constant_force_load, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The reason codes in the bit order of `BatchResult.reason_flags`.
    m.add(
        "REASONS",
        pyo3::types::PyTuple::new(m.py(), graspstab_core::analysis::ReasonCodes::CODES)?,
    )?;
    // The codes of the planner's rejections: `PlanResult.rejection` holds i + 1 for
    // `REJECTIONS[i]` (0: a stable grasp).
    let rejections: Vec<&str> = graspstab_core::plan::Rejection::ALL
        .iter()
        .map(|r| r.code())
        .collect();
    m.add("REJECTIONS", pyo3::types::PyTuple::new(m.py(), rejections)?)?;
    // The friction coefficient assumed at rolling contacts without `friction` (optimize,
    // plan, to_mjcf) and the required friction above which `Analysis.warnings` warns.
    m.add("DEFAULT_FRICTION", graspstab_core::model::DEFAULT_FRICTION)?;
    m.add(
        "REQUIRED_FRICTION_WARNING",
        graspstab_core::analysis::advice::REQUIRED_FRICTION_WARNING,
    )?;
    Ok(())
}
