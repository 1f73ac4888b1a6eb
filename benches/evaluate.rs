//! Criterion benchmarks of the hot paths (issue "Speed").
//!
//! Rerun (short runs; the machine is shared, so wall-clock figures move by ±20 %):
//!
//! ```text
//! cargo bench --bench evaluate -- --warm-up-time 1 --measurement-time 3
//! cargo bench --bench evaluate -- --warm-up-time 1 --measurement-time 3 grasp/   # a group
//! ```
//!
//! For stable comparisons between commits use instruction counts instead:
//! `scripts/bench.sh callgrind` (valgrind's callgrind on `examples/time_evaluate.rs`).
//!
//! FIGURES (medians; see docs/performance.md for the machine and the full table)
//! are filled in by the last measurement recorded there.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use graspstab::analysis::sensitivity::sensitivity;
use graspstab::analysis::{analyse, Evaluator, Options};
use graspstab::batch::{evaluate_batch_into, BatchInputs, BatchResults};
use graspstab::examples::yamada_example;
use graspstab::file::parse_str;
use graspstab::Grasp;

/// The paper's Example 1 (Table 2) at m_o = 0.5 kg.
fn example1() -> Grasp {
    yamada_example(1, 0.5).expect("Example 1 exists")
}

/// One finger costs the difference between the two-finger grasp and this one-finger
/// grasp (finger 1 of Example 1 alone): both pay the same validation, eigen-decomposition
/// and verdict once.
fn finger(c: &mut Criterion) {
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
fn grasp(c: &mut Criterion) {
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
fn sensitivities(c: &mut Criterion) {
    let mut group = c.benchmark_group("sensitivity");
    let g = example1();
    let mut ev = Evaluator::new(Options::default());
    group.bench_function("example1_evaluate_and_all_sensitivities", |b| {
        b.iter(|| {
            let a = ev.evaluate(black_box(&g)).expect("valid");
            sensitivity(&g, a).map(|s| s.d_stiffness_d_link_mass[(0, 0)])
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
fn file(c: &mut Criterion) {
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

/// 10⁶ Example-1-like samples: joint positions within ±0.05 rad of the paper's, object
/// mass 0-1 kg, link masses 0.02-0.06 kg (deterministic pseudo-random numbers).
struct Samples {
    positions: Vec<f64>,
    object_mass: Vec<f64>,
    link_masses: Vec<f64>,
    grip: Vec<f64>,
}

impl Samples {
    fn new(grasp: &Grasp, n: usize) -> Self {
        let base: Vec<f64> = grasp
            .fingers
            .iter()
            .flat_map(|f| f.joints.iter().map(|j| j.position))
            .collect();
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = move || {
            // xorshift64*: reproducible, no dependency.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut positions = Vec::with_capacity(n * base.len());
        let mut link_masses = Vec::with_capacity(n * base.len());
        let mut object_mass = Vec::with_capacity(n);
        for _ in 0..n {
            positions.extend(base.iter().map(|q| q + 0.1 * (uniform() - 0.5)));
            link_masses.extend(base.iter().map(|_| 0.02 + 0.04 * uniform()));
            object_mass.push(uniform());
        }
        Samples {
            positions,
            object_mass,
            link_masses,
            grip: vec![10.0; n],
        }
    }
}

fn batch(c: &mut Criterion) {
    const N: usize = 1_000_000;
    let g = example1();
    let samples = Samples::new(&g, N);
    let mut out = BatchResults::default();
    let mut group = c.benchmark_group("batch");
    group.sample_size(10);
    group.throughput(Throughput::Elements(N as u64));
    let fixed_forces = BatchInputs {
        joint_positions: Some(&samples.positions),
        object_mass: Some(&samples.object_mass),
        link_masses: Some(&samples.link_masses),
        grip: None,
    };
    let balanced = BatchInputs {
        grip: Some(&samples.grip),
        ..fixed_forces
    };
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

criterion_group!(benches, finger, grasp, sensitivities, file, batch);
criterion_main!(benches);
