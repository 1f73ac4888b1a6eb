//! Input checks that turn every would-be NaN, panic or division by zero into a
//! [`GraspError`] naming the key.

use crate::error::{GraspError, Result};
use crate::model::{ContactModel, Fingertip, Grasp};
use crate::se2::Pose;

/// `Ok` for a finite `v`; the key is only built (on the cold path) when it is not.
#[inline(always)]
fn finite(key: impl FnOnce() -> String, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(non_finite(key(), v))
    }
}

#[cold]
#[inline(never)]
fn non_finite(key: String, value: f64) -> GraspError {
    GraspError::NonFinite { key, value }
}

#[inline]
fn finite_pose(key: &dyn Fn() -> String, p: &Pose) -> Result<()> {
    let v = p.translation();
    finite(|| format!("{}.x", key()), v.x)?;
    finite(|| format!("{}.y", key()), v.y)?;
    finite(|| format!("{}.angle", key()), p.0.rotation.re)?;
    finite(|| format!("{}.angle", key()), p.0.rotation.im)
}

/// Checks a grasp for the closed-form (three-joint) analysis: no fingers, non-finite
/// numbers, negative masses, non-SPD stiffness, κ_o + κ_f ≤ 0, a sliding contact with
/// tangential force. Kinematic singularities are found during evaluation.
///
/// `joints` restricts the allowed joint count (`Some(3)` for the closed forms).
///
/// ```
/// use graspstab_core::analysis::validate;
/// let mut g = graspstab_core::examples::yamada_example(1, 0.1).unwrap();
/// g.fingers[0].contact.object_curvature = -300.0;
/// assert!(validate(&g, Some(3)).is_err());
/// ```
pub fn validate(grasp: &Grasp, joints: Option<usize>) -> Result<()> {
    if grasp.fingers.is_empty() {
        return Err(GraspError::NoFingers);
    }
    finite(|| "gravity[0]".into(), grasp.gravity.x)?;
    finite(|| "gravity[1]".into(), grasp.gravity.y)?;
    finite(|| "object.mass".into(), grasp.object.mass)?;
    if grasp.object.mass < 0.0 {
        return Err(GraspError::OutOfRange {
            key: "object.mass".into(),
            reason: format!("the object mass must be >= 0 (got {})", grasp.object.mass),
        });
    }
    finite(|| "object.com[0]".into(), grasp.object.com.x)?;
    finite(|| "object.com[1]".into(), grasp.object.com.y)?;
    finite_pose(&|| "object.pose".into(), &grasp.object.pose)?;

    for (k, finger) in grasp.fingers.iter().enumerate() {
        let fk = |s: &str| format!("finger[{}].{}", k + 1, s);
        let n = finger.joints.len();
        if let Some(want) = joints {
            if n != want {
                return Err(GraspError::UnsupportedJointCount {
                    finger: finger.name.clone(),
                    joints: n,
                });
            }
        }
        let freedom = match finger.contact.model {
            ContactModel::Rolling => 1,
            ContactModel::Sliding => 2,
        };
        if n + freedom < 3 {
            return Err(GraspError::TooFewJoints {
                finger: finger.name.clone(),
                joints: n,
                contact_freedom: freedom,
            });
        }
        finite_pose(&|| fk("base"), &finger.base)?;
        for (l, joint) in finger.joints.iter().enumerate() {
            let jk = |s: &str| format!("finger[{}].joint[{}].{}", k + 1, l + 1, s);
            finite_pose(&|| jk("offset"), &joint.offset)?;
            finite(|| jk("position"), joint.position)?;
            finite(|| jk("mass"), joint.mass)?;
            finite(|| jk("com[0]"), joint.com.x)?;
            finite(|| jk("com[1]"), joint.com.y)?;
            if joint.mass < 0.0 {
                return Err(GraspError::OutOfRange {
                    key: jk("mass"),
                    reason: format!("a link mass must be >= 0 (got {})", joint.mass),
                });
            }
        }
        let s = &finger.stiffness;
        if s.shape() != (n, n) {
            return Err(GraspError::StiffnessShape {
                finger: finger.name.clone(),
                rows: s.nrows(),
                cols: s.ncols(),
                joints: n,
            });
        }
        // On the column-major slice: no temporary matrices, so validation never
        // allocates for three-joint fingers (the hot path of `Evaluator::evaluate`).
        let entries = s.as_slice();
        let mut scale = 0.0_f64;
        for v in entries {
            finite(|| fk("stiffness"), *v)?;
            scale = scale.max(v.abs());
        }
        let symmetric = (0..n).all(|r| {
            (0..r).all(|c| (entries[c * n + r] - entries[r * n + c]).abs() <= 1e-12 * scale)
        });
        if !symmetric {
            return Err(GraspError::StiffnessNotSpd {
                finger: finger.name.clone(),
                reason: "the matrix is not symmetric".into(),
            });
        }
        let spd = if n == 3 {
            nalgebra::Cholesky::new(nalgebra::Matrix3::from_column_slice(entries)).is_some()
        } else {
            nalgebra::Cholesky::new(s.clone()).is_some()
        };
        if !spd || scale == 0.0 {
            return Err(GraspError::StiffnessNotSpd {
                finger: finger.name.clone(),
                reason: "it has an eigenvalue <= 0".into(),
            });
        }
        match finger.tip {
            Fingertip::Round {
                offset,
                contact_angle,
                radius,
            } => {
                finite_pose(&|| fk("tip.offset"), &offset)?;
                finite(|| fk("tip.contact_angle"), contact_angle)?;
                finite(|| fk("tip.radius"), radius)?;
                if radius <= 0.0 {
                    return Err(GraspError::OutOfRange {
                        key: fk("tip.radius"),
                        reason: format!("the fingertip radius must be > 0 (got {radius}); give `frame` and `curvature` for a flat or concave tip"),
                    });
                }
            }
            Fingertip::Frame { frame, curvature } => {
                finite_pose(&|| fk("tip.frame"), &frame)?;
                finite(|| fk("tip.curvature"), curvature)?;
            }
        }
        let c = &finger.contact;
        finite(|| fk("contact.object_curvature"), c.object_curvature)?;
        finite(|| fk("contact.force[0]"), c.force.x)?;
        finite(|| fk("contact.force[1]"), c.force.y)?;
        let kf = finger.tip.curvature();
        if !(c.object_curvature + kf > 0.0) {
            return Err(GraspError::CurvatureSum {
                finger: finger.name.clone(),
                object: c.object_curvature,
                finger_curvature: kf,
            });
        }
        if c.model == ContactModel::Sliding && c.force.y.abs() > 1e-9 * c.force.norm().max(1e-300) {
            return Err(GraspError::SlidingTangentialForce {
                finger: finger.name.clone(),
                tangential: c.force.y,
            });
        }
        if let Some(mu) = c.friction {
            finite(|| fk("contact.friction"), mu)?;
            if mu < 0.0 {
                return Err(GraspError::OutOfRange {
                    key: fk("contact.friction"),
                    reason: format!("a friction coefficient must be >= 0 (got {mu})"),
                });
            }
        }
    }
    Ok(())
}
