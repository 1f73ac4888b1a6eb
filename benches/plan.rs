//! Criterion benchmarks of the grasp planner (`graspstab::plan`): candidates per second
//! for a two-finger three-joint hand (Example 1's fingers) on an ellipse, the two
//! outline positions searched on a grid, and the parts of one candidate.
//!
//! ```text
//! cargo bench --bench plan -- --warm-up-time 1 --measurement-time 5
//! ```
//!
//! `plan/run_*` is a whole plan (no refinement) on rayon's pool (`RAYON_NUM_THREADS`),
//! reported as elements (candidates) per second; `candidate/*` splits one candidate on
//! one thread: the placement of both fingers (`place_grasp`), then everything
//! (`judge`: placement, geometry and collision checks, balance, analysis, verdict), then
//! judge plus the metrics (ε's convex hull, σ_min). The figures are in the report.
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use graspstab::placement::PlaceOptions;
use graspstab::plan::{PlanOptions, Planner};

#[path = "support/hand.rs"]
mod hand;
use hand::hand_on_ellipse;

fn plan(c: &mut Criterion) {
    let (grasp, space) = hand_on_ellipse();
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    for (name, starts) in [("run_1024_default_starts", 32), ("run_1024_one_start", 1)] {
        let options = PlanOptions {
            samples: 1024,
            refine_evaluations: 0,
            place: PlaceOptions {
                starts,
                ..PlaceOptions::default()
            },
            ..PlanOptions::default()
        };
        let planner = Planner::new(&grasp, &space, options).unwrap();
        group.throughput(Throughput::Elements(planner.candidates() as u64));
        group.bench_function(name, |b| b.iter(|| black_box(planner.run().accepted())));
    }
    group.finish();

    let mut group = c.benchmark_group("candidate");
    for (label, starts) in [("default_starts", 32), ("one_start", 1)] {
        let options = PlanOptions {
            place: PlaceOptions {
                starts,
                ..PlaceOptions::default()
            },
            ..PlanOptions::default()
        };
        let planner = Planner::new(&grasp, &space, options).unwrap();
        let mut values = Vec::new();
        planner.candidate_values(planner.candidates() / 2 + 32, &mut values);
        let mut ws = planner.workspace();
        assert!(ws.evaluate(&planner, &values).is_ok());
        group.bench_function(format!("judge_{label}"), |b| {
            b.iter(|| black_box(ws.judge(&planner, black_box(&values)).is_ok()))
        });
        group.bench_function(format!("judge_and_metrics_{label}"), |b| {
            b.iter(|| black_box(ws.evaluate(&planner, black_box(&values)).is_ok()))
        });
    }
    group.finish();
}

criterion_group!(benches, plan);
criterion_main!(benches);
