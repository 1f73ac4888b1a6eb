//! Masses and inertias of the exported bodies (kg, kg·m² about the centre of mass, about
//! the plane's normal).
//!
//! The file's `object.inertia` and `finger[k].joint[l].inertia` win; without them:
//! * the object is a uniform disc of radius R (the largest distance from the object-frame
//!   origin to a contact point): I = m R² / 2. With an object shape this is where the
//!   shape's own inertia at uniform density belongs;
//! * a link is a uniform rod from its joint to the next joint (to the fingertip centre, or
//!   the contact point of a frame tip, for the last link): I = m l² / 12.
//!
//! MuJoCo needs positive masses and inertias on moving bodies. A massless body (a file
//! mass of 0) gets [`placeholder_mass`] and is made weightless in the model
//! (`gravcomp` = 1), so the statics are the file's; every inertia is at least
//! m (R/1000)², which a zero-length link would otherwise give as 0.

use nalgebra::Vector2;

use crate::model::{Finger, Fingertip, Grasp};

/// The body mass used for a massless body: 0.1 of the grasp's largest mass (object or
/// link), or 0.01 kg when everything is massless. Not smaller: MuJoCo's contact stiffness
/// grows with the masses at the contact (see [`super::MjcfOptions::contact_stiffness`]), and
/// a light placeholder at a fingertip makes the contact soft against the finger.
///
/// ```
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// assert!((graspstab_core::export::inertia::placeholder_mass(&g) - 0.05).abs() < 1e-15);
/// ```
pub fn placeholder_mass(grasp: &Grasp) -> f64 {
    let largest = grasp
        .fingers
        .iter()
        .flat_map(|f| f.joints.iter().map(|j| j.mass))
        .fold(grasp.object.mass, f64::max);
    if largest > 0.0 {
        0.1 * largest
    } else {
        0.01
    }
}

/// R: the largest distance from the object-frame origin to a contact point (m).
///
/// ```
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// assert!((graspstab_core::export::inertia::object_size(&g) - 0.02).abs() < 1e-12);
/// ```
pub fn object_size(grasp: &Grasp) -> f64 {
    let inv = grasp.object.pose.inverse();
    grasp
        .fingers
        .iter()
        .map(|f| inv.transform_point(&f.contact_frame().translation()).norm())
        .fold(0.0, f64::max)
}

/// The object's inertia about its centre of mass for the body mass `mass`: the file's
/// `object.inertia`, else the disc of radius `size` (m R²/2), at least m (R/1000)².
///
/// ```
/// use graspstab_core::export::inertia::object_inertia;
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// assert!((object_inertia(&g, 0.5, 0.02) - 1e-4).abs() < 1e-18);
/// ```
pub fn object_inertia(grasp: &Grasp, mass: f64, size: f64) -> f64 {
    let i = grasp.object.inertia.unwrap_or(0.5 * mass * size * size);
    i.max(floor(mass, size))
}

/// The inertia of link `l` of `finger` about its centre of mass for the body mass `mass`:
/// the file's `joint.inertia`, else a uniform rod of the link's length (m l²/12), at least
/// m (R/1000)² with R = `size`.
///
/// ```
/// use graspstab_core::export::inertia::link_inertia;
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// // Table 2: links of 0.03 m and 0.04 kg
/// assert!((link_inertia(&g.fingers[0], 0, 0.04, 0.02) - 0.04 * 0.03f64.powi(2) / 12.0).abs() < 1e-18);
/// ```
pub fn link_inertia(finger: &Finger, l: usize, mass: f64, size: f64) -> f64 {
    let i = finger.joints[l]
        .inertia
        .unwrap_or_else(|| mass * link_length(finger, l).powi(2) / 12.0);
    i.max(floor(mass, size))
}

/// The length of link `l`: from its joint to where the next joint sits on it (the next
/// `offset`), or for the last
/// link to the fingertip centre (round tip) or the contact point (frame tip).
pub fn link_length(finger: &Finger, l: usize) -> f64 {
    let n = finger.joints.len();
    if l + 1 < n {
        // the next joint's origin before its own motion: where it sits on this link
        finger.joints[l + 1].offset.translation().norm()
    } else {
        tip_reference_point(&finger.tip).norm()
    }
}

/// Where the last link's rod ends, in the last link frame: the fingertip centre of a round
/// tip, the contact point of a frame tip.
pub(crate) fn tip_reference_point(tip: &Fingertip) -> Vector2<f64> {
    match tip {
        Fingertip::Round { offset, .. } => offset.translation(),
        Fingertip::Frame { frame, .. } => frame.translation(),
    }
}

fn floor(mass: f64, size: f64) -> f64 {
    mass * (1e-3 * size).powi(2)
}
