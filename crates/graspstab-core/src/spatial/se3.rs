//! SE(3) pieces of the spatial model: the displacement chart (1.1), the exponential map of
//! SO(3) and its left Jacobian with coefficients that keep their digits near zero, all
//! generic over the scalar type so that the analysis differentiates them exactly with
//! (hyper-)dual numbers ([`Real`]).
//!
//! The chart (grasp-file format 2): `g_o(ε)·y = o_bo + R_bo (x + R(θ) y)`,
//! `R(θ) = exp([θ]×)`; the object's angular velocity is `ω = R_bo J_l(θ) θ̇` with
//! `J_l(θ) = I + b [θ]× + c [θ]×²`, `b = (1 − cos|θ|)/|θ|²`, `c = (|θ| − sin|θ|)/|θ|³`.
//!
//! ```
//! use graspstab_core::spatial::se3::{exp_so3, left_jacobian};
//! use nalgebra::Vector3;
//! let theta = Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2);
//! let r = exp_so3(&theta);
//! assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-15);
//! // J_l(θ) θ = θ: the rotation axis is its own image.
//! assert!((left_jacobian(&theta) * theta - theta).norm() < 1e-15);
//! ```

use nalgebra::{Isometry3, Matrix3, RealField, Vector3};
use num_dual::{Dual2SVec64, Dual64};

/// A scalar the spatial model can be evaluated in: `f64`, or a dual number carrying
/// exact first ([`Dual64`]) or second ([`HyperDual64`]) derivatives.
pub trait Real: RealField + Copy {
    /// The real part (the value without derivatives).
    fn re(self) -> f64;
    /// The constant `x`.
    #[inline]
    fn c(x: f64) -> Self {
        nalgebra::convert(x)
    }
}

impl Real for f64 {
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn c(x: f64) -> Self {
        x
    }
}

impl Real for Dual64 {
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
}

/// A second-order dual number in two seed directions: its Hessian's off-diagonal entry
/// is the mixed second derivative along the two seeds (the hyper-dual number of the
/// analysis; num-dual's own `HyperDual` is not an nalgebra `RealField` in 0.11).
pub type HyperDual64 = Dual2SVec64<2>;

impl Real for HyperDual64 {
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
}

/// Below this |θ|² the SO(3) coefficients are evaluated by their Taylor series (|θ| <
/// 1e-2; the first omitted term is below 1e-16 relative), where the closed forms lose
/// their digits (the spatial model, §1.1, §5.9).
const SERIES_BELOW: f64 = 1e-4;

/// The coefficients `(a, b, c) = (sin t / t, (1 − cos t)/t², (t − sin t)/t³)` of
/// `t² = |θ|²`: series near zero, `b = 2 sin²(t/2)/t²` otherwise.
#[inline]
pub fn so3_coefficients<T: Real>(t2: T) -> (T, T, T) {
    if t2.re() < SERIES_BELOW {
        let t4 = t2 * t2;
        let t6 = t4 * t2;
        let a = T::one() - t2 / T::c(6.0) + t4 / T::c(120.0) - t6 / T::c(5040.0);
        let b = T::c(0.5) - t2 / T::c(24.0) + t4 / T::c(720.0) - t6 / T::c(40320.0);
        let c = T::c(1.0 / 6.0) - t2 / T::c(120.0) + t4 / T::c(5040.0) - t6 / T::c(362880.0);
        (a, b, c)
    } else {
        let t = t2.sqrt();
        let s = t.sin();
        let h = (t * T::c(0.5)).sin();
        (s / t, T::c(2.0) * h * h / t2, (t - s) / (t * t2))
    }
}

/// `[v]×`: the matrix of `u ↦ v × u`.
#[inline]
pub fn hat<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -v.z, v.y, v.z, z, -v.x, -v.y, v.x, z)
}

/// `R(θ) = exp([θ]×) = I + a [θ]× + b [θ]×²` (Rodrigues), exact near θ = 0.
pub fn exp_so3<T: Real>(theta: &Vector3<T>) -> Matrix3<T> {
    let (a, b, _) = so3_coefficients(theta.dot(theta));
    let k = hat(theta);
    Matrix3::identity() + k * a + k * k * b
}

/// The left Jacobian `J_l(θ) = I + b [θ]× + c [θ]×²` of SO(3): `ω = J_l(θ) θ̇` is the
/// angular velocity (in the frame θ is expressed in) of `R(θ(t))`.
pub fn left_jacobian<T: Real>(theta: &Vector3<T>) -> Matrix3<T> {
    let (_, b, c) = so3_coefficients(theta.dot(theta));
    let k = hat(theta);
    Matrix3::identity() + k * b + k * k * c
}

/// The rotation about the unit axis `axis` by the angle `q` (Rodrigues).
#[inline]
pub fn axis_rotation<T: Real>(axis: &Vector3<f64>, q: T) -> Matrix3<T> {
    let k = hat(&axis.map(T::c));
    Matrix3::identity() + k * q.sin() + k * k * (T::one() - q.cos())
}

/// A rigid transform in a scalar type: `p ↦ R p + t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame<T: Real> {
    /// Rotation.
    pub rotation: Matrix3<T>,
    /// Translation.
    pub translation: Vector3<T>,
}

impl<T: Real> Frame<T> {
    /// The constant frame of an `Isometry3<f64>`.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Frame {
            rotation: iso.rotation.to_rotation_matrix().into_inner().map(T::c),
            translation: iso.translation.vector.map(T::c),
        }
    }

    /// `self · other`.
    #[inline]
    pub fn compose(&self, other: &Frame<T>) -> Frame<T> {
        Frame {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The image of the point `p`.
    #[inline]
    pub fn point(&self, p: &Vector3<T>) -> Vector3<T> {
        self.rotation * p + self.translation
    }
}

/// The object pose of the chart (1.1) at ε = (x, θ): `g_o(ε) = (o_bo + R_bo x, R_bo R(θ))`.
pub fn object_pose<T: Real>(initial: &Frame<T>, x: &Vector3<T>, theta: &Vector3<T>) -> Frame<T> {
    Frame {
        rotation: initial.rotation * exp_so3(theta),
        translation: initial.translation + initial.rotation * x,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn coefficients_are_continuous_at_the_series_switch() {
        for t2 in [SERIES_BELOW * (1.0 - 1e-12), SERIES_BELOW * (1.0 + 1e-12)] {
            let (a, b, c) = so3_coefficients(t2);
            let t = f64::sqrt(t2);
            assert!((a - t.sin() / t).abs() < 1e-15);
            assert!((b - (1.0 - t.cos()) / t2).abs() < 1e-12);
            assert!((c - 1.0 / 6.0 + t2 / 120.0).abs() < 1e-11);
        }
    }

    #[test]
    fn left_jacobian_is_the_angular_velocity_of_exp() {
        // ω = J_l θ̇ with [ω]× = Ṙ Rᵀ, by dual numbers along θ̇.
        let theta = [0.3, -0.2, 0.5];
        let dot = [0.7, 0.1, -0.4];
        let th: Vector3<Dual64> = Vector3::from_fn(|i, _| Dual64::new(theta[i], dot[i]));
        let r = exp_so3(&th);
        let rd = r.map(|v| v.eps) * r.map(|v| v.re).transpose();
        let omega = Vector3::new(rd[(2, 1)], rd[(0, 2)], rd[(1, 0)]);
        let jl = left_jacobian(&Vector3::from(theta)) * Vector3::from(dot);
        assert!((omega - jl).norm() < 1e-14, "{omega} {jl}");
        // And at zero, through the series: J_l(0) = I and ∂J_l/∂θ = ½[·]×.
        let z: Vector3<Dual64> = Vector3::from_fn(|i, _| Dual64::new(0.0, dot[i]));
        let j = left_jacobian(&z);
        let d = j.map(|v| v.eps);
        assert!((d - hat(&Vector3::from(dot)) * 0.5).norm() < 1e-15);
        assert!((j.map(|v| v.re()) - Matrix3::identity()).norm() == 0.0);
    }
}
