//! Integer arguments that count something (samples, pixels, points, a finger number).
//!
//! pyo3 converts a Python `int` to `usize`/`u32` with an `OverflowError` for a negative
//! or too large value, and only `TypeError`s get the argument's name. These converters,
//! used with `#[pyo3(from_py_with = "counts::NAME")]`, raise a `ValueError` that names the
//! argument and the accepted range instead; a non-integer stays pyo3's `TypeError`.

use pyo3::exceptions::{PyOverflowError, PyValueError};
use pyo3::prelude::*;

/// `obj` as a `T` (whose largest value is `max`), or a `ValueError` naming `name`.
fn count<T: TryFrom<u64>>(obj: &Bound<'_, PyAny>, name: &str, max: u64) -> PyResult<T> {
    let out_of_range = || {
        let got = obj.str().map(|s| s.to_string()).unwrap_or_default();
        PyValueError::new_err(format!(
            "{name} must be an integer in 0..={max} (got {got})"
        ))
    };
    match obj.extract::<u64>() {
        Ok(v) => T::try_from(v).map_err(|_| out_of_range()),
        Err(e) if e.is_instance_of::<PyOverflowError>(obj.py()) => Err(out_of_range()),
        Err(e) => Err(e),
    }
}

macro_rules! named_counts {
    ($($name:ident: $t:ty),* $(,)?) => {$(
        #[doc = concat!("The `", stringify!($name), "` argument (see the module).")]
        pub(crate) fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$t> {
            // Lossless: every count type here is at most 64 bits wide.
            count::<$t>(obj, stringify!($name), <$t>::MAX as u64)
        }
    )*};
}

named_counts!(samples: usize, width: u32, height: u32, font_size: u32, n: usize, finger: usize);
