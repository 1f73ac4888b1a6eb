//! The stiffness tensor of constant forces (Svinin et al., eqs 3-7) and the closed forms
//! of its gravity part (eqs 20-22).

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::constant_force::decomposition::spatial_centre;
use crate::error::Result;

/// Ω(a): the cross-product matrix, Ω(a) b = a × b (the operator of eqs 9, 10, 20).
///
/// ```
/// use graspstab_core::constant_force::skew;
/// use nalgebra::Vector3;
/// let (a, b) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert_eq!(skew(&a) * b, a.cross(&b));
/// ```
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    a.cross_matrix()
}

/// The point ρ after the finite rotation θ, Rodrigues' form as printed in eq (3):
/// `ρ(θ) = ρ + θ × (ρ + ½ θ × ρ) / (1 + ¼ θᵀθ)` (θ = 2 tan(φ/2) · axis).
///
/// ```
/// use graspstab_core::constant_force::finite_rotation;
/// use nalgebra::Vector3;
/// // θ = 2 tan(π/4) z = 2 z turns x by a right angle.
/// let p = finite_rotation(&Vector3::new(0.0, 0.0, 2.0), &Vector3::x());
/// assert!((p - Vector3::y()).norm() < 1e-15);
/// ```
pub fn finite_rotation(theta: &Vector3<f64>, rho: &Vector3<f64>) -> Vector3<f64> {
    rho + theta.cross(&(rho + theta.cross(rho) * 0.5)) / (1.0 + 0.25 * theta.norm_squared())
}

/// The potential Π(θ) − Π(0) = −Σ f_iᵀ (ρ_i(θ) − ρ_i) of constant forces (eq 4), summed from
/// the displacements so no digits cancel. In equilibrium it equals
/// `½ θᵀ K θ / (1 + ¼ θᵀθ)`.
///
/// ```
/// use graspstab_core::constant_force::{potential, stiffness_tensor};
/// use nalgebra::Vector3;
/// let pts = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()];
/// let f: Vec<_> = pts.iter().map(|p| p * 3.0).collect(); // in equilibrium
/// let k = stiffness_tensor(&pts, &f);
/// let theta = Vector3::new(0.2, -0.4, 0.9);
/// let closed = 0.5 * theta.dot(&(k * theta)) / (1.0 + 0.25 * theta.norm_squared());
/// assert!((potential(&pts, &f, &theta) - closed).abs() < 1e-14);
/// ```
pub fn potential(points: &[Vector3<f64>], forces: &[Vector3<f64>], theta: &Vector3<f64>) -> f64 {
    points
        .iter()
        .zip(forces)
        .map(|(p, f)| -f.dot(&(finite_rotation(theta, p) - p)))
        .sum()
}

/// The stiffness tensor K = Σ (ρ_iᵀ f_i) I − ρ_i f_iᵀ (eq 5). Its symmetric part is the
/// Hessian of Π(θ) at θ = 0; K − Kᵀ = Ω(Σ ρ_i × f_i), zero in equilibrium.
///
/// ```
/// use graspstab_core::constant_force::stiffness_tensor;
/// use nalgebra::Vector3;
/// // Stretching forces f_i = k ρ_i (eq 7): K is k times an inertia tensor, positive definite.
/// let pts = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()];
/// let f: Vec<_> = pts.iter().map(|p| p * 2.0).collect();
/// let k = stiffness_tensor(&pts, &f);
/// assert!((k - nalgebra::Matrix3::identity() * 8.0).norm() < 1e-15);
/// ```
pub fn stiffness_tensor(points: &[Vector3<f64>], forces: &[Vector3<f64>]) -> Matrix3<f64> {
    points
        .iter()
        .zip(forces)
        .fold(Matrix3::zeros(), |k, (p, f)| {
            k + Matrix3::identity() * p.dot(f) - p * f.transpose()
        })
}

/// The planar rotational stiffness K = Σ ρ_iᵀ f_i (eq 6).
///
/// ```
/// use graspstab_core::constant_force::planar_stiffness;
/// use nalgebra::Vector2;
/// // Yamada Example 1 squeezed with 10 N at ±2 cm: K = −0.4 N·m/rad (compression destabilises).
/// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
/// let f = [Vector2::new(-10.0, 0.49), Vector2::new(10.0, 0.49)];
/// assert!((planar_stiffness(&pts, &f) + 0.4).abs() < 1e-15);
/// ```
pub fn planar_stiffness(points: &[Vector2<f64>], forces: &[Vector2<f64>]) -> f64 {
    points.iter().zip(forces).map(|(p, f)| p.dot(f)).sum()
}

/// (ρ_c, f_c, J_c, μ_c) of eq (20).
type GravityInvariants = (Vector3<f64>, Vector3<f64>, Matrix3<f64>, Vector3<f64>);

/// ρ_c, f_c = −m g, J_c and μ_c = J_c⁻¹ m_c with m_c = −ρ_c × f_c (the quantities of eq 20).
fn gravity_invariants(
    points: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
) -> Result<GravityInvariants> {
    let (rho_c, j_c, j_inv) = spatial_centre(points)?;
    let f_c = -mass * gravity;
    let mu_c = j_inv * (-rho_c.cross(&f_c));
    Ok((rho_c, f_c, j_c, mu_c))
}

/// The gravity-induced stiffness in the form of eq (20):
/// `K_G = Ωᵀ(f_c) Ω(ρ_c) + Σ r_i μ_cᵀ Ωᵀ(r_i)`. Equals K(f_G) for f_G of eq (12).
///
/// ```
/// use graspstab_core::constant_force::{gravity_stiffness_eq20, spatial_gravity_part, stiffness_tensor};
/// use nalgebra::Vector3;
/// let pts = [Vector3::new(0.03, 0.0, 0.01), Vector3::new(-0.01, 0.02, 0.0), Vector3::new(-0.01, -0.02, -0.02)];
/// let g = Vector3::new(0.0, 0.0, -9.8);
/// let mut f_g = [Vector3::zeros(); 3];
/// spatial_gravity_part(&pts, 0.2, g, &mut f_g).unwrap();
/// let k_g = gravity_stiffness_eq20(&pts, 0.2, g).unwrap();
/// assert!((k_g - stiffness_tensor(&pts, &f_g)).norm() < 1e-14);
/// ```
pub fn gravity_stiffness_eq20(
    points: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
) -> Result<Matrix3<f64>> {
    let (rho_c, f_c, _, mu_c) = gravity_invariants(points, mass, gravity)?;
    let first = skew(&f_c).transpose() * skew(&rho_c);
    Ok(points.iter().fold(first, |k, p| {
        let r = p - rho_c;
        k + r * mu_c.transpose() * skew(&r).transpose()
    }))
}

/// The gravity-induced stiffness through the geometric invariants, eq (21):
/// `K_G = Ωᵀ(ρ_c) Ω(f_c) + Ω(μ_c) {J_c − σ I}`, σ = ½ tr J_c. Symmetric, and equal to
/// eq (20); `tr K_G = 2 ρ_cᵀ f_c`, so (22) is necessary in space.
///
/// ```
/// use graspstab_core::constant_force::{gravity_stiffness_eq20, gravity_stiffness_eq21};
/// use nalgebra::Vector3;
/// let pts = [Vector3::new(0.03, 0.0, 0.01), Vector3::new(-0.01, 0.02, 0.0), Vector3::new(-0.01, -0.02, -0.02)];
/// let g = Vector3::new(0.0, 0.0, -9.8);
/// let a = gravity_stiffness_eq20(&pts, 0.2, g).unwrap();
/// let b = gravity_stiffness_eq21(&pts, 0.2, g).unwrap();
/// assert!((a - b).norm() < 1e-14 && (b - b.transpose()).norm() < 1e-14);
/// ```
pub fn gravity_stiffness_eq21(
    points: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
) -> Result<Matrix3<f64>> {
    let (rho_c, f_c, j_c, mu_c) = gravity_invariants(points, mass, gravity)?;
    let sigma = 0.5 * j_c.trace();
    Ok(skew(&rho_c).transpose() * skew(&f_c) + skew(&mu_c) * (j_c - Matrix3::identity() * sigma))
}

/// The split K_G = K'_G + K''_G of eqs (23)-(24): K'_G = ½ {Ωᵀ(ρ_c) Ω(f_c) + Ωᵀ(f_c) Ω(ρ_c)},
/// K''_G = ½ {Ω(μ_c) J_c − J_c Ω(μ_c)}. K''_G vanishes when J_c ∝ I (regular polyhedra).
///
/// ```
/// use graspstab_core::constant_force::{gravity_stiffness_eq21, gravity_stiffness_parts};
/// use nalgebra::Vector3;
/// let pts = [Vector3::new(0.03, 0.0, 0.01), Vector3::new(-0.01, 0.02, 0.0), Vector3::new(-0.01, -0.02, -0.02)];
/// let g = Vector3::new(0.0, 0.0, -9.8);
/// let (k1, k2) = gravity_stiffness_parts(&pts, 0.2, g).unwrap();
/// assert!((k1 + k2 - gravity_stiffness_eq21(&pts, 0.2, g).unwrap()).norm() < 1e-14);
/// ```
pub fn gravity_stiffness_parts(
    points: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
) -> Result<(Matrix3<f64>, Matrix3<f64>)> {
    let (rho_c, f_c, j_c, mu_c) = gravity_invariants(points, mass, gravity)?;
    let first = skew(&rho_c).transpose() * skew(&f_c);
    let second = skew(&mu_c) * j_c;
    Ok((
        (first + first.transpose()) * 0.5,
        (second - j_c * skew(&mu_c)) * 0.5,
    ))
}

/// The eigenvalues of K'_G by eq (25), ascending: ρ_cᵀ f_c and
/// (ρ_cᵀ f_c ± |ρ_c| |f_c|)/2. By Cauchy's inequality (26) one is negative unless
/// ρ_c ∥ f_c.
///
/// ```
/// use graspstab_core::constant_force::eq25_eigenvalues;
/// use nalgebra::Vector3;
/// let l = eq25_eigenvalues(&Vector3::new(0.0, 0.01, 0.0), &Vector3::new(0.0, 1.0, 1.0));
/// // ρ_cᵀ f_c = 0.01, |ρ_c| |f_c| = 0.01 √2: (0.01 ∓ 0.01 √2)/2 on either side of 0.01.
/// let half_root2 = 0.5 * std::f64::consts::SQRT_2;
/// assert!((l[0] - 0.01 * (0.5 - half_root2)).abs() < 1e-15, "{l:?}");
/// assert!((l[1] - 0.01).abs() < 1e-15, "{l:?}");
/// assert!((l[2] - 0.01 * (0.5 + half_root2)).abs() < 1e-15, "{l:?}");
/// ```
pub fn eq25_eigenvalues(rho_c: &Vector3<f64>, f_c: &Vector3<f64>) -> [f64; 3] {
    let dot = rho_c.dot(f_c);
    let product = rho_c.norm() * f_c.norm();
    let mut l = [dot, 0.5 * (dot - product), 0.5 * (dot + product)];
    l.sort_by(f64::total_cmp);
    l
}
