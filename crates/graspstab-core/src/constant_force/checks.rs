//! Validation of constant-force inputs and the conversions between the row layout of the
//! public API (one row per contact) and the 3-vectors the formulas use (z = 0 in the plane).

use nalgebra::{DMatrix, DVector, Vector2, Vector3};

use crate::constant_force::decomposition::{check_collinear_balance, contacts_error};
use crate::error::{GraspError, Result};

/// Contact points closer than this fraction of the largest |ρ_i| count as one point.
const COINCIDENCE_TOLERANCE: f64 = 1e-12;

/// `Ok` for 2 and 3, the `dim` error otherwise.
pub(crate) fn check_dim(dim: usize) -> Result<()> {
    if dim == 2 || dim == 3 {
        Ok(())
    } else {
        Err(GraspError::OutOfRange {
            key: "dim".into(),
            reason: format!("must be 2 or 3, got {dim}"),
        })
    }
}

/// The first non-finite value as a [`GraspError::NonFinite`] naming `key`.
pub(crate) fn check_finite(key: &str, values: impl IntoIterator<Item = f64>) -> Result<()> {
    match values.into_iter().find(|v| !v.is_finite()) {
        Some(value) => Err(GraspError::NonFinite {
            key: key.into(),
            value,
        }),
        None => Ok(()),
    }
}

/// Mass finite and ≥ 0, gravity finite.
pub(crate) fn check_body(mass: f64, gravity: &Vector3<f64>) -> Result<()> {
    check_finite("mass", [mass])?;
    if mass < 0.0 {
        return Err(GraspError::OutOfRange {
            key: "mass".into(),
            reason: format!("must be ≥ 0, got {mass}"),
        });
    }
    check_finite("gravity", gravity.iter().copied())
}

/// Enough contacts for `dim`, finite, pairwise distinct and — in space — not all on one
/// line (with the specific error when that line cannot carry the weight `mg`).
pub(crate) fn check_points(pts: &[Vector3<f64>], dim: usize, mg: Vector3<f64>) -> Result<()> {
    for (i, p) in pts.iter().enumerate() {
        check_finite(&format!("contact[{}].point", i + 1), p.iter().copied())?;
    }
    let size = pts.iter().map(|p| p.norm()).fold(0.0, f64::max);
    for (i, p) in pts.iter().enumerate() {
        for (j, q) in pts.iter().enumerate().skip(i + 1) {
            if !((p - q).norm() > COINCIDENCE_TOLERANCE * size) {
                return Err(GraspError::OutOfRange {
                    key: format!("contact[{}].point", j + 1),
                    reason: format!(
                        "coincides with contact[{}]: their virtual spring (eq 14) has no \
                         length and the grasp matrix (eq 9) loses rank",
                        i + 1
                    ),
                });
            }
        }
    }
    if dim == 3 && pts.len() >= 2 {
        check_collinear_balance(pts, mg)?;
    }
    // Two spatial contacts whose line gravity has no moment about (checked above) have a
    // well-defined K (eq 5); J_c is singular and its pseudo-inverse decomposes the forces.
    if pts.len() < 2 {
        return Err(contacts_error(format!(
            "a {} constant-force analysis needs at least 2 contacts, got {}",
            if dim == 2 { "planar" } else { "spatial" },
            pts.len(),
        )));
    }
    Ok(())
}

/// Forces as many as points, finite.
pub(crate) fn check_forces(pts: &[Vector3<f64>], forces: &[Vector3<f64>]) -> Result<()> {
    if forces.len() != pts.len() {
        return Err(contacts_error(format!(
            "{} forces for {} contact points",
            forces.len(),
            pts.len()
        )));
    }
    for (i, f) in forces.iter().enumerate() {
        check_finite(&format!("contact[{}].force", i + 1), f.iter().copied())?;
    }
    Ok(())
}

/// A 2- or 3-vector as a 3-vector (z = 0 in the plane).
pub(crate) fn embed_vector(v: &DVector<f64>) -> Vector3<f64> {
    Vector3::new(
        v.get(0).copied().unwrap_or(0.0),
        v.get(1).copied().unwrap_or(0.0),
        v.get(2).copied().unwrap_or(0.0),
    )
}

/// Rows (n × 2 or n × 3) as 3-vectors.
pub(crate) fn embed_rows(m: &DMatrix<f64>) -> Vec<Vector3<f64>> {
    m.row_iter()
        .map(|r| {
            Vector3::new(
                r[0],
                r.get(1).copied().unwrap_or(0.0),
                r.get(2).copied().unwrap_or(0.0),
            )
        })
        .collect()
}

/// 3-vectors as rows with `dim` columns.
pub(crate) fn rows_of(v: &[Vector3<f64>], dim: usize) -> DMatrix<f64> {
    DMatrix::from_fn(v.len(), dim, |i, c| v[i][c])
}

/// The first `dim` components of a 3-vector.
pub(crate) fn truncate(v: &Vector3<f64>, dim: usize) -> DVector<f64> {
    DVector::from_iterator(dim, v.iter().take(dim).copied())
}

/// 3-vectors to planar ones (drops z).
pub(crate) fn planar(v: &[Vector3<f64>]) -> Vec<Vector2<f64>> {
    v.iter().map(|p| Vector2::new(p.x, p.y)).collect()
}

/// Planar vectors to 3-vectors with z = 0.
pub(crate) fn lift(v: &[Vector2<f64>]) -> Vec<Vector3<f64>> {
    v.iter().map(|p| Vector3::new(p.x, p.y, 0.0)).collect()
}
