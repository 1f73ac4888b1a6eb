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

use nalgebra::{DMatrix, Vector2};

use crate::model::{Finger, Fingertip, Grasp, JointKind};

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

/// MuJoCo's translational inverse weight of the object body at `qpos` = 0
/// (`body_invweight0`, the mean over MuJoCo's three axes of the diagonal of J M⁻¹ Jᵀ, J the
/// Jacobian of the body's centre of mass and M the model's inertia matrix): the object's
/// three joints move it freely in the plane, so in the plane J M⁻¹ Jᵀ is the identity over
/// the mass and along y it is 0: 2 / (3 m).
///
/// ```
/// assert_eq!(graspstab_core::export::inertia::object_inverse_weight(0.5), 4.0 / 3.0);
/// ```
pub fn object_inverse_weight(mass: f64) -> f64 {
    2.0 / (3.0 * mass)
}

/// MuJoCo's translational inverse weight (`body_invweight0`) of the last link of `finger`
/// at `qpos` = 0: the mean over MuJoCo's three axes of the diagonal of J M⁻¹ Jᵀ, J the
/// Jacobian of the link's centre of mass and M the finger's joint-space inertia matrix
/// (each finger is its own kinematic tree, so M is block diagonal); 1/m for the body MuJoCo
/// treats as simple (a single prismatic joint, the centre of mass at the body origin).
/// `masses[l]` and `inertias[l]` are the exported bodies' masses and inertias (about the
/// plane's normal). `None` when M is singular.
///
/// ```
/// use graspstab_core::export::inertia::link_inverse_weight;
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let w = link_inverse_weight(&g.fingers[0], &[0.04; 3], &[3e-6; 3]).unwrap();
/// assert!(w > 1.0 / (3.0 * 0.04)); // lighter than the link alone: the chain moves it
/// ```
pub fn link_inverse_weight(finger: &Finger, masses: &[f64], inertias: &[f64]) -> Option<f64> {
    let n = finger.joints.len();
    if n == 1
        && finger.joints[0].kind == JointKind::Prismatic
        && finger.joints[0].com == Vector2::zeros()
    {
        return Some(1.0 / masses[0]);
    }
    let mut frames = Vec::with_capacity(n);
    finger.for_each_link_frame(|_, f| frames.push(*f));
    // J_c of link m's centre of mass (2 x n, in the plane) and whether joint j turns it
    let jacobian = |m: usize| {
        let c = frames[m].transform_point(&finger.joints[m].com);
        let mut j = DMatrix::zeros(2, n);
        for (l, frame) in frames.iter().enumerate().take(m + 1) {
            let column = match finger.joints[l].kind {
                JointKind::Revolute => {
                    let r = c - frame.translation();
                    Vector2::new(-r.y, r.x)
                }
                JointKind::Prismatic => frame.transform_vector(&Vector2::x()),
            };
            j.set_column(l, &column);
        }
        j
    };
    let mut inertia = DMatrix::zeros(n, n);
    for m in 0..n {
        let j = jacobian(m);
        inertia += j.transpose() * &j * masses[m];
        let turns = DMatrix::from_fn(1, n, |_, l| {
            f64::from(u8::from(
                l <= m && finger.joints[l].kind == JointKind::Revolute,
            ))
        });
        inertia += turns.transpose() * turns * inertias[m];
    }
    let j = jacobian(n - 1);
    let solved = inertia.cholesky()?.solve(&j.transpose());
    Some((j * solved).trace() / 3.0)
}

fn floor(mass: f64, size: f64) -> f64 {
    mass * (1e-3 * size).powi(2)
}
