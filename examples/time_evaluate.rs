//! Times `Evaluator::evaluate` on the paper's Example 1 and prints the analyses as JSON,
//! for `scripts/compare_numpy.py` (which checks the numbers and compares the speed) and
//! for instruction-count profiles:
//!
//! ```text
//! cargo run --release --example time_evaluate -- --masses 0,0.25,0.5 --repeats 20000
//! valgrind --tool=callgrind target/release/examples/time_evaluate --repeats 10000 --sensitivity
//! ```
//!
//! Options: `--masses m1,m2,...` object masses in kg (default 0.5; the forces are the
//! paper's `Lf1 f = [−10, m_o g/2]`, `Lf2 f = [−10, −m_o g/2]`), `--repeats N` evaluations
//! per timing round (default 20000), `--rounds R` timing rounds (default 15; the median is
//! reported), `--sensitivity` to time the analysis followed by all sensitivities,
//! `--batch N` to time `batch::evaluate_batch_into` on N Example-1-like samples instead
//! (positions and masses varied; `--balanced` also re-balances the forces per sample).
//!
//! Besides wall time it reports on-CPU time (of this thread, or of the whole process for
//! a batch), which a busy shared machine disturbs much less.

use std::time::Instant;

use cpu_time::{ProcessTime, ThreadTime};
use graspstab::analysis::sensitivity::sensitivity;
use graspstab::analysis::{Evaluator, Options};
use graspstab::batch::{evaluate_batch_into, BatchResults};
use graspstab::examples::yamada_example;
use graspstab::Grasp;

#[path = "../benches/support/samples.rs"]
mod samples;

struct Args {
    masses: Vec<f64>,
    repeats: usize,
    rounds: usize,
    sensitivity: bool,
    batch: Option<usize>,
    balanced: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        masses: vec![0.5],
        repeats: 20_000,
        rounds: 15,
        sensitivity: false,
        batch: None,
        balanced: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--masses" => {
                args.masses = value()?
                    .split(',')
                    .map(|s| {
                        s.trim()
                            .parse::<f64>()
                            .map_err(|e| format!("--masses: {e}"))
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--repeats" => {
                args.repeats = value()?.parse().map_err(|e| format!("--repeats: {e}"))?
            }
            "--rounds" => args.rounds = value()?.parse().map_err(|e| format!("--rounds: {e}"))?,
            "--sensitivity" => args.sensitivity = true,
            "--batch" => args.batch = Some(value()?.parse().map_err(|e| format!("--batch: {e}"))?),
            "--balanced" => args.balanced = true,
            other => return Err(format!("unknown option {other}")),
        }
    }
    if args.masses.is_empty() || args.repeats == 0 || args.rounds == 0 {
        return Err("--masses, --repeats and --rounds must not be empty or zero".into());
    }
    Ok(args)
}

/// Median (wall, on-CPU) nanoseconds per evaluation over the rounds, each round cycling
/// through `grasps`.
fn time_per_evaluation(grasps: &[Grasp], args: &Args) -> (f64, f64) {
    let mut evaluator = Evaluator::new(Options::default());
    let mut checksum = 0.0;
    let (mut wall, mut cpu): (Vec<f64>, Vec<f64>) = (0..args.rounds)
        .map(|_| {
            let (start, start_cpu) = (Instant::now(), ThreadTime::now());
            for i in 0..args.repeats {
                let grasp = &grasps[i % grasps.len()];
                let analysis = evaluator.evaluate(grasp).expect("Example 1 is valid");
                checksum += analysis.eigenvalues[0];
                if args.sensitivity {
                    let s = sensitivity(grasp, analysis).expect("Example 1 has sensitivities");
                    checksum += s.d_stiffness_d_link_mass[(0, 0)];
                }
            }
            let per = |d: std::time::Duration| d.as_nanos() as f64 / args.repeats as f64;
            (per(start.elapsed()), per(start_cpu.elapsed()))
        })
        .unzip();
    std::hint::black_box(checksum);
    (median(&mut wall), median(&mut cpu))
}

/// Median (wall, process on-CPU) seconds of one batch of `n` samples, and the errors.
fn time_batch(grasp: &Grasp, n: usize, args: &Args) -> (f64, f64, usize) {
    let samples = samples::Samples::new(grasp, n);
    let inputs = if args.balanced {
        samples.balanced()
    } else {
        samples.fixed_forces()
    };
    let mut out = BatchResults::default();
    let (mut wall, mut cpu): (Vec<f64>, Vec<f64>) = (0..args.rounds)
        .map(|_| {
            let (start, start_cpu) = (Instant::now(), ProcessTime::now());
            evaluate_batch_into(grasp, &inputs, &Options::default(), &mut out)
                .expect("the inputs have the right shapes");
            (
                start.elapsed().as_secs_f64(),
                start_cpu.elapsed().as_secs_f64(),
            )
        })
        .unzip();
    (median(&mut wall), median(&mut cpu), out.error_count())
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn json_numbers(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| format!("{v:e}")).collect();
    format!("[{}]", items.join(", "))
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("time_evaluate: {e}");
            std::process::exit(2);
        }
    };
    let grasps: Vec<Grasp> = args
        .masses
        .iter()
        .map(|&m| yamada_example(1, m).expect("Example 1 exists"))
        .collect();
    if let Some(n) = args.batch {
        let (wall, cpu, errors) = time_batch(&grasps[0], n, &args);
        println!(
            "{{\"batch\": {n}, \"balanced\": {}, \"threads\": {}, \"wall_s\": {wall:.4}, \"cpu_s\": {cpu:.4}, \"grasps_per_wall_s\": {:.0}, \"grasps_per_cpu_s\": {:.0}, \"errors\": {errors}}}",
            args.balanced,
            rayon::current_num_threads(),
            n as f64 / wall,
            n as f64 / cpu,
        );
        return;
    }
    let (ns, cpu_ns) = time_per_evaluation(&grasps, &args);
    let mut evaluator = Evaluator::new(Options::default());
    let analyses: Vec<String> = grasps
        .iter()
        .zip(&args.masses)
        .map(|(g, m)| {
            let a = evaluator.evaluate(g).expect("Example 1 is valid");
            let torques: Vec<f64> = a
                .fingers
                .iter()
                .flat_map(|f| f.joint_torques.iter().copied())
                .collect();
            let conditions: Vec<f64> = a
                .fingers
                .iter()
                .map(|f| f.condition.min_eigenvalue())
                .collect();
            format!(
                "{{\"object_mass\": {m:e}, \"stiffness\": {}, \"wrench\": {}, \"eigenvalues\": {}, \"joint_torques\": {}, \"finger_conditions\": {}, \"stable\": {}}}",
                json_numbers(a.stiffness.transpose().as_slice()),
                json_numbers(a.wrench.as_slice()),
                json_numbers(a.eigenvalues.as_slice()),
                json_numbers(&torques),
                json_numbers(&conditions),
                a.stable()
            )
        })
        .collect();
    println!(
        "{{\"ns_per_evaluation\": {ns:.1}, \"cpu_ns_per_evaluation\": {cpu_ns:.1}, \"sensitivity\": {}, \"repeats\": {}, \"rounds\": {}, \"analyses\": [{}]}}",
        args.sensitivity,
        args.repeats,
        args.rounds,
        analyses.join(", ")
    );
}
