//! The force decomposition f = f_G + f_I of Svinin et al., eqs (8)-(13).
//!
//! Contact points ρ_i are measured from the centre of mass, forces act *on* the body,
//! and the static equations (2) read Σ f_i = −m g, Σ ρ_i × f_i = 0. Shifting the
//! reference to the geometric centre ρ_c = (1/n) Σ ρ_i (eq 8) makes B_c B_cᵀ block
//! diagonal, diag{nI, J_c}, so the pseudo-inverse is explicit and every part below is
//! O(n) and allocation-free.
//!
//! Planar (eqs 8-13 with Ω(r) r' = r × r' a scalar) and spatial versions live side by side;
//! the planar ones are what [`crate::forces::balance`] uses.

use nalgebra::{Matrix3, SymmetricEigen, Vector2, Vector3};

use crate::error::{GraspError, Result};
use crate::se2::cross;

/// An [`GraspError::OutOfRange`] about the contact set (key `contacts`).
pub(crate) fn contacts_error(reason: String) -> GraspError {
    GraspError::OutOfRange {
        key: "contacts".into(),
        reason,
    }
}

/// ρ_c (eq 8) and J_c (eq 10, planar: Σ |r_i|²) of a planar point set.
fn planar_centre(points: &[Vector2<f64>]) -> Result<(Vector2<f64>, f64)> {
    let n = points.len();
    if n < 2 {
        return Err(contacts_error(format!(
            "a planar force decomposition needs at least 2 contact points, got {n}"
        )));
    }
    let rho_c = points.iter().fold(Vector2::zeros(), |a, p| a + p) / n as f64;
    let j_c: f64 = points.iter().map(|p| (p - rho_c).norm_squared()).sum();
    let scale: f64 = points
        .iter()
        .map(|p| p.norm_squared())
        .sum::<f64>()
        .max(1e-300);
    if !j_c.is_finite() {
        return Err(contacts_error(
            "the contact points are not finite numbers".into(),
        ));
    }
    if !(j_c > 1e-24 * scale) {
        return Err(contacts_error(
            "all contact points coincide: no moment can be balanced (J_c = 0, eq 10)".into(),
        ));
    }
    Ok((rho_c, j_c))
}

fn check_len<P, O>(points: &[P], out: &[O], what: &str) -> Result<()> {
    if out.len() != points.len() {
        return Err(GraspError::Invalid(format!(
            "{what}: {} vectors for {} contact points",
            out.len(),
            points.len()
        )));
    }
    Ok(())
}

/// The gravity-balancing forces f_G = B_o⁺ Φ_o (eq 12) of a planar body of mass `mass`
/// under gravity `gravity`: the minimum-norm contact forces (on the body) that hold it.
///
/// Planar form of eq (12): `f_Gi = −m g / n + (r_i^⊥ / J_c) (ρ_c × m g)` with
/// `r_i^⊥ = Ω r_i`.
///
/// ```
/// use graspstab_core::constant_force::planar_gravity_part;
/// use nalgebra::Vector2;
/// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
/// let mut f = [Vector2::zeros(); 2];
/// planar_gravity_part(&pts, 0.1, Vector2::new(0.0, -9.8), &mut f).unwrap();
/// assert!((f[0] - Vector2::new(0.0, 0.49)).norm() < 1e-15);
/// ```
pub fn planar_gravity_part(
    points: &[Vector2<f64>],
    mass: f64,
    gravity: Vector2<f64>,
    out: &mut [Vector2<f64>],
) -> Result<()> {
    check_len(points, out, "planar_gravity_part")?;
    let (rho_c, j_c) = planar_centre(points)?;
    let mg = mass * gravity;
    let n = points.len() as f64;
    let moment = cross(&rho_c, &mg) / j_c;
    for (p, o) in points.iter().zip(out.iter_mut()) {
        let r = p - rho_c;
        *o = -mg / n + Vector2::new(-r.y, r.x) * moment;
    }
    Ok(())
}

/// The internal part f_I = P_I φ (eq 13) of arbitrary forces `phi`: the component of
/// `phi` that exerts no net force and no net moment on the body.
///
/// Planar form: `f_Ii = φ_i − (1/n) Σ φ_k − r_i^⊥ (Σ r_k × φ_k) / J_c`.
///
/// ```
/// use graspstab_core::constant_force::planar_internal_part;
/// use nalgebra::Vector2;
/// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
/// let squeeze = [Vector2::new(-1.0, 0.0), Vector2::new(1.0, 0.0)];
/// let mut f = [Vector2::zeros(); 2];
/// planar_internal_part(&pts, &squeeze, &mut f).unwrap();
/// assert!((f[0] - squeeze[0]).norm() < 1e-15); // a pure squeeze is already internal
/// ```
pub fn planar_internal_part(
    points: &[Vector2<f64>],
    phi: &[Vector2<f64>],
    out: &mut [Vector2<f64>],
) -> Result<()> {
    check_len(points, out, "planar_internal_part")?;
    check_len(points, phi, "planar_internal_part")?;
    let (rho_c, j_c) = planar_centre(points)?;
    let n = points.len() as f64;
    let mut sum = Vector2::zeros();
    let mut moment = 0.0;
    for (p, f) in points.iter().zip(phi) {
        sum += f;
        moment += cross(&(p - rho_c), f);
    }
    let mean = sum / n;
    let moment = moment / j_c;
    for ((p, f), o) in points.iter().zip(phi).zip(out.iter_mut()) {
        let r = p - rho_c;
        *o = f - mean - Vector2::new(-r.y, r.x) * moment;
    }
    Ok(())
}

/// ρ_c (eq 8), J_c = Σ Ωᵀ(r_i) Ω(r_i) = Σ (|r_i|² I − r_i r_iᵀ) (eq 10) and J_c⁻¹ of a
/// spatial point set. J_c is positive definite unless the points are collinear; for two
/// contacts (always collinear) the pseudo-inverse J_c⁺ is returned instead, three or more
/// collinear contacts are an error.
pub(crate) fn spatial_centre(
    points: &[Vector3<f64>],
) -> Result<(Vector3<f64>, Matrix3<f64>, Matrix3<f64>)> {
    let n = points.len();
    if n < 2 {
        return Err(contacts_error(format!(
            "a spatial force decomposition needs at least 3 non-collinear contact points, got {n}"
        )));
    }
    let rho_c = points.iter().fold(Vector3::zeros(), |a, p| a + p) / n as f64;
    let mut j_c = Matrix3::zeros();
    for p in points {
        let r = p - rho_c;
        j_c += Matrix3::identity() * r.norm_squared() - r * r.transpose();
    }
    if !j_c.iter().all(|v| v.is_finite()) {
        return Err(contacts_error(
            "the contact points are not finite numbers".into(),
        ));
    }
    let scale: f64 = points
        .iter()
        .map(|p| p.norm_squared())
        .sum::<f64>()
        .max(1e-300);
    let eigen = SymmetricEigen::new(j_c);
    let (lo, hi) = eigen
        .eigenvalues
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if !(hi > 1e-24 * scale) {
        return Err(contacts_error(
            "all contact points coincide: no moment can be balanced (J_c = 0, eq 10)".into(),
        ));
    }
    let inverse = if lo > 1e-10 * hi {
        j_c.try_inverse()
    } else if n == 2 {
        // Two contacts on the line u: J_c = s (I − u uᵀ), s = Σ |r_i|², whose
        // pseudo-inverse (I − u uᵀ)/s gives the minimum-norm decomposition (eqs 12, 13
        // with B_o⁺): B_o B_oᵀ = diag(n I, J_c) about ρ_c, so B_o⁺ = B_oᵀ diag(I/n, J_c⁺).
        // Moments about u cannot be balanced; callers check that there are none.
        let u = (points[0] - points[1]).normalize();
        let s = points
            .iter()
            .map(|p| (p - rho_c).norm_squared())
            .sum::<f64>();
        Some((Matrix3::identity() - u * u.transpose()) / s)
    } else {
        None
    };
    let Some(inv) = inverse else {
        return Err(contacts_error(format!(
            "the {n} contact points are collinear: J_c (eq 10) is singular, so no moment about \
             their common line can be balanced; a spatial analysis needs at least 3 \
             non-collinear contacts"
        )));
    };
    Ok((rho_c, j_c, inv))
}

/// The direction of the line through all `points` when they are collinear (and not all
/// equal), `None` otherwise.
pub(crate) fn common_line(points: &[Vector3<f64>]) -> Option<Vector3<f64>> {
    let first = points.first()?;
    let far = points
        .iter()
        .max_by(|a, b| (*a - first).norm().total_cmp(&(*b - first).norm()))?;
    let line = far - first;
    let length = line.norm();
    if !(length > 0.0) {
        return None;
    }
    let u = line / length;
    let collinear = points
        .iter()
        .all(|p| !((p - first).cross(&u).norm() > 1e-10 * length));
    collinear.then_some(u)
}

/// Collinear contacts (two contacts always are) can hold a weight `mg` only if its moment
/// about their common line vanishes, i.e. gravity lies in the plane of the centre of mass
/// and the line. The [`GraspError::InfeasibleBalance`] when it does not.
pub(crate) fn check_collinear_balance(points: &[Vector3<f64>], mg: Vector3<f64>) -> Result<()> {
    let (Some(u), Some(first)) = (common_line(points), points.first()) else {
        return Ok(());
    };
    // Forces at points of the line have no moment about it; the weight acts at the origin
    // (the centre of mass).
    let moment = (-first).cross(&mg).dot(&u);
    let scale = points.iter().map(|p| p.norm()).fold(0.0, f64::max) * mg.norm();
    if moment.abs() > 1e-9 * scale {
        return Err(GraspError::InfeasibleBalance {
            reason: format!(
                "the {} contacts lie on one line and cannot hold the weight: it has a moment of \
                 {moment:.6e} N·m about that line (gravity must lie in the plane of the centre \
                 of mass and the contacts)",
                points.len()
            ),
        });
    }
    Ok(())
}

/// Like [`planar_gravity_part`] in space: f_G = B_o⁺ Φ_o (eq 12),
/// `f_Gi = (Ωᵀ(r_i) J_c⁻¹ Ω(ρ_c) − I/n) m g = −m g/n + (J_c⁻¹ (ρ_c × m g)) × r_i`.
///
/// Needs 2 contacts or at least 3 non-collinear ones. Two contacts can hold a body only if
/// gravity has no moment about their line (it lies in the plane of the centre of mass and
/// both contacts; else [`GraspError::InfeasibleBalance`]); J_c is then singular and its
/// pseudo-inverse gives the minimum-norm f_G.
///
/// ```
/// use graspstab_core::constant_force::spatial_gravity_part;
/// use nalgebra::Vector3;
/// let pts = [Vector3::new(0.02, 0.0, 0.0), Vector3::new(-0.01, 0.02, 0.0), Vector3::new(-0.01, -0.02, 0.0)];
/// let mut f = [Vector3::zeros(); 3];
/// spatial_gravity_part(&pts, 0.3, Vector3::new(0.0, 0.0, -9.8), &mut f).unwrap();
/// let total: Vector3<f64> = f.iter().sum();
/// assert!((total - Vector3::new(0.0, 0.0, 0.3 * 9.8)).norm() < 1e-12);
/// ```
pub fn spatial_gravity_part(
    points: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
    out: &mut [Vector3<f64>],
) -> Result<()> {
    check_len(points, out, "spatial_gravity_part")?;
    let mg = mass * gravity;
    check_collinear_balance(points, mg)?;
    let (rho_c, _, j_inv) = spatial_centre(points)?;
    let n = points.len() as f64;
    let mu = j_inv * rho_c.cross(&mg);
    for (p, o) in points.iter().zip(out.iter_mut()) {
        *o = -mg / n + mu.cross(&(p - rho_c));
    }
    Ok(())
}

/// Like [`planar_internal_part`] in space: f_I = P_I φ (eq 13),
/// `f_Ii = φ_i − (1/n) Σ φ_k − Ωᵀ(r_i) J_c⁻¹ Σ r_k × φ_k`.
///
/// ```
/// use graspstab_core::constant_force::spatial_internal_part;
/// use nalgebra::Vector3;
/// let pts = [Vector3::new(0.02, 0.0, 0.0), Vector3::new(-0.01, 0.02, 0.0), Vector3::new(-0.01, -0.02, 0.01)];
/// let phi = [Vector3::new(1.0, 2.0, 3.0), Vector3::zeros(), Vector3::zeros()];
/// let mut f = [Vector3::zeros(); 3];
/// spatial_internal_part(&pts, &phi, &mut f).unwrap();
/// let total: Vector3<f64> = f.iter().sum();
/// assert!(total.norm() < 1e-12);
/// ```
pub fn spatial_internal_part(
    points: &[Vector3<f64>],
    phi: &[Vector3<f64>],
    out: &mut [Vector3<f64>],
) -> Result<()> {
    check_len(points, out, "spatial_internal_part")?;
    check_len(points, phi, "spatial_internal_part")?;
    let (rho_c, _, j_inv) = spatial_centre(points)?;
    let n = points.len() as f64;
    let mut sum = Vector3::zeros();
    let mut moment = Vector3::zeros();
    for (p, f) in points.iter().zip(phi) {
        sum += f;
        moment += (p - rho_c).cross(f);
    }
    let mean = sum / n;
    let w = j_inv * moment;
    for ((p, f), o) in points.iter().zip(phi).zip(out.iter_mut()) {
        *o = f - mean - w.cross(&(p - rho_c));
    }
    Ok(())
}
