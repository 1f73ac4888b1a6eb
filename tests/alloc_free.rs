//! The hot path does not touch the heap: after a first call has sized its buffers,
//! [`Evaluator::evaluate`] of a grasp whose values change in place allocates nothing.
//!
//! A counting global allocator records the allocations of the *current thread* only, so
//! the test harness running other tests in parallel cannot disturb the counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use graspstab::analysis::{Evaluator, Options, Terms};
use graspstab::examples::yamada_example;
use graspstab::model::{Contact, ContactModel, Finger, Fingertip, Grasp, Joint, JointKind};
use graspstab::{forces, Pose};

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting every allocation and reallocation per thread.
struct Counting;

// SAFETY: every call is forwarded unchanged to `System`, which upholds the contract of
// `GlobalAlloc`; the counter is a const-initialised thread local without a destructor,
// so touching it never allocates or panics (and `try_with` covers thread teardown).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        System.alloc(layout)
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        System.alloc_zeroed(layout)
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        System.realloc(ptr, layout, new_size)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// The number of heap allocations `f` makes on this thread.
fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

/// Example 1 plus a third finger pressing from above: a revolute-prismatic-revolute chain
/// with a full SPD stiffness and a flat tip, forces balanced with a 10 N grip.
fn three_finger_grasp() -> Grasp {
    let mut grasp = yamada_example(1, 0.3).unwrap();
    let top = grasp.object.pose.translation().y + 0.09;
    let mut finger = Finger::new(
        "top",
        Pose::new(0.004, top, -std::f64::consts::FRAC_PI_2),
        vec![
            Joint::new(JointKind::Revolute, Pose::identity(), 0.1).with_mass(0.03, [0.015, 0.0]),
            Joint::new(JointKind::Prismatic, Pose::new(0.03, 0.0, 0.0), 0.01)
                .with_mass(0.02, [0.01, 0.0]),
            Joint::new(JointKind::Revolute, Pose::new(0.02, 0.0, 0.0), -0.1)
                .with_mass(0.01, [0.005, 0.0]),
        ],
        Fingertip::Frame {
            frame: Pose::new(0.012, 0.0, 0.0),
            curvature: 0.0,
        },
        Contact::new(ContactModel::Rolling, 100.0, [-5.0, 0.0]),
    );
    finger.stiffness =
        nalgebra::DMatrix::from_row_slice(3, 3, &[2.0, 0.3, 0.1, 0.3, 400.0, 0.5, 0.1, 0.5, 1.5]);
    grasp.fingers.push(finger);
    forces::balance(&mut grasp, 10.0).unwrap();
    grasp
}

/// Evaluates `grasp` once to size the buffers, then `repeats` times with its joint
/// positions, masses and forces changed in place; returns the allocations of the repeats.
fn allocations_of_repeated_evaluation(mut grasp: Grasp, options: Options, repeats: usize) -> usize {
    let mut evaluator = Evaluator::new(options);
    let first = evaluator.evaluate(&grasp).map(|a| a.stable());
    assert!(first.is_ok(), "the test grasp must be valid: {first:?}");
    allocations_in(|| {
        for i in 0..repeats {
            let d = 1e-4 * (i % 17) as f64;
            grasp.fingers[0].joints[1].position += d;
            grasp.fingers[1].joints[2].position -= d;
            grasp.object.mass = 0.3 + d;
            grasp.fingers[0].contact.force.x = -10.0 - d;
            let analysis = evaluator.evaluate(&grasp).expect("still valid");
            assert!(analysis.eigenvalues.iter().all(|v| v.is_finite()));
            grasp.fingers[0].joints[1].position -= d;
            grasp.fingers[1].joints[2].position += d;
        }
    })
}

#[test]
fn evaluating_example_1_again_does_not_allocate() {
    let n = allocations_of_repeated_evaluation(
        yamada_example(1, 0.5).unwrap(),
        Options::default(),
        1000,
    );
    assert_eq!(n, 0, "{n} heap allocations in 1000 evaluations");
}

#[test]
fn evaluating_a_three_finger_grasp_with_a_prismatic_joint_again_does_not_allocate() {
    let grasp = three_finger_grasp();
    let n = allocations_of_repeated_evaluation(grasp, Options::default(), 1000);
    assert_eq!(n, 0, "{n} heap allocations in 1000 evaluations");
}

#[test]
fn evaluating_the_three_finger_example_file_again_does_not_allocate() {
    let text = include_str!("../examples/three-finger-prismatic.toml");
    let file = graspstab::file::parse_str(text, "three-finger-prismatic.toml").unwrap();
    assert!(file.grasp.fingers.iter().all(|f| f.joints.len() == 3));
    let n = allocations_of_repeated_evaluation(file.grasp, Options::default(), 1000);
    assert_eq!(n, 0, "{n} heap allocations in 1000 evaluations");
}

#[test]
fn the_structural_model_does_not_allocate_either() {
    let options = Options {
        terms: Terms::Structural,
        ..Options::default()
    };
    let n = allocations_of_repeated_evaluation(three_finger_grasp(), options, 200);
    assert_eq!(n, 0, "{n} heap allocations in 200 evaluations");
}

#[test]
fn rebalancing_rolling_contacts_does_not_allocate() {
    let mut grasp = three_finger_grasp();
    let n = allocations_in(|| {
        for i in 0..200 {
            grasp.object.mass = 0.1 + 1e-3 * i as f64;
            forces::balance(&mut grasp, 10.0).expect("balanceable");
        }
    });
    assert_eq!(n, 0, "{n} heap allocations in 200 balances");
}

#[test]
fn sensitivities_into_a_reused_sensitivity_do_not_allocate() {
    use graspstab::analysis::sensitivity::{sensitivity_into, Sensitivity};
    let mut grasp = yamada_example(1, 0.5).unwrap();
    let mut evaluator = Evaluator::new(Options::default());
    let mut out = Sensitivity::default();
    sensitivity_into(&grasp, evaluator.evaluate(&grasp).unwrap(), &mut out).unwrap();
    let n = allocations_in(|| {
        for i in 0..200 {
            grasp.object.mass = 0.3 + 1e-3 * i as f64;
            let analysis = evaluator.evaluate(&grasp).expect("still valid");
            sensitivity_into(&grasp, analysis, &mut out).expect("sensitivities");
        }
    });
    assert_eq!(n, 0, "{n} heap allocations in 200 sensitivity_into calls");
}

#[test]
fn the_counter_sees_allocations() {
    // Guards against a counter that silently counts nothing.
    let n = allocations_in(|| {
        let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
        assert_eq!(v.len(), 3);
    });
    assert_eq!(n, 1);
}

#[test]
fn placing_a_finger_again_does_not_allocate() {
    use graspstab::placement::{PlaceOptions, Placer, Target, TipAngle};
    // A redundant finger (revolute, prismatic, revolute, revolute, θ_k solved: 5 unknowns,
    // so every local solver runs) and Example 1's right finger (3 unknowns).
    let mut redundant = yamada_example(1, 0.0).unwrap().fingers[0].clone();
    redundant.joints.insert(
        1,
        Joint::new(JointKind::Prismatic, Pose::new(0.01, 0.0, 0.0), 0.005),
    );
    let three = yamada_example(1, 0.0).unwrap().fingers[0].clone();
    let mut placer = Placer::new(PlaceOptions::default());
    let target = |i: usize| Target {
        point: nalgebra::Vector2::new(0.02, 0.0724 + 1e-4 * (i % 13) as f64),
        normal: nalgebra::Vector2::new(1.0, 0.0),
        size: 0.02,
    };
    let mut sizing = |finger: &Finger, tip| {
        let placed = placer.place(finger, &target(0), tip).map(|p| p.residual);
        assert!(matches!(placed, Ok(r) if r <= 1e-12), "{placed:?}");
    };
    sizing(&redundant, TipAngle::Solve);
    sizing(&three, TipAngle::Keep);
    let n = allocations_in(|| {
        for i in 0..50 {
            let a = placer
                .place(&redundant, &target(i), TipAngle::Solve)
                .map(|p| p.residual);
            assert!(matches!(a, Ok(r) if r <= 1e-12));
            let b = placer
                .place(&three, &target(i), TipAngle::Keep)
                .map(|p| p.residual);
            assert!(matches!(b, Ok(r) if r <= 1e-12));
        }
    });
    assert_eq!(n, 0, "{n} heap allocations in 100 placements");
}

#[test]
fn outline_queries_do_not_allocate() {
    use graspstab::shape::Shape;
    use nalgebra::Vector2;
    let shapes = [
        Shape::circle(0.03).unwrap(),
        Shape::ellipse(0.04, 0.015).unwrap(),
        Shape::stadium(0.02, 0.01).unwrap(),
        Shape::rectangle(0.04, 0.02, 0.004).unwrap(),
        Shape::polygon(
            &[
                [-0.01, -0.01],
                [0.03, -0.01],
                [0.03, 0.005],
                [0.005, 0.005],
                [0.005, 0.03],
                [-0.01, 0.03],
            ],
            0.002,
        )
        .unwrap(),
        Shape::spline(&[
            [0.03, 0.0],
            [0.01, 0.02],
            [0.0, 0.012],
            [-0.01, 0.02],
            [-0.03, 0.0],
            [0.0, -0.02],
        ])
        .unwrap(),
    ];
    for shape in &shapes {
        let mut sink = 0.0;
        let n = allocations_in(|| {
            for k in 0..50 {
                let s = (f64::from(k) + 0.5) / 50.0;
                let p = Vector2::new(0.05 * s - 0.02, 0.01);
                sink += shape.at_s(s).map_or(0.0, |q| q.curvature);
                sink += shape.at_angle(6.0 * s - 3.0).map_or(0.0, |q| q.arc_length);
                sink += shape.closest_point(&p).s + shape.signed_distance(&p);
                sink += shape.segment_depth(&p, &Vector2::new(0.0, -0.03));
                sink += shape.perimeter() + shape.size();
            }
        });
        assert!(sink.is_finite());
        assert_eq!(n, 0, "{shape:?}");
    }
}

#[test]
fn re_placing_the_fingers_of_a_grasp_does_not_allocate() {
    use graspstab::placement::grasp::{FingerPlace, PlacementRecord};
    use graspstab::placement::outline::OutlineAt;
    use graspstab::placement::{PlaceOptions, Placer};
    use graspstab::shape::Shape;
    let template = yamada_example(1, 0.5).unwrap();
    let stadium = Shape::stadium(0.02, 0.01).unwrap();
    let places = |angle: f64| {
        [
            Some(FingerPlace {
                at: OutlineAt::Angle(angle),
                tip_angle: None,
            }),
            Some(FingerPlace {
                at: OutlineAt::Angle(std::f64::consts::PI),
                tip_angle: Some(-0.785),
            }),
        ]
    };
    let mut grasp = template.clone();
    let mut records: Vec<Option<PlacementRecord>> = Vec::new();
    let mut placer = Placer::new(PlaceOptions::default());
    placer
        .place_grasp(&template, &stadium, &places(0.0), &mut grasp, &mut records)
        .unwrap();
    let n = allocations_in(|| {
        for i in 0..20 {
            let angle = -0.3 + 0.03 * f64::from(i);
            let placed = placer.place_grasp(
                &template,
                &stadium,
                &places(angle),
                &mut grasp,
                &mut records,
            );
            assert!(placed.is_ok());
        }
    });
    assert_eq!(n, 0, "{n} heap allocations in 20 re-placements of a grasp");
}

#[test]
fn judging_plan_candidates_again_does_not_allocate() {
    use graspstab::plan::{FingerSearch, PlanOptions, Planner, PositionSpan, SearchSpace, Span};
    use graspstab::shape::Shape;
    let mut template = yamada_example(1, 0.0).unwrap();
    template.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
    let searched = |lo: f64, hi: f64| {
        Some(FingerSearch {
            at: PositionSpan::Angle(Span::Range { lo, hi }),
            tip_angle: None,
        })
    };
    let space = SearchSpace {
        fingers: vec![searched(-0.3, 0.3), searched(2.9, 3.4)],
        grip: Span::Range { lo: 5.0, hi: 15.0 },
    };
    let planner = Planner::new(&template, &space, PlanOptions::default()).unwrap();
    let mut ws = planner.workspace();
    // The stable candidates among the first 200 (a rejection's error names its finger,
    // which allocates), their values computed beforehand.
    let mut candidates = Vec::new();
    for i in 0..200 {
        let mut values = Vec::new();
        planner.candidate_values(i, &mut values);
        if ws.judge(&planner, &values).is_ok() {
            candidates.push(values);
        }
    }
    assert!(
        candidates.len() > 10,
        "{} stable candidates",
        candidates.len()
    );
    let n = allocations_in(|| {
        for values in &candidates {
            assert!(ws.judge(&planner, values).is_ok());
        }
    });
    assert_eq!(
        n,
        0,
        "{n} heap allocations judging {} candidates",
        candidates.len()
    );
}

#[path = "../crates/graspstab-core/tests/support/spatial.rs"]
mod spatial_support;

/// Evaluates a spatial grasp once to size the buffers, then `repeats` times with a joint
/// position, the object's mass and a normal force changed in place (`move_things`; else
/// only a joint stiffness changes); returns the allocations of the repeats.
fn spatial_allocations(
    mut grasp: graspstab_core::spatial::SpatialGrasp,
    repeats: usize,
    move_things: bool,
    check: impl Fn(&graspstab_core::spatial::SpatialAnalysis),
) -> usize {
    use graspstab_core::spatial::SpatialEvaluator;
    let mut evaluator = SpatialEvaluator::new(Options::default());
    let first = evaluator.evaluate(&grasp).map(|a| a.stable());
    assert!(first.is_ok(), "the test grasp must be valid: {first:?}");
    let mass = grasp.object.mass;
    let fx = grasp.fingers[0].contact.force.x;
    allocations_in(|| {
        for i in 0..repeats {
            let d = 1e-5 * (i % 17) as f64;
            if move_things {
                grasp.fingers[0].joints[1].position += d;
                grasp.object.mass = mass + d;
                grasp.fingers[0].contact.force.x = fx - d;
            }
            grasp.fingers[1].stiffness[(0, 0)] *= 1.0 + d;
            let analysis = evaluator.evaluate(&grasp).expect("still valid");
            assert!(analysis.scaled_eigenvalues.iter().all(|v| v.is_finite()));
            check(analysis);
            grasp.fingers[1].stiffness[(0, 0)] /= 1.0 + d;
            if move_things {
                grasp.fingers[0].joints[1].position -= d;
            }
        }
    })
}

#[test]
fn evaluating_a_spatial_grasp_again_does_not_allocate() {
    for model in [ContactModel::Rolling, ContactModel::Sliding] {
        let grasp = spatial_support::ellipsoid_grasp(model);
        assert!(grasp.fingers.iter().all(|f| f.joints.len() == 3));
        let n = spatial_allocations(grasp, 500, true, |a| assert_eq!(a.fingers.len(), 3));
        assert_eq!(
            n, 0,
            "{model:?}: {n} heap allocations in 500 spatial evaluations"
        );
    }
}

#[test]
fn naming_spatial_neutral_directions_again_does_not_allocate() {
    // Two opposed rolling fingers of three prismatic joints pinch a sphere: the spin about
    // the line through the contacts is neutral and named (the analysis module's example).
    use graspstab_core::spatial::model::*;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    let finger = |name: &str, side: f64| {
        let joint =
            |axis| SpatialJoint::new(JointKind::Prismatic, Isometry3::identity(), axis, 0.0);
        let joints = vec![
            joint(Vector3::x_axis()),
            joint(Vector3::y_axis()),
            joint(Vector3::z_axis()),
        ];
        let turn = if side > 0.0 {
            std::f64::consts::PI
        } else {
            0.0
        };
        let base = Isometry3::from_parts(
            Translation3::new(0.05 * side, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn),
        );
        let tip = SphereTip::new(Vector3::new(0.03, 0.0, 0.0), 0.01, Vector3::x_axis());
        let contact = SpatialContact::new(ContactModel::Rolling, [-5.0, 0.0, 0.0]);
        let mut f = SpatialFinger::new(name, base, joints, tip, contact);
        f.stiffness *= 1e4;
        f
    };
    let object = SpatialObject::new(0.0, Isometry3::identity())
        .with_shape(SolidShape::Sphere { radius: 0.01 });
    let grasp = SpatialGrasp::new(
        [0.0; 3],
        object,
        vec![finger("thumb", -1.0), finger("index", 1.0)],
    );
    let n = spatial_allocations(grasp, 200, false, |a| {
        assert!(!a.stable());
        let name = a.neutral_directions[0].name.as_deref().unwrap_or("");
        assert!(name.contains("thumb and index"), "{name}");
        assert!(a.reasons.iter().any(|r| r.code() == "neutral_direction"));
    });
    assert_eq!(
        n, 0,
        "{n} heap allocations in 200 evaluations naming neutral directions"
    );
}
