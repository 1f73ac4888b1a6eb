//! The planar embedding (a contract of format 2, docs/grasp-files.md): a planar [`Grasp`]
//! as the [`SpatialGrasp`] that moves in the plane z = 0.
//!
//! The rules, one per kind of data:
//!
//! | planar (format 1) | spatial (format 2) |
//! |---|---|
//! | pose (x, y, angle) | xyz = [x, y, 0], rpy = [0, 0, angle] |
//! | revolute joint | axis [0, 0, 1] |
//! | prismatic joint (A_t(q u₁), eq 5) | axis [1, 0, 0] of its joint frame: the same in-plane axis |
//! | com [x, y], gravity [g_x, g_y] | [x, y, 0], [g_x, g_y, 0] |
//! | round tip (offset angle a, θ_k, radius r) | sphere of radius r, contact_direction (cos(θ_k + a), sin(θ_k + a), 0) |
//! | explicit tip of curvature κ_f > 0 | sphere of radius 1/κ_f (centre 1/κ_f behind the contact along its normal) |
//! | κ_o | object_curvature [κ_o, k_z], direction = Σ_Lok's y axis in the object frame |
//! | force [f_x, f_y] | [f_x, f_y, 0] |
//! | length, masses, stiffness, torque limits | the same |
//!
//! With these, the spatial contact frame Σ_Lfk ([`SpatialFinger::contact_frame`]) has the
//! planar Σ_Lfk's x and y axes in the plane and z = e_z, at the same origin. A flat
//! (κ_f = 0) or concave (κ_f < 0) explicit tip has no sphere: an error. The object's 2-D
//! shape is not embedded (format 2 shapes are solids); the fingers are embedded as the
//! planar grasp holds them (placed fingers at their solved postures, κ_o from the outline).
//!
//! k_z, the object's curvature across the plane, is free: the planar analysis does not
//! see it, the out-of-plane verdict does. It is κ_o unless given.
//!
//! ```
//! use graspstab_core::spatial::embed::embed;
//! let planar = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
//! let spatial = embed(&planar, None).unwrap();
//! let (p, s) = (planar.fingers[0].contact_frame(), spatial.fingers[0].contact_frame());
//! assert!((s.translation.vector.xy() - p.translation()).norm() < 1e-15);
//! assert!((s.rotation * nalgebra::Vector3::z() - nalgebra::Vector3::z()).norm() < 1e-15);
//! ```

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector2, Vector3};

use super::model::{
    ObjectCurvature, SpatialContact, SpatialFinger, SpatialGrasp, SpatialJoint, SpatialObject,
    SphereTip,
};
use crate::error::{GraspError, Result, Shown};
use crate::model::{Finger, Fingertip, Grasp, JointKind};
use crate::se2::Pose;

/// The rotation `rpy = [0, 0, angle]` (URDF: Rz(angle)), exactly as a format 2 file with
/// that `rpy` reads.
pub fn yaw(angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.0, 0.0, angle)
}

/// A planar pose (x, y, angle) as the spatial pose xyz = [x, y, 0], rpy = [0, 0, angle].
///
/// ```
/// use graspstab_core::se2::Pose;
/// let p = graspstab_core::spatial::embed::embed_pose(&Pose::new(0.1, 0.2, 0.3));
/// let v = p * nalgebra::Point3::new(1.0, 0.0, 0.0);
/// assert!((v.x - (0.1 + 0.3f64.cos())).abs() < 1e-15 && v.z == 0.0);
/// ```
pub fn embed_pose(p: &Pose) -> Isometry3<f64> {
    let t = p.translation();
    Isometry3::from_parts(Translation3::new(t.x, t.y, 0.0), yaw(p.angle()))
}

fn vec3(v: &Vector2<f64>) -> Vector3<f64> {
    Vector3::new(v.x, v.y, 0.0)
}

/// The planar grasp embedded in space by the rules of the module doc; `kz` is the object's
/// curvature across the plane at every contact (κ_o of each contact when `None`).
///
/// Errors: a flat or concave explicit tip (no sphere has that curvature), a non-finite
/// `kz`.
pub fn embed(grasp: &Grasp, kz: Option<f64>) -> Result<SpatialGrasp> {
    if let Some(k) = kz {
        if !k.is_finite() {
            return Err(GraspError::NonFinite {
                key: "kz".into(),
                value: k,
            });
        }
    }
    let object_pose = embed_pose(&grasp.object.pose);
    let fingers = grasp
        .fingers
        .iter()
        .enumerate()
        .map(|(k, f)| embed_finger(f, k, &object_pose, kz))
        .collect::<Result<Vec<_>>>()?;
    let mut object = SpatialObject::new(grasp.object.mass, object_pose);
    object.com = vec3(&grasp.object.com);
    let mut spatial = SpatialGrasp::new([grasp.gravity.x, grasp.gravity.y, 0.0], object, fingers);
    spatial.name = grasp.name.clone();
    spatial.length = grasp.length;
    Ok(spatial)
}

fn embed_finger(
    f: &Finger,
    k: usize,
    object_pose: &Isometry3<f64>,
    kz: Option<f64>,
) -> Result<SpatialFinger> {
    let joints = f
        .joints
        .iter()
        .map(|j| {
            let axis = match j.kind {
                JointKind::Revolute => Vector3::z_axis(),
                JointKind::Prismatic => Vector3::x_axis(),
            };
            let mut s = SpatialJoint::new(j.kind, embed_pose(&j.offset), axis, j.position);
            s.mass = j.mass;
            s.com = vec3(&j.com);
            s.torque_limit = j.torque_limit;
            s
        })
        .collect();
    let tip = embed_tip(&f.tip, k)?;
    let mut contact =
        SpatialContact::new(f.contact.model, [f.contact.force.x, f.contact.force.y, 0.0]);
    contact.friction = f.contact.friction;
    let mut finger = SpatialFinger::new(f.name.clone(), embed_pose(&f.base), joints, tip, contact);
    finger.stiffness = f.stiffness.clone();
    // κ_o along Σ_Lok's y axis (= −Σ_Lfk's y), in the object frame; k_z across the plane.
    let tangent = -(finger.contact_frame().rotation * Vector3::y());
    let direction = object_pose.rotation.inverse() * tangent;
    let k_o = f.contact.object_curvature;
    finger.contact.object_curvature = Some(ObjectCurvature::Principal {
        k1: k_o,
        k2: kz.unwrap_or(k_o),
        direction,
    });
    Ok(finger)
}

fn embed_tip(tip: &Fingertip, k: usize) -> Result<SphereTip> {
    match *tip {
        Fingertip::Round {
            offset,
            contact_angle,
            radius,
        } => {
            let a = offset.angle() + contact_angle;
            let direction = Unit::new_unchecked(Vector3::new(a.cos(), a.sin(), 0.0));
            Ok(SphereTip::new(vec3(&offset.translation()), radius, direction))
        }
        Fingertip::Frame { frame, curvature } if curvature > 0.0 => {
            let radius = 1.0 / curvature;
            let a = frame.angle();
            let x = Vector3::new(a.cos(), a.sin(), 0.0);
            let center = vec3(&frame.translation()) - x * radius;
            Ok(SphereTip::new(center, radius, Unit::new_unchecked(x)))
        }
        Fingertip::Frame { curvature, .. } => Err(GraspError::OutOfRange {
            key: format!("finger[{}].tip.curvature", k + 1),
            reason: format!(
                "a format 2 fingertip is a sphere: a tip of curvature κ_f = {} 1/m ({}) has no spatial embedding; give it a radius (κ_f > 0)",
                Shown(curvature),
                if curvature == 0.0 { "a flat pad" } else { "concave" }
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_pad_is_a_clear_error() {
        let mut g = crate::examples::yamada_example(1, 0.5).unwrap();
        let frame = g.fingers[1].tip.contact_frame();
        g.fingers[1].tip = Fingertip::Frame {
            frame,
            curvature: 0.0,
        };
        let err = embed(&g, None).unwrap_err();
        let GraspError::OutOfRange { key, reason } = err else {
            panic!("{err:?}")
        };
        assert_eq!(key, "finger[2].tip.curvature");
        assert!(reason.contains("flat pad"), "{reason}");
    }

    #[test]
    fn an_explicit_convex_tip_is_the_sphere_of_its_curvature() {
        let mut g = crate::examples::yamada_example(1, 0.5).unwrap();
        let before = g.fingers[0].contact_frame();
        let frame = g.fingers[0].tip.contact_frame();
        g.fingers[0].tip = Fingertip::Frame {
            frame,
            curvature: 200.0,
        };
        let s = embed(&g, Some(3.0)).unwrap();
        assert!((s.fingers[0].tip.radius - 0.005).abs() < 1e-15);
        let c = s.fingers[0].contact_frame();
        assert!((c.translation.vector.xy() - before.translation()).norm() < 1e-15);
        match &s.fingers[0].contact.object_curvature {
            Some(ObjectCurvature::Principal { k1, k2, .. }) => {
                assert_eq!((*k1, *k2), (g.fingers[0].contact.object_curvature, 3.0));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_non_finite_kz_is_refused() {
        let g = crate::examples::yamada_example(1, 0.5).unwrap();
        assert!(matches!(
            embed(&g, Some(f64::NAN)),
            Err(GraspError::NonFinite { .. })
        ));
    }
}
