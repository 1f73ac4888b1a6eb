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
    // --mu inf: the paper's rolling contacts, no friction cone (the default mu = 0.5 is
    // tested below).
    let v = json_of(&[
        "optimize",
        &ex1(),
        "--mu",
        "inf",
        "--write",
        out.to_str().unwrap(),
    ]);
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
    let v = json_of(&["optimize", &ex1(), "--mu", "inf", "--min-grip", "100"]);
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

#[test]
fn the_default_mu_keeps_the_forces_inside_the_cones_and_is_printed_as_assumed() {
    let out = graspstab()
        .args(["optimize", &ex1()])
        .assert()
        .success()
        .get_output()
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mu = v["friction"]["mu"].as_f64().unwrap();
    assert_eq!(mu, 0.5);
    for f in v["friction"]["fingers"].as_array().unwrap() {
        assert_eq!(f["from"], "assumed");
        assert_eq!(f["mu"], 0.5);
    }
    for f in v["forces"].as_array().unwrap() {
        let (fx, fy) = (f[0].as_f64().unwrap(), f[1].as_f64().unwrap());
        assert!(fy.abs() <= mu * fx.abs() + 1e-9, "{f} outside the cone");
        // The weight 4.9 N inside cones of 0.5 needs 4.9 N of squeeze per finger.
        assert!((fx + 4.9).abs() < 1e-9, "{f}");
    }
    // Every finger on its cone edge: the bounds decide, in the JSON and on stderr.
    let binding = v["binding"].as_array().unwrap();
    assert_eq!(binding.len(), 2);
    assert_eq!(binding[0]["finger"], "finger-1");
    assert_eq!(binding[0]["bound"], "friction_cone");
    let note = v["bounds_decide"].as_str().unwrap();
    assert!(note.contains("edge of its friction cone"), "{note}");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains(
            "assumed mu = 0.5 at the rolling contacts without `friction` (finger-1, finger-2)"
        ),
        "{err}"
    );
    assert!(err.contains(note), "{err}");
    // Without cones every finger sits at f_min: said in words.
    let v = json_of(&["optimize", &ex1(), "--mu", "inf"]);
    assert_eq!(v["friction"]["mu"], serde_json::Value::Null);
    assert_eq!(v["binding"][1]["bound"], "min_force");
    let note = v["bounds_decide"].as_str().unwrap();
    assert!(
        note.contains("the margin rises as the squeeze falls, so your f_min decides"),
        "{note}"
    );
    // Three fingers with friction 0.8 in the file: two on their cones, the thumb at f_min;
    // every finger on a bound, each named.
    let v = json_of(&[
        "optimize",
        &example("three-finger-prismatic.toml").to_string_lossy(),
    ]);
    let note = v["bounds_decide"].as_str().unwrap();
    assert!(note.contains("every finger sits on a bound"), "{note}");
    assert!(note.contains("thumb at f_min"), "{note}");
    assert_eq!(v["friction"]["fingers"][0]["from"], "file");
    // A bad mu is a usage error naming --mu.
    let out = graspstab()
        .args(["optimize", &ex1(), "--mu=-1"])
        .assert()
        .code(2)
        .get_output()
        .clone();
    assert!(String::from_utf8(out.stderr).unwrap().contains("--mu"));
}

#[test]
fn a_mass_in_grams_is_infeasible_inside_the_cones_with_the_reason() {
    let text = std::fs::read_to_string(example("yamada-example-1.toml")).unwrap();
    let text = text.replacen("mass = 0.5 ", "mass = 500.0 ", 1);
    let path = temp("ex1-500kg.toml");
    std::fs::write(&path, text).unwrap();
    let out = graspstab()
        .args(["optimize", path.to_str().unwrap()])
        .assert()
        .code(1)
        .get_output()
        .clone();
    let err = String::from_utf8(out.stderr).unwrap();
    for needle in [
        "no feasible contact forces: no forces inside the friction cones",
        "finger-1 mu = 0.5 (assumed)",
        "the weight 4.9000e3 N (object.mass = 500 kg)",
        "needs a normal force of 4.9000e3 N, above f_max = 100 N",
    ] {
        assert!(err.contains(needle), "missing `{needle}` in {err}");
    }
    // And check says why before anything is optimised: the mass and the friction needed.
    let out = graspstab()
        .args(["check", path.to_str().unwrap()])
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("object.mass: 500 kg is heavier than a cube of osmium"),
        "{text}"
    );
    assert!(
        text.contains("finger[1] 'finger-1' needs mu >= 245.0000"),
        "{text}"
    );
}

#[test]
fn check_of_an_optimised_file_without_cones_names_the_friction_it_needs() {
    let out = temp("ex1-free.toml");
    json_of(&[
        "optimize",
        &ex1(),
        "--mu",
        "inf",
        "--write",
        out.to_str().unwrap(),
    ]);
    let text = String::from_utf8(
        graspstab()
            .args(["check", out.to_str().unwrap()])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone(),
    )
    .unwrap();
    assert!(
        text.contains("needs mu >= 2.45 (|f_y|/(-f_x)); no `friction` given"),
        "{text}"
    );
    for k in ["finger[1] 'finger-1'", "finger[2] 'finger-2'"] {
        let needle = format!("{k} needs mu >= 2.4500");
        assert!(text.contains(&needle), "missing `{needle}` in {text}");
    }
    assert!(text.contains("finger[1].contact.friction"), "{text}");
    assert!(!text.contains("warnings: none"), "{text}");
    // eval lists the same warning in its JSON.
    let v = json_of(&["eval", out.to_str().unwrap()]);
    let w = &v["warnings"][0];
    assert_eq!(w["code"], "required_friction");
    assert_eq!(w["key"], "finger[1].contact.friction");
    assert!((v["fingers"][0]["required_friction"].as_f64().unwrap() - 2.45).abs() < 1e-9);
}
