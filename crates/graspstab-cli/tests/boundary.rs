//! `graspstab boundary`: stability boundaries of the examples as JSON, and its errors.

mod common;

use common::{example, graspstab, json_of};
use predicates::prelude::*;
use serde_json::Value;

/// `graspstab boundary examples/NAME --vary VARY` as JSON.
fn boundary_json(name: &str, vary: &str) -> Value {
    let file = example(name);
    json_of(&["boundary", file.to_str().unwrap(), "--vary", vary])
}

#[test]
fn example_3_turns_unstable_near_0_93_kg() {
    let v = boundary_json("yamada-example-3.toml", "object.mass=0:2:65");
    assert_eq!(v["key"], "object.mass");
    assert_eq!(
        (v["lower"].as_f64(), v["upper"].as_f64()),
        (Some(0.0), Some(2.0))
    );
    assert_eq!(
        (v["at_lower"].as_str(), v["at_upper"].as_str()),
        (Some("stable"), Some("unstable"))
    );
    let edges = v["boundaries"].as_array().unwrap();
    assert_eq!(edges.len(), 1);
    let edge = &edges[0];
    let value = edge["value"].as_f64().unwrap();
    assert!((value - 0.93).abs() < 0.01, "{value}");
    let (below, above) = (&edge["below"], &edge["above"]);
    assert_eq!(below["state"], "stable");
    assert_eq!(below["reasons"].as_array().unwrap().len(), 0);
    assert_eq!(above["state"], "unstable");
    // Bisected to the threshold: the unstable side's margin is at most tau * max (positive
    // but below it, or <= 0).
    let code = above["reasons"][0]["code"].as_str().unwrap();
    assert!(
        ["non_positive_eigenvalue", "eigenvalue_below_tolerance"].contains(&code),
        "{code}"
    );
    assert_eq!(below["scaled_eigenvalues"].as_array().unwrap().len(), 3);
    let width = above["value"].as_f64().unwrap() - below["value"].as_f64().unwrap();
    assert!(width > 0.0 && width <= 2.0 * 1.01e-12, "{width}");
    assert_eq!(below["eigenvalues"].as_array().unwrap().len(), 3);
    assert!(v["evaluations"].as_u64().unwrap() > 65);
}

#[test]
fn the_keys_come_in_a_readable_order() {
    let file = example("yamada-example-1.toml");
    let out = common::stdout_of(&[
        "boundary",
        file.to_str().unwrap(),
        "--vary",
        "object.mass=0:0.01:9",
    ]);
    let at = |k: &str| out.find(&format!("\"{k}\"")).unwrap();
    assert!(
        at("file") < at("key") && at("key") < at("at_lower") && at("at_lower") < at("boundaries")
    );
    assert!(
        at("boundaries") < at("below")
            && at("below") < at("above")
            && at("above") < at("evaluations")
    );
}

#[test]
fn no_change_is_an_empty_list_and_exit_0() {
    let v = boundary_json("yamada-example-2.toml", "object.mass=0:1:9");
    assert_eq!(v["boundaries"].as_array().unwrap().len(), 0);
    assert_eq!(v["at_lower"], "stable");
}

#[test]
fn a_grasp_from_stdin_and_an_invalid_range() {
    let file = example("yamada-example-1.toml");
    let out = graspstab()
        .args([
            "boundary",
            "-",
            "--vary",
            "object.mass=-0.01:0.001:5",
            "--pretty",
        ])
        .pipe_stdin(&file)
        .unwrap()
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["file"], "<stdin>");
    assert_eq!(v["at_lower"], "invalid");
    let edge = &v["boundaries"][0];
    assert_eq!(edge["below"]["state"], "invalid");
    assert!(edge["below"]["eigenvalues"].is_null());
    assert!(edge["below"]["reasons"][0]["message"]
        .as_str()
        .unwrap()
        .contains("object mass must be >= 0"));
    assert!(edge["value"].as_f64().unwrap().abs() < 1e-13);
}

#[test]
fn bad_arguments_exit_2_and_bad_keys_exit_1_naming_the_key() {
    let file = example("yamada-example-1.toml");
    let path = file.to_str().unwrap();
    for (vary, reason) in [
        ("object.mass=0:1:1", "SAMPLES must be at least 2"),
        ("object.mass=1:1:5", "FROM and TO must differ"),
        ("object.mass=0:1", "'0:1' is not FROM:TO:STEPS"),
        (
            "object.mass=0:1:1000001",
            "the samples must be from 2 to 1000000",
        ),
        (
            "object.mass=-1e308:1e308:5",
            "[-1e308, 1e308] is too wide: its width is not a finite number",
        ),
    ] {
        graspstab()
            .args(["boundary", path, "--vary", vary])
            .assert()
            .code(2)
            .stdout("")
            .stderr(predicate::str::contains(reason));
    }
    graspstab()
        .args([
            "boundary",
            path,
            "--vary",
            "object.mass=0:1:5",
            "--tolerance",
            "0",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "the tolerance must be in (0, 1), got 0",
        ));
    graspstab()
        .args(["boundary", path, "--vary", "object.mas=0:1:5"])
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::contains("object.mas"))
        .stderr(predicate::str::contains("did you mean `mass`"));
}
