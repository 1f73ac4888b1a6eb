//! `--help` of the program and of every command: a description, the options, examples.

mod common;

use common::graspstab;
use predicates::prelude::*;

#[test]
fn every_command_has_help_with_examples() {
    for (command, about) in [
        ("eval", "print the results as JSON"),
        ("check", "Validate a grasp file"),
        ("sweep", "Vary file parameters over a grid"),
        ("boundary", "Find where the grasp turns unstable"),
        (
            "verify",
            "Compare the closed forms with the exact-energy verifier",
        ),
        ("forces", "Constant-force rotational stability"),
        ("draw", "Draw a grasp file as a picture (SVG, PNG or PDF)"),
    ] {
        graspstab()
            .args([command, "--help"])
            .assert()
            .success()
            .stdout(predicate::str::contains("Examples:"))
            .stdout(predicate::str::contains(format!("graspstab {command} ")))
            .stdout(predicate::str::contains("Usage: graspstab"));
        graspstab()
            .arg("--help")
            .assert()
            .success()
            .stdout(predicate::str::contains(command))
            .stdout(predicate::str::contains(about));
    }
}

#[test]
fn help_explains_exit_codes_and_version_works() {
    graspstab()
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("Exit codes: 0 success"));
    graspstab()
        .arg("--version")
        .assert()
        .success()
        .stdout(predicate::str::starts_with("graspstab "));
}

#[test]
fn draw_help_names_every_picture_format() {
    graspstab()
        .args(["draw", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("as a picture (SVG, PNG or PDF"))
        .stdout(predicate::str::contains("SVG picture").not());
}
