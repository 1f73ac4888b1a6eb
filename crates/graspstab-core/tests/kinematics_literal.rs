//! The forward kinematics against numbers worked out by hand (cos/sin of the stated
//! angles, written out), not against the crate's own `Pose` products: a joint's motion
//! `offset · M(position + q_d)` (M = A_r for revolute, A_t([q, 0]) for prismatic; Yamada
//! 2015 eqs 4-5), a round fingertip's `offset · A_r(θ) · A_t([radius, 0])` (Table 2) and a
//! whole finger's contact frame (eq 3). The exact-energy verifier builds its starting
//! configuration with the same code as the closed forms, so a slip here would cancel
//! between the two; the reference vectors and these literals catch it.

use graspstab_core::model::{Contact, ContactModel, Finger, Fingertip, Joint, JointKind};
use graspstab_core::se2::Pose;

/// Literals are given to ~1e-17 m; the products round at ~1e-17 too.
const TOL: f64 = 1e-15;

fn assert_pose(got: Pose, x: f64, y: f64, angle: f64, what: &str) {
    let t = got.translation();
    let err = [
        (t.x - x).abs(),
        (t.y - y).abs(),
        (got.angle() - angle).abs(),
    ];
    assert!(
        err.iter().all(|e| *e <= TOL),
        "{what}: got ({}, {}, {}), expected ({x}, {y}, {angle})",
        t.x,
        t.y,
        got.angle()
    );
}

#[test]
fn prismatic_joint_behind_an_angled_offset_slides_along_the_rotated_axis() {
    // offset (0.02, −0.01) rotated by 0.5 rad, then A_t([0.03 + 0.004, 0]):
    // x = 0.02 + 0.034 cos 0.5, y = −0.01 + 0.034 sin 0.5.
    let j = Joint::new(JointKind::Prismatic, Pose::new(0.02, -0.01, 0.5), 0.03);
    assert_pose(
        j.transform(0.004),
        0.049_837_807_104_272_67,
        0.006_300_468_312_542_903,
        0.5,
        "prismatic",
    );
    // q_d = 0 is the file's position alone.
    assert_pose(
        j.transform(0.0),
        0.02 + 0.03 * 0.877_582_561_890_372_8,
        -0.01 + 0.03 * 0.479_425_538_604_203,
        0.5,
        "prismatic at q_d = 0",
    );
}

#[test]
fn revolute_joint_turns_after_its_offset() {
    // The offset's translation stays; the angles add: 0.2 + 0.7 + 0.05.
    let j = Joint::new(JointKind::Revolute, Pose::new(0.03, 0.01, 0.2), 0.7);
    let m = j.transform(0.05);
    assert_pose(m, 0.03, 0.01, 0.95, "revolute");
    // A point 1 cm along the link: (0.03 + 0.01 cos 0.95, 0.01 + 0.01 sin 0.95).
    let p = m.transform_point(&nalgebra::Vector2::new(0.01, 0.0));
    assert!(
        (p.x - (0.03 + 0.01 * 0.581_683_089_463_883_6)).abs() <= TOL,
        "{p}"
    );
    assert!(
        (p.y - (0.01 + 0.01 * 0.813_415_504_789_373_7)).abs() <= TOL,
        "{p}"
    );
}

#[test]
fn round_tip_contact_frame_at_a_nonzero_contact_angle() {
    // offset (0.03, 0.002, 0.1), θ = 0.6, radius 5 mm: the contact point is 5 mm from the
    // tip centre along angle 0.7, and the frame's x axis (the outward normal) points there.
    let tip = Fingertip::Round {
        offset: Pose::new(0.03, 0.002, 0.1),
        contact_angle: 0.6,
        radius: 0.005,
    };
    assert_pose(
        tip.contact_frame(),
        0.033_824_210_936_422_44,
        0.005_221_088_436_188_456,
        0.7,
        "round tip",
    );
    assert!((tip.curvature() - 200.0).abs() <= 1e-12);
    // A tip given by its frame is that frame.
    let frame = Fingertip::Frame {
        frame: Pose::new(0.04, -0.001, -0.3),
        curvature: 150.0,
    };
    assert_pose(frame.contact_frame(), 0.04, -0.001, -0.3, "frame tip");
}

#[test]
fn finger_contact_frame_chains_base_joints_and_tip() {
    // base (0.1, −0.05, 1.2); revolute at 0.4; prismatic 15 mm behind offset
    // (0.04, 0, −0.3); revolute at −0.5 behind (0.025, 0.003, 0); round tip offset 2 cm,
    // θ = −0.35, radius 6 mm. Angle: 1.2 + 0.4 − 0.3 − 0.5 − 0.35 = 0.45.
    let joints = vec![
        Joint::new(JointKind::Revolute, Pose::identity(), 0.4),
        Joint::new(JointKind::Prismatic, Pose::new(0.04, 0.0, -0.3), 0.015),
        Joint::new(JointKind::Revolute, Pose::new(0.025, 0.003, 0.0), -0.5),
    ];
    let tip = Fingertip::Round {
        offset: Pose::new(0.02, 0.0, 0.0),
        contact_angle: -0.35,
        radius: 0.006,
    };
    let finger = Finger::new(
        "f",
        Pose::new(0.1, -0.05, 1.2),
        joints,
        tip,
        Contact::new(ContactModel::Sliding, 0.0, [-1.0, 0.0]),
    );
    assert_pose(
        finger.contact_frame(),
        0.125_978_114_497_739_7,
        0.046_284_683_046_879_52,
        0.45,
        "finger",
    );
    // q_d moves the prismatic joint: +1 mm along its axis at angle 1.2 + 0.4 − 0.3 = 1.3.
    let moved = finger.contact_frame_displaced(&[0.0, 0.001, 0.0]);
    let d = moved.translation() - finger.contact_frame().translation();
    assert!((d.x - 0.001 * 0.267_498_828_624_587_35).abs() <= TOL, "{d}");
    assert!((d.y - 0.001 * 0.963_558_185_417_193).abs() <= TOL, "{d}");
}
