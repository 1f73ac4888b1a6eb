//! Fingers with any number of joints (issue "Fingers with any number of joints"): the
//! general path of `analysis` against the exact-energy verifier for n = 1, 2, 4, 5 on
//! random grasps, and a redundant finger whose extra joint is made very stiff tending to
//! the three-joint result. (The `njoint_*` reference vectors are checked in
//! `closed_form_vectors` and `verify_vectors`.)

mod support {
    pub mod random;
    pub mod tally;
}

use graspstab_core::analysis::{analyse, Options, StabilityCondition};
use graspstab_core::examples::yamada_example;
use graspstab_core::model::{Fingertip, Joint, JointKind};
use graspstab_core::se2::Pose;
use graspstab_core::verify::{compare, VerifyOptions};
use nalgebra::DMatrix;
use support::random::{campaign_cases, seeded, Spec};
use support::tally::Tally;

/// Random grasps per joint count.
const CASES: u64 = 20;
const TOL: f64 = 1e-9;

fn spec(joints: usize) -> Spec {
    Spec {
        fingers: (2, 4),
        joints: (joints, joints),
        // One joint needs both contact parameters free (n + 2 ≥ 3).
        sliding: if joints == 1 { 1.0 } else { 0.4 },
        ..Spec::default()
    }
}

#[test]
fn general_path_matches_the_exact_energy_for_1_2_4_and_5_joints() {
    let started = std::time::Instant::now();
    let mut lines = Vec::new();
    let mut all = Vec::new();
    for joints in [1, 2, 4, 5] {
        let mut tally = Tally::default();
        let mut tangent_dims = std::collections::BTreeSet::new();
        for seed in 0..campaign_cases(CASES) {
            let grasp = seeded(1000 * joints as u64 + seed, &spec(joints));
            assert!(grasp.fingers.iter().all(|f| f.joint_count() == joints));
            let closed = analyse(&grasp, &Options::default()).expect("well posed");
            for f in &closed.fingers {
                if let StabilityCondition::Tangent(ev) = &f.condition {
                    tangent_dims.insert(ev.len());
                }
            }
            let result = compare(&grasp, &closed, &VerifyOptions::default());
            tally.record(&format!("n = {joints}, seed {seed}"), result, TOL);
        }
        lines.push(format!(
            "n = {joints}: worst {:.2e} ({}), tangent dimensions {tangent_dims:?}",
            tally.worst.value, tally.worst.name
        ));
        all.extend(tally.failures);
    }
    eprintln!("{} ({:.2?})", lines.join("\n"), started.elapsed());
    assert!(all.is_empty(), "{}", all.join("\n"));
}

/// Example 1 with an extra revolute joint in the middle of every finger's last link,
/// of stiffness `k` (N·m/rad), at its zero position.
fn with_stiff_extra_joint(k: f64) -> graspstab_core::Grasp {
    let mut g = yamada_example(1, 0.3).unwrap();
    for f in &mut g.fingers {
        let Fingertip::Round {
            offset,
            contact_angle,
            radius,
        } = f.tip
        else {
            unreachable!("the paper's fingertips are round")
        };
        let half = Pose::new(0.5 * offset.translation().x, 0.0, 0.0);
        f.joints.push(Joint::new(JointKind::Revolute, half, 0.0));
        f.tip = Fingertip::Round {
            offset: half,
            contact_angle,
            radius,
        };
        let mut s = DMatrix::zeros(4, 4);
        s.view_mut((0, 0), (3, 3)).copy_from(&f.stiffness);
        s[(3, 3)] = k;
        f.stiffness = s;
    }
    g
}

#[test]
fn redundant_finger_with_a_very_stiff_extra_joint_tends_to_the_three_joint_result() {
    let three = analyse(&yamada_example(1, 0.3).unwrap(), &Options::default()).unwrap();
    let scale = three.stiffness.amax();
    let mut previous = f64::INFINITY;
    for k in [1e1, 1e3, 1e5, 1e7] {
        let grasp = with_stiff_extra_joint(k);
        let four = analyse(&grasp, &Options::default()).unwrap();
        let diff = (four.stiffness - three.stiffness).amax() / scale;
        // A compliance 1/k in series: the difference falls like 1/k.
        assert!(
            diff < 0.05 * previous,
            "k = {k}: {diff:.3e} after {previous:.3e}"
        );
        previous = diff;
        for (a, b) in four.fingers.iter().zip(&three.fingers) {
            assert_eq!(a.joint_torques.len(), 4);
            let dt = (a.joint_torques.rows(0, 3) - &b.joint_torques).amax();
            assert!(dt < 1e-12, "torques of the original joints: {dt:e}");
        }
    }
    assert!(previous < 1e-7, "k = 1e7: {previous:e}");
    // The verifier agrees on the redundant finger too.
    let grasp = with_stiff_extra_joint(1e3);
    let closed = analyse(&grasp, &Options::default()).unwrap();
    let c = compare(&grasp, &closed, &VerifyOptions::default()).unwrap();
    assert!(
        c.agrees(TOL),
        "{}: {:e}",
        c.largest_relative_diff_entry,
        c.largest_relative_diff
    );
}
