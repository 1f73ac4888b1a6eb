//! Rigid motions of the plane, SE(2), and the paper's matrices built from them (eq 1).
//!
//! A [`Pose`] `aA_b` is the pose of a frame Σ_b seen from a frame Σ_a: a rotation `aR_b`
//! and a translation `ap_b`, stored as an [`Isometry2`]. Composition follows the
//! homogeneous-matrix product, `aA_c = aA_b · bA_c`, which is `Mul` here.

use nalgebra::{
    Isometry2, Matrix2, Matrix3, Matrix3x2, Translation2, UnitComplex, Vector2, Vector3,
};

/// Ω = Rot(π/2): the planar cross-product matrix, `Ω v` turns `v` by a right angle (eq 1).
pub const OMEGA: Matrix2<f64> = Matrix2::new(0.0, -1.0, 1.0, 0.0);

/// The planar cross product `a ⊗ b = a_x b_y − a_y b_x` (the paper's ⊗, eq 1).
///
/// ```
/// use graspstab_core::se2::cross;
/// use nalgebra::Vector2;
/// assert_eq!(cross(&Vector2::x(), &Vector2::y()), 1.0);
/// ```
#[inline]
pub fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A frame pose `aA_b ∈ SE(2)`: where Σ_b is, seen from Σ_a.
///
/// ```
/// use graspstab_core::se2::Pose;
/// use std::f64::consts::FRAC_PI_2;
/// // A_t([1, 0]) · A_r(π/2): translate, then rotate (the file format's pose convention).
/// let a = Pose::new(1.0, 0.0, FRAC_PI_2);
/// let p = a.transform_point(&nalgebra::Vector2::new(1.0, 0.0));
/// assert!((p - nalgebra::Vector2::new(1.0, 1.0)).norm() < 1e-15);
/// assert!((a * a.inverse()).translation().norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose(pub Isometry2<f64>);

impl Default for Pose {
    fn default() -> Self {
        Self::identity()
    }
}

impl Pose {
    /// The identity transform I₃.
    #[inline]
    pub fn identity() -> Self {
        Pose(Isometry2::identity())
    }

    /// `A_t([x, y]) · A_r(angle)`: translate, then rotate.
    #[inline]
    pub fn new(x: f64, y: f64, angle: f64) -> Self {
        Pose(Isometry2::new(Vector2::new(x, y), angle))
    }

    /// The pure translation `A_t(p)` of eq (1).
    #[inline]
    pub fn translation_of(p: Vector2<f64>) -> Self {
        // Built from parts: no sin/cos of a zero angle on the hot path.
        Pose(Isometry2::from_parts(
            Translation2::from(p),
            UnitComplex::identity(),
        ))
    }

    /// The pure rotation `A_r(ζ)` of eq (1).
    #[inline]
    pub fn rotation_of(angle: f64) -> Self {
        Pose(Isometry2::from_parts(
            Translation2::identity(),
            UnitComplex::new(angle),
        ))
    }

    /// The half turn `A_r(π)` with exact entries (cos π = −1, sin π = 0), as used for
    /// the object contact frame Σ_Lok = Σ_Lfk A_r(π) (eq 12).
    #[inline]
    pub fn half_turn() -> Self {
        Pose(Isometry2::from_parts(
            Translation2::identity(),
            UnitComplex::from_cos_sin_unchecked(-1.0, 0.0),
        ))
    }

    /// The contact-point motion `A_C(κ, α) = A_t(−u₁/κ) A_r(κα) A_t(u₁/κ)` of eq (1):
    /// the frame moved by arc length `α` along the +y axis of a surface of curvature `κ`.
    /// Evaluated in a form that is exact for a flat surface (κ = 0).
    ///
    /// ```
    /// use graspstab_core::se2::Pose;
    /// let flat = Pose::surface_motion(0.0, 0.01);
    /// assert!((flat.translation() - nalgebra::Vector2::new(0.0, 0.01)).norm() < 1e-18);
    /// ```
    #[inline]
    pub fn surface_motion(curvature: f64, arc: f64) -> Self {
        let phi = curvature * arc;
        // sin(φ)/κ and 2 sin²(φ/2)/κ, written without dividing by κ.
        let half = 0.5 * phi;
        let (s_half, c_half) = half.sin_cos();
        let sinc_half = if half.abs() < 1e-8 {
            1.0 - half * half / 6.0
        } else {
            s_half / half
        };
        // sin φ / κ = arc · sinc(φ/2) cos(φ/2);  2 sin²(φ/2)/κ = arc · sinc(φ/2) sin(φ/2)
        let y = arc * sinc_half * c_half;
        let x = -arc * sinc_half * s_half;
        Pose::new(x, y, phi)
    }

    /// Translation part `ap_b`.
    #[inline]
    pub fn translation(&self) -> Vector2<f64> {
        self.0.translation.vector
    }

    /// Rotation angle of `aR_b` in (−π, π].
    #[inline]
    pub fn angle(&self) -> f64 {
        self.0.rotation.angle()
    }

    /// Rotation part `aR_b`.
    #[inline]
    pub fn rotation(&self) -> Matrix2<f64> {
        *self.0.rotation.to_rotation_matrix().matrix()
    }

    /// The unit complex number of the rotation.
    #[inline]
    pub fn unit_complex(&self) -> UnitComplex<f64> {
        self.0.rotation
    }

    /// The inverse transform `bA_a`.
    #[inline]
    pub fn inverse(&self) -> Self {
        Pose(self.0.inverse())
    }

    /// `aA_b · bp`: a point of Σ_b expressed in Σ_a.
    #[inline]
    pub fn transform_point(&self, p: &Vector2<f64>) -> Vector2<f64> {
        self.0.rotation * p + self.0.translation.vector
    }

    /// `aR_b · bv`: a free vector of Σ_b expressed in Σ_a.
    #[inline]
    pub fn transform_vector(&self, v: &Vector2<f64>) -> Vector2<f64> {
        self.0.rotation * v
    }

    /// `bR_a · av`: a free vector of Σ_a expressed in Σ_b.
    #[inline]
    pub fn inverse_transform_vector(&self, v: &Vector2<f64>) -> Vector2<f64> {
        self.0.rotation.inverse() * v
    }

    /// The 3×3 homogeneous matrix `aA_b` of eq (1).
    #[inline]
    pub fn to_homogeneous(&self) -> Matrix3<f64> {
        self.0.to_homogeneous()
    }

    /// The matrix `aB_b = [[aR_b, −Ω ap_b], [0, 1]]` of eq (1): it maps a small motion
    /// `[v; ω]` of Σ_b expressed in Σ_b (the twist of `A_t(v)A_r(ω)` applied after aA_b)
    /// to the same motion expressed at Σ_a.
    #[inline]
    pub fn b_matrix(&self) -> Matrix3<f64> {
        let r = self.rotation();
        let t = -(OMEGA * self.translation());
        Matrix3::new(
            r[(0, 0)],
            r[(0, 1)],
            t.x,
            r[(1, 0)],
            r[(1, 1)],
            t.y,
            0.0,
            0.0,
            1.0,
        )
    }

    /// The matrix `aW_b = [aR_b; ap_b ⊗ aR_b] = [I₂₃ bB_a]ᵀ` of eq (1): the wrench at Σ_a
    /// (force in Σ_a, moment about its origin) of a force given in Σ_b at Σ_b's origin.
    #[inline]
    pub fn w_matrix(&self) -> Matrix3x2<f64> {
        let r = self.rotation();
        let p = self.translation();
        let c0 = Vector2::new(r[(0, 0)], r[(1, 0)]);
        let c1 = Vector2::new(r[(0, 1)], r[(1, 1)]);
        Matrix3x2::new(
            r[(0, 0)],
            r[(0, 1)],
            r[(1, 0)],
            r[(1, 1)],
            cross(&p, &c0),
            cross(&p, &c1),
        )
    }

    /// The pose as `[x, y, angle]`.
    #[inline]
    pub fn to_vector(&self) -> Vector3<f64> {
        let t = self.translation();
        Vector3::new(t.x, t.y, self.angle())
    }

    /// True when every number of the pose is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        let t = self.translation();
        t.x.is_finite()
            && t.y.is_finite()
            && self.0.rotation.re.is_finite()
            && self.0.rotation.im.is_finite()
    }
}

impl std::ops::Mul for Pose {
    type Output = Pose;
    #[inline]
    fn mul(self, rhs: Pose) -> Pose {
        Pose(self.0 * rhs.0)
    }
}

/// The rotations `A_r(angle)` of a few angles from the last evaluation (a finger's
/// joints and round tip), keyed on the exact bits of each angle: evaluating the same
/// angle again returns the same rotation without another `sin_cos`, and a changed angle
/// recomputes only its own slot. The results are bit-for-bit those of
/// [`Pose::rotation_of`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct RotationCache<const N: usize> {
    slots: [(u64, UnitComplex<f64>); N],
}

impl<const N: usize> Default for RotationCache<N> {
    fn default() -> Self {
        // sin 0 = 0 and cos 0 = 1 exactly: the identity is `rotation_of(0.0)`.
        RotationCache {
            slots: [(0.0_f64.to_bits(), UnitComplex::identity()); N],
        }
    }
}

impl<const N: usize> RotationCache<N> {
    /// `Pose::rotation_of(angle)`, from slot `slot` when it holds this very angle.
    #[inline]
    pub fn rotation(&mut self, slot: usize, angle: f64) -> Pose {
        let (bits, rotation) = &mut self.slots[slot];
        if *bits != angle.to_bits() {
            *bits = angle.to_bits();
            *rotation = UnitComplex::new(angle);
        }
        Pose(Isometry2::from_parts(Translation2::identity(), *rotation))
    }
}

/// A cache is not part of a result: analyses that hold different caches compare equal.
impl<const N: usize> PartialEq for RotationCache<N> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cached_rotations_equal_rotation_of() {
        let mut cache = RotationCache::<2>::default();
        for angle in [0.0, -0.0, 0.78, 0.78, -2.5, 0.0, 1e-300] {
            assert_eq!(cache.rotation(1, angle), Pose::rotation_of(angle));
            assert_eq!(cache.rotation(0, angle), Pose::rotation_of(angle));
        }
    }

    #[test]
    fn surface_motion_matches_the_product_of_eq1() {
        for &(k, a) in &[(100.0, 0.003), (-50.0, 0.01), (1e-3, 0.2), (200.0, -0.004)] {
            let exact = Pose::translation_of(Vector2::new(-1.0 / k, 0.0))
                * Pose::rotation_of(k * a)
                * Pose::translation_of(Vector2::new(1.0 / k, 0.0));
            let ours = Pose::surface_motion(k, a);
            assert!((exact.to_homogeneous() - ours.to_homogeneous()).norm() < 1e-12);
        }
    }

    #[test]
    fn b_matrix_is_the_adjoint() {
        // aA_b · exp(ξ) = exp(aB_b ξ) · aA_b to first order.
        let a = Pose::new(0.3, -0.2, 0.7);
        let xi = Vector3::new(1e-7, -2e-7, 3e-7);
        let moved = a * Pose::new(xi.x, xi.y, xi.z);
        let mapped = a.b_matrix() * xi;
        let moved2 = Pose::new(mapped.x, mapped.y, mapped.z) * a;
        assert!((moved.to_homogeneous() - moved2.to_homogeneous()).norm() < 1e-12);
    }

    #[test]
    fn w_is_transpose_of_i23_b_inverse() {
        let a = Pose::new(0.3, -0.2, 0.7);
        let b_inv = a.inverse().b_matrix();
        let w = a.w_matrix();
        let expect = b_inv.fixed_view::<2, 3>(0, 0).transpose();
        assert!((w - expect).norm() < 1e-14);
    }
}
