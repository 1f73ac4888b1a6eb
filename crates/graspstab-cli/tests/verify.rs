//! `graspstab verify`: closed forms against the exact-energy verifier, side by side.

mod common;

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
        let path = example(name);
        let v = json_of(&["verify", "--format", "json", path.to_str().unwrap()]);
        assert_eq!(
            v["agrees"], true,
            "{name}: {}",
            v["largest_relative_diff_entry"]
        );
        let largest = v["largest_relative_diff"].as_f64().unwrap();
        assert!(largest < 1e-9, "{name}: {largest}");
        let entries = v["entries"].as_array().unwrap();
        assert!(entries.iter().any(|e| e["name"] == "H[2][2]"), "{name}");
        // The largest difference is the largest of the entries.
        let max = entries
            .iter()
            .map(|e| e["relative_diff"].as_f64().unwrap())
            .fold(0.0, f64::max);
        assert_eq!(max, largest, "{name}");
    }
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
