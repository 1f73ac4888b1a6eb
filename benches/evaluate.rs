//! Criterion benchmarks of the hot paths (issue "Speed").
//!
//! The single-thread groups (`finger`, `grasp`, `sensitivity`, `file`) measure the
//! *on-CPU time of the benchmark thread* (`CLOCK_THREAD_CPUTIME_ID` through the `cpu-time`
//! crate), not wall time: this machine has 2 cores shared by many processes, and time spent
//! waiting for a core would otherwise dominate. The `batch` group runs on several threads
//! and measures wall time, so its figures are only meaningful on an idle machine.
//!
//! Rerun (short runs):
//!
//! ```text
//! cargo bench --bench evaluate -- --warm-up-time 1 --measurement-time 3
//! cargo bench --bench evaluate -- --warm-up-time 1 --measurement-time 3 grasp/   # a group
//! ```
//!
//! For comparisons between commits use instruction counts: `scripts/bench.sh callgrind`.
//!
//! Figures of 2026-12-17 (2-vCPU AMD EPYC VM, quiet: load average 0.9-1.6; criterion
//! medians; instruction counts from `scripts/bench.sh callgrind`; the targets and the
//! history in docs/performance.md):
//!
//! | bench | median |
//! |---|---|
//! | finger/example1_one_finger_grasp | 766 ns (CPU) |
//! | finger/example1_two_finger_grasp | 674 ns (CPU) |
//! | grasp/example1_evaluate | 667-701 ns (CPU), 5 417 instructions |
//! | grasp/example1_evaluate_moving_joint | 944 ns (CPU) |
//! | grasp/example1_analyse_owned | 1.41 µs (CPU) |
//! | sensitivity/example1_evaluate_and_all_sensitivities | 1.87-1.93 µs (CPU), 15 932 instructions |
//! | sensitivity/example1_evaluate_and_all_sensitivities_into | 1.57 µs (CPU), 13 790 instructions, no allocation |
//! | sensitivity/example1_sensitivities_only | 1.07 µs (CPU) |
//! | file/yamada_example_1_parse_and_evaluate | 131 µs (CPU) |
//! | file/three_finger_prismatic_parse_and_evaluate | 190 µs (CPU) |
//! | file/three_finger_prismatic_evaluate | 1.17 µs (CPU) |
//! | batch/1e6_positions_masses_* | `time_evaluate --batch 1000000`: 0.51 s wall on 2 cores (1.95 × 10⁶ /s), 0.65 s re-balanced; 7 161 / 9 699 instructions per sample |
//!
//! Recounted 2026-12-18 on `main` (70d73da): evaluate 5 551 instructions, with all
//! sensitivities 15 850, with `sensitivity_into` 13 696 (code-generation drift of the
//! commits since; the same code); after that day's overflow checks (results summed, an
//! error when not finite): 5 553, 16 589, 14 448. That day's machine ran the same binary at about 750 ns
//! or about 1 150 ns per evaluation, from run to run: compare times only in alternating runs.
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use graspstab::analysis::sensitivity::{sensitivity, sensitivity_into, Sensitivity};
use graspstab::analysis::{analyse, Evaluator, Options};
use graspstab::batch::{evaluate_batch_into, BatchResults};
use graspstab::examples::yamada_example;
use graspstab::file::parse_str;
use graspstab::Grasp;

#[path = "support/samples.rs"]
mod samples;
use samples::Samples;

#[path = "support/thread_cpu.rs"]
mod thread_cpu;
use thread_cpu::ThreadCpuTime;

type Cpu = Criterion<ThreadCpuTime>;

/// The paper's Example 1 (Table 2) at m_o = 0.5 kg.
fn example1() -> Grasp {
    yamada_example(1, 0.5).expect("Example 1 exists")
}

/// One finger costs the difference between the two-finger grasp and this one-finger
/// grasp (finger 1 of Example 1 alone): both pay the same validation, eigen-decomposition
/// and verdict once.
fn finger(c: &mut Cpu) {
    let mut group = c.benchmark_group("finger");
    let mut one = example1();
    one.fingers.truncate(1);
    let mut ev = Evaluator::new(Options::default());
    group.bench_function("example1_one_finger_grasp", |b| {
        b.iter(|| ev.evaluate(black_box(&one)).map(|a| a.eigenvalues[0]))
    });
    let two = example1();
    group.bench_function("example1_two_finger_grasp", |b| {
        b.iter(|| ev.evaluate(black_box(&two)).map(|a| a.eigenvalues[0]))
    });
    group.finish();
}

/// The full analysis: G, H, eigen-decomposition, finger conditions, verdict.
fn grasp(c: &mut Cpu) {
    let mut group = c.benchmark_group("grasp");
    let g = example1();
    let mut ev = Evaluator::new(Options::default());
    group.bench_function("example1_evaluate", |b| {
        b.iter(|| ev.evaluate(black_box(&g)).map(|a| a.eigenvalues[0]))
    });
    // A planner's loop: change a joint position in place, evaluate again.
    let mut moving = example1();
    let mut step = 0usize;
    group.bench_function("example1_evaluate_moving_joint", |b| {
        b.iter(|| {
            step = (step + 1) % 64;
            moving.fingers[0].joints[1].position = 0.785 + 1e-4 * step as f64;
            ev.evaluate(black_box(&moving)).map(|a| a.eigenvalues[0])
        })
    });
    // The convenience function returns an owned analysis (allocates its buffers).
    group.bench_function("example1_analyse_owned", |b| {
        b.iter(|| analyse(black_box(&g), &Options::default()).map(|a| a.eigenvalues[0]))
    });
    group.finish();
}

/// The analysis followed by every sensitivity (curvatures, contact condition, masses).
fn sensitivities(c: &mut Cpu) {
    let mut group = c.benchmark_group("sensitivity");
    let g = example1();
    let mut ev = Evaluator::new(Options::default());
    group.bench_function("example1_evaluate_and_all_sensitivities", |b| {
        b.iter(|| {
            let a = ev.evaluate(black_box(&g)).expect("valid");
            sensitivity(&g, a).map(|s| s.d_stiffness_d_link_mass[(0, 0)])
        })
    });
    // The same into one reused `Sensitivity` (what a loop over grasps would do).
    let mut reused = Sensitivity::default();
    group.bench_function("example1_evaluate_and_all_sensitivities_into", |b| {
        b.iter(|| {
            let a = ev.evaluate(black_box(&g)).expect("valid");
            sensitivity_into(&g, a, &mut reused).map(|()| reused.d_stiffness_d_link_mass[(0, 0)])
        })
    });
    let a = analyse(&g, &Options::default()).expect("valid");
    group.bench_function("example1_sensitivities_only", |b| {
        b.iter(|| sensitivity(black_box(&g), &a).map(|s| s.d_stiffness_d_link_mass[(0, 0)]))
    });
    group.finish();
}

/// Reading a grasp file (TOML, balance forces solved) and analysing it: the work of
/// `graspstab eval FILE` without process start-up and JSON output.
fn file(c: &mut Cpu) {
    let mut group = c.benchmark_group("file");
    for (name, text) in [
        (
            "yamada_example_1",
            include_str!("../examples/yamada-example-1.toml"),
        ),
        (
            "three_finger_prismatic",
            include_str!("../examples/three-finger-prismatic.toml"),
        ),
    ] {
        group.bench_function(format!("{name}_parse"), |b| {
            b.iter(|| parse_str(black_box(text), "bench.toml").map(|f| f.grasp.fingers.len()))
        });
        let mut ev = Evaluator::new(Options::default());
        group.bench_function(format!("{name}_parse_and_evaluate"), |b| {
            b.iter(|| {
                let file = parse_str(black_box(text), "bench.toml").expect("valid example");
                ev.evaluate(&file.grasp).map(|a| a.eigenvalues[0])
            })
        });
        let grasp = parse_str(text, "bench.toml").expect("valid example").grasp;
        group.bench_function(format!("{name}_evaluate"), |b| {
            b.iter(|| ev.evaluate(black_box(&grasp)).map(|a| a.eigenvalues[0]))
        });
    }
    group.finish();
}

fn batch(c: &mut Criterion) {
    const N: usize = 1_000_000;
    let g = example1();
    let samples = Samples::new(&g, N);
    let mut out = BatchResults::default();
    let mut group = c.benchmark_group("batch");
    group.sample_size(10);
    group.throughput(Throughput::Elements(N as u64));
    let fixed_forces = samples.fixed_forces();
    let balanced = samples.balanced();
    let options = Options::default();
    for (name, inputs) in [
        ("1e6_positions_masses", &fixed_forces),
        ("1e6_positions_masses_balanced", &balanced),
    ] {
        group.bench_function(format!("{name}_all_threads"), |b| {
            b.iter(|| evaluate_batch_into(&g, inputs, &options, &mut out))
        });
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a one-thread pool");
        group.bench_function(format!("{name}_one_thread"), |b| {
            b.iter(|| one.install(|| evaluate_batch_into(&g, inputs, &options, &mut out)))
        });
    }
    group.finish();
}

/// The force optimiser (issue "graspstab optimize"; goal ≤ 1 ms per solve): the affine
/// pieces, the semidefinite program by clarabel and the polish, for Example 1 and the
/// three-finger example.
fn optimize(c: &mut Criterion<ThreadCpuTime>) {
    use graspstab::optimize::{optimize, OptimizeOptions};
    let ex1 = yamada_example(1, 0.5).unwrap();
    let three = parse_str(
        include_str!("../examples/three-finger-prismatic.toml"),
        "three-finger-prismatic.toml",
    )
    .unwrap()
    .grasp;
    let options = OptimizeOptions::default();
    let mut group = c.benchmark_group("optimize");
    group.bench_function("example1_max_margin", |b| {
        b.iter(|| optimize(black_box(&ex1), &options).unwrap())
    });
    group.bench_function("three_finger_max_margin", |b| {
        b.iter(|| optimize(black_box(&three), &options).unwrap())
    });
    // Without friction cones (`--mu inf`): the problem of the 0.59 / 1.50 ms measured
    // before the cones (#28) and the Rust BLAS/LAPACK (#26).
    let frictionless = OptimizeOptions {
        friction: f64::INFINITY,
        ..OptimizeOptions::default()
    };
    group.bench_function("example1_max_margin_mu_inf", |b| {
        b.iter(|| optimize(black_box(&ex1), &frictionless).unwrap())
    });
    group.bench_function("three_finger_max_margin_mu_inf", |b| {
        b.iter(|| optimize(black_box(&three), &frictionless).unwrap())
    });
    let min_grip = OptimizeOptions {
        objective: graspstab::optimize::Objective::MinGrip { margin: 851.0 },
        ..OptimizeOptions::default()
    };
    group.bench_function("three_finger_min_grip_851", |b| {
        b.iter(|| optimize(black_box(&three), &min_grip).unwrap())
    });
    group.finish();
}

criterion_group! {
    name = single_thread;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = finger, grasp, sensitivities, file, optimize
}
criterion_group!(all_threads, batch);
criterion_main!(single_thread, all_threads);
