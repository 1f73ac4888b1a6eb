//! Two classic grasp quality measures, for comparison with the stability margin: the
//! Ferrari-Canny ε and the smallest singular value of the grasp matrix.
//!
//! Both work on the contact wrenches in the object frame Σ_bo (the frame of H, eq 40):
//! a force f on the object at the contact point p gives the wrench
//! `w = (f_x, f_y, (p × f) / L)`, the torque row divided by the plan's length L so that all
//! three rows are in newtons (as D H D is all in N/m, [`crate::analysis::margin`]).
//! The force of finger k presses along the inward normal n_k (the x axis of Σ_Lfk, eq 12)
//! with the tangent t_k the y axis of Σ_Lfk.
//!
//! * **Ferrari-Canny ε** (Ferrari & Canny 1992, the "L1" measure): the radius of the
//!   largest origin-centred ball inside the convex hull of the wrenches of unit normal
//!   forces, the friction cone of each contact linearised by its two edges
//!   `f = n_k ± μ_k t_k` (one wrench `f = n_k` when μ_k = 0). ε is the smallest distance
//!   from the origin to a facet of the hull (parry's 3-D convex hull), and 0 when the
//!   origin is not strictly inside: fewer than four wrenches, a flat hull, or the origin
//!   within `1e-12·max|w|` of the boundary or outside it.
//! * **σ_min of the grasp matrix** G (3 × m): one column `(n_k, (p_k × n_k)/L)` per
//!   contact and, for a contact that carries tangential force (rolling), one more
//!   `(t_k, (p_k × t_k)/L)`. Its singular values are the square roots of the eigenvalues
//!   of the 3 × 3 matrix G Gᵀ (a sum of one outer product per column, no allocation).
//!   Its round-off (~1e-16·σ_max²) would turn an exact zero into ~1e-8·σ_max, so an
//!   eigenvalue of G Gᵀ below 1e-14·σ_max² counts as 0: singular values under
//!   1e-7·σ_max are reported as 0 (fewer than three columns always leave σ_min = 0).

use nalgebra::{Matrix3, Point3, Vector2, Vector3};

use crate::se2::cross;

/// One contact seen from the object: where it is and how it can push.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactWrench {
    /// The contact point in Σ_bo (m).
    pub point: Vector2<f64>,
    /// The unit inward normal n_k in Σ_bo: the direction a pressing finger pushes.
    pub normal: Vector2<f64>,
    /// μ_k of the linearised friction cone (0: the normal wrench only).
    pub friction: f64,
    /// Whether the contact carries tangential force (a column t_k in the grasp matrix):
    /// true for rolling contacts, false for frictionless sliding ones.
    pub tangential: bool,
}

impl ContactWrench {
    /// The unit tangent t_k = n_k turned by +90° (the y axis of Σ_Lfk).
    pub fn tangent(&self) -> Vector2<f64> {
        Vector2::new(-self.normal.y, self.normal.x)
    }

    /// The wrench `(f, (p × f)/L)` of a force `f` at this contact.
    pub fn wrench(&self, f: &Vector2<f64>, length: f64) -> Vector3<f64> {
        Vector3::new(f.x, f.y, cross(&self.point, f) / length)
    }
}

/// The Ferrari-Canny ε of `contacts` (N: the wrenches are of unit normal forces), torque
/// rows divided by `length` (m, > 0). See the [module documentation](self).
///
/// ```
/// use graspstab_core::plan::quality::{ferrari_canny, ContactWrench};
/// use nalgebra::Vector2;
/// // Two antipodal fingers with friction μ on a disc of radius r, L = r: ε = μ/√(μ²+2).
/// let (mu, r) = (0.5, 0.01);
/// let c = |x: f64| ContactWrench {
///     point: Vector2::new(x, 0.0),
///     normal: Vector2::new(-x.signum(), 0.0),
///     friction: mu,
///     tangential: true,
/// };
/// let eps = ferrari_canny(&[c(r), c(-r)], r);
/// assert!((eps - mu / (mu * mu + 2.0).sqrt()).abs() < 1e-12);
/// ```
pub fn ferrari_canny(contacts: &[ContactWrench], length: f64) -> f64 {
    let mut points = Vec::with_capacity(2 * contacts.len());
    for c in contacts {
        let (n, t) = (c.normal, c.tangent());
        if c.friction > 0.0 {
            for side in [1.0, -1.0] {
                let w = c.wrench(&(n + side * c.friction * t), length);
                points.push(Point3::new(w.x, w.y, w.z));
            }
        } else {
            let w = c.wrench(&n, length);
            points.push(Point3::new(w.x, w.y, w.z));
        }
    }
    epsilon_of_points(&points)
}

/// ε of a wrench set: the smallest distance from the origin to a facet of its hull, 0
/// when the origin is not strictly inside.
fn epsilon_of_points(points: &[Point3<f64>]) -> f64 {
    if points.len() < 4
        || !points
            .iter()
            .all(|p| p.coords.iter().all(|x| x.is_finite()))
    {
        return 0.0;
    }
    let scale = points.iter().map(|p| p.coords.amax()).fold(0.0, f64::max);
    // A flat wrench set (all torques zero, coplanar normals...) has no interior; the hull
    // algorithm would reject it as "almost coplanar" anyway, so it is decided here.
    let gram = points
        .iter()
        .fold(Matrix3::zeros(), |m, p| m + p.coords * p.coords.transpose());
    let (values, _) = crate::linalg::sorted_eigen3(&gram);
    if !(values[0] > 1e-24 * values[2]) {
        return 0.0;
    }
    let hull_points: Vec<parry3d_f64::na::Point3<f64>> = points
        .iter()
        .map(|p| parry3d_f64::na::Point3::new(p.x, p.y, p.z))
        .collect();
    let Ok((vertices, faces)) = parry3d_f64::transformation::try_convex_hull(&hull_points) else {
        return 0.0;
    };
    if vertices.len() < 4 || faces.is_empty() {
        return 0.0;
    }
    let centroid = vertices
        .iter()
        .fold(Vector3::zeros(), |s, v| s + Vector3::new(v.x, v.y, v.z))
        / vertices.len() as f64;
    let mut smallest = f64::INFINITY;
    for face in &faces {
        let [a, b, c] = face.map(|i| {
            let v = vertices[i as usize];
            Vector3::new(v.x, v.y, v.z)
        });
        let normal = (b - a).cross(&(c - a));
        let norm = normal.norm();
        if !(norm > 0.0) {
            continue; // a sliver facet: its neighbours bound the hull there
        }
        // Outward: away from the centroid, which is strictly inside a hull with volume.
        let mut unit = normal / norm;
        if unit.dot(&(a - centroid)) < 0.0 {
            unit = -unit;
        }
        smallest = smallest.min(unit.dot(&a));
    }
    if smallest > 1e-12 * scale && smallest.is_finite() {
        smallest
    } else {
        0.0
    }
}

/// The singular values of the grasp matrix of `contacts` (torque rows divided by
/// `length`), descending; zeros beyond its column count. See the
/// [module documentation](self).
///
/// ```
/// use graspstab_core::plan::quality::{grasp_singular_values, ContactWrench};
/// use nalgebra::Vector2;
/// // Two frictionless fingers squeezing a disc: G = [[-1, 1], [0, 0], [0, 0]], σ = (√2, 0, 0).
/// let c = |x: f64| ContactWrench {
///     point: Vector2::new(x, 0.0),
///     normal: Vector2::new(-x.signum(), 0.0),
///     friction: 0.0,
///     tangential: false,
/// };
/// let s = grasp_singular_values(&[c(0.01), c(-0.01)], 0.01);
/// assert!((s[0] - 2f64.sqrt()).abs() < 1e-15 && s[1] == 0.0 && s[2] == 0.0);
/// ```
pub fn grasp_singular_values(contacts: &[ContactWrench], length: f64) -> Vector3<f64> {
    let mut ggt = Matrix3::zeros();
    let mut columns = 0;
    for c in contacts {
        let w = c.wrench(&c.normal, length);
        ggt += w * w.transpose();
        columns += 1;
        if c.tangential {
            let w = c.wrench(&c.tangent(), length);
            ggt += w * w.transpose();
            columns += 1;
        }
    }
    let (values, _) = crate::linalg::sorted_eigen3(&ggt);
    // Ascending eigenvalues of G Gᵀ ≥ 0 up to round-off: σ descending.
    let cut = 1e-14 * values[2];
    let sigma = |i: usize, rank: usize| {
        if columns < rank || !(values[i] > cut) {
            0.0
        } else {
            values[i].sqrt()
        }
    };
    Vector3::new(sigma(2, 1), sigma(1, 2), sigma(0, 3))
}
