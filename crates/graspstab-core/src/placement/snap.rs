//! Snapping a measured posture onto the object's outline (`snap = true` on a finger of a
//! file with `[object.shape]`).
//!
//! Joint angles read off a hand to four decimals put the contact some 1e-7 m off the
//! outline, far above the tolerance of the geometry check ([`super::geometry`]: 1e-9·R and
//! 1e-9 rad). Snapping moves the contact onto the outline, with Σ_Lfk's x axis re-opposed
//! to the outward normal, by the smallest change of the joint positions: Gauss-Newton on
//! the two conditions the check demands,
//!
//! r(q) = (d(q), R·ψ(q)), d the signed distance of the contact point p from the outline
//! (along the outward normal at the nearest outline point q*, > 0 outside) and ψ the angle
//! from Σ_Lfk's x axis to minus that normal,
//!
//! each step the least-norm solution Δz = −J_zᵀ (J_z J_zᵀ)⁻¹ r of the linearised
//! conditions in the scaled positions z (rad for revolute joints, m / R for prismatic ones,
//! as the placement's metric; J_z by central differences), the nearest outline point
//! found again after each step. The contact may slide along the outline: only its distance
//! and its normal are conditions, so a finger of two joints can be snapped too. The tip's
//! θ_k is kept. The iteration stops when |d| ≤ 1e-12·R and |ψ| ≤ 1e-12 rad (a thousandth
//! of the check's tolerance), when a step no longer reduces |r|, or after 50 steps; the
//! result must then pass [`super::geometry::outline_contact`], else the snap fails.
//!
//! A posture farther off than [`SNAP_BOUND`] (1e-3·R, or 1e-3 rad for the normal) is not
//! snapped: that is a typo or a wrong geometry, not a measurement.

use nalgebra::{Matrix2, Vector2};

use super::geometry::outline_contact;
use crate::error::GraspError;
use crate::model::{Finger, JointKind};
use crate::se2::{cross, Pose};
use crate::shape::Shape;

/// The farthest a snap moves a contact: 1e-3·R from the outline (R = [`Shape::size`]),
/// and 1e-3 rad between the contact frame's x axis and minus the outward normal.
pub const SNAP_BOUND: f64 = 1e-3;

/// What a snap changed, for reports.
#[derive(Clone, Debug, PartialEq)]
pub struct SnapRecord {
    /// Δq per joint, base outwards (rad or m): the snapped positions minus the given ones.
    pub delta: Vec<f64>,
    /// The given posture's contact point: its distance from the outline (m, ≥ 0).
    pub distance: f64,
    /// The given posture's angle between Σ_Lfk's x axis and minus the outward normal
    /// (rad, ≥ 0).
    pub angle: f64,
}

/// The signed distance of `finger`'s contact point from `shape` (object at `pose`) and the
/// signed angle from Σ_Lfk's x axis to minus the outward normal at the nearest point.
fn miss(shape: &Shape, pose: &Pose, finger: &Finger) -> (f64, f64) {
    let frame = pose.inverse() * finger.contact_frame();
    let p = frame.translation();
    let q = shape.closest_point(&p);
    let d = (p - q.point).dot(&q.normal);
    let x = frame.transform_vector(&Vector2::x());
    let inward = -q.normal;
    (d, cross(&x, &inward).atan2(x.dot(&inward)))
}

/// Snaps `finger` onto `shape` (of an object at `object_pose`, base frame): its joint
/// positions are changed in place, by the smallest change (module docs) that puts its
/// contact on the outline with the normals opposed.
///
/// ```
/// use graspstab_core::placement::snap::snap_finger;
/// use graspstab_core::shape::Shape;
/// let mut grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let stadium = Shape::stadium(0.02, 0.01).unwrap();
/// // Table 2's posture typed to four decimals (rad).
/// for joint in &mut grasp.fingers[0].joints {
///     joint.position = 0.7854;
/// }
/// let pose = grasp.object.pose;
/// let record = snap_finger(&stadium, &pose, &mut grasp.fingers[0]).unwrap();
/// assert!(record.distance > 1e-10 && record.distance < 1e-5);
/// assert!(record.delta.iter().all(|d| d.abs() < 1e-4));
/// graspstab_core::placement::geometry::outline_contact(&stadium, &pose, &grasp.fingers[0]).unwrap();
/// ```
///
/// # Errors
/// [`GraspError::SnapTooFar`] when the given posture is farther off than [`SNAP_BOUND`];
/// [`GraspError::SnapFailed`] when the iteration does not reach the outline (the joints
/// cannot move the contact along the normal, or the nearest outline point is a corner).
pub fn snap_finger(
    shape: &Shape,
    object_pose: &Pose,
    finger: &mut Finger,
) -> Result<SnapRecord, GraspError> {
    let size = shape.size();
    let given: Vec<f64> = finger.joints.iter().map(|j| j.position).collect();
    let (d0, a0) = miss(shape, object_pose, finger);
    if !(d0.abs() <= SNAP_BOUND * size && a0.abs() <= SNAP_BOUND) {
        return Err(GraspError::SnapTooFar {
            finger: finger.name.clone(),
            distance: d0.abs(),
            angle: a0.abs(),
            bound: SNAP_BOUND * size,
        });
    }
    // Scale of each position: 1 rad, R for a prismatic joint.
    let weights: Vec<f64> = finger
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => 1.0,
            JointKind::Prismatic => size,
        })
        .collect();
    let norm = |(d, a): (f64, f64)| (d / size).abs().max(a.abs());
    let mut r = miss(shape, object_pose, finger);
    let h = 1e-7;
    for _ in 0..50 {
        if norm(r) <= 1e-12 {
            break;
        }
        // J_z (2 × n): rows d and R·ψ, by central differences in z.
        let n = finger.joints.len();
        let mut jac = vec![[0.0; 2]; n];
        for (l, row) in jac.iter_mut().enumerate() {
            let q = finger.joints[l].position;
            finger.joints[l].position = q + h * weights[l];
            let plus = miss(shape, object_pose, finger);
            finger.joints[l].position = q - h * weights[l];
            let minus = miss(shape, object_pose, finger);
            finger.joints[l].position = q;
            *row = [
                (plus.0 - minus.0) / (2.0 * h),
                size * (plus.1 - minus.1) / (2.0 * h),
            ];
        }
        let mut jjt = Matrix2::zeros();
        for row in &jac {
            jjt[(0, 0)] += row[0] * row[0];
            jjt[(0, 1)] += row[0] * row[1];
            jjt[(1, 1)] += row[1] * row[1];
        }
        jjt[(1, 0)] = jjt[(0, 1)];
        let rhs = Vector2::new(r.0, size * r.1);
        // The least-norm step: Δz = −J_zᵀ y with (J_z J_zᵀ) y = r; a 2×2 that is not
        // invertible (the joints cannot move the contact along the normal) falls back
        // to the pseudo-inverse's least-squares step.
        let y = jjt.try_inverse().map(|inv| inv * rhs).unwrap_or_else(|| {
            jjt.pseudo_inverse(1e-14 * jjt.norm())
                .unwrap_or_else(|_| Matrix2::zeros())
                * rhs
        });
        let before: Vec<f64> = finger.joints.iter().map(|j| j.position).collect();
        for (l, joint) in finger.joints.iter_mut().enumerate() {
            joint.position -= weights[l] * (jac[l][0] * y.x + jac[l][1] * y.y);
        }
        let next = miss(shape, object_pose, finger);
        if !(norm(next) < norm(r)) {
            for (joint, q) in finger.joints.iter_mut().zip(&before) {
                joint.position = *q;
            }
            break;
        }
        r = next;
    }
    let failed = |finger: &Finger, reason: String| GraspError::SnapFailed {
        finger: finger.name.clone(),
        reason,
    };
    outline_contact(shape, object_pose, finger).map_err(|e| failed(finger, e.to_string()))?;
    Ok(SnapRecord {
        delta: finger
            .joints
            .iter()
            .zip(&given)
            .map(|(j, q)| j.position - q)
            .collect(),
        distance: d0.abs(),
        angle: a0.abs(),
    })
}
