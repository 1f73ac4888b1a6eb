//! Small rigid motions of the plane, composed without cancellation.
//!
//! The verifier differentiates the energy numerically, so what matters is the rounding
//! error of an energy *change*. Evaluating the closure of eq (12) with absolute poses
//! (coordinates of ~0.1 m) leaves an error of one unit in the last place of those
//! coordinates, ~1e-17 m, in every contact position: with a 10 N contact force that is
//! 1e-16 J of noise in the energy, which a second difference with 1e-5 m steps turns into
//! 1e-6 N/m in H. Here every motion is written relative to the initial configuration —
//! `D = A · M(q_d) · A⁻¹`, the conjugate of a joint or object motion by a fixed frame — so
//! its translation is proportional to the displacement and carries a rounding error
//! relative to the displacement itself. Rotation angles are added, never recovered with
//! `atan2`, and `R(θ) − I` uses `cos θ − 1 = −2 sin²(θ/2)`.

use nalgebra::Vector2;

use crate::se2::Pose;

/// A planar rigid motion `p ↦ R(angle) p + translation`, meant for motions close to the
/// identity (its translation is small compared with the coordinates it moves).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Motion {
    /// Rotation angle (rad), the exact sum of the composed angles.
    pub angle: f64,
    /// Translation (m).
    pub translation: Vector2<f64>,
}

/// `(cos θ − 1, sin θ)`, accurate to relative rounding also for small θ.
#[inline]
fn rotation_minus_identity(angle: f64) -> (f64, f64) {
    let s_half = (0.5 * angle).sin();
    (-2.0 * s_half * s_half, angle.sin())
}

/// `R(θ) v`.
#[inline]
fn rotate(angle: f64, v: &Vector2<f64>) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// `(R(θ) − I) v` without cancellation.
#[inline]
fn rotate_minus_identity(angle: f64, v: &Vector2<f64>) -> Vector2<f64> {
    let (cm1, s) = rotation_minus_identity(angle);
    Vector2::new(cm1 * v.x - s * v.y, s * v.x + cm1 * v.y)
}

impl Motion {
    /// The identity.
    pub const IDENTITY: Motion = Motion {
        angle: 0.0,
        translation: Vector2::new(0.0, 0.0),
    };

    /// `frame · A_r(θ) · frame⁻¹`: a rotation by θ about the origin of `frame`, in the
    /// coordinates `frame` is given in. Its translation is `(I − R(θ)) p_frame`.
    #[inline]
    pub fn rotation_about(frame: &Pose, angle: f64) -> Motion {
        Motion {
            angle,
            translation: -rotate_minus_identity(angle, &frame.translation()),
        }
    }

    /// `frame · A_t(d u₁) · frame⁻¹`: a translation by `d` along the x axis of `frame`.
    #[inline]
    pub fn translation_along(frame: &Pose, d: f64) -> Motion {
        Motion {
            angle: 0.0,
            translation: frame.transform_vector(&Vector2::new(d, 0.0)),
        }
    }

    /// `frame⁻¹ · A_t(x) · A_r(ζ) · frame`: the object motion of eq (2) seen from a frame
    /// fixed in the object (`frame` in object coordinates).
    #[inline]
    pub fn conjugated_object_motion(frame: &Pose, x: Vector2<f64>, zeta: f64) -> Motion {
        let moved = x + rotate_minus_identity(zeta, &frame.translation());
        Motion {
            angle: zeta,
            translation: frame.inverse_transform_vector(&moved),
        }
    }

    /// The surface motion `A_C(κ, α)` of eq (1), exact at κ = 0 (see
    /// [`Pose::surface_motion`]).
    #[inline]
    pub fn surface(curvature: f64, arc: f64) -> Motion {
        let m = Pose::surface_motion(curvature, arc);
        Motion {
            angle: curvature * arc,
            translation: m.translation(),
        }
    }

    /// `self · other`.
    #[inline]
    pub fn then(&self, other: &Motion) -> Motion {
        Motion {
            angle: self.angle + other.angle,
            translation: self.translation + rotate(self.angle, &other.translation),
        }
    }

    /// The inverse motion.
    #[inline]
    pub fn inverse(&self) -> Motion {
        Motion {
            angle: -self.angle,
            translation: -rotate(-self.angle, &self.translation),
        }
    }

    /// `A_r(−π) · self · A_r(π)`: the same motion seen from a frame turned by π (eq 12's
    /// finger-to-object contact frame), computed exactly (the rotation by π negates).
    #[inline]
    pub fn flipped(&self) -> Motion {
        Motion {
            angle: self.angle,
            translation: -self.translation,
        }
    }

    /// How far the motion moves the point `p`: `R p + t − p`, without cancellation.
    #[inline]
    pub fn displacement_of(&self, p: &Vector2<f64>) -> Vector2<f64> {
        rotate_minus_identity(self.angle, p) + self.translation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn as_pose(m: &Motion) -> Pose {
        Pose::new(m.translation.x, m.translation.y, m.angle)
    }

    fn close(a: &Pose, b: &Pose) -> bool {
        (a.to_homogeneous() - b.to_homogeneous()).amax() < 1e-14
    }

    #[test]
    fn conjugates_match_the_pose_products() {
        let frame = Pose::new(0.03, -0.07, 0.6);
        let r = Motion::rotation_about(&frame, 0.2);
        assert!(close(
            &as_pose(&r),
            &(frame * Pose::rotation_of(0.2) * frame.inverse())
        ));
        let t = Motion::translation_along(&frame, 0.01);
        assert!(close(
            &as_pose(&t),
            &(frame * Pose::new(0.01, 0.0, 0.0) * frame.inverse())
        ));
        let x = Vector2::new(0.002, -0.001);
        let o = Motion::conjugated_object_motion(&frame, x, -0.3);
        assert!(close(
            &as_pose(&o),
            &(frame.inverse() * Pose::new(x.x, x.y, -0.3) * frame)
        ));
    }

    #[test]
    fn composition_inverse_and_flip_match_the_pose_products() {
        let a = Motion::surface(100.0, 0.003);
        let b = Motion::rotation_about(&Pose::new(0.05, 0.02, 0.0), -0.1);
        assert!(close(&as_pose(&a.then(&b)), &(as_pose(&a) * as_pose(&b))));
        assert!(close(&as_pose(&a.inverse()), &as_pose(&a).inverse()));
        let pi = Pose::rotation_of(std::f64::consts::PI);
        assert!(close(
            &as_pose(&b.flipped()),
            &(pi.inverse() * as_pose(&b) * pi)
        ));
        let p = Vector2::new(0.04, -0.01);
        let moved = as_pose(&b).transform_point(&p) - p;
        assert!((b.displacement_of(&p) - moved).norm() < 1e-17);
    }

    #[test]
    fn small_motions_keep_relative_precision() {
        // A rotation by 1e-9 rad about a point 0.1 m away moves by 1e-10 m: the result
        // must be right to ~1e-16 relative, which absolute coordinates cannot give.
        let frame = Pose::new(0.1, 0.0, 0.0);
        let r = Motion::rotation_about(&frame, 1e-9);
        assert!((r.translation.y + 1e-10).abs() < 1e-25);
        assert!((r.translation.x - 0.5e-19).abs() < 1e-33);
    }
}
