//! Times the grasp planner on the benchmark hand (Example 1's two three-joint fingers on
//! a 20 × 12 mm ellipse, both outline positions searched; `benches/support/hand.rs`) and
//! prints candidates per second, wall and on-CPU, with the rejection counts:
//!
//! ```text
//! cargo run --release --example time_plan -- --samples 4096 --starts 32
//! RAYON_NUM_THREADS=1 valgrind --tool=callgrind target/release/examples/time_plan --samples 1024 --rounds 1
//! ```
//!
//! Options: `--samples N` candidates (default 4096; a grid: two ranges), `--starts S`
//! placement starts per finger (default: `PlaceOptions::default()`), `--kronecker` to
//! draw the candidates from the Kronecker sequence instead of the grid (no two share a
//! finger's place, so no placement is reused), `--rounds R` timed
//! runs (default 5; the median is reported). Every candidate is placed, checked, balanced
//! and analysed, and the accepted ones get their metrics (ε, σ_min); refinement is off
//! (a few hundred extra evaluations of the best candidates). Figures: docs/performance.md.

use std::time::Instant;

use cpu_time::ProcessTime;
use graspstab::placement::PlaceOptions;
use graspstab::plan::{PlanOptions, Planner, Rejection, Sampling};

#[path = "../benches/support/hand.rs"]
mod hand;

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    match args.iter().position(|a| a == name) {
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{name} needs a number")),
        None => default,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let samples: usize = arg(&args, "--samples", 4096);
    let starts: usize = arg(&args, "--starts", PlaceOptions::default().starts);
    let rounds: usize = arg(&args, "--rounds", 5).max(1);
    let (grasp, space) = hand::hand_on_ellipse();
    let options = PlanOptions {
        samples,
        refine_evaluations: 0,
        sampling: if args.iter().any(|a| a == "--kronecker") {
            Sampling::Kronecker
        } else {
            Sampling::Auto
        },
        place: PlaceOptions {
            starts,
            ..PlaceOptions::default()
        },
        ..PlanOptions::default()
    };
    let planner = Planner::new(&grasp, &space, options).expect("the benchmark plan is valid");
    let mut wall = Vec::new();
    let mut cpu = Vec::new();
    let mut last = None;
    for _ in 0..rounds {
        let (t, c) = (Instant::now(), ProcessTime::now());
        let result = planner.run();
        wall.push(t.elapsed().as_secs_f64());
        cpu.push(c.elapsed().as_secs_f64());
        last = Some(result);
    }
    let result = last.expect("at least one round");
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (w, c) = (median(&mut wall), median(&mut cpu));
    let n = result.candidates as f64;
    println!(
        "{} candidates ({}, {} accepted), {starts} placement starts, {} threads",
        result.candidates,
        result.sampling.as_str(),
        result.accepted(),
        rayon::current_num_threads()
    );
    println!("wall {w:.4} s: {:.4e} candidates/s", n / w);
    println!("cpu  {c:.4} s: {:.4e} candidates per CPU-second", n / c);
    for reason in Rejection::ALL {
        println!("  rejected {:<24} {}", reason.code(), result.count(reason));
    }
}
