//! The grasps of Yamada 2015, Section 4, built in code (Table 2).
//!
//! The same grasps ship as grasp files in the repository's `examples/` folder.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use nalgebra::Vector2;

use crate::error::{GraspError, Result};
use crate::model::*;
use crate::se2::Pose;

/// Table 2: g = 9.8 m/s².
pub const G: f64 = 9.8;
/// Table 2: object half length l_o (m).
pub const OBJECT_HALF_LENGTH: f64 = 0.02;
/// Table 2: link length l_kl (m).
pub const LINK_LENGTH: f64 = 0.03;
/// Table 2: κ_o (1/m).
pub const OBJECT_CURVATURE: f64 = 100.0;
/// Table 2: κ_f (1/m).
pub const FINGER_CURVATURE: f64 = 200.0;
/// Table 2: link mass m_kl (kg).
pub const LINK_MASS: f64 = 0.04;
/// Table 2: the grip f = −Lfk f_x (N).
pub const GRIP: f64 = 10.0;

/// Joint angles of fingers 1 and 2 and contact directions θ_1, θ_2 of Examples 1-5.
fn configuration(example: u8) -> Option<([f64; 3], [f64; 3], f64, f64)> {
    let (p4, p2) = (FRAC_PI_4, FRAC_PI_2);
    Some(match example {
        1 | 2 | 6 => ([p4, p4, p4], [3.0 * p4, -p4, -p4], p4, -p4),
        3 => ([p2, -p4, p2], [p2, p4, -p2], p4, -p4),
        4 => ([p4, p2, -p4], [3.0 * p4, -p2, p4], p2, -p2),
        5 => ([3.0 * p4, -p2, p4], [p4, p2, -p4], p2, -p2),
        _ => return None,
    })
}

/// Example `example` (1-6) of Yamada 2015 with object mass `object_mass` (kg), rolling
/// contacts, link mass 0.04 kg, grip 10 N and the paper's forces
/// `Lf1 f = [−f, s m_o g/2]`, `Lf2 f = [−f, −s m_o g/2]` (s = −1 under the palm, Example 2).
/// Example 6 is Example 1; vary its link masses yourself.
///
/// ```
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// assert_eq!(g.fingers.len(), 2);
/// assert!((g.fingers[0].contact.force.y - 2.45).abs() < 1e-12);
/// ```
pub fn yamada_example(example: u8, object_mass: f64) -> Result<Grasp> {
    yamada_example_with(example, object_mass, LINK_MASS, ContactModel::Rolling)
}

/// Like [`yamada_example`] with the link mass and contact model chosen. A sliding contact
/// cannot carry the tangential force the object's weight needs; use `object_mass = 0`.
pub fn yamada_example_with(
    example: u8,
    object_mass: f64,
    link_mass: f64,
    model: ContactModel,
) -> Result<Grasp> {
    let (q1, q2, th1, th2) = configuration(example).ok_or_else(|| {
        GraspError::Invalid(format!("Yamada 2015 has Examples 1-6, not {example}"))
    })?;
    let under_palm = example == 2;
    let s = if under_palm { -1.0 } else { 1.0 };
    let fy = s * object_mass * G / 2.0;
    let base_x = OBJECT_HALF_LENGTH + 1.0 / FINGER_CURVATURE;
    let finger = |name: &str, x: f64, q: [f64; 3], theta: f64, fy: f64| {
        let joints = (0..3)
            .map(|l| {
                let offset = if l == 0 {
                    Pose::identity()
                } else {
                    Pose::new(LINK_LENGTH, 0.0, 0.0)
                };
                Joint::new(JointKind::Revolute, offset, q[l])
                    .with_mass(link_mass, [LINK_LENGTH / 2.0, 0.0])
            })
            .collect();
        Finger::new(
            name,
            Pose::new(x, 0.0, 0.0),
            joints,
            Fingertip::Round {
                offset: Pose::new(LINK_LENGTH, 0.0, 0.0),
                contact_angle: theta,
                radius: 1.0 / FINGER_CURVATURE,
            },
            Contact::new(model, OBJECT_CURVATURE, [-GRIP, fy]),
        )
    };
    let fingers = vec![
        finger("finger-1", base_x, q1, th1, fy),
        finger("finger-2", -base_x, q2, th2, -fy),
    ];
    let centroid = fingers
        .iter()
        .map(|f| f.contact_frame().translation())
        .fold(Vector2::zeros(), |a, b| a + b)
        / 2.0;
    let gravity = if under_palm { [0.0, G] } else { [0.0, -G] };
    let mut grasp = Grasp::new(
        gravity,
        Object::new(object_mass, Pose::new(centroid.x, centroid.y, 0.0)),
        fingers,
    );
    grasp.name = format!("yamada2015-example-{example}");
    Ok(grasp)
}
