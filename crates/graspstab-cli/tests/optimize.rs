//! `graspstab optimize`: the JSON keys, the written file evaluates to the optimum, the
//! min-grip modes, and the errors (binding constraint, bad options, bad torque_limit).

mod common;

use std::path::PathBuf;

use common::{example, graspstab, json_of};

fn ex1() -> String {
    example("yamada-example-1.toml")
        .to_string_lossy()
        .into_owned()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("graspstab-cli-optimize-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Example 1 with `torque_limit = LIMIT` on finger-2's first joint.
fn ex1_with_torque_limit(limit: &str) -> PathBuf {
    let text = std::fs::read_to_string(example("yamada-example-1.toml")).unwrap();
    let marker = "position_deg = 135.0";
    assert!(text.contains(marker));
    let text = text.replacen(marker, &format!("{marker}\n  torque_limit = {limit}"), 1);
    let path = temp(&format!("ex1-limit-{limit}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn example_1_is_most_stable_at_the_least_squeeze_and_the_written_file_evaluates_to_it() {
    let out = temp("ex1-optimal.toml");
    let v = json_of(&["optimize", &ex1(), "--write", out.to_str().unwrap()]);
    for key in [
        "forces",
        "margin",
        "length",
        "active",
        "file_margin",
        "solver",
        "analysis",
        "solver_margin",
        "total_normal_force",
        "least_squeeze",
        "f_min",
        "f_max",
    ] {
        assert!(v.get(key).is_some(), "missing `{key}`");
    }
    assert_eq!(v["solver"]["status"], "solved");
    assert!(v["solver"]["iterations"].as_u64().unwrap() > 0);
    let forces = v["forces"].as_array().unwrap();
    assert_eq!(forces.len(), 2);
    // f_min = 1 N by default; gravity m_o g / 2 = 2.45 N on each finger's tangent.
    for (f, fy) in forces.iter().zip([2.45, -2.45]) {
        assert!((f[0].as_f64().unwrap() + 1.0).abs() < 1e-9, "{f}");
        assert!((f[1].as_f64().unwrap() - fy).abs() < 1e-9, "{f}");
    }
    let margin = v["margin"].as_f64().unwrap();
    assert!(margin > 0.0 && v["file_margin"].as_f64().unwrap() < 0.0);
    assert!(v["analysis"]["stable"].as_bool().unwrap());
    assert_eq!(v["active"][0]["code"], "min_force");
    assert_eq!(v["active"][0]["finger"], "finger-1");
    // The written file holds the optimal forces: eval gives the same margin.
    let e = json_of(&["eval", out.to_str().unwrap()]);
    assert_eq!(e["equilibrium"], true);
    assert_eq!(e["scaled_eigenvalues"][0].as_f64().unwrap(), margin);
    assert_eq!(e["fingers"][0]["force"], forces[0]);
}

#[test]
fn min_grip_reports_the_least_squeeze_when_it_has_the_margin() {
    let v = json_of(&["optimize", &ex1(), "--min-grip", "100"]);
    assert_eq!(v["objective"], "min_grip");
    assert_eq!(v["least_squeeze"], true);
    assert!((v["total_normal_force"].as_f64().unwrap() - 2.0).abs() < 1e-9);
    assert!(v["margin"].as_f64().unwrap() >= 100.0);
}

#[test]
fn an_unreachable_torque_limit_is_named() {
    let path = ex1_with_torque_limit("0.001");
    let out = graspstab()
        .args(["optimize", path.to_str().unwrap()])
        .assert()
        .code(1)
        .get_output()
        .clone();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("torque limit of finger-2 joint 1"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn bad_options_and_keys_are_clear_errors() {
    let out = graspstab()
        .args(["optimize", &ex1(), "--fmin", "0"])
        .assert()
        .code(2)
        .get_output()
        .clone();
    assert!(String::from_utf8(out.stderr).unwrap().contains("--fmin"));
    let out = graspstab()
        .args(["optimize", &ex1(), "--fmax", "0.5"])
        .assert()
        .code(2)
        .get_output()
        .clone();
    assert!(String::from_utf8(out.stderr).unwrap().contains("--fmax"));
    let path = ex1_with_torque_limit("-1.0");
    let out = graspstab()
        .args(["optimize", path.to_str().unwrap()])
        .assert()
        .code(1)
        .get_output()
        .clone();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("torque_limit") && err.contains("> 0"), "{err}");
}
