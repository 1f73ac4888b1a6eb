//! The findings of the coverage-guided fuzzer (`fuzz/`, docs/fuzzing.md), replayed in the
//! ordinary suite: every input under `tests/data/fuzz/<target>/` goes through the very
//! pipeline and oracles of that fuzz target (`fuzz/src/oracles.rs`, `specs.rs` and
//! `structured.rs`, included here by path), and must pass them now. The committed corpora
//! `fuzz/corpus/<target>/` are replayed too: they cover every branch the fuzzer reached.
//! The open findings (`tests/data/fuzz/open/<target>/<name>`, fixed elsewhere) must still
//! fail as `oracles::OPEN` says: once fixed, the test says to move them to the replayed ones.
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
    for (path, in_corpus) in findings
        .iter()
        .map(|p| (p, false))
        .chain(corpus.iter().map(|p| (p, true)))
    {
        let data = std::fs::read(path).unwrap();
        if let Err(e) = pipeline(&data) {
            // The fuzzer keeps inputs that meet an open finding (it counts them and goes
            // on), so the corpus may hold some; the open findings have their own test.
            if in_corpus && oracles::open_finding(&e).is_some() {
                continue;
            }
            failures.push(format!("{}: {e}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    (findings.len(), corpus.len())
}

#[test]
fn grasp_file_inputs_pass_the_oracles() {
    let (findings, corpus) = replay("grasp_file", oracles::grasp_file);
    assert!(findings >= 1);
    assert!(corpus >= 20, "the grasp_file corpus has {corpus} inputs");
}

#[test]
fn spatial_file_inputs_pass_the_oracles() {
    let (_, corpus) = replay("spatial_file", oracles::spatial_file);
    assert!(corpus >= 20, "the spatial_file corpus has {corpus} inputs");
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

/// The `structured` target's pipeline on raw bytes (as libFuzzer hands them over).
fn structured_bytes(data: &[u8]) -> oracles::Finding {
    let u = arbitrary::Unstructured::new(data);
    match <structured::Input as arbitrary::Arbitrary>::arbitrary_take_rest(u) {
        Ok(input) => structured::run(&input),
        Err(_) => Ok(()),
    }
}

#[test]
fn structured_inputs_pass_the_oracles() {
    let (findings, corpus) = replay("structured", structured_bytes);
    assert!(findings >= 2);
    assert!(corpus >= 4, "the structured corpus has {corpus} inputs");
}

#[test]
fn open_findings_still_fail_as_recorded() {
    let mut named = Vec::new();
    for (target, pipeline) in [
        ("grasp_file", oracles::grasp_file as Pipeline),
        ("constant_force_file", oracles::constant_force_file),
        ("cli_specs", specs::cli_specs),
        ("structured", structured_bytes),
    ] {
        for path in inputs(&root().join("tests/data/fuzz/open").join(target)) {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let data = std::fs::read(&path).unwrap();
            match pipeline(&data) {
                Err(e) => assert_eq!(
                    oracles::open_finding(&e),
                    Some(name.as_str()),
                    "{}: fails otherwise: {e}",
                    path.display()
                ),
                Ok(()) => panic!(
                    "{} passes now: move it to tests/data/fuzz/{target}/ (replayed) and drop \
                     its entry from fuzz/src/oracles.rs OPEN",
                    path.display()
                ),
            }
            named.push(name);
        }
    }
    // Every OPEN entry has its input.
    for (name, _) in oracles::OPEN {
        assert!(
            named.iter().any(|n| n == name),
            "no input for open finding {name}"
        );
    }
}

#[test]
fn the_oracles_catch_what_they_are_for() {
    // A non-finite number in an Ok result is named with its path.
    let e = oracles::finite(&[1.0, f64::NAN], "report").unwrap_err();
    assert!(e.contains("report[1] = NaN"), "{e}");
    assert!(oracles::finite(&[1.0, 2.0], "report").is_ok());
    // An unreadable spec is no finding; a readable one passes its round trip.
    assert!(specs::cli_specs(b"object.mass=0:1:11\nnot a spec").is_ok());
    // The written grasp may differ from the original in pose rotations by ulps only.
    let g = graspstab_core::examples::yamada_example(1, 0.1).unwrap();
    let t = g.object.pose.translation();
    let turned = |by: f64| {
        let mut h = g.clone();
        h.object.pose = graspstab_core::Pose::new(t.x, t.y, g.object.pose.angle() + 0.7 + by);
        h
    };
    let ulps = f64::EPSILON;
    assert!(oracles::same_but_rotations(
        &turned(0.0),
        &turned(2.0 * ulps)
    ));
    assert_ne!(turned(0.0), turned(2.0 * ulps));
    assert!(!oracles::same_but_rotations(&turned(0.0), &turned(1e-12)));
    let mut heavier = turned(0.0);
    heavier.object.mass *= 1.0 + ulps;
    assert!(!oracles::same_but_rotations(&turned(0.0), &heavier));
    // A zero's sign does not count (a stiffness matrix's -0.0 may be written as 0.0);
    // -0.05 is no zero.
    let mut signed = turned(0.0);
    signed.fingers[0].stiffness[(0, 1)] = -0.0;
    assert!(oracles::same_but_rotations(&turned(0.0), &signed));
    signed.fingers[0].stiffness[(0, 1)] = -0.05;
    assert!(!oracles::same_but_rotations(&turned(0.0), &signed));
    // An open finding is recognised by its text, nothing else is.
    for (name, text) in oracles::OPEN {
        assert_eq!(oracles::open_finding(&format!("...{text}...")), Some(*name));
    }
    assert_eq!(
        oracles::open_finding("SVG holds NaN: ...>\nNaN N\n</text>..."),
        None
    );
    // The grasp_file pipeline runs to the end on an example (it analyses, reports, draws).
    let text = std::fs::read(root().join("examples/yamada-example-2.toml")).unwrap();
    assert!(oracles::grasp_file(&text).is_ok());
}
