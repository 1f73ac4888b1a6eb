//! The grasp files of `examples/`: the paper's Examples 1-6 are the grasps of
//! `graspstab_core::examples`, their analysis is the reference vectors', `balance` gives
//! the paper's forces, and every example writes back to itself.

mod file_support;

use file_support::*;
use graspstab_core::examples::{yamada_example_with, G, GRIP};
use graspstab_core::file::ForcesMode;
use graspstab_core::forces::balance_parts;
use graspstab_core::model::{ContactModel, Grasp, JointKind};
use graspstab_core::se2::Pose;
use graspstab_core::Options;

/// Table 2's link mass, and Example 6's file value.
fn link_mass(example: u8) -> f64 {
    if example == 6 {
        0.08
    } else {
        0.04
    }
}

const OBJECT_MASS: f64 = 0.5;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

fn close_pose(a: &Pose, b: &Pose, what: &str) {
    let (va, vb) = (a.to_vector(), b.to_vector());
    for i in 0..3 {
        close(va[i], vb[i], 1e-15, what);
    }
}

/// The same grasp up to rounding (angles are written in degrees in the files).
fn assert_same_grasp(a: &Grasp, b: &Grasp) {
    assert_eq!(a.name, b.name);
    assert_eq!(a.gravity, b.gravity);
    assert_eq!(a.object.mass, b.object.mass);
    assert_eq!(a.object.com, b.object.com);
    close_pose(&a.object.pose, &b.object.pose, "object.pose");
    assert_eq!(a.fingers.len(), b.fingers.len());
    for (fa, fb) in a.fingers.iter().zip(&b.fingers) {
        let name = &fa.name;
        assert_eq!(fa.name, fb.name);
        close_pose(&fa.base, &fb.base, &format!("{name}.base"));
        assert_eq!(fa.stiffness, fb.stiffness, "{name}.stiffness");
        assert_eq!(fa.joints.len(), fb.joints.len());
        for (l, (ja, jb)) in fa.joints.iter().zip(&fb.joints).enumerate() {
            let what = format!("{name}.joint[{}]", l + 1);
            assert_eq!(ja.kind, jb.kind, "{what}.type");
            close_pose(&ja.offset, &jb.offset, &format!("{what}.offset"));
            close(ja.position, jb.position, 1e-15, &format!("{what}.position"));
            assert_eq!(ja.mass, jb.mass, "{what}.mass");
            assert_eq!(ja.com, jb.com, "{what}.com");
        }
        close_pose(
            &fa.tip.contact_frame(),
            &fb.tip.contact_frame(),
            &format!("{name}.tip"),
        );
        assert_eq!(fa.tip.curvature(), fb.tip.curvature(), "{name}: kappa_f");
        assert_eq!(fa.contact.model, fb.contact.model);
        assert_eq!(fa.contact.object_curvature, fb.contact.object_curvature);
        assert_eq!(fa.contact.friction, fb.contact.friction);
        for i in 0..2 {
            close(
                fa.contact.force[i],
                fb.contact.force[i],
                1e-13,
                &format!("{name}.contact.force[{i}]"),
            );
        }
    }
}

#[test]
fn paper_examples_are_the_grasps_built_in_code() {
    for n in 1..=6u8 {
        let file = must_load(&example(&format!("yamada-example-{n}.toml")));
        let expected =
            yamada_example_with(n, OBJECT_MASS, link_mass(n), ContactModel::Rolling).unwrap();
        assert_same_grasp(&file.grasp, &expected);
        assert_eq!(file.forces, ForcesMode::Balance { grip: GRIP });
        assert!(
            file.pose_defaulted,
            "Example {n} relies on the default object pose"
        );
    }
}

#[test]
fn balance_gives_the_papers_forces_for_every_example_and_mass() {
    for n in 1..=6u8 {
        let mut file = must_load(&example(&format!("yamada-example-{n}.toml")));
        // Over the palm Lf1 f = [-f, m_o g/2], Lf2 f = [-f, -m_o g/2]; under it (Example 2)
        // the signs of the y components flip (Sections 4.1, 4.2).
        let s = if n == 2 { -1.0 } else { 1.0 };
        for m in [0.0, 0.1, 0.25, 0.5, 1.0] {
            file.set("object.mass", m).unwrap();
            let f1 = file.grasp.fingers[0].contact.force;
            let f2 = file.grasp.fingers[1].contact.force;
            let what = format!("Example {n}, m_o = {m}");
            close(f1.x, -GRIP, 1e-13, &what);
            close(f1.y, s * m * G / 2.0, 1e-13, &what);
            close(f2.x, -GRIP, 1e-13, &what);
            close(f2.y, -s * m * G / 2.0, 1e-13, &what);
        }
        file.set("forces.grip", 4.0).unwrap();
        close(
            file.grasp.fingers[1].contact.force.x,
            -4.0,
            1e-13,
            "grip 4 N",
        );
    }
}

#[test]
fn paper_examples_match_the_reference_vectors() {
    let cases = [
        ("yamada-example-1.toml", "yamada_ex1_mo0.50"),
        ("yamada-example-2.toml", "yamada_ex2_mo0.50"),
        ("yamada-example-3.toml", "yamada_ex3_mo0.50"),
        ("yamada-example-4.toml", "yamada_ex4_mo0.50"),
        ("yamada-example-5.toml", "yamada_ex5_mo0.50"),
        ("yamada-example-6.toml", "yamada_ex6_ml0.08"),
        ("yamada-example-1-sliding.toml", "yamada_ex1_sliding_nograv"),
    ];
    for (file_name, vector_name) in cases {
        let file = must_load(&example(file_name));
        assert_matches_vector(&eval_json(&file), &vector(vector_name), file_name);
    }
}

#[test]
fn sliding_example_is_weightless_and_cannot_be_given_a_weight() {
    let mut file = must_load(&example("yamada-example-1-sliding.toml"));
    for f in &file.grasp.fingers {
        assert_eq!(f.contact.model, ContactModel::Sliding);
        close(f.contact.force.x, -GRIP, 1e-13, "f_x");
        close(f.contact.force.y, 0.0, 1e-13, "f_y");
    }
    let err = file.set("object.mass", 0.5).unwrap_err();
    assert_eq!(err.key, "object.mass");
    for name in ["finger-1", "finger-2"] {
        assert!(
            err.reason.contains(&format!(
                "finger '{name}' (sliding) would have to carry a tangential force of 2.450000 N"
            )),
            "{err}"
        );
    }
    assert_eq!(file.grasp.object.mass, 0.0, "a failed set changes nothing");
}

#[test]
fn three_finger_prismatic_is_stable_and_its_grip_is_the_mean_squeeze() {
    let file = must_load(&example("three-finger-prismatic.toml"));
    let g = &file.grasp;
    assert_eq!(g.fingers.len(), 3);
    assert!(g
        .fingers
        .iter()
        .any(|f| f.joints.iter().any(|j| j.kind == JointKind::Prismatic)));
    assert!(
        g.fingers[2].stiffness[(0, 1)] != 0.0,
        "the thumb has a full stiffness matrix"
    );
    let a = file.analyse(&Options::default()).unwrap();
    assert!(
        a.equilibrium,
        "balance holds the object: G = {:?}",
        a.wrench
    );
    assert!(a.stable(), "{:?}", a.reasons);

    // The forces are m_o · (gravity part per kg) + grip · (internal part per N), and the
    // internal part presses with a mean normal component of exactly `grip`.
    let ForcesMode::Balance { grip } = file.forces else {
        panic!("balance mode")
    };
    let parts = balance_parts(g).unwrap();
    let mean_squeeze: f64 = parts.per_unit_grip.iter().map(|f| -f.x).sum::<f64>() / 3.0;
    close(
        mean_squeeze,
        1.0,
        1e-12,
        "mean normal component of the internal part per newton of grip",
    );
    for (k, f) in g.fingers.iter().enumerate() {
        let expected = g.object.mass * parts.per_unit_mass[k] + grip * parts.per_unit_grip[k];
        assert!((f.contact.force - expected).norm() < 1e-12, "finger {k}");
        assert!(f.contact.force.x < 0.0, "finger {k} presses");
    }
}

#[test]
fn n_joint_examples_are_balanced_and_stable() {
    let two = must_load(&example("two-joint-fingers.toml"));
    assert!(two.grasp.fingers.iter().all(|f| f.joints.len() == 2));
    assert!(two
        .grasp
        .fingers
        .iter()
        .all(|f| f.contact.model == ContactModel::Rolling));
    let a = two.analyse(&Options::default()).unwrap();
    assert!(a.equilibrium && a.stable(), "{:?}", a.reasons);
    for f in &a.fingers {
        assert!(
            f.condition.eigenvalues().is_empty(),
            "2 joints + rolling: the closure manifold is a point"
        );
        assert_eq!(f.joint_torques.len(), 2);
    }

    let four = must_load(&example("four-joint-redundant.toml"));
    assert!(four.grasp.fingers.iter().all(|f| f.joints.len() == 4));
    let a = four.analyse(&Options::default()).unwrap();
    assert!(a.equilibrium && a.stable(), "{:?}", a.reasons);
    for f in &a.fingers {
        let c = f.condition.eigenvalues();
        assert_eq!(
            c.len(),
            2,
            "4 joints + 1 contact parameter - 3 closure equations"
        );
        assert!(c.iter().all(|v| *v > 0.0));
    }
    // A mirror-symmetric grasp: H has the structure of eq (44), h12 = h23 = 0.
    assert!(a.stiffness[(0, 1)].abs() < 1e-9 * a.stiffness.amax());
    assert!(a.stiffness[(1, 2)].abs() < 1e-9 * a.stiffness.amax());
}

#[test]
fn every_example_round_trips() {
    let files = example_files();
    assert!(
        files.len() >= 10,
        "examples/ has {} grasp files",
        files.len()
    );
    for path in files {
        assert_round_trip(&must_load(&path));
    }
}
