//! Geometry checks of a grasp whose object has an outline: every contact lies on the
//! outline with the normals opposed (and a given κ_o is the outline's), and no link and no
//! fingertip disc enters the object's interior, apart from each fingertip touching at its
//! contact.
//!
//! The links of finger k are the segments joining the base origin, each joint frame's
//! origin Σ_kl and the fingertip centre (a round tip) or the contact point (a frame tip).
//! The fingertip disc is the round tip, or for a frame tip of curvature κ_f > 0 the disc of
//! radius 1/κ_f centred at Σ_Lfk·A_t([−1/κ_f, 0]) (a flat or concave tip adds no disc).
//! Depths: a segment's is [`Shape::segment_depth`] (asked through
//! [`Shape::segment_penetration`], which skips it where the segment cannot enter); a disc's is its radius minus the
//! signed distance of its centre (how far it overlaps the outline).
//!
//! Tolerances, all relative to R = [`Shape::size`] (the largest distance from the object
//! origin to the outline) so that no verdict depends on the units: a contact touches when
//! it is within [`TOUCH_TOLERANCE`]·R of the outline, normals are opposed within
//! [`NORMAL_TOLERANCE`] rad, a given κ_o equals the outline's within [`TOUCH_TOLERANCE`]
//! relative (TOUCH_TOLERANCE/R absolute near 0), and a part penetrates when it is deeper
//! than [`TOUCH_TOLERANCE`]·R.

use nalgebra::Vector2;

use crate::error::GraspError;
use crate::model::{Finger, Fingertip, Grasp};
use crate::se2::{cross, Pose};
use crate::shape::{OutlinePoint, Shape};

/// Relative (to R) distance within which a contact touches the outline, and depth beyond
/// which a link or disc penetrates.
pub const TOUCH_TOLERANCE: f64 = 1e-9;
/// Angle (rad) within which the contact frame's x axis is minus the outward normal.
pub const NORMAL_TOLERANCE: f64 = 1e-9;

/// Where `finger`'s contact touches `shape` (of an object at `object_pose`, base frame):
/// the outline point nearest to the contact point, after checking that the contact is on
/// the outline, not on a sharp corner, and that Σ_Lfk's x axis is minus the outward
/// normal there.
///
/// ```
/// use graspstab_core::placement::geometry::outline_contact;
/// use graspstab_core::shape::Shape;
/// let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let stadium = Shape::stadium(0.02, 0.01).unwrap();
/// let p = outline_contact(&stadium, &grasp.object.pose, &grasp.fingers[0]).unwrap();
/// assert!(p.s.abs() < 1e-12 && (p.curvature - 100.0).abs() < 1e-9); // the right end
/// ```
pub fn outline_contact(
    shape: &Shape,
    object_pose: &Pose,
    finger: &Finger,
) -> Result<OutlinePoint, GraspError> {
    let frame = object_pose.inverse() * finger.contact_frame();
    let p = frame.translation();
    let q = shape.closest_point(&p);
    let size = shape.size();
    let tolerance = TOUCH_TOLERANCE * size;
    let distance = (p - q.point).norm();
    if !(distance <= tolerance) {
        let side = if (p - q.point).dot(&q.normal) < 0.0 {
            "inside"
        } else {
            "outside"
        };
        return Err(GraspError::OffOutline {
            finger: finger.name.clone(),
            distance,
            side,
            tolerance,
        });
    }
    if q.corner {
        return Err(GraspError::ContactOnCorner {
            finger: finger.name.clone(),
            s: q.s,
        });
    }
    let x = frame.transform_vector(&Vector2::x());
    let inward = -q.normal;
    let angle = cross(&x, &inward).atan2(x.dot(&inward)).abs();
    if !(angle <= NORMAL_TOLERANCE) {
        return Err(GraspError::NormalsNotOpposed {
            finger: finger.name.clone(),
            angle,
        });
    }
    Ok(q)
}

/// Checks that `given` κ_o equals the outline's curvature at `point` (within
/// [`TOUCH_TOLERANCE`] relative, [`TOUCH_TOLERANCE`]/R absolute near 0; R = `size`).
///
/// ```
/// use graspstab_core::placement::geometry::check_curvature;
/// use graspstab_core::shape::Shape;
/// let c = Shape::circle(0.01).unwrap();
/// let p = c.at_s(0.0).unwrap();
/// assert!(check_curvature("f", 100.0, &p, c.size()).is_ok());
/// assert!(check_curvature("f", 101.0, &p, c.size()).is_err());
/// ```
pub fn check_curvature(
    finger: &str,
    given: f64,
    point: &OutlinePoint,
    size: f64,
) -> Result<(), GraspError> {
    let allowed = TOUCH_TOLERANCE * point.curvature.abs().max(1.0 / size);
    if (given - point.curvature).abs() <= allowed {
        Ok(())
    } else {
        Err(GraspError::CurvatureDiffers {
            finger: finger.to_owned(),
            given,
            outline: point.curvature,
            s: point.s,
        })
    }
}

/// The geometry checks of a grasp with an object outline (nothing to check without one):
/// every contact on the outline ([`outline_contact`]) with its κ_o equal to the outline's
/// ([`check_curvature`]), and no link or fingertip disc of any finger deeper inside the
/// object than [`TOUCH_TOLERANCE`]·R. The first violation is returned, naming the finger,
/// the link and the depth. Allocates nothing unless it fails.
///
/// ```
/// use graspstab_core::placement::geometry::check_geometry;
/// use graspstab_core::shape::Shape;
/// use graspstab_core::GraspError;
/// let mut grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// // A stadium 1 mm longer: the fingertips sink 0.5 mm into its round ends.
/// grasp.object.shape = Some(Shape::stadium(0.021, 0.01).unwrap());
/// assert!(matches!(check_geometry(&grasp), Err(GraspError::OffOutline { side: "inside", .. })));
/// ```
pub fn check_geometry(grasp: &Grasp) -> Result<(), GraspError> {
    let Some(shape) = &grasp.object.shape else {
        return Ok(());
    };
    let size = shape.size();
    for finger in &grasp.fingers {
        let q = outline_contact(shape, &grasp.object.pose, finger)?;
        check_curvature(&finger.name, finger.contact.object_curvature, &q, size)?;
        check_finger_outside(shape, &grasp.object.pose, finger)?;
    }
    Ok(())
}

/// No link and no fingertip disc of `finger` deeper than [`TOUCH_TOLERANCE`]·R inside
/// `shape` (object at `object_pose`).
///
/// ```
/// use graspstab_core::placement::geometry::check_finger_outside;
/// use graspstab_core::shape::Shape;
/// let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let big = Shape::circle(0.05).unwrap(); // swallows the fingertips and the last links
/// let e = check_finger_outside(&big, &grasp.object.pose, &grasp.fingers[0]).unwrap_err();
/// assert!(e.to_string().contains("link 3 (joint 3 to the fingertip centre)"), "{e}");
/// ```
pub fn check_finger_outside(
    shape: &Shape,
    object_pose: &Pose,
    finger: &Finger,
) -> Result<(), GraspError> {
    let tolerance = TOUCH_TOLERANCE * shape.size();
    let to_object = object_pose.inverse();
    let n = finger.joint_count();
    let mut previous = to_object.transform_point(&finger.base.translation());
    let mut worst: Option<(usize, f64)> = None;
    let mut last_frame = finger.base;
    let contact = finger.for_each_link_frame(|l, frame| {
        let here = to_object.transform_point(&frame.translation());
        if worst.is_none() {
            worst = shape
                .segment_penetration(&previous, &here, tolerance)
                .map(|depth| (l, depth));
        }
        previous = here;
        last_frame = *frame;
    });
    if let Some((l, depth)) = worst {
        return Err(penetration(
            finger,
            link_name(l, n, &finger.tip),
            depth,
            tolerance,
        ));
    }
    // The last link, to the tip centre (round) or the contact point (frame), and the disc.
    let contact = to_object * contact;
    let (end, disc) = match finger.tip {
        Fingertip::Round { offset, radius, .. } => {
            let centre = (to_object * last_frame * offset).translation();
            (centre, Some((centre, radius)))
        }
        Fingertip::Frame { curvature, .. } => {
            let disc = (curvature > 0.0).then(|| {
                let r = 1.0 / curvature;
                (contact.transform_point(&Vector2::new(-r, 0.0)), r)
            });
            (contact.translation(), disc)
        }
    };
    if let Some(depth) = shape.segment_penetration(&previous, &end, tolerance) {
        return Err(penetration(
            finger,
            link_name(n, n, &finger.tip),
            depth,
            tolerance,
        ));
    }
    if let Some((centre, radius)) = disc {
        let depth = radius - shape.signed_distance(&centre);
        if depth > tolerance {
            return Err(penetration(
                finger,
                "the fingertip disc".into(),
                depth,
                tolerance,
            ));
        }
    }
    Ok(())
}

fn penetration(finger: &Finger, part: String, depth: f64, tolerance: f64) -> GraspError {
    GraspError::Penetration {
        finger: finger.name.clone(),
        part,
        depth,
        tolerance,
    }
}

/// The name of segment `l` of a finger with `n` joints: 0 from the base to joint 1, then
/// link l from joint l to joint l + 1, the last to the tip centre or the contact point.
fn link_name(l: usize, n: usize, tip: &Fingertip) -> String {
    if l == 0 {
        return if n == 0 {
            "the segment from the base to the fingertip".into()
        } else {
            "the segment from the base to joint 1".into()
        };
    }
    if l < n {
        return format!("link {l} (joint {l} to joint {})", l + 1);
    }
    match tip {
        Fingertip::Round { .. } => format!("link {n} (joint {n} to the fingertip centre)"),
        Fingertip::Frame { .. } => format!("link {n} (joint {n} to the contact point)"),
    }
}
