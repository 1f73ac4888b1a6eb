//! The paper's Examples 1 and 2 (Table 2) re-created by placing their fingers on the
//! stadium the object is: length 0.02 m between the semicircle centres, radius 0.01 m,
//! its frame at (0, 0.03 (1 + √2)). Finger-1 touches the right end (outward normal +x)
//! with θ_1 = 45°, finger-2 the left end (−x) with θ_2 = −45°. From guesses near Table 2's
//! joint positions the placement gives Table 2's positions to 1e-12 rad and the analysis
//! of the examples as built in `examples` to 1e-12 relative; from guesses 0 finger-2
//! takes its other elbow branch, (90°, 45°, −90°).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use graspstab::analysis::{analyse, Options};
use graspstab::examples::yamada_example;
use graspstab::placement::{PlaceOptions, Placer, Target, TipAngle};
use graspstab::Grasp;
use nalgebra::{Matrix3, Vector2, Vector3};

const OBJECT_Y: f64 = 0.072_426_406_871_192_85; // 0.03 (1 + √2)
const SIZE: f64 = 0.02; // R of the stadium: half length + radius

fn target(side: f64) -> Target {
    Target {
        point: Vector2::new(side * 0.02, OBJECT_Y),
        normal: Vector2::new(side, 0.0),
        size: SIZE,
    }
}

/// Example `example` with every joint set to `guesses` and the fingers then placed.
fn placed_example(example: u8, mass: f64, guesses: [[f64; 3]; 2]) -> Grasp {
    let mut grasp = yamada_example(example, mass).unwrap();
    let mut placer = Placer::new(PlaceOptions::default());
    for (k, (finger, side)) in grasp.fingers.iter_mut().zip([1.0, -1.0]).enumerate() {
        for (joint, g) in finger.joints.iter_mut().zip(guesses[k]) {
            joint.position = g;
        }
        let placed = placer.place(finger, &target(side), TipAngle::Keep).unwrap();
        assert!(placed.residual <= 1e-15, "residual {:e} m", placed.residual);
        placed.apply_to(finger);
    }
    grasp
}

fn assert_close_matrix(a: &Matrix3<f64>, b: &Matrix3<f64>, what: &str) {
    let scale = b.amax();
    assert!((a - b).amax() <= 1e-12 * scale, "{what}: {a} vs {b}");
}

fn assert_close_vector(a: &Vector3<f64>, b: &Vector3<f64>, what: &str) {
    let scale = b.amax().max(f64::MIN_POSITIVE);
    assert!((a - b).amax() <= 1e-12 * scale, "{what}: {a} vs {b}");
}

#[test]
fn examples_1_and_2_placed_from_near_guesses_are_table_2() {
    let d = 1f64.to_radians();
    let near = [
        [30.0 * d, 60.0 * d, 40.0 * d],
        [150.0 * d, -60.0 * d, -40.0 * d],
    ];
    let table2 = [[FRAC_PI_4; 3], [3.0 * FRAC_PI_4, -FRAC_PI_4, -FRAC_PI_4]];
    for example in [1, 2] {
        for mass in [0.0, 0.5] {
            let placed = placed_example(example, mass, near);
            let reference = yamada_example(example, mass).unwrap();
            for (k, finger) in placed.fingers.iter().enumerate() {
                for (l, joint) in finger.joints.iter().enumerate() {
                    assert!(
                        (joint.position - table2[k][l]).abs() <= 1e-12,
                        "Example {example}, finger {k}, joint {l}: {} rad, Table 2 {}",
                        joint.position,
                        table2[k][l]
                    );
                }
            }
            let a = analyse(&placed, &Options::default()).unwrap();
            let b = analyse(&reference, &Options::default()).unwrap();
            assert_close_matrix(&a.stiffness, &b.stiffness, "H");
            assert_close_vector(&a.eigenvalues, &b.eigenvalues, "eigenvalues");
            assert_eq!(a.stable(), b.stable());
            for (fa, fb) in a.fingers.iter().zip(&b.fingers) {
                assert_close_matrix(&fa.stiffness, &fb.stiffness, "H_k");
                let (ta, tb) = (&fa.joint_torques, &fb.joint_torques);
                let scale = tb.amax();
                assert!((ta - tb).amax() <= 1e-12 * scale, "torques {ta} vs {tb}");
            }
        }
    }
}

#[test]
fn from_zero_guesses_finger_2_takes_the_other_elbow_branch() {
    let grasp = placed_example(1, 0.5, [[0.0; 3]; 2]);
    let expected = [FRAC_PI_2, FRAC_PI_4, -FRAC_PI_2];
    let q: Vec<f64> = grasp.fingers[1].joints.iter().map(|j| j.position).collect();
    for (a, b) in q.iter().zip(expected) {
        assert!(
            (a - b).abs() <= 1e-12,
            "finger-2 placed at {q:?}, expected (90°, 45°, −90°)"
        );
    }
    // Its metric from 0 is below that of Table 2's branch, and the grasp still analyses.
    let metric = |q: &[f64]| q.iter().map(|x| x * x).sum::<f64>();
    assert!(metric(&q) < metric(&[3.0 * FRAC_PI_4, -FRAC_PI_4, -FRAC_PI_4]));
    analyse(&grasp, &Options::default()).unwrap();
}
