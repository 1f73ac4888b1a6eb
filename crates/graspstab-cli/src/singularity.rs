//! How close a finger is to a kinematic singularity.

use graspstab_core::Finger;
use nalgebra::DMatrix;

/// The ratio of the smallest to the largest singular value of the finger Jacobian
/// Lfk J (eq 14) with its translational rows divided by the finger's length scale (the
/// largest joint-to-contact distance), so that the ratio is free of units: 1 for a
/// perfectly conditioned finger, 0 at a singularity.
///
/// `jacobian` is the 3×n matrix of the analysis (rows x, y, rotation of Σ_Lfk).
pub fn jacobian_singular_ratio(finger: &Finger, jacobian: &DMatrix<f64>) -> f64 {
    let mut joints = vec![finger.base.translation()];
    let contact = finger.for_each_link_frame(|_, frame| joints.push(frame.translation()));
    let tip = contact.translation();
    let length = joints
        .iter()
        .map(|p| (p - tip).norm())
        .fold(0.0_f64, f64::max)
        .max(1e-12);
    let mut scaled = jacobian.clone();
    for r in 0..scaled.nrows().min(2) {
        scaled.row_mut(r).scale_mut(1.0 / length);
    }
    let sv = scaled.singular_values();
    let largest = sv.max();
    if !(largest > 0.0) {
        return 0.0;
    }
    sv.min() / largest
}

#[cfg(test)]
mod tests {
    use super::*;
    use graspstab_core::examples::yamada_example;
    use graspstab_core::{analyse, Options};

    #[test]
    fn paper_fingers_are_well_conditioned_and_a_stretched_one_is_not() {
        let grasp = yamada_example(1, 0.0).unwrap();
        let a = analyse(&grasp, &Options::default()).unwrap();
        for (f, fa) in grasp.fingers.iter().zip(&a.fingers) {
            let r = jacobian_singular_ratio(f, &fa.jacobian);
            assert!(r > 0.05 && r <= 1.0, "{r}");
        }
        // Nearly stretched: three revolute joints almost on one line with the contact point.
        let mut near = grasp.clone();
        let finger = &mut near.fingers[0];
        finger.joints[1].position = 1e-4;
        finger.joints[2].position = 0.0;
        if let graspstab_core::Fingertip::Round { contact_angle, .. } = &mut finger.tip {
            *contact_angle = 0.0;
        }
        let a = analyse(&near, &Options::default()).unwrap();
        let r = jacobian_singular_ratio(&near.fingers[0], &a.fingers[0].jacobian);
        assert!(r < 1e-3, "{r}");
    }
}
