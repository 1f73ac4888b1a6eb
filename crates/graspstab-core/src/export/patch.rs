//! The contact geometry of the export without an object shape: each surface is the local
//! piece the analysis knows, a circle of its curvature or a flat face.
//!
//! A surface is given by a frame whose x axis is its outward normal at the contact (the
//! finger contact frame Σ_Lfk in the last link frame, the object contact frame Σ_Lok in
//! the object frame, eq 12) and its curvature κ:
//! * κ > 0: the circle of radius 1/κ tangent at the contact, centre p − n/κ (a sphere in
//!   MuJoCo, which in the plane y = 0 is that circle: for a round fingertip this is the
//!   tip itself);
//! * κ = 0: a flat face, a box whose face x = 0 of the frame passes through the contact;
//! * κ < 0: a concave piece, which no primitive reproduces: an error. With the object's
//!   outline a concave object patch is exported as its tangent plane (κ = 0), and the
//!   outline is the object's body (see [`super::outline`]).

use nalgebra::Vector2;

use crate::error::GraspError;
use crate::se2::Pose;

/// One exported surface piece.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Patch {
    /// A circle (a MuJoCo sphere): centre and radius, in the frame the surface was given in.
    Circle {
        /// Centre (m).
        centre: Vector2<f64>,
        /// Radius 1/κ (m).
        radius: f64,
    },
    /// A flat face: the box `[−2 half_depth, 0] × [−half_length, half_length]` of `frame`.
    Flat {
        /// The surface frame (x = outward normal), in the frame the surface was given in.
        frame: Pose,
        /// Half the box's extent along the surface (m).
        half_length: f64,
        /// Half the box's depth below the surface (m).
        half_depth: f64,
    },
}

impl Patch {
    /// The box's centre, in the frame the surface was given in (the circle's centre).
    pub fn centre(&self) -> Vector2<f64> {
        match *self {
            Patch::Circle { centre, .. } => centre,
            Patch::Flat {
                frame, half_depth, ..
            } => frame.transform_point(&Vector2::new(-half_depth, 0.0)),
        }
    }
}

/// The patch of the surface with outward-normal frame `frame` and curvature `curvature`;
/// a flat patch extends `size` along the surface on either side and `size`/2 deep. `what`
/// names the surface in the error (`finger 'right'`, its fingertip or object patch).
///
/// ```
/// use graspstab_core::export::patch::{surface_patch, Patch};
/// use graspstab_core::se2::Pose;
/// // Example 1's object patch at finger 1: normal +x at (0.02, 0), kappa_o = 100 1/m
/// let p = surface_patch(&Pose::new(0.02, 0.0, 0.0), 100.0, 0.02, "finger 'finger-1'", "object patch").unwrap();
/// match p { Patch::Circle { centre, radius } => {
///     assert!((radius - 0.01).abs() < 1e-15 && (centre.x - 0.01).abs() < 1e-15);
/// } _ => unreachable!() }
/// assert!(surface_patch(&Pose::identity(), -50.0, 0.02, "finger 'f'", "object patch").is_err());
/// ```
pub fn surface_patch(
    frame: &Pose,
    curvature: f64,
    size: f64,
    what: &str,
    surface: &str,
) -> Result<Patch, GraspError> {
    if curvature > 0.0 {
        let radius = 1.0 / curvature;
        let normal = frame.transform_vector(&Vector2::x());
        Ok(Patch::Circle {
            centre: frame.translation() - normal * radius,
            radius,
        })
    } else if curvature == 0.0 {
        Ok(Patch::Flat {
            frame: *frame,
            half_length: size,
            half_depth: 0.5 * size,
        })
    } else {
        Err(GraspError::NotExportable {
            what: what.to_owned(),
            reason: format!(
                "its {surface} is concave (curvature {curvature} 1/m); a concave piece has no \
                 MuJoCo primitive (only convex circles and flat faces are exported){}",
                if surface == "object patch" {
                    "; with the object's outline ([object.shape]) it is exported as its \
                     tangent plane"
                } else {
                    ""
                }
            ),
        })
    }
}
