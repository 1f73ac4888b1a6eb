use graspstab::analysis::{Evaluator, Options};
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100000);
    let mut g = graspstab::examples::yamada_example(1, 0.5).unwrap();
    let mut ev = Evaluator::new(Options::default());
    let mut acc = 0.0;
    let t = std::time::Instant::now();
    for i in 0..n {
        g.fingers[0].joints[0].position = 0.785 + 1e-6 * (i % 100) as f64;
        acc += ev.evaluate(&g).unwrap().eigenvalues[0];
    }
    let dt = t.elapsed();
    println!("{} ns/eval acc {acc}", dt.as_nanos() as f64 / n as f64);
}
