//! Fingers placed on object outlines (`Placer::place_on_outline`).
//!
//! - The paper's Examples 1 and 2 (Table 2) from the stadium the object is (length 0.02 m
//!   between the semicircle centres, radius 0.01 m, frame at (0, 0.03 (1 + √2))):
//!   finger-1 at `at.angle = 0` with θ_1 = 45°, finger-2 at `at.angle = π` with θ_2 = −45°.
//!   From guesses near Table 2's the solved positions are Table 2's (1e-12 rad), κ_o = 100
//!   comes from the outline, and the analysis is the examples' (H, H_k, eigenvalues and
//!   torques to 1e-12 relative to the largest entry of each; G, zero in equilibrium, to
//!   1e-12 of the grip), for m_o = 0 and 0.5; from guesses 0 finger-2 takes
//!   the other elbow branch, (90°, 45°, −90°).
//! - Seeded random shapes, poses and fingers, built backwards: the object is posed so that
//!   the outline point at `at` is where a random posture's contact frame is, normals
//!   opposed. The placement must touch it (independent forward kinematics, residual
//!   ≤ 1e-12 m), take κ_o from the outline and be the nearest posture (no posture of the
//!   independent multi-start is nearer).

#[path = "support/placement.rs"]
mod support;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use graspstab::analysis::{analyse, Options};
use graspstab::examples::yamada_example;
use graspstab::placement::outline::OutlineAt;
use graspstab::placement::{PlaceOptions, PlacementError, Placer, Target, TipAngle};
use graspstab::shape::{Shape, ShapeError};
use graspstab::{Grasp, Pose};
use nalgebra::{Matrix3, Vector2, Vector3};
use support::*;

const OBJECT_Y: f64 = 0.072_426_406_871_192_85; // 0.03 (1 + √2)

/// Example `example` with every joint set to `guesses`, then both fingers placed on the
/// stadium (κ_o from the outline).
fn placed_example(example: u8, mass: f64, guesses: [[f64; 3]; 2]) -> Grasp {
    let mut grasp = yamada_example(example, mass).unwrap();
    let stadium = Shape::stadium(0.02, 0.01).unwrap();
    let pose = Pose::new(0.0, OBJECT_Y, 0.0);
    let mut placer = Placer::new(PlaceOptions::default());
    for (k, (finger, angle)) in grasp.fingers.iter_mut().zip([0.0, PI]).enumerate() {
        for (joint, g) in finger.joints.iter_mut().zip(guesses[k]) {
            joint.position = g;
        }
        let placed = placer
            .place_on_outline(
                finger,
                &stadium,
                &pose,
                OutlineAt::Angle(angle),
                TipAngle::Keep,
            )
            .unwrap();
        assert!(
            placed.placement.residual <= 1e-15,
            "residual {:e} m",
            placed.placement.residual
        );
        assert!((placed.outline.curvature - 100.0).abs() <= 1e-12 * 100.0);
        placed.apply_to(finger);
    }
    grasp
}

fn assert_close_matrix(a: &Matrix3<f64>, b: &Matrix3<f64>, what: &str) {
    assert!((a - b).amax() <= 1e-12 * b.amax(), "{what}: {a} vs {b}");
}

fn assert_close_vector(a: &Vector3<f64>, b: &Vector3<f64>, what: &str) {
    assert!((a - b).amax() <= 1e-12 * b.amax(), "{what}: {a} vs {b}");
}

#[test]
fn examples_1_and_2_placed_on_their_stadium_are_table_2() {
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
            // G vanishes in equilibrium: compared against the grip (10 N) instead.
            assert!(
                (a.wrench - b.wrench).amax() <= 1e-12 * 10.0,
                "G {} vs {}",
                a.wrench,
                b.wrench
            );
            assert_close_vector(&a.eigenvalues, &b.eigenvalues, "eigenvalues");
            assert_eq!(a.stable(), b.stable());
            for (fa, fb) in a.fingers.iter().zip(&b.fingers) {
                assert_close_matrix(&fa.stiffness, &fb.stiffness, "H_k");
                let (ta, tb) = (&fa.joint_torques, &fb.joint_torques);
                assert!(
                    (ta - tb).amax() <= 1e-12 * tb.amax(),
                    "torques {ta} vs {tb}"
                );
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
    let metric = |q: &[f64]| q.iter().map(|x| x * x).sum::<f64>();
    assert!(metric(&q) < metric(&[3.0 * FRAC_PI_4, -FRAC_PI_4, -FRAC_PI_4]));
    analyse(&grasp, &Options::default()).unwrap();
}

/// A random outline: circle, ellipse, stadium, rounded rectangle, filleted polygon, or a
/// spline through a star of points (concave stretches included); and whether a ray from
/// the origin crosses it once everywhere (convex around the origin).
fn random_shape(rng: &mut Rng) -> (Shape, bool) {
    let size = rng.uniform(0.01, 0.04);
    match rng.next() % 6 {
        0 => (Shape::circle(size).unwrap(), true),
        1 => (
            Shape::ellipse(size, size * rng.uniform(0.3, 1.0)).unwrap(),
            true,
        ),
        2 => (
            Shape::stadium(size, size * rng.uniform(0.2, 0.6)).unwrap(),
            true,
        ),
        3 => {
            let (w, h) = (size, size * rng.uniform(0.4, 1.0));
            let r = h * rng.uniform(0.05, 0.45);
            (Shape::rectangle(w, h, r).unwrap(), true)
        }
        4 => {
            let points = [
                [size, -0.5 * size],
                [size, 0.6 * size],
                [-0.8 * size, 0.4 * size],
                [-0.6 * size, -0.7 * size],
            ];
            (Shape::polygon(&points, 0.1 * size).unwrap(), true)
        }
        _ => {
            let n = 6 + (rng.next() % 4) as usize;
            let points: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let a = 2.0 * PI * i as f64 / n as f64;
                    let r = size
                        * if i % 2 == 0 {
                            1.0
                        } else {
                            rng.uniform(0.55, 0.9)
                        };
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            (Shape::spline(&points).unwrap(), false)
        }
    }
}

#[test]
fn random_fingers_placed_on_random_outlines_touch_and_are_the_nearest_posture() {
    let mut rng = Rng(13_000_013);
    let mut placer = Placer::new(PlaceOptions::default());
    let (mut cases, mut by_angle, mut concave, mut worst) = (0, 0, 0, 0.0_f64);
    while cases < 500 {
        let (spec, truth, guess) = random_case(&mut rng, false);
        let n = spec.joints.len();
        let (shape, ray_once) = random_shape(&mut rng);
        let at = if ray_once && rng.chance(0.5) {
            OutlineAt::Angle(rng.uniform(-PI, PI))
        } else {
            OutlineAt::S(rng.uniform(0.0, 1.0))
        };
        let Ok(outline) = at.point_on(&shape) else {
            continue;
        };
        // Pose the object so that its outline point is at the posture's contact, the
        // outward normal opposite to the contact frame's x axis.
        let frame = spec.contact_frame(&truth[..n], truth[n]);
        let (p, u) = (
            Vector2::new(frame[0][2], frame[1][2]),
            Vector2::new(frame[0][0], frame[1][0]),
        );
        let turn = (-u.y).atan2(-u.x) - outline.normal.y.atan2(outline.normal.x);
        let m = mul(
            &hom(0.0, 0.0, turn),
            &hom(outline.point.x, outline.point.y, 0.0),
        );
        let pose = Pose::new(p.x - m[0][2], p.y - m[1][2], turn);
        let mut spec = spec;
        spec.size = shape.size();
        let target = Target {
            point: p,
            normal: -u,
            size: spec.size,
        };

        let theta = if spec.free_tip { guess[n] } else { truth[n] };
        let mut finger = spec.finger(&guess, theta);
        let tip = if spec.free_tip {
            TipAngle::Solve
        } else {
            TipAngle::Keep
        };
        let placed = placer
            .place_on_outline(&finger, &shape, &pose, at, tip)
            .unwrap_or_else(|e| panic!("case {cases}: {spec:?} on {shape:?} at {at:?}: {e}"));
        assert_eq!(placed.outline, outline);
        worst = worst.max(placed.placement.residual);
        let x = check_placement(&spec, &placed.placement, &guess, theta, &target);
        placed.apply_to(&mut finger);
        assert_eq!(finger.contact.object_curvature, outline.curvature);
        let ours = spec.metric(&x, &guess);
        let unknowns = spec.unknowns();
        assert!(
            spec.metric(&truth[..unknowns], &guess) >= ours - 1e-9 * (1.0 + ours),
            "case {cases}: the built posture is nearer than the placement {x:?}"
        );
        let starts = if unknowns > 3 { 8 } else { 30 };
        if let Some((theirs, y)) =
            independent_nearest(&spec, &guess, theta, &target, &mut rng, starts)
        {
            assert!(
                theirs >= ours - 1e-8 * (1.0 + ours),
                "case {cases}: independent posture {y:?} ({theirs}) nearer than {x:?} ({ours})"
            );
        }
        cases += 1;
        by_angle += usize::from(matches!(at, OutlineAt::Angle(_)));
        concave += usize::from(outline.curvature < 0.0);
    }
    println!("{cases} outline placements ({by_angle} by ray angle, {concave} on concave stretches); worst residual {worst:e} m");
    assert!(by_angle > 100 && concave > 10);
}

#[test]
fn a_ray_crossing_twice_or_a_sharp_corner_is_an_error_naming_the_finger() {
    let finger = yamada_example(1, 0.0).unwrap().fingers[0].clone();
    let mut placer = Placer::new(PlaceOptions::default());
    let pose = Pose::new(0.0, OBJECT_Y, 0.0);
    // A C-shaped spline around the origin: some rays leave through the notch and cross
    // an arm again.
    let points = [
        [0.01, 0.0],
        [0.01, 0.02],
        [-0.03, 0.02],
        [-0.01, 0.005],
        [-0.01, -0.005],
        [-0.03, -0.02],
        [0.01, -0.02],
    ];
    let crescent = Shape::spline(&points).unwrap();
    let twice = (0..720)
        .map(|i| f64::from(i) * PI / 360.0)
        .find(|a| {
            matches!(
                crescent.at_angle(*a),
                Err(ShapeError::RayCrossesMoreThanOnce { .. })
            )
        })
        .expect("a ray from the origin crosses the C twice");
    let square = Shape::rectangle(0.02, 0.02, 0.0).unwrap();
    for (shape, at) in [
        (&square, OutlineAt::Angle(FRAC_PI_4)),
        (&square, OutlineAt::S(0.125)),
        (&crescent, OutlineAt::Angle(twice)),
    ] {
        match placer.place_on_outline(&finger, shape, &pose, at, TipAngle::Keep) {
            Err(e @ PlacementError::Outline { .. }) => {
                let text = e.to_string();
                assert!(
                    text.contains("'finger-1'") && text.contains("place.at"),
                    "{text}"
                );
            }
            other => panic!("{at:?} on {shape:?}: {other:?}"),
        }
    }
}

#[test]
fn sweeping_one_contact_along_the_outline_keeps_the_rest_and_equals_placing_each_value_alone() {
    use graspstab::placement::grasp::{FingerPlace, PlacementRecord};
    // Example 1 with guesses near Table 2: finger-1's contact moves along the right
    // semicircle (θ_1 solved), finger-2 stays at the left end with θ_2 = −45°.
    let mut template = yamada_example(1, 0.5).unwrap();
    let d = 1f64.to_radians();
    for (finger, guesses) in template.fingers.iter_mut().zip([
        [30.0 * d, 60.0 * d, 40.0 * d],
        [150.0 * d, -60.0 * d, -40.0 * d],
    ]) {
        for (joint, g) in finger.joints.iter_mut().zip(guesses) {
            joint.position = g;
        }
    }
    let stadium = Shape::stadium(0.02, 0.01).unwrap();
    let places = |angle: f64| {
        [
            Some(FingerPlace {
                at: OutlineAt::Angle(angle),
                tip_angle: None,
            }),
            Some(FingerPlace {
                at: OutlineAt::Angle(PI),
                tip_angle: Some(-FRAC_PI_4),
            }),
        ]
    };
    let mut placer = Placer::new(PlaceOptions::default());
    let mut swept = template.clone();
    let mut records: Vec<Option<PlacementRecord>> = Vec::new();
    let mut finger_2: Option<Vec<f64>> = None;
    let mut contacts = Vec::new();
    for i in 0..9 {
        let angle = -0.6 + 0.15 * f64::from(i);
        placer
            .place_grasp(
                &template,
                &stadium,
                &places(angle),
                &mut swept,
                &mut records,
            )
            .unwrap();
        // The same value placed alone, from a fresh copy of the template.
        let mut alone = template.clone();
        let mut alone_records = Vec::new();
        placer
            .place_grasp(
                &template,
                &stadium,
                &places(angle),
                &mut alone,
                &mut alone_records,
            )
            .unwrap();
        assert_eq!(
            swept, alone,
            "angle {angle}: the sweep differs from placing the value alone"
        );
        assert_eq!(records, alone_records);
        assert_eq!(swept.object.pose, template.object.pose);
        let q2: Vec<f64> = swept.fingers[1].joints.iter().map(|j| j.position).collect();
        match &finger_2 {
            None => finger_2 = Some(q2),
            Some(first) => assert_eq!(
                first, &q2,
                "finger-2 moved while finger-1's contact was swept"
            ),
        }
        let record = records[0].as_ref().unwrap();
        let on_outline = stadium.at_angle(angle).unwrap();
        assert_eq!(record.contact_point, on_outline.point);
        assert_eq!(record.object_curvature, on_outline.curvature);
        assert_eq!(record.s, on_outline.s);
        assert!(record.residual <= 1e-12);
        let q1: Vec<f64> = swept.fingers[0].joints.iter().map(|j| j.position).collect();
        assert_eq!(record.joint_positions, q1);
        // The contact frame of the placed finger is on the outline point, in the base frame.
        let p = swept.fingers[0].contact_frame().translation();
        let expected = swept.object.pose.transform_point(&on_outline.point);
        assert!(
            (p - expected).norm() <= 1e-12,
            "angle {angle}: contact {p} vs {expected}"
        );
        contacts.push(p);
        analyse(&swept, &Options::default()).unwrap();
    }
    // The contact really moved along the semicircle (0.15 rad steps: 1.5 mm apart).
    for pair in contacts.windows(2) {
        assert!((pair[1] - pair[0]).norm() > 1e-3);
    }
}

#[test]
fn a_tip_angle_for_a_frame_tip_is_an_error_naming_the_finger() {
    use graspstab::model::Fingertip;
    use graspstab::placement::grasp::FingerPlace;
    let mut template = yamada_example(1, 0.0).unwrap();
    template.fingers[0].tip = Fingertip::Frame {
        frame: Pose::new(0.035, 0.0, 0.0),
        curvature: 0.0,
    };
    let stadium = Shape::stadium(0.02, 0.01).unwrap();
    let places = [
        Some(FingerPlace {
            at: OutlineAt::Angle(0.0),
            tip_angle: Some(0.3),
        }),
        None,
    ];
    let mut grasp = template.clone();
    let err = Placer::new(PlaceOptions::default())
        .place_grasp(&template, &stadium, &places, &mut grasp, &mut Vec::new())
        .unwrap_err();
    assert!(
        matches!(&err, PlacementError::NoTipAngle { finger } if finger == "finger-1"),
        "{err}"
    );
}

#[test]
fn placements_that_do_not_match_the_grasp_are_an_error() {
    let template = yamada_example(1, 0.0).unwrap();
    let stadium = Shape::stadium(0.02, 0.01).unwrap();
    let mut grasp = template.clone();
    let err = Placer::new(PlaceOptions::default())
        .place_grasp(&template, &stadium, &[None], &mut grasp, &mut Vec::new())
        .unwrap_err();
    assert!(matches!(err, PlacementError::Mismatch { .. }), "{err}");
    assert!(
        err.to_string().contains("1 placements") && err.to_string().contains("grasp of 2"),
        "{err}"
    );
}
