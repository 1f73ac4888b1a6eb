//! JSON shapes of nalgebra values in the constant-force report: matrices as arrays of rows,
//! vectors as flat arrays (the layout of the reference vectors in `tests/vectors/svinin`).

use nalgebra::{DMatrix, DVector};
use serde::ser::{SerializeSeq, Serializer};

/// A matrix as an array of its rows.
pub(crate) fn rows<S: Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(m.nrows()))?;
    for r in m.row_iter() {
        seq.serialize_element(&r.iter().copied().collect::<Vec<f64>>())?;
    }
    seq.end()
}

/// An optional matrix as an array of rows or `null`.
pub(crate) fn opt_rows<S: Serializer>(m: &Option<DMatrix<f64>>, s: S) -> Result<S::Ok, S::Error> {
    match m {
        Some(m) => rows(m, s),
        None => s.serialize_none(),
    }
}

/// A vector as a flat array.
pub(crate) fn vector<S: Serializer>(v: &DVector<f64>, s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter())
}

/// The columns of a matrix as an array (eigenvectors: `[i]` belongs to eigenvalue `i`).
pub(crate) fn columns<S: Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(m.ncols()))?;
    for c in m.column_iter() {
        seq.serialize_element(&c.iter().copied().collect::<Vec<f64>>())?;
    }
    seq.end()
}

/// An optional vector as a flat array or `null`.
pub(crate) fn opt_vector<S: Serializer>(v: &Option<DVector<f64>>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(v) => vector(v, s),
        None => s.serialize_none(),
    }
}
