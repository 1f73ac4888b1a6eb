//! Every reference grasp file of `shared/vectors/yamada/` read by the grasp-file parser:
//! it parses, writes back to the same grasp, and its analysis is the vector's `output`
//! within the tolerance of `shared/vectors/README.md`.

mod file_support;

use file_support::*;

fn vector_files() -> Vec<std::path::PathBuf> {
    let files = toml_files(&vectors_dir());
    assert!(
        files.len() >= 40,
        "expected the ~49 reference grasp files, found {}",
        files.len()
    );
    files
}

fn case_name(path: &std::path::Path) -> String {
    file_name(path).trim_end_matches(".toml").to_owned()
}

fn three_joint(file: &graspstab_core::file::GraspFile) -> bool {
    file.grasp.fingers.iter().all(|f| f.joints.len() == 3)
}

#[test]
fn every_vector_file_parses_and_round_trips() {
    for path in vector_files() {
        let file = must_load(&path);
        assert_eq!(file.grasp.name, case_name(&path));
        assert!(
            !file.pose_defaulted,
            "{}: the vectors give the object pose",
            path.display()
        );
        assert!(file.warnings().is_empty(), "{:?}", file.warnings());
        assert_round_trip(&file);
    }
}

#[test]
fn three_joint_vectors_match_their_reference_analysis() {
    let mut checked = 0;
    for path in vector_files() {
        let file = must_load(&path);
        if !three_joint(&file) {
            continue;
        }
        let name = case_name(&path);
        assert_matches_vector(&eval_json(&file), &vector(&name), &name);
        checked += 1;
    }
    assert!(checked >= 40, "only {checked} three-joint cases checked");
}

#[test]
fn n_joint_vectors_match_their_reference_analysis() {
    let mut checked = 0;
    for path in vector_files() {
        let file = must_load(&path);
        if three_joint(&file) {
            continue;
        }
        let name = case_name(&path);
        assert_matches_vector(&eval_json(&file), &vector(&name), &name);
        checked += 1;
    }
    assert!(checked >= 1, "no n-joint case found");
}

/// The repository's copy `tests/vectors/` is byte-identical to the read-only
/// `shared/vectors` whenever both exist (a fresh clone tests on the copy).
#[test]
fn vendored_vectors_match_shared() {
    let Some(shared) = file_support::shared_vectors() else {
        return; // no shared folder on this machine: nothing to compare
    };
    let vendored = file_support::vendored_vectors();
    for sub in ["yamada", "svinin"] {
        let mut names: Vec<_> = std::fs::read_dir(shared.join(sub))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert!(names.len() > 5, "{sub}: too few vectors");
        for name in names {
            let a = std::fs::read(shared.join(sub).join(&name)).unwrap();
            let b = std::fs::read(vendored.join(sub).join(&name))
                .unwrap_or_else(|e| panic!("tests/vectors/{sub}/{name:?} missing: {e}"));
            assert!(
                a == b,
                "tests/vectors/{sub}/{name:?} differs from shared/vectors"
            );
        }
    }
}
