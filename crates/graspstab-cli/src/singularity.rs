//! How close a finger is to a kinematic singularity.

use graspstab_core::{Finger, JointKind};
use nalgebra::DMatrix;

/// The ratio of the smallest to the largest singular value of the finger Jacobian
/// Lfk J (eq 14) made free of units with the finger's length scale L (the largest
/// joint-to-contact distance): translational rows divided by L, prismatic columns
/// multiplied by L. 1 for a perfectly conditioned finger, 0 at a singularity.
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
    // A prismatic joint moves in metres: measured in finger lengths, like the twist.
    for (c, joint) in finger.joints.iter().enumerate().take(scaled.ncols()) {
        if joint.kind == JointKind::Prismatic {
            scaled.column_mut(c).scale_mut(length);
        }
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

    /// The grasp with every length multiplied by `s` (a change of units).
    fn scaled(grasp: &graspstab_core::Grasp, s: f64) -> graspstab_core::Grasp {
        use graspstab_core::{Fingertip, Pose};
        let pose = |p: &Pose| Pose::new(s * p.translation().x, s * p.translation().y, p.angle());
        let mut g = grasp.clone();
        for f in &mut g.fingers {
            f.base = pose(&f.base);
            for j in &mut f.joints {
                j.offset = pose(&j.offset);
                if j.kind == JointKind::Prismatic {
                    j.position *= s;
                }
            }
            if let Fingertip::Round { offset, radius, .. } = &mut f.tip {
                *offset = pose(offset);
                *radius *= s;
            }
            f.contact.object_curvature /= s;
        }
        g.object.pose = pose(&g.object.pose);
        g
    }

    #[test]
    fn the_ratio_does_not_depend_on_units_with_prismatic_joints() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/three-finger-prismatic.toml"
        );
        let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
        assert!(file.grasp.fingers[1]
            .joints
            .iter()
            .any(|j| j.kind == JointKind::Prismatic));
        let ratios = |g: &graspstab_core::Grasp| -> Vec<f64> {
            let a = analyse(g, &Options::default()).unwrap();
            g.fingers
                .iter()
                .zip(&a.fingers)
                .map(|(f, fa)| jacobian_singular_ratio(f, &fa.jacobian))
                .collect()
        };
        let metres = ratios(&file.grasp);
        let millimetres = ratios(&scaled(&file.grasp, 1000.0));
        for (a, b) in metres.iter().zip(&millimetres) {
            assert!((a - b).abs() < 1e-9 * a, "{a} vs {b}");
        }
    }
}
