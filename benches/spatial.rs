//! Criterion benchmark of the spatial analysis (issue #27 "Speed"): a three-finger grasp of
//! an ellipsoid by rolling (or sliding) fingers of three revolute joints, evaluated again
//! and again with one reused [`SpatialEvaluator`]. Goal: ≤ 5 µs on one core. Reported in
//! on-CPU time of the bench thread, "µs (CPU)" (wall time on the shared 2-core machine
//! swung by ±25 % from run to run; docs/performance.md, "The spatial analysis").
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

#[path = "support/thread_cpu.rs"]
mod thread_cpu;
use thread_cpu::ThreadCpuTime;

fn bench(c: &mut Criterion<ThreadCpuTime>) {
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

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = bench
}
criterion_main!(benches);
