//! Shared helpers of the command-line integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

/// The `graspstab` binary of this package.
pub fn graspstab() -> Command {
    Command::cargo_bin("graspstab").expect("the graspstab binary is built for the tests")
}

/// The repository root (two levels above this crate).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file of the repository's `examples/`.
pub fn example(name: &str) -> PathBuf {
    repo_root().join("examples").join(name)
}

// The one locator of the reference vectors, shared with the core's tests.
#[path = "../../../graspstab-core/tests/support/locate.rs"]
mod locate;

/// The reference vectors (`yamada/`, `svinin/`): `$GRASPSTAB_VECTORS`, else the read-only
/// `shared/vectors` above the checkout, else the repository's copy `tests/vectors/`.
pub fn vectors_dir() -> PathBuf {
    locate::vectors_root()
}

/// Runs `graspstab ARGS` expecting success, and returns stdout as text.
pub fn stdout_of(args: &[&str]) -> String {
    let out = graspstab().args(args).output().expect("graspstab runs");
    assert!(
        out.status.success(),
        "graspstab {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// Runs `graspstab ARGS` expecting success, and parses stdout as JSON.
pub fn json_of(args: &[&str]) -> Value {
    serde_json::from_str(&stdout_of(args)).expect("stdout is JSON")
}

/// Every number of a (nested) JSON array, in order.
pub fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().expect("a finite number")],
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        other => panic!("expected numbers, got {other}"),
    }
}

/// The largest magnitude of a list (NaN-sticky).
pub fn max_abs(xs: &[f64]) -> f64 {
    graspstab_core::verify::max_abs(xs)
}

/// The vectors' tolerance (README): every entry within `1e-9 · scale`, `scale` being the
/// largest magnitude of the reference (or a given larger scale); returns the largest
/// error relative to the scale.
pub fn assert_close(ours: &Value, reference: &Value, scale: f64, what: &str) -> f64 {
    let (a, b) = (numbers(ours), numbers(reference));
    assert_eq!(
        a.len(),
        b.len(),
        "{what}: {} numbers vs {} in the reference",
        a.len(),
        b.len()
    );
    if b.is_empty() {
        return 0.0; // e.g. the empty condition of a finger whose closure manifold is a point
    }
    let scale = scale.max(max_abs(&b));
    assert!(
        scale > 0.0,
        "{what}: reference is all zeros and no scale is given"
    );
    let worst = graspstab_core::verify::max_abs_diff(&a, &b) / scale;
    assert!(
        worst <= 1e-9,
        "{what}: relative error {worst:.3e} > 1e-9\n ours {a:?}\n ref  {b:?}"
    );
    worst
}
