//! `graspstab check`: the human-readable summary and its warnings.

mod common;

use common::{example, graspstab, repo_root, stdout_of, vectors_dir};
use predicates::prelude::*;

fn check_output(args: &[&str]) -> String {
    stdout_of(&[&["check"], args].concat())
}

#[test]
fn prints_pose_contacts_forces_residual_and_verdict() {
    let text = check_output(&[example("yamada-example-1.toml").to_str().unwrap()]);
    // Table 2: the contacts (and their midpoint, the object frame) are at y = 0.03 (1 + √2) m.
    for needle in [
        "object pose used: x = 0 m, y = 0.0724264 m, angle = 0 rad (0 deg)  [defaulted",
        "base frame [0.02, 0.0724264] m",
        "object frame [0.02, 0] m",
        "object frame [-0.02, 0] m",
        "contact force Lf f    [-10, 2.45] N (solved; presses)",
        "contact force Lf f    [-10, -2.45] N (solved; presses)",
        "forces: balance (solved against gravity, grip 10 N)",
        "equilibrium residual G = ",
        ": in equilibrium",
        "the contact forces alone (ideal force sources, Svinin eq 6) give K = -0.4",
        "verdict: NOT stable",
        "warnings: none",
    ] {
        assert!(text.contains(needle), "missing `{needle}` in:\n{text}");
    }
}

#[test]
fn a_pose_from_the_file_is_said_so() {
    let path = vectors_dir().join("yamada/yamada_ex1_mo0.50.toml");
    let text = check_output(&[path.to_str().unwrap()]);
    assert!(text.contains("[from the file]"), "{text}");
    assert!(text.contains("(given; presses)"), "{text}");
}

/// Example 1 with a friction coefficient, or finger 1 nearly stretched, from stdin.
fn modified_example_1(edit: impl Fn(String) -> String) -> String {
    edit(std::fs::read_to_string(example("yamada-example-1.toml")).unwrap())
}

#[test]
fn warns_when_the_friction_cone_is_violated() {
    // |f_y| / |f_x| = 2.45 / 10 = 0.245: inside a cone of 0.5, outside one of 0.2.
    let with = |mu: f64| {
        modified_example_1(|t| {
            t.replace(
                "  model = \"rolling\"",
                &format!("  model = \"rolling\"\n  friction = {mu}"),
            )
        })
    };
    let inside = graspstab()
        .args(["check", "-"])
        .write_stdin(with(0.5))
        .output()
        .unwrap();
    let inside = String::from_utf8(inside.stdout).unwrap();
    assert!(inside.contains("vs mu = 0.5 (inside the cone)"), "{inside}");
    assert!(inside.contains("warnings: none"));
    graspstab()
        .args(["check", "-"])
        .write_stdin(with(0.2))
        .assert()
        .success()
        .stdout(predicate::str::contains("OUTSIDE the cone"))
        .stdout(predicate::str::contains(
            "finger[1] 'finger-1': friction cone violated: |f_y| = 2.45 N > mu |f_x| = 2 N",
        ))
        .stdout(predicate::str::contains(
            "finger[2] 'finger-2': friction cone violated",
        ));
}

#[test]
fn warns_near_a_singularity() {
    let text = std::fs::read_to_string(example("yamada-example-1.toml")).unwrap();
    // The paper's fingers have a singular-value ratio of about 0.054: no warning by
    // default, one with a stricter threshold.
    graspstab()
        .args(["check", "--singularity-threshold", "0.1", "-"])
        .write_stdin(text.clone())
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "finger[1] 'finger-1' is near a kinematic singularity",
        ))
        .stdout(predicate::str::contains(
            "finger[2] 'finger-2' is near a kinematic singularity",
        ));
    graspstab()
        .args(["check", "--singularity-threshold", "2", "-"])
        .write_stdin(text)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--singularity-threshold must be between 0 and 1 (got 2)",
        ));
}

#[test]
fn the_files_own_warnings_are_printed() {
    // A full stiffness matrix that overrides a different per-joint value.
    let text = std::fs::read_to_string(example("yamada-example-1.toml")).unwrap();
    let text = text.replacen(
        "[[finger]]",
        "[[finger]]\nstiffness = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
        1,
    );
    let dir = std::env::temp_dir().join(format!("graspstab-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("override.toml");
    std::fs::write(&path, text).unwrap();
    let out = check_output(&[path.to_str().unwrap()]);
    assert!(
        out.contains("finger[1].joint[1].stiffness: ignored: the finger's full `stiffness` matrix overrides it"),
        "{out}"
    );
    assert!(!out.contains("warnings: none"), "{out}");
}

#[test]
fn a_joint_torque_above_its_torque_limit_is_a_warning() {
    // Example 1's finger-1 joint 1 carries |tau_s| = 0.7286 N m (README); a limit of 0.5
    // is exceeded, a limit of 1 is not (joint 2, |tau_s| = 0.4438 N m).
    let text = std::fs::read_to_string(example("yamada-example-1.toml")).unwrap();
    let marker = "[[finger.joint]]";
    let first = text.find(marker).unwrap();
    let second = first + marker.len() + text[first + marker.len()..].find(marker).unwrap();
    let mut limited = String::new();
    limited.push_str(&text[..first + marker.len()]);
    limited.push_str("\n  torque_limit = 0.5");
    limited.push_str(&text[first + marker.len()..second + marker.len()]);
    limited.push_str("\n  torque_limit = 1.0");
    limited.push_str(&text[second + marker.len()..]);
    let dir = std::env::temp_dir().join(format!("graspstab-torque-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("limited.toml");
    std::fs::write(&path, limited).unwrap();
    let out = check_output(&[path.to_str().unwrap()]);
    assert!(
        out.contains("joint[1]: |tau_s| = 0.728645 exceeds its torque_limit 0.5 (N m)"),
        "{out}"
    );
    assert!(!out.contains("joint[2]: |tau_s|"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_readme_shows_the_end_of_the_first_command_as_it_is() {
    // The README's set-up command (`check examples/yamada-example-1.toml`) with the lines
    // it ends with: they must be the real output's last lines.
    let readme = std::fs::read_to_string(repo_root().join("README.md")).unwrap();
    let after = readme
        .split_once("ends with the answer and why:")
        .expect("the README introduces the first command's output")
        .1;
    let block = after
        .split_once("```text\n")
        .and_then(|(_, rest)| rest.split_once("```"))
        .expect("a text block follows")
        .0;
    let text = check_output(&[example("yamada-example-1.toml").to_str().unwrap()]);
    assert!(
        text.trim_end().ends_with(block.trim_end()),
        "README block:\n{block}\nreal output:\n{text}"
    );
}

#[test]
fn unit_slips_are_warned_about_at_their_keys() {
    // Degrees in a radian key, g in mm/s^2, a tip radius in mm typed as m, grams as kg.
    let text = modified_example_1(|t| {
        t.replacen("position_deg = 45.0 ", "position = 45.0 ", 1)
            .replace("gravity = [0.0, -9.8]", "gravity = [0.0, -9800.0]")
            .replacen("radius = 0.005 ", "radius = 5.0 ", 1)
            // The size L of the tip test: without it L is the contact length, which a
            // 5 m tip moves with it.
            .replacen("gravity = ", "length = 0.02\ngravity = ", 1)
            .replacen("mass = 0.5 ", "mass = 500.0 ", 1)
    });
    let out = graspstab()
        .args(["check", "-"])
        .write_stdin(text.clone())
        .assert()
        .success()
        .get_output()
        .clone();
    let out = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "finger[1].joint[1].position: finger[1] 'finger-1' joint 1: |q| = 45 rad is more than a full turn (2 pi); degrees? use position_deg",
        "gravity: |g| = 9800 m/s^2 is outside the plausible 0.1-100 m/s^2",
        "finger[1].tip.radius: finger[1] 'finger-1': tip radius 5 m is far from the grasp size",
        "object.mass: 500 kg is heavier than a cube of osmium",
    ] {
        assert!(out.contains(needle), "missing `{needle}` in:\n{out}");
    }
    // eval lists them, with their codes and keys, under `warnings`.
    let eval = graspstab()
        .args(["eval", "-"])
        .write_stdin(text)
        .assert()
        .success()
        .get_output()
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&eval.stdout).unwrap();
    let keys: Vec<(&str, &str)> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| (w["code"].as_str().unwrap(), w["key"].as_str().unwrap()))
        .collect();
    for want in [
        ("gravity_magnitude", "gravity"),
        ("object_mass", "object.mass"),
        ("joint_position_turns", "finger[1].joint[1].position"),
        ("tip_radius_size", "finger[1].tip.radius"),
    ] {
        assert!(keys.contains(&want), "{want:?} not in {keys:?}");
    }
    // The example itself draws none.
    let v = common::json_of(&["eval", example("yamada-example-1.toml").to_str().unwrap()]);
    assert_eq!(v["warnings"], serde_json::json!([]));
}

#[test]
fn friction_on_a_sliding_contact_is_ignored_and_said_so() {
    let text = std::fs::read_to_string(example("yamada-example-1-sliding.toml")).unwrap();
    let text = text.replace(
        "  model = \"sliding\"",
        "  model = \"sliding\"\n  friction = 0.5",
    );
    let out = graspstab()
        .args(["check", "-"])
        .write_stdin(text)
        .assert()
        .success()
        .get_output()
        .clone();
    let out = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.contains("finger[1].contact.friction: finger[1] 'finger-1': friction = 0.5 is ignored: a sliding contact is frictionless"),
        "{out}"
    );
    assert!(
        out.contains("friction              none: a sliding contact is frictionless"),
        "{out}"
    );
    assert!(!out.contains("vs mu"), "{out}");
}

#[test]
fn the_friction_each_rolling_contact_needs_is_printed() {
    let text = check_output(&[example("yamada-example-1.toml").to_str().unwrap()]);
    // 2.45 N over 10 N: below the warning threshold of 1.
    assert!(
        text.contains("friction              needs mu >= 0.245 (|f_y|/(-f_x)); no `friction` given: assumed not to slip (warned above mu = 1)"),
        "{text}"
    );
}
