//! Errors to Python: every [`FileError`] (and every core error, located in the grasp's
//! file) becomes a `graspstab.GraspError` (a `ValueError`) with `key`, `reason`, `file`,
//! `line` and `column` attributes. The exception class is defined in Python
//! (`graspstab/_errors.py`) so that it pickles and has a normal constructor.

use graspstab_core::file::FileError;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::PyType;

static GRASP_ERROR: GILOnceCell<Py<PyType>> = GILOnceCell::new();

fn grasp_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    GRASP_ERROR.import(py, "graspstab._errors", "GraspError")
}

/// A `graspstab.GraspError` for a file error.
pub(crate) fn file_error(py: Python<'_>, e: &FileError) -> PyErr {
    let made = grasp_error_type(py)
        .and_then(|t| t.call1((e.to_string(), &e.key, &e.reason, &e.file, e.line, e.column)));
    match made {
        Ok(instance) => PyErr::from_value(instance),
        Err(err) => err,
    }
}

/// A `graspstab.GraspError` about a key without a file position (e.g. a batch input).
pub(crate) fn key_error(py: Python<'_>, file: &str, key: &str, reason: impl Into<String>) -> PyErr {
    file_error(
        py,
        &FileError {
            file: file.to_owned(),
            line: None,
            column: None,
            key: key.to_owned(),
            reason: reason.into(),
        },
    )
}

/// A `ValueError` for a bad option value (`terms="..."`, `on_error="..."`).
pub(crate) fn bad_option(name: &str, got: &str, allowed: &[&str]) -> PyErr {
    PyValueError::new_err(format!(
        "{name} must be one of {} (got {got:?})",
        allowed
            .iter()
            .map(|a| format!("{a:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// The name of `obj`'s type, for error messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}
