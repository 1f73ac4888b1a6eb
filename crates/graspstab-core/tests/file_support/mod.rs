//! Shared by the `file_*` tests: where the repository's grasp files and the reference
//! vectors are, and comparisons at the tolerance of `shared/vectors/README.md`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

#[path = "../support/locate.rs"]
mod locate;

use graspstab_core::file::{load, GraspFile};
use graspstab_core::report::GraspReport;
use graspstab_core::Options;
use serde_json::Value;

/// The repository root (two levels above this crate).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `examples/NAME` of the repository.
pub fn example(name: &str) -> PathBuf {
    repo_root().join("examples").join(name)
}

/// Every `examples/*.toml` grasp file (the constant-force inputs `constant-force-*` are
/// another format), sorted.
pub fn example_files() -> Vec<PathBuf> {
    toml_files(&repo_root().join("examples"))
        .into_iter()
        .filter(|p| !file_name(p).starts_with("constant-force-"))
        .collect()
}

/// Every `examples/constant-force-*.toml` (the constant-force format), sorted.
pub fn constant_force_example_files() -> Vec<PathBuf> {
    toml_files(&repo_root().join("examples"))
        .into_iter()
        .filter(|p| file_name(p).starts_with("constant-force-"))
        .collect()
}

/// `tests/data/errors/` of the repository.
pub fn errors_dir() -> PathBuf {
    repo_root().join("tests/data/errors")
}

#[allow(unused_imports)]
pub use locate::{shared_folder, shared_vectors, vendored_vectors};

/// The folders of Yamada-model grasp files under the vectors root: the paper's examples
/// and variants, and sliding mixed with rolling.
pub const CASE_FOLDERS: [&str; 2] = ["yamada", "yamada-sliding"];

/// The reference vectors folder `sub` (`yamada`, `yamada-sliding`; see `support/locate.rs`).
pub fn vectors_dir(sub: &str) -> PathBuf {
    locate::vectors_root().join(sub)
}

/// The `*.toml` files of `dir`, sorted.
pub fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    out.sort();
    out
}

/// The file name of a path, as text.
pub fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Loads a grasp file, panicking with the error's full text.
pub fn must_load(path: &Path) -> GraspFile {
    load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// The JSON of `graspstab eval` for a grasp file: analysis + report.
pub fn eval_json(file: &GraspFile) -> Value {
    let analysis = file
        .analyse(&Options::default())
        .unwrap_or_else(|e| panic!("{e}"));
    serde_json::to_value(GraspReport::new(&file.grasp, &analysis, None))
        .expect("serialisable report")
}

/// The reference JSON of vector `name` (in whichever of [`CASE_FOLDERS`] holds it).
pub fn vector(name: &str) -> Value {
    let path = CASE_FOLDERS
        .iter()
        .map(|sub| vectors_dir(sub).join(format!("{name}.json")))
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("no reference vector {name}.json in {CASE_FOLDERS:?}"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn numbers(v: &Value, what: &str) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap_or(f64::NAN)],
        Value::Array(items) => items.iter().flat_map(|x| numbers(x, what)).collect(),
        _ => panic!("{what}: expected numbers, found {v}"),
    }
}

fn max_abs(xs: &[f64]) -> f64 {
    graspstab_core::verify::max_abs(xs)
}

/// README tolerance: every entry within `1e-9 · scale`, with `scale` the largest entry
/// of the reference (or the given floor, for quantities that are ~0 by construction).
pub fn assert_close(got: &Value, want: &Value, floor: f64, what: &str) {
    let (g, w) = (numbers(got, what), numbers(want, what));
    assert_eq!(
        g.len(),
        w.len(),
        "{what}: {} values, expected {}",
        g.len(),
        w.len()
    );
    let tol = 1e-9 * max_abs(&w).max(floor);
    for (i, (a, b)) in g.iter().zip(&w).enumerate() {
        assert!(
            (a - b).abs() <= tol,
            "{what}[{i}]: got {a:e}, expected {b:e} (tolerance {tol:e})\n got {got}\nwant {want}"
        );
    }
}

/// Eigenvectors (rows) compared up to sign, for eigenvalues that are well separated.
pub fn assert_vectors_close(got: &Value, want: &Value, what: &str) {
    let (g, w) = (numbers(got, what), numbers(want, what));
    assert_eq!(g.len(), w.len(), "{what}");
    for (i, (a, b)) in g.chunks(3).zip(w.chunks(3)).enumerate() {
        let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
        let s = dot.signum();
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - s * y).abs() <= 1e-8,
                "{what}[{i}]: got {a:?}, expected ±{b:?}"
            );
        }
    }
}

/// Compares the eval JSON of a grasp file with the `output` of a reference vector: the
/// keys of the format's output contract, at the README tolerance. For fingers with other
/// than three joints only the eigenvalues of the stability condition are comparable
/// (README).
pub fn assert_matches_vector(got: &Value, reference: &Value, case: &str) {
    let want = &reference["output"];
    let fingers_got = got["fingers"].as_array().expect("fingers");
    let fingers_want = want["fingers"].as_array().expect("fingers");
    assert_eq!(
        fingers_got.len(),
        fingers_want.len(),
        "{case}: finger count"
    );
    // G ≈ 0 at equilibrium: compare it on the scale of the fingers' wrenches it sums.
    let wrench_scale = fingers_want
        .iter()
        .map(|f| max_abs(&numbers(&f["wrench"], "wrench")))
        .fold(0.0, graspstab_core::verify::nan_max);
    assert_close(
        &got["wrench"],
        &want["wrench"],
        wrench_scale,
        &format!("{case}: wrench"),
    );
    assert_eq!(
        got["equilibrium"], want["equilibrium"],
        "{case}: equilibrium"
    );
    assert_close(
        &got["stiffness"],
        &want["stiffness"],
        0.0,
        &format!("{case}: stiffness"),
    );
    assert_close(
        &got["eigenvalues"],
        &want["eigenvalues"],
        0.0,
        &format!("{case}: eigenvalues"),
    );
    assert_vectors_close(
        &got["eigenvectors"],
        &want["eigenvectors"],
        &format!("{case}: eigenvectors"),
    );
    assert_eq!(got["stable"], want["stable"], "{case}: stable");
    for (k, (fg, fw)) in fingers_got.iter().zip(fingers_want).enumerate() {
        let what = |key: &str| format!("{case}: fingers[{k}].{key}");
        assert_eq!(fg["contact"], fw["contact"], "{}", what("contact"));
        assert_close(&fg["force"], &fw["force"], 0.0, &what("force"));
        assert_close(
            &fg["joint_torques"],
            &fw["joint_torques"],
            0.0,
            &what("joint_torques"),
        );
        if fw["n_joints"] == 3 {
            assert_close(
                &fg["stability_condition"],
                &fw["stability_condition"],
                0.0,
                &what("stability_condition"),
            );
        } else {
            assert_close(
                &fg["stability_condition_eigenvalues"],
                &fw["stability_condition_eigenvalues"],
                0.0,
                &what("stability_condition_eigenvalues"),
            );
        }
        assert_eq!(fg["stable"], fw["stable"], "{}", what("stable"));
        let own_wrench = max_abs(&numbers(&fw["wrench"], "wrench"));
        assert_close(&fg["wrench"], &fw["wrench"], own_wrench, &what("wrench"));
        assert_close(&fg["stiffness"], &fw["stiffness"], 0.0, &what("stiffness"));
    }
}

/// `to_toml` round trip: the written file reads back to the same grasp, bit for bit, with
/// the same forces mode; writing it again gives the same text.
pub fn assert_round_trip(file: &GraspFile) {
    let text = file.to_toml();
    let again = graspstab_core::file::parse_str(&text, "written.toml").unwrap_or_else(|e| {
        panic!(
            "{}: the written file does not parse: {e}\n{text}",
            file.origin
        )
    });
    assert_eq!(
        again.grasp, file.grasp,
        "{}: round trip changed the grasp\n{text}",
        file.origin
    );
    assert_eq!(
        again.forces, file.forces,
        "{}: round trip changed the forces mode",
        file.origin
    );
    assert_eq!(
        again.to_toml(),
        text,
        "{}: writing is not idempotent",
        file.origin
    );
}
