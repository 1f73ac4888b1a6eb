//! The findings of the coverage-guided fuzzer (`fuzz/`, docs/fuzzing.md), replayed in the
//! ordinary suite: every input under `tests/data/fuzz/<target>/` goes through the very
//! pipeline and oracles of that fuzz target (`fuzz/src/oracles.rs`, `specs.rs` and
//! `structured.rs`, included here by path), and must pass them now. The committed corpora
//! `fuzz/corpus/<target>/` are replayed too: they cover every branch the fuzzer reached.
#![cfg(all(feature = "toml", feature = "draw"))]

#[path = "../../../fuzz/src/oracles.rs"]
#[allow(dead_code)]
mod oracles;
#[path = "../../../fuzz/src/specs.rs"]
mod specs;
#[path = "../../../fuzz/src/structured.rs"]
mod structured;
#[path = "../../../crates/graspstab-cli/src/commands/sweep/grid.rs"]
#[allow(dead_code)]
mod vary;

use std::path::{Path, PathBuf};

type Pipeline = fn(&[u8]) -> oracles::Finding;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The files of `dir` (none when it does not exist), sorted.
fn inputs(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p| p.is_file() && p.extension().is_none_or(|e| e != "md"));
    files.sort();
    files
}

/// Replays every input of `target` (findings and corpus); returns how many ran.
fn replay(target: &str, pipeline: Pipeline) -> (usize, usize) {
    let findings = inputs(&root().join("tests/data/fuzz").join(target));
    let corpus = inputs(&root().join("fuzz/corpus").join(target));
    let mut failures = Vec::new();
    for path in findings.iter().chain(&corpus) {
        let data = std::fs::read(path).unwrap();
        if let Err(e) = pipeline(&data) {
            failures.push(format!("{}: {e}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    (findings.len(), corpus.len())
}

#[test]
fn grasp_file_inputs_pass_the_oracles() {
    let (_, corpus) = replay("grasp_file", oracles::grasp_file);
    assert!(corpus >= 20, "the grasp_file corpus has {corpus} inputs");
}

#[test]
fn constant_force_file_inputs_pass_the_oracles() {
    let (_, corpus) = replay("constant_force_file", oracles::constant_force_file);
    assert!(
        corpus >= 4,
        "the constant_force_file corpus has {corpus} inputs"
    );
}

#[test]
fn cli_spec_inputs_pass_the_oracles() {
    let (_, corpus) = replay("cli_specs", specs::cli_specs);
    assert!(corpus >= 5, "the cli_specs corpus has {corpus} inputs");
}

#[test]
fn structured_inputs_pass_the_oracles() {
    let pipeline: Pipeline = |data| {
        let u = arbitrary::Unstructured::new(data);
        match <structured::Input as arbitrary::Arbitrary>::arbitrary_take_rest(u) {
            Ok(input) => structured::run(&input),
            Err(_) => Ok(()),
        }
    };
    let (findings, _) = replay("structured", pipeline);
    // invalid-grasp-written, svg-label-inf-N.
    assert!(findings >= 2);
}

#[test]
fn the_oracles_catch_what_they_are_for() {
    // A non-finite number in an Ok result is named with its path.
    let e = oracles::finite(&[1.0, f64::NAN], "report").unwrap_err();
    assert!(e.contains("report[1] = NaN"), "{e}");
    assert!(oracles::finite(&[1.0, 2.0], "report").is_ok());
    // An unreadable spec is no finding; a readable one passes its round trip.
    assert!(specs::cli_specs(b"object.mass=0:1:11\nnot a spec").is_ok());
    // The grasp_file pipeline runs to the end on an example (it analyses, reports, draws).
    let text = std::fs::read(root().join("examples/yamada-example-2.toml")).unwrap();
    assert!(oracles::grasp_file(&text).is_ok());
}
