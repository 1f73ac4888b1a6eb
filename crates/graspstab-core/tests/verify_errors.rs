//! The verifier on bad input: typed errors naming the finger or option, never a panic
//! or a silent NaN.

use graspstab_core::analysis::{analyse, Options};
use graspstab_core::examples::yamada_example;
use graspstab_core::model::Fingertip;
use graspstab_core::se2::Pose;
use graspstab_core::verify::{compare, exact_derivatives, reduced_finger_energy, VerifyOptions};
use graspstab_core::GraspError;
use nalgebra::Vector3;

#[test]
fn bad_options_are_rejected_by_name() {
    let g = yamada_example(1, 0.1).unwrap();
    for (options, key) in [
        (
            VerifyOptions {
                rotation_step: 0.0,
                ..VerifyOptions::default()
            },
            "VerifyOptions.rotation_step",
        ),
        (
            VerifyOptions {
                rotation_step: f64::NAN,
                ..VerifyOptions::default()
            },
            "VerifyOptions.rotation_step",
        ),
        (
            VerifyOptions {
                translation_step: Some(-1e-4),
                ..VerifyOptions::default()
            },
            "VerifyOptions.translation_step",
        ),
        (
            VerifyOptions {
                levels: 1,
                ..VerifyOptions::default()
            },
            "VerifyOptions.levels",
        ),
    ] {
        match exact_derivatives(&g, &options) {
            Err(GraspError::OutOfRange { key: k, .. }) => assert_eq!(k, key),
            other => panic!("{key}: expected OutOfRange, got {other:?}"),
        }
    }
}

#[test]
fn invalid_grasps_get_the_analysis_errors() {
    let mut g = yamada_example(1, 0.1).unwrap();
    g.fingers[1].contact.object_curvature = -250.0; // κ_o + κ_f < 0
    assert!(matches!(
        exact_derivatives(&g, &VerifyOptions::default()),
        Err(GraspError::CurvatureSum { finger, .. }) if finger == "finger-2"
    ));

    let mut g = yamada_example(1, 0.1).unwrap();
    g.fingers[0].joints.truncate(1); // one joint and a rolling contact: 1 + 1 < 3
    g.fingers[0].stiffness = nalgebra::DMatrix::identity(1, 1);
    assert!(matches!(
        exact_derivatives(&g, &VerifyOptions::default()),
        Err(GraspError::TooFewJoints { finger, joints: 1, contact_freedom: 1 }) if finger == "finger-1"
    ));

    let mut g = yamada_example(1, 0.1).unwrap();
    g.object.com.x = f64::INFINITY;
    assert!(matches!(
        exact_derivatives(&g, &VerifyOptions::default()),
        Err(GraspError::NonFinite { .. })
    ));

    let mut g = yamada_example(1, 0.0).unwrap();
    g.fingers.clear();
    assert!(matches!(
        exact_derivatives(&g, &VerifyOptions::default()),
        Err(GraspError::NoFingers)
    ));
}

#[test]
fn a_finger_at_a_kinematic_singularity_is_named() {
    // A stretched finger (all joints at 0, a flat tip on the link axis) cannot move its
    // contact along the link: the closure Jacobian is singular.
    let mut g = yamada_example(1, 0.0).unwrap();
    let finger = &mut g.fingers[0];
    for j in &mut finger.joints {
        j.position = 0.0;
    }
    finger.tip = Fingertip::Frame {
        frame: Pose::new(0.03, 0.0, 0.0),
        curvature: 0.0,
    };
    match exact_derivatives(&g, &VerifyOptions::default()) {
        Err(GraspError::SingularJacobian { finger, .. }) => assert_eq!(finger, "finger-1"),
        other => panic!("expected SingularJacobian, got {other:?}"),
    }
}

#[test]
fn compare_refuses_an_analysis_of_another_grasp() {
    let two = yamada_example(1, 0.1).unwrap();
    let mut three = two.clone();
    three.fingers.push(two.fingers[0].clone());
    let a = analyse(&two, &Options::default()).unwrap();
    assert!(matches!(
        compare(&three, &a, &VerifyOptions::default()),
        Err(GraspError::Invalid(_))
    ));
}

#[test]
fn finger_index_out_of_range_is_an_error() {
    let g = yamada_example(1, 0.1).unwrap();
    assert!(matches!(
        reduced_finger_energy(&g, 5, Vector3::zeros()),
        Err(GraspError::Invalid(msg)) if msg.contains("out of range")
    ));
}
