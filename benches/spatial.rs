//! Criterion benchmark of the spatial analysis (issue #27 "Speed"): a three-finger grasp of
//! an ellipsoid by rolling fingers of three revolute joints, evaluated again and again
//! with one reused [`SpatialEvaluator`]. Goal: ≤ 5 µs on one core.
//!
//! ```text
//! cargo bench --bench spatial -- --warm-up-time 1 --measurement-time 3
//! ```
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use graspstab_core::analysis::Options;
use graspstab_core::spatial::SpatialEvaluator;
use graspstab_core::ContactModel;

#[path = "../crates/graspstab-core/tests/support/spatial.rs"]
mod spatial_support;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("spatial");
    for model in [ContactModel::Rolling, ContactModel::Sliding] {
        let grasp = spatial_support::ellipsoid_grasp(model);
        let mut ev = SpatialEvaluator::new(Options::default());
        group.bench_function(
            format!("three_finger_three_joint_{model:?}").to_lowercase(),
            |b| {
                b.iter(|| {
                    let a = ev.evaluate(black_box(&grasp)).unwrap();
                    black_box(a.stiffness[(0, 0)]);
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
