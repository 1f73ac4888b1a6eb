//! Integer arguments that count something (samples, pixels, points, a finger number, a
//! seed): one converter for the whole API.
//!
//! pyo3 converts a Python `int` to `usize`/`u32` with an `OverflowError` for a negative
//! or too large value, and takes `True` for 1. [`count`] converts by hand instead: any
//! object with `__index__` (a NumPy integer too); a negative or too large value is a
//! `graspstab.GraspError` (a `ValueError`) whose key is the argument; a bool or a
//! non-integer is a `TypeError` naming it. The `from_py_with` converters below apply it to
//! an argument of that name.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyBool;

use crate::build::PYTHON_ORIGIN;
use crate::errors::{key_error, type_name};

/// `obj` as a count in 0..=`max`, the errors naming the argument `name` (see the module).
pub(crate) fn count(obj: &Bound<'_, PyAny>, name: &str, max: u64) -> PyResult<u64> {
    let py = obj.py();
    if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{name} must be an integer, not a bool"
        )));
    }
    let index = py
        .import("operator")?
        .call_method1("index", (obj,))
        .map_err(|_| {
            PyTypeError::new_err(format!("{name} must be an integer, got {}", type_name(obj)))
        })?;
    if index.lt(0)? {
        return Err(key_error(
            py,
            PYTHON_ORIGIN,
            name,
            format!("must be an integer in 0..={max} (>= 0), not {index}"),
        ));
    }
    match index.extract::<u64>() {
        Ok(v) if v <= max => Ok(v),
        _ => Err(key_error(
            py,
            PYTHON_ORIGIN,
            name,
            format!("must be an integer in 0..={max} (at most {max}), not {index}"),
        )),
    }
}

macro_rules! named_counts {
    ($($name:ident: $t:ty),* $(,)?) => {$(
        #[doc = concat!("The `", stringify!($name), "` argument (see the module).")]
        pub(crate) fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$t> {
            // Lossless both ways: every count type here is at most 64 bits wide, and the
            // value is at most its MAX.
            count(obj, stringify!($name), <$t>::MAX as u64).map(|v| v as $t)
        }
    )*};
}

named_counts!(samples: usize, width: u32, height: u32, font_size: u32, n: usize, finger: usize);
