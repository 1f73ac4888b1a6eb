//! Every reference grasp file of `shared/vectors/yamada/` and `yamada-sliding/` read by the
//! grasp-file parser:
//! it parses, writes back to the same grasp, and its analysis is the vector's `output`
//! within the tolerance of `shared/vectors/README.md`.

mod file_support;

use file_support::*;

fn vector_files() -> Vec<std::path::PathBuf> {
    let sliding = toml_files(&vectors_dir("yamada-sliding"));
    assert!(
        sliding.len() >= 8,
        "expected the 8 yamada-sliding grasp files, found {}",
        sliding.len()
    );
    let files: Vec<_> = toml_files(&vectors_dir("yamada"))
        .into_iter()
        .chain(sliding)
        .collect();
    assert!(
        files.len() >= 50,
        "expected the 42 + 8 reference grasp files, found {}",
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
    assert!(checked >= 46, "only {checked} three-joint cases checked");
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
    assert!(checked >= 4, "only {checked} n-joint cases checked");
}

/// Every file of `dir` and its subfolders, as paths relative to `dir`, sorted.
fn tree(dir: &std::path::Path) -> std::collections::BTreeSet<std::path::PathBuf> {
    let mut out = std::collections::BTreeSet::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.insert(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out
}

/// The repository's copy `tests/vectors/` holds exactly the files of the read-only
/// `shared/vectors` (found beside the checkout or above it: CI has `<clone>/../shared`),
/// byte for byte, plus its own `VENDORED.md`. A missing, extra or changed copy fails;
/// the check is skipped only when there is no `shared/` folder at all (a fresh clone on
/// its own), and says so.
#[test]
fn vendored_vectors_match_shared() {
    let Some(shared) = file_support::shared_folder() else {
        eprintln!(
            "SKIPPED vendored_vectors_match_shared: no shared/ folder above {}; \
             the copy tests/vectors is used unchecked",
            env!("CARGO_MANIFEST_DIR")
        );
        return;
    };
    let original = shared.join("vectors");
    assert!(
        original.join("yamada").is_dir(),
        "{} exists but holds no vectors/yamada: the copy cannot be checked",
        shared.display()
    );
    let vendored = file_support::vendored_vectors();
    let want = tree(&original);
    let mut have = tree(&vendored);
    assert!(
        have.remove(std::path::Path::new("VENDORED.md")),
        "tests/vectors/VENDORED.md (what the copy is) is missing"
    );
    for sub in ["yamada", "yamada-sliding", "svinin"] {
        let n = want.iter().filter(|p| p.starts_with(sub)).count();
        assert!(n > 5, "{}: only {n} files in {sub}/", original.display());
    }
    let missing: Vec<_> = want.difference(&have).collect();
    let extra: Vec<_> = have.difference(&want).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "tests/vectors differs from {}: missing copies {missing:?}, extra files {extra:?} \
         (refresh with `cp -r ../shared/vectors/* tests/vectors/`)",
        original.display()
    );
    for name in &want {
        let a = std::fs::read(original.join(name)).unwrap();
        let b = std::fs::read(vendored.join(name)).unwrap();
        assert!(
            a == b,
            "tests/vectors/{} differs from {}",
            name.display(),
            original.display()
        );
    }
    eprintln!(
        "tests/vectors: {} files identical to {}",
        want.len(),
        original.display()
    );
}
