//! The force decomposition f = f_G + f_I of Svinin et al., eqs (8)-(13).
//!
//! Contact points ρ_i are measured from the centre of mass, forces act *on* the body,
//! and the static equations (2) read Σ f_i = −m g, Σ ρ_i × f_i = 0. Shifting the
//! reference to the geometric centre ρ_c = (1/n) Σ ρ_i (eq 8) makes B_c B_cᵀ block
//! diagonal, diag{nI, J_c}, so the pseudo-inverse is explicit and every part below is
//! O(n) and allocation-free.

use nalgebra::Vector2;

use crate::error::{GraspError, Result};
use crate::se2::cross;

/// ρ_c (eq 8) and J_c (eq 10, planar: Σ |r_i|²) of a planar point set.
fn planar_centre(points: &[Vector2<f64>]) -> Result<(Vector2<f64>, f64)> {
    let n = points.len();
    if n < 2 {
        return Err(GraspError::Invalid(format!(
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
    if !(j_c > 1e-24 * scale) || !j_c.is_finite() {
        return Err(GraspError::Invalid(
            "the contact points coincide: no moment can be balanced".into(),
        ));
    }
    Ok((rho_c, j_c))
}

fn check_len(points: &[Vector2<f64>], out: &[Vector2<f64>], what: &str) -> Result<()> {
    if out.len() != points.len() {
        return Err(GraspError::Invalid(format!(
            "{what}: {} outputs for {} contact points",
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
