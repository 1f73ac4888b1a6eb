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
use graspstab::examples::yamada_example;
use graspstab::placement::PlaceOptions;
use graspstab::plan::{FingerSearch, PlanOptions, Planner, PositionSpan, SearchSpace, Span};
use graspstab::shape::Shape;
use graspstab::Grasp;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn hand_on_ellipse() -> (Grasp, SearchSpace) {
    let mut grasp = yamada_example(1, 0.0).unwrap();
    grasp.object.shape = Some(Shape::ellipse(0.02, 0.012).unwrap());
    let place = |lo: f64, hi: f64| {
        Some(FingerSearch {
            at: PositionSpan::Angle(Span::Range {
                lo: lo * DEG,
                hi: hi * DEG,
            }),
            tip_angle: None,
        })
    };
    let space = SearchSpace {
        fingers: vec![place(-40.0, 40.0), place(140.0, 220.0)],
        grip: Span::Fixed(10.0),
    };
    (grasp, space)
}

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
