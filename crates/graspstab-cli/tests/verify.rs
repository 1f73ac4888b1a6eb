//! `graspstab verify`: closed forms against the exact-energy verifier, side by side.

mod common;
#[path = "../../graspstab-core/tests/support/spatial.rs"]
mod spatial_support;

use common::{example, graspstab, json_of, stdout_of};
use predicates::prelude::*;

#[test]
fn the_examples_agree_with_the_exact_energy() {
    for name in [
        "yamada-example-1.toml",
        "yamada-example-1-sliding.toml",
        "three-finger-prismatic.toml",
        "two-joint-fingers.toml",
        "four-joint-redundant.toml",
    ] {
        let v = agreeing_json(name, 1e-9);
        let entries = v["entries"].as_array().unwrap();
        assert!(entries.iter().any(|e| e["name"] == "H[2][2]"), "{name}");
    }
}

/// `graspstab verify --format json` of the example `name`: it agrees, its largest
/// difference is below `bound` and is the largest of the entries'.
fn agreeing_json(name: &str, bound: f64) -> serde_json::Value {
    let path = example(name);
    let v = json_of(&["verify", "--format", "json", path.to_str().unwrap()]);
    assert_eq!(
        v["agrees"], true,
        "{name}: {}",
        v["largest_relative_diff_entry"]
    );
    let largest = v["largest_relative_diff"].as_f64().unwrap();
    assert!(largest < bound, "{name}: {largest}");
    let max = v["entries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["relative_diff"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(max, largest, "{name}");
    v
}

#[test]
fn text_shows_both_columns_and_the_largest_difference() {
    let text = stdout_of(&["verify", example("yamada-example-1.toml").to_str().unwrap()]);
    for needle in [
        "closed form",
        "exact",
        "rel. diff",
        "H[0][0]",
        "eigenvalues[0]",
        "largest difference: ",
        "within 1e-9: agree",
    ] {
        assert!(text.contains(needle), "no `{needle}` in\n{text}");
    }
    // A tolerance below the verifier's accuracy is reported as a disagreement, exit 0.
    graspstab()
        .args([
            "verify",
            "--tolerance",
            "1e-20",
            example("yamada-example-1.toml").to_str().unwrap(),
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("within 1e-20: DISAGREE"));
}

#[test]
fn invalid_input_and_usage() {
    let singular = common::repo_root().join("tests/data/errors/singular-finger.toml");
    graspstab()
        .args(["verify", singular.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(": finger[1]: "));
    // `--tolerance=-1`: `--tolerance -1` stops at clap ("unexpected argument '-1'") and
    // never reaches the tolerance check this is about.
    for bad in ["--tolerance=-1", "--tolerance=0", "--tolerance=nan"] {
        graspstab()
            .args([
                "verify",
                bad,
                example("yamada-example-1.toml").to_str().unwrap(),
            ])
            .assert()
            .code(2)
            .stdout("")
            .stderr(predicate::str::contains("--tolerance must be > 0"));
    }
}

/// A grasp whose fourth finger's stationary point folds away within 4-9 µm of object
/// motion: the verifier agrees after retrying with smaller steps, and says so.
#[test]
fn a_grasp_that_needs_smaller_steps_still_agrees_and_says_so() {
    let path = common::repo_root().join("tests/data/verify/fold-within-micrometres.toml");
    let path = path.to_str().unwrap();
    let v = json_of(&["verify", "--format", "json", path]);
    assert_eq!(v["agrees"], true, "{}", v["largest_relative_diff_entry"]);
    let step = v["first_rotation_step"].as_f64().unwrap();
    assert!(step < 1e-4, "{step}");
    let text = stdout_of(&["verify", path]);
    assert!(
        text.contains("verifier's first rotation step: 3.90625e-5 rad (default 0.01"),
        "{text}"
    );
    assert!(text.contains("within 1e-9: agree"), "{text}");
    // At the default steps the first-step line is not shown.
    let example = stdout_of(&["verify", example("yamada-example-1.toml").to_str().unwrap()]);
    assert!(!example.contains("first rotation step"), "{example}");
}

#[test]
fn spatial_examples_agree_with_the_spatial_exact_energy() {
    for name in [
        "spatial/sphere-pinch.toml",
        "spatial/sphere-pinch-vertical.toml",
        "spatial/ellipsoid-three-finger.toml",
        "spatial/cylinder-sliding.toml",
    ] {
        let v = agreeing_json(name, 1e-7);
        assert_eq!(v["tolerance"].as_f64(), Some(1e-5), "{name}");
        let entries = v["entries"].as_array().unwrap();
        for key in [
            "G[5]",
            "H[5][5]",
            "finger[1].H[0][0]",
            "finger[1].joint_torques[0]",
        ] {
            assert!(entries.iter().any(|e| e["name"] == key), "{name}: no {key}");
        }
    }
    let text = stdout_of(&[
        "verify",
        example("spatial/sphere-pinch.toml").to_str().unwrap(),
    ]);
    for needle in [
        "spatial analysis",
        "H[0][0]",
        "largest difference: ",
        "within 1e-5: agree",
    ] {
        assert!(text.contains(needle), "no `{needle}` in\n{text}");
    }
    // --tolerance applies to format 2 as to format 1.
    let strict = json_of(&[
        "verify",
        "--format",
        "json",
        "--tolerance=1e-20",
        example("spatial/sphere-pinch.toml").to_str().unwrap(),
    ]);
    assert_eq!(
        (strict["tolerance"].as_f64(), &strict["agrees"]),
        (Some(1e-20), &serde_json::Value::Bool(false))
    );
}

#[test]
fn a_spatial_grasp_the_verifier_cannot_measure_is_an_error() {
    // The sliding variant of the property tests' ellipsoid grasp: finger 1's base lies on
    // its contact normal, so its stationary point runs away within micrometres of object
    // motion. The verifier says so (exit 1) instead of printing a number.
    let mut file =
        graspstab_core::file::spatial::load(&example("spatial/sphere-pinch.toml")).unwrap();
    file.grasp = spatial_support::ellipsoid_grasp(graspstab_core::ContactModel::Sliding);
    file.forces = graspstab_core::file::ForcesMode::Explicit;
    file.surface = vec![None; file.grasp.fingers.len()];
    graspstab()
        .args(["verify", "-"])
        .write_stdin(file.to_toml())
        .assert()
        .failure()
        .code(1)
        .stderr(predicate::str::contains("finger 'f1'"))
        .stderr(predicate::str::contains("did not converge"));
}

#[test]
fn a_bad_spatial_file_is_an_error_at_its_key() {
    // A format 2 file read from standard input with a misspelt key: the spatial reader's
    // error, at the key's line, exit 1, nothing on stdout.
    let text = std::fs::read_to_string(example("spatial/sphere-pinch.toml")).unwrap();
    let line = text.lines().position(|l| l.starts_with("mass = ")).unwrap() + 1;
    let bad = text.replacen("\nmass = ", "\nmas = ", 1);
    graspstab()
        .args(["verify", "-"])
        .write_stdin(bad)
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::contains(format!(
            "<stdin>:{line}:1: object.mas: unknown key `mas`; did you mean `mass`?"
        )));
    // An object whose sphere misses the fingertips: the reader's geometric check, named
    // at the finger's tip.
    let off = text.replacen("radius = 0.02", "radius = 0.5", 1);
    graspstab()
        .args(["verify", "-"])
        .write_stdin(off)
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::contains(
            "finger[1].tip: the contact point of finger 'right'",
        ))
        .stderr(predicate::str::contains("from the object's surface"));
}
