//! Criterion benchmarks of finger placement (`graspstab::placement`), wall time of one
//! `Placer::place` with the default 32 starts, on a reused workspace.
//!
//! ```text
//! cargo bench --bench placement -- --warm-up-time 1 --measurement-time 3
//! ```
//!
//! Figures of 2026-12-18 (2-vCPU VM under a load average of 15, so several times the
//! figures of a quiet machine; criterion medians):
//!
//! | bench | median |
//! |---|---|
//! | placement/example1_finger_3_joints | 254 µs |
//! | placement/rprr_tip_angle_solved_5_unknowns | 1.21 ms |
//!
//! Each placement is `PlaceOptions::starts` local solves (24 when measured, 32 now); the time is about
//! proportional to that count.
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use graspstab::examples::yamada_example;
use graspstab::model::{Joint, JointKind};
use graspstab::placement::{PlaceOptions, Placer, Target, TipAngle};
use graspstab::Pose;
use nalgebra::Vector2;

fn placement(c: &mut Criterion) {
    let target = Target {
        point: Vector2::new(0.02, 0.072_426_406_871_192_85),
        normal: Vector2::new(1.0, 0.0),
        size: 0.02,
    };
    let mut three = yamada_example(1, 0.0).unwrap().fingers[0].clone();
    for (joint, guess) in three.joints.iter_mut().zip([0.5, 0.9, 0.7]) {
        joint.position = guess;
    }
    let mut redundant = three.clone();
    redundant.joints.insert(
        1,
        Joint::new(JointKind::Prismatic, Pose::new(0.01, 0.0, 0.0), 0.005),
    );
    let mut group = c.benchmark_group("placement");
    for (name, finger, tip) in [
        ("example1_finger_3_joints", &three, TipAngle::Keep),
        (
            "rprr_tip_angle_solved_5_unknowns",
            &redundant,
            TipAngle::Solve,
        ),
    ] {
        let mut placer = Placer::new(PlaceOptions::default());
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    placer
                        .place(black_box(finger), &target, tip)
                        .map(|p| p.residual),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, placement);
criterion_main!(benches);
