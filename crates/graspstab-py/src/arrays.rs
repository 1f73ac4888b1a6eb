//! NumPy conversions: small nalgebra values out, validated float64 arrays in.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use numpy::{
    PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

/// A flat row-major vector (of `f64`, `bool`, `u8`, ...) as a NumPy array of `shape`,
/// without a copy.
pub(crate) fn array<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, data).reshape(shape)?.into_any())
}

/// A 3×3 matrix as a (3, 3) array.
pub(crate) fn mat3<'py>(py: Python<'py>, m: &Matrix3<f64>) -> PyResult<Bound<'py, PyAny>> {
    array(py, (0..9).map(|i| m[(i / 3, i % 3)]).collect(), &[3, 3])
}

/// A 3-vector as a (3,) array.
pub(crate) fn vec3<'py>(py: Python<'py>, v: &Vector3<f64>) -> PyResult<Bound<'py, PyAny>> {
    array(py, v.iter().copied().collect(), &[3])
}

/// A dynamic matrix as a 2-D array.
pub(crate) fn dmat<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyAny>> {
    let (r, c) = m.shape();
    array(py, (0..r * c).map(|i| m[(i / c, i % c)]).collect(), &[r, c])
}

/// A dynamic vector as a 1-D array.
pub(crate) fn dvec<'py>(py: Python<'py>, v: &DVector<f64>) -> PyResult<Bound<'py, PyAny>> {
    array(py, v.iter().copied().collect(), &[v.len()])
}

/// Rows (e.g. a stability condition) as a 2-D array.
pub(crate) fn rows<'py>(py: Python<'py>, r: &[Vec<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let n = r.len();
    let m = r.first().map_or(0, Vec::len);
    array(py, r.iter().flatten().copied().collect(), &[n, m])
}

/// The expected shape of an input, for messages: dimension names and sizes
/// (`None` = any size, bound to the first dimension of the first array seen).
pub(crate) struct Expected<'a> {
    pub name: &'a str,
    pub dims: Vec<(&'a str, Option<usize>)>,
}

impl Expected<'_> {
    fn describe(&self) -> String {
        let sizes: Vec<String> = self
            .dims
            .iter()
            .map(|(n, s)| s.map_or((*n).to_owned(), |s| s.to_string()))
            .collect();
        let names: Vec<&str> = self.dims.iter().map(|(n, _)| *n).collect();
        let one = if sizes.len() == 1 { "," } else { "" };
        format!("({}{one}) = ({}{one})", sizes.join(", "), names.join(", "))
    }
}

/// `obj` as a C-contiguous float64 array of the expected shape, borrowed when it is one
/// already (no copy), converted otherwise.
///
/// Accepts float64 arrays as they are, other real NumPy dtypes (integers, float32) and
/// nested lists/tuples of numbers converted to float64. A complex, boolean, object or
/// string array is a `TypeError`; a wrong shape a `ValueError` naming the expected shape.
pub(crate) fn float_array<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    expected: &Expected<'_>,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let np = py.import("numpy")?;
    let arr = if obj.downcast::<PyUntypedArray>().is_ok() {
        obj.clone()
    } else if obj.downcast::<PyList>().is_ok() || obj.downcast::<PyTuple>().is_ok() {
        np.call_method1("asarray", (obj,))?
    } else {
        return Err(PyTypeError::new_err(format!(
            "{}: expected a float64 array of shape {}, got {}",
            expected.name,
            expected.describe(),
            obj.get_type().name()?
        )));
    };
    let untyped = arr.downcast::<PyUntypedArray>()?;
    let kind: char = untyped.dtype().getattr("kind")?.extract()?;
    if !matches!(kind, 'f' | 'i' | 'u') {
        return Err(PyTypeError::new_err(format!(
            "{}: expected real numbers (float64) of shape {}, got dtype {}",
            expected.name,
            expected.describe(),
            untyped.dtype().str()?
        )));
    }
    let shape = untyped.shape().to_vec();
    let matches = shape.len() == expected.dims.len()
        && shape
            .iter()
            .zip(&expected.dims)
            .all(|(got, (_, want))| want.is_none_or(|w| w == *got));
    if !matches {
        return Err(PyValueError::new_err(format!(
            "{}: expected shape {}, got {:?}",
            expected.name,
            expected.describe(),
            shape
        )));
    }
    let ready = arr
        .downcast::<PyArrayDyn<f64>>()
        .is_ok_and(|a| a.is_c_contiguous());
    let floats = if ready {
        arr
    } else {
        let kwargs = pyo3::types::PyDict::new(py);
        kwargs.set_item("dtype", np.getattr("float64")?)?;
        np.call_method("ascontiguousarray", (arr,), Some(&kwargs))?
    };
    Ok(floats.downcast_into::<PyArrayDyn<f64>>()?.readonly())
}

/// [`float_array`] copied into a vector (C order), for small inputs.
pub(crate) fn float_input(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    expected: &Expected<'_>,
) -> PyResult<Vec<f64>> {
    Ok(float_array(py, obj, expected)?.as_slice()?.to_vec())
}

/// The first dimension of an array-like, when it has one (for sizing a batch).
pub(crate) fn leading_len(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    Ok(shape(py, obj)?.first().copied())
}

/// The number of dimensions of an array-like (`numpy.ndim`).
pub(crate) fn ndim(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    py.import("numpy")?.call_method1("ndim", (obj,))?.extract()
}

/// The shape of an array-like (`numpy.shape`).
pub(crate) fn shape(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    py.import("numpy")?.call_method1("shape", (obj,))?.extract()
}
