//! The checks of a format 2 file that need the whole grasp: contacts on the object's
//! solid (the surface point nearest each contact, [`nearest_point`] of the analysis'
//! surfaces, its distance and angle), principal
//! curvature directions off the normal, and the relative curvature K_o + I/radius
//! positive definite (docs/grasp-files.md, "Format 2").

use nalgebra::Vector3;

use crate::error::Shown;
use crate::spatial::model::{ObjectCurvature, SolidShape, SpatialGrasp};
use crate::spatial::surface::nearest_point;

/// A contact point must lie within this many R (the shape's size) of the surface.
pub const SURFACE_DISTANCE_TOLERANCE: f64 = 1e-6;
/// ... and its contact direction within this angle (rad) of minus the surface normal; a
/// principal curvature direction must be at least this far from the normal.
pub const SURFACE_ANGLE_TOLERANCE: f64 = 1e-6;

/// Where a contact meets the object's solid: the surface point nearest the contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceContact {
    /// The nearest surface point, object frame (m).
    pub point: Vector3<f64>,
    /// The outward unit normal there, object frame.
    pub normal: Vector3<f64>,
    /// Distance from the contact point to `point` (m).
    pub distance: f64,
    /// Angle between the contact direction and minus `normal` (rad).
    pub angle: f64,
}

/// A failed check: the key it is about (finger-relative keys are prefixed by the caller)
/// and the reason.
pub(crate) struct Failed {
    pub key: String,
    pub reason: String,
}

/// The contact of every finger with the object's solid (`None` without a shape), or the
/// first contact that is off the surface, not opposed to its normal or off a cylinder's
/// side.
pub(crate) fn surface_contacts(
    grasp: &SpatialGrasp,
) -> Result<Vec<Option<SurfaceContact>>, Failed> {
    let Some(shape) = &grasp.object.shape else {
        return Ok(vec![None; grasp.fingers.len()]);
    };
    let size = shape.size();
    let inverse = grasp.object.pose.inverse();
    let mut out = Vec::with_capacity(grasp.fingers.len());
    for (k, finger) in grasp.fingers.iter().enumerate() {
        let frame = inverse * finger.contact_frame();
        let p = frame.translation.vector;
        let direction = frame.rotation * Vector3::x();
        let near = nearest_point(shape, &p);
        let (point, normal) = (near.point, near.normal);
        let distance = (p - point).norm();
        let angle = direction.angle(&-normal);
        let contact = SurfaceContact {
            point,
            normal,
            distance,
            angle,
        };
        let key = |s: &str| format!("finger[{}].{s}", k + 1);
        if !(distance <= SURFACE_DISTANCE_TOLERANCE * size) {
            return Err(Failed {
                key: key("tip"),
                reason: format!(
                    "the contact point of finger '{}' (tip centre + radius · contact_direction, at [{}, {}, {}] in the object frame) is {} m from the object's surface; it must be within {SURFACE_DISTANCE_TOLERANCE:e}·R = {} m",
                    finger.name,
                    Shown(p.x),
                    Shown(p.y),
                    Shown(p.z),
                    Shown(distance),
                    Shown(SURFACE_DISTANCE_TOLERANCE * size)
                ),
            });
        }
        if !(angle <= SURFACE_ANGLE_TOLERANCE) {
            return Err(Failed {
                key: key("tip.contact_direction"),
                reason: format!(
                    "the contact direction of finger '{}' is {} rad from minus the surface normal (the tip must touch the surface head on, into the object); it must be within {SURFACE_ANGLE_TOLERANCE:e} rad",
                    finger.name,
                    Shown(angle)
                ),
            });
        }
        if let SolidShape::Cylinder {
            length: Some(length),
            ..
        } = shape
        {
            if !(point.z.abs() < 0.5 * length) {
                return Err(Failed {
                    key: key("tip"),
                    reason: format!(
                        "finger '{}' touches the cylinder at z = {} m, off its side (|z| < length/2 = {} m): contacts on the side only",
                        finger.name,
                        Shown(point.z),
                        Shown(0.5 * length)
                    ),
                });
            }
        }
        out.push(Some(contact));
    }
    Ok(out)
}

/// Without a shape: every principal direction off the contact normal, and every relative
/// curvature K_o + I/radius positive definite (a sphere tip of radius r on principal
/// curvatures k_i: 1 + k_i r > 0; always true for r = 0).
pub(crate) fn curvatures(grasp: &SpatialGrasp) -> Result<(), Failed> {
    let inverse = grasp.object.pose.rotation.inverse();
    for (k, finger) in grasp.fingers.iter().enumerate() {
        let key = |s: &str| format!("finger[{}].contact.{s}", k + 1);
        let (k1, k2) = match &finger.contact.object_curvature {
            None => continue,
            Some(ObjectCurvature::Umbilic(c)) => (*c, *c),
            Some(ObjectCurvature::Principal { k1, k2, direction }) => {
                let normal = inverse * (finger.contact_frame().rotation * Vector3::x());
                let off = direction.angle(&normal).min(direction.angle(&-normal));
                if !(off > SURFACE_ANGLE_TOLERANCE) {
                    return Err(Failed {
                        key: key("object_curvature_direction"),
                        reason: format!(
                            "the principal direction of finger '{}' is {} rad from the contact normal: it must lie off the normal (it is projected onto the tangent plane) by more than {SURFACE_ANGLE_TOLERANCE:e} rad",
                            finger.name,
                            Shown(off)
                        ),
                    });
                }
                (*k1, *k2)
            }
        };
        let r = finger.tip.radius;
        for kk in [k1, k2] {
            if !(r == 0.0 || 1.0 + kk * r > 0.0) {
                return Err(Failed {
                    key: key("object_curvature"),
                    reason: format!(
                        "the relative curvature K_o + I/radius of finger '{}' is not positive definite: object curvature {} 1/m against the tip's 1/radius = {} 1/m (a line or area contact, or the tip inside a concave surface)",
                        finger.name,
                        Shown(kk),
                        Shown(1.0 / r)
                    ),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_point_of_an_ellipsoid_is_on_it_and_normal_to_the_offset() {
        let a = Vector3::new(0.03, 0.02, 0.01);
        for p in [
            Vector3::new(0.05, 0.01, 0.02),
            Vector3::new(0.01, 0.005, 0.002),
            Vector3::new(0.0, 0.0, 0.02),
            Vector3::new(0.02, 0.0, 0.0),
        ] {
            let near = nearest_point(&SolidShape::Ellipsoid { semi_axes: a }, &p);
            let (q, n) = (near.point, near.normal);
            let on: f64 = (0..3).map(|i| (q[i] / a[i]).powi(2)).sum();
            assert!((on - 1.0).abs() < 1e-12, "{p:?}: {on}");
            // p − q is along the normal (the Lagrange condition).
            let d = p - q;
            assert!(d.cross(&n).norm() <= 1e-12 * a.max(), "{p:?}");
        }
        // A point on the surface is its own nearest point.
        let q0 = Vector3::new(0.03 * 0.6, 0.02 * 0.8, 0.0);
        let q = nearest_point(&SolidShape::Ellipsoid { semi_axes: a }, &q0).point;
        assert!((q - q0).norm() < 1e-15);
    }

    #[test]
    fn spheres_and_cylinders() {
        let near = nearest_point(
            &SolidShape::Sphere { radius: 2.0 },
            &Vector3::new(0.0, 3.0, 0.0),
        );
        assert_eq!(
            (near.point, near.normal),
            (Vector3::new(0.0, 2.0, 0.0), Vector3::y())
        );
        let cyl = SolidShape::Cylinder {
            radius: 1.0,
            length: None,
        };
        let near = nearest_point(&cyl, &Vector3::new(2.0, 0.0, 5.0));
        assert_eq!(
            (near.point, near.normal),
            (Vector3::new(1.0, 0.0, 5.0), Vector3::x())
        );
    }
}
