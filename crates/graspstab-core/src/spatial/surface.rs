//! Object surfaces near a contact: the solid shapes (sphere, ellipsoid, cylinder side) with
//! their exact normal and shape operator K_o (eq 1.3 of the spatial model), the nearest surface
//! point of a contact (the file checks), and the contact patch the analysis uses.
//!
//! The stiffness needs the surface only to second order at the contact (the spatial model
//! §1.7: the tangential second-order terms are multiplied by the tangential part of the
//! closure multiplier, which is zero), so every surface enters the analysis as a
//! [`ContactPatch`]: the contact point, its outward normal, a tangent basis and K_o, with
//! the regular chart of the osculating quadric over the tangent plane,
//! `y(s) = y₀ + s₁t₁ + s₂t₂ − ½ sᵀK s n₀`, whose normal is `n(s) ∝ n₀ + (K s)₁t₁ + (K s)₂t₂`.
//!
//! ```
//! use graspstab_core::spatial::{surface::nearest_point, SolidShape};
//! use nalgebra::Vector3;
//! let e = SolidShape::Ellipsoid { semi_axes: Vector3::new(0.03, 0.02, 0.01) };
//! let near = nearest_point(&e, &Vector3::new(0.031, 0.0, 0.0));
//! assert!((near.point - Vector3::new(0.03, 0.0, 0.0)).norm() < 1e-15);
//! assert!((near.distance - 0.001).abs() < 1e-15);
//! assert!((near.normal - Vector3::x()).norm() < 1e-15);
//! ```

use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};

use super::model::{ObjectCurvature, SolidShape};
use super::se3::Real;

/// The weights w of the shape's quadric `F(y) = Σ w_i y_i² − 1` (F < 0 inside; the
/// cylinder ignores z).
pub(crate) fn quadric_weights(shape: &SolidShape) -> Vector3<f64> {
    match shape {
        SolidShape::Sphere { radius } => Vector3::repeat(1.0 / (radius * radius)),
        SolidShape::Ellipsoid { semi_axes } => semi_axes.map(|a| 1.0 / (a * a)),
        SolidShape::Cylinder { radius, .. } => {
            let w = 1.0 / (radius * radius);
            Vector3::new(w, w, 0.0)
        }
    }
}

/// The outward unit normal of the shape's surface at (or through) the point `y`
/// (object frame): `∇F/|∇F|`.
pub fn normal(shape: &SolidShape, y: &Vector3<f64>) -> Vector3<f64> {
    quadric_weights(shape).component_mul(y).normalize()
}

/// An orthonormal tangent basis `[t₁ t₂]` at the unit normal `n`, with (n, t₁, t₂)
/// right-handed; `t₁` is the projection of `hint` onto the tangent plane when it is not
/// within 1e-6 rad of ±n, else of the coordinate axis least aligned with n.
pub fn tangent_basis(n: &Vector3<f64>, hint: &Vector3<f64>) -> Matrix3x2<f64> {
    let mut t1 = hint - n * n.dot(hint);
    if !(t1.norm() > 1e-6 * hint.norm()) {
        let i = n.iamin();
        let e = Vector3::from_fn(|r, _| if r == i { 1.0 } else { 0.0 });
        t1 = e - n * n.dot(&e);
    }
    let t1 = t1.normalize();
    Matrix3x2::from_columns(&[t1, n.cross(&t1)])
}

/// The shape operator `K_o = Tᵀ ∇²F T / |∇F|` (eq 1.3) of the shape's surface at the
/// surface point `y` in the tangent basis `t` (2×2, symmetric; I/R for a sphere,
/// diag(1/R, 0) for a cylinder in its (circumferential, axial) basis).
pub fn curvature(shape: &SolidShape, y: &Vector3<f64>, t: &Matrix3x2<f64>) -> Matrix2<f64> {
    let w = quadric_weights(shape);
    let grad = 2.0 * w.component_mul(y);
    let hess = Matrix3x2::from_fn(|r, c| 2.0 * w[r] * t[(r, c)]);
    (t.transpose() * hess) / grad.norm()
}

/// The surface point nearest a point, its distance and the outward normal there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearestPoint {
    /// The nearest surface point (object frame).
    pub point: Vector3<f64>,
    /// The outward unit normal there.
    pub normal: Vector3<f64>,
    /// Distance from the given point to the surface (≥ 0).
    pub distance: f64,
    /// True when the given point is inside the solid.
    pub inside: bool,
}

/// The surface point of `shape` nearest `p` (object frame): radial for the sphere and the
/// cylinder side (the cylinder's `length` is ignored: contacts are on its side), and for
/// the ellipsoid the root of Eberly's one-dimensional equation by bisection (exact to
/// rounding; "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid").
/// The file layer checks the contract's "within 1e-6·R of the surface, within 1e-6 rad
/// of minus the normal" with it.
pub fn nearest_point(shape: &SolidShape, p: &Vector3<f64>) -> NearestPoint {
    match shape {
        SolidShape::Sphere { radius } => radial(p, *radius, Vector3::new(1.0, 1.0, 1.0)),
        SolidShape::Cylinder { radius, .. } => radial(p, *radius, Vector3::new(1.0, 1.0, 0.0)),
        SolidShape::Ellipsoid { semi_axes } => ellipsoid_nearest(semi_axes, p),
    }
}

/// Radial projection onto a sphere (mask 1,1,1) or a z-cylinder (mask 1,1,0).
fn radial(p: &Vector3<f64>, radius: f64, mask: Vector3<f64>) -> NearestPoint {
    let radial = p.component_mul(&mask);
    let rho = radial.norm();
    let n = if rho > 0.0 {
        radial / rho
    } else {
        Vector3::x()
    };
    NearestPoint {
        point: p - radial + n * radius,
        normal: n,
        distance: (rho - radius).abs(),
        inside: rho < radius,
    }
}

/// Eberly's method in the first octant, signs restored afterwards.
fn ellipsoid_nearest(e: &Vector3<f64>, p: &Vector3<f64>) -> NearestPoint {
    let sign = p.map(|v| if v < 0.0 { -1.0 } else { 1.0 });
    let y = p.abs();
    let inside = (y.component_div(e)).norm_squared() < 1.0;
    // x_i = e_i² y_i / (t + e_i²) with t the root of Σ (e_i y_i/(t + e_i²))² = 1,
    // t > −min e_i² where some y_i > 0. Bisection on a bracket that always holds.
    let g = |t: f64| {
        (0..3)
            .map(|i| (e[i] * y[i] / (t + e[i] * e[i])).powi(2))
            .sum::<f64>()
            - 1.0
    };
    let emin = e.min();
    let point = if y.iter().all(|&v| v == 0.0) {
        // The centre: nearest along the smallest semi-axis.
        let i = e.imin();
        Vector3::from_fn(|r, _| if r == i { e[i] } else { 0.0 })
    } else {
        // Components with y_i = 0 may need the degenerate branch of Eberly; the bisection
        // below is valid whenever the root lies above −min over the i with y_i > 0.
        let active_min = (0..3)
            .filter(|&i| y[i] > 0.0)
            .map(|i| e[i] * e[i])
            .fold(f64::INFINITY, f64::min);
        let mut lo = -active_min;
        let mut hi = e.max() * y.norm();
        if g(hi) > 0.0 {
            hi *= 2.0;
        }
        let mut x = None;
        if (0..3).any(|i| y[i] == 0.0 && e[i] * e[i] < active_min) {
            // Degenerate case: the nearest point may leave the plane y_i = 0; try the
            // root at t = −e_i² for the smallest such axis.
            let i = (0..3)
                .filter(|&i| y[i] == 0.0)
                .min_by(|&a, &b| e[a].total_cmp(&e[b]))
                .unwrap_or(0);
            let t = -e[i] * e[i];
            let mut xs = Vector3::zeros();
            let mut rest = 0.0;
            for j in 0..3 {
                if j != i {
                    xs[j] = e[j] * e[j] * y[j] / (t + e[j] * e[j]);
                    rest += (xs[j] / e[j]).powi(2);
                }
            }
            if rest < 1.0 {
                xs[i] = e[i] * (1.0 - rest).sqrt();
                x = Some(xs);
            }
        }
        x.unwrap_or_else(|| {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if g(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let t = 0.5 * (lo + hi);
            Vector3::from_fn(|i, _| e[i] * e[i] * y[i] / (t + e[i] * e[i]))
        })
    };
    let _ = emin;
    let point = point.component_mul(&sign);
    let shape = SolidShape::Ellipsoid { semi_axes: *e };
    NearestPoint {
        point,
        normal: normal(&shape, &point),
        distance: (p - point).norm(),
        inside,
    }
}

/// The object surface at one contact, to second order: what the analysis needs of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPatch {
    /// The contact point y₀ (object frame).
    pub point: Vector3<f64>,
    /// The outward unit normal n₀ there (object frame).
    pub normal: Vector3<f64>,
    /// The orthonormal tangent basis `[t₁ t₂]`, (n₀, t₁, t₂) right-handed.
    pub tangent: Matrix3x2<f64>,
    /// The shape operator K_o in that basis (2×2 symmetric, 1/m).
    pub curvature: Matrix2<f64>,
}

impl ContactPatch {
    /// The patch of a solid at the surface point `y` (object frame), tangent basis from
    /// `hint` ([`tangent_basis`]).
    pub fn of_shape(shape: &SolidShape, y: &Vector3<f64>, hint: &Vector3<f64>) -> Self {
        let n = normal(shape, y);
        let t = tangent_basis(&n, hint);
        ContactPatch {
            point: *y,
            normal: n,
            tangent: t,
            curvature: curvature(shape, y, &t),
        }
    }

    /// The patch of a contact without a shape: point, outward normal, tangent basis from
    /// `hint`, and the given principal curvatures.
    pub fn of_curvature(
        y: &Vector3<f64>,
        n: &Vector3<f64>,
        hint: &Vector3<f64>,
        curvature: &ObjectCurvature,
    ) -> Self {
        let t = tangent_basis(n, hint);
        let k = match curvature {
            ObjectCurvature::Umbilic(k) => Matrix2::new(*k, 0.0, 0.0, *k),
            ObjectCurvature::Principal { k1, k2, direction } => {
                let d = tangent_basis(n, direction);
                // K = k1 d₁d₁ᵀ + k2 d₂d₂ᵀ in the basis t.
                let c = t.transpose() * d;
                c * Matrix2::new(*k1, 0.0, 0.0, *k2) * c.transpose()
            }
        };
        ContactPatch {
            point: *y,
            normal: *n,
            tangent: t,
            curvature: 0.5 * (k + k.transpose()),
        }
    }

    /// The chart of the osculating quadric: surface point y(s) and unit normal n(s).
    pub fn chart<T: Real>(&self, s: &Vector2<T>) -> (Vector3<T>, Vector3<T>) {
        let t = self.tangent.map(T::c);
        let n0 = self.normal.map(T::c);
        let k = self.curvature.map(T::c);
        let ks = k * s;
        let y = self.point.map(T::c) + t * s - n0 * (s.dot(&ks) * T::c(0.5));
        let n = (n0 + t * ks).normalize();
        (y, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curvature_of_the_shapes() {
        let s = SolidShape::Sphere { radius: 0.02 };
        let y = Vector3::new(0.0, 0.02, 0.0);
        let p = ContactPatch::of_shape(&s, &y, &Vector3::x());
        assert!((p.curvature - Matrix2::identity() * 50.0).norm() < 1e-12);
        let c = SolidShape::Cylinder {
            radius: 0.02,
            length: None,
        };
        let y = Vector3::new(0.02, 0.0, 0.005);
        let p = ContactPatch::of_shape(&c, &y, &Vector3::y());
        assert!((p.curvature - Matrix2::new(50.0, 0.0, 0.0, 0.0)).norm() < 1e-12);
        // Ellipsoid at the end of its a axis: curvatures a/b², a/c².
        let e = SolidShape::Ellipsoid {
            semi_axes: Vector3::new(0.03, 0.02, 0.01),
        };
        let p = ContactPatch::of_shape(&e, &Vector3::new(0.03, 0.0, 0.0), &Vector3::y());
        let want = Matrix2::new(0.03 / 0.0004, 0.0, 0.0, 0.03 / 0.0001);
        assert!((p.curvature - want).norm() < 1e-9 * want.norm());
    }

    #[test]
    fn ellipsoid_nearest_point_is_orthogonal() {
        let e = Vector3::new(0.03, 0.02, 0.01);
        for p in [
            Vector3::new(0.02, 0.015, 0.004),
            Vector3::new(-0.05, 0.01, -0.02),
            Vector3::new(0.001, -0.001, 0.0005),
        ] {
            let near = ellipsoid_nearest(&e, &p);
            let q = near.point;
            assert!(((q.component_div(&e)).norm_squared() - 1.0).abs() < 1e-12);
            let d = p - q;
            assert!(d.cross(&near.normal).norm() < 1e-10 * d.norm().max(1e-3));
        }
    }
}
