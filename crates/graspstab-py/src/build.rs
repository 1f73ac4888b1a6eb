//! Grasps built from Python values: a dict (or builder objects with a `_table()` method)
//! with the tables and keys of the grasp file is written as TOML and read by the file
//! parser, so defaults, checks and error messages (with key paths such as
//! `finger[2].joint[1].stiffness`) are exactly those of the file format. `None` values
//! are left out (the format's default applies).

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use toml::Value;

/// The name used as the "file" of errors in grasps built from Python objects.
pub(crate) const PYTHON_ORIGIN: &str = "<python>";

/// The key path of a child, in the file's notation (`finger[2]`, `gravity[0]`).
fn child_path(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_owned()
    } else {
        format!("{parent}.{key}")
    }
}

fn element_path(parent: &str, index: usize, tables: bool) -> String {
    // Arrays of tables are numbered from 1 in key paths, number arrays from 0.
    format!("{parent}[{}]", if tables { index + 1 } else { index })
}

fn type_error(path: &str, obj: &Bound<'_, PyAny>) -> PyErr {
    let type_name = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    PyTypeError::new_err(format!(
        "{path}: cannot use a value of type {type_name} in a grasp (numbers, strings, booleans, lists, dicts and the graspstab builder objects are accepted)"
    ))
}

/// A Python value as a TOML value; `None` for Python `None` (key left out).
fn value(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Option<Value>> {
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(b) = obj.downcast::<PyBool>() {
        return Ok(Some(Value::Boolean(b.is_true())));
    }
    if let Ok(i) = obj.downcast::<PyInt>() {
        return Ok(Some(match i.extract::<i64>() {
            Ok(v) => Value::Integer(v),
            Err(_) => Value::Float(i.extract::<f64>()?),
        }));
    }
    if let Ok(f) = obj.downcast::<PyFloat>() {
        return Ok(Some(Value::Float(f.value())));
    }
    if let Ok(s) = obj.downcast::<PyString>() {
        return Ok(Some(Value::String(s.extract::<String>()?)));
    }
    if let Ok(d) = obj.downcast::<PyDict>() {
        return table(d, path).map(|t| Some(Value::Table(t)));
    }
    if obj.downcast::<PyList>().is_ok() || obj.downcast::<PyTuple>().is_ok() {
        return array(obj, path).map(Some);
    }
    if obj.hasattr("_table")? {
        return value(&obj.call_method0("_table")?, path);
    }
    // NumPy arrays and scalars (np.float64 is a float already; np.int64, np.float32 are not).
    if obj.hasattr("tolist")? && obj.hasattr("dtype")? {
        return value(&obj.call_method0("tolist")?, path);
    }
    Err(type_error(path, obj))
}

fn array(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    let items: Vec<Bound<'_, PyAny>> = obj.try_iter()?.collect::<PyResult<_>>()?;
    let tables = items
        .iter()
        .any(|i| i.downcast::<PyDict>().is_ok() || i.hasattr("_table").unwrap_or(false));
    let mut out = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let p = element_path(path, i, tables);
        match value(item, &p)? {
            Some(v) => out.push(v),
            None => {
                return Err(PyTypeError::new_err(format!(
                    "{p}: None is not allowed inside a list"
                )))
            }
        }
    }
    Ok(Value::Array(out))
}

fn table(d: &Bound<'_, PyDict>, path: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{}: table keys must be strings",
                if path.is_empty() { "grasp" } else { path }
            ))
        })?;
        if let Some(v) = value(&v, &child_path(path, &key))? {
            t.insert(key, v);
        }
    }
    Ok(t)
}

/// The grasp-file text of a top-level dict (with `format` defaulting to 1).
pub(crate) fn toml_text(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let mut t = table(d, "")?;
    t.entry("format").or_insert(Value::Integer(1));
    toml::to_string(&t)
        .map_err(|e| PyTypeError::new_err(format!("cannot write the grasp as TOML: {e}")))
}
