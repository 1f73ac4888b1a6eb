//! `graspstab eval`: one object per file, an array for several, stdin, options.

mod common;

use common::{example, graspstab, json_of};
use predicates::prelude::*;
use serde_json::Value;

fn ex1() -> String {
    example("yamada-example-1.toml")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn one_file_gives_one_object_with_the_keys_of_the_format() {
    let v = json_of(&["eval", &ex1()]);
    let keys = [
        "name",
        "wrench",
        "equilibrium",
        "stiffness",
        "eigenvalues",
        "eigenvectors",
        "stable",
        "fingers",
    ];
    for key in keys {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let finger_keys = [
        "name",
        "contact",
        "force",
        "joint_torques",
        "stability_condition",
        "stable",
        "wrench",
        "stiffness",
    ];
    for f in v["fingers"].as_array().unwrap() {
        for key in finger_keys {
            assert!(f.get(key).is_some(), "finger: missing {key}");
        }
    }
    assert_eq!(v["name"], "yamada2015-example-1");
    assert_eq!(v["terms"], "full");
    assert!(v.get("sensitivity").is_none());
    // The fingers as ideal force sources (Svinin et al.): K = −f · 2 l_o = −0.4 N m/rad.
    let k = v["constant_force"]["stiffness"].as_f64().unwrap();
    assert!((k + 0.4).abs() < 1e-12, "{k}");
}

#[test]
fn an_unstable_grasp_exits_0_and_says_why() {
    // Example 1 at 0.5 kg is an inverted pendulum: unstable in rotation.
    let v = json_of(&["eval", &ex1()]);
    assert_eq!(v["stable"], false);
    assert_eq!(v["reasons"][0]["code"], "non_positive_eigenvalue");
}

#[test]
fn several_files_give_an_array_in_argument_order() {
    let ex2 = example("yamada-example-2.toml")
        .to_string_lossy()
        .into_owned();
    let v = json_of(&["eval", &ex1(), &ex2, &ex1()]);
    let items = v.as_array().expect("an array");
    let names: Vec<&Value> = items.iter().map(|x| &x["name"]).collect();
    assert_eq!(
        names,
        [
            "yamada2015-example-1",
            "yamada2015-example-2",
            "yamada2015-example-1"
        ]
    );
}

#[test]
fn stdin_gives_the_same_result_as_the_file() {
    let from_file = graspstab().args(["eval", &ex1()]).output().unwrap().stdout;
    graspstab()
        .args(["eval", "-"])
        .pipe_stdin(example("yamada-example-1.toml"))
        .unwrap()
        .assert()
        .success()
        .stdout(from_file);
}

#[test]
fn stdin_may_be_mixed_with_files_but_given_once() {
    let ex2 = example("yamada-example-2.toml")
        .to_string_lossy()
        .into_owned();
    let out = graspstab()
        .args(["eval", &ex2, "-"])
        .pipe_stdin(example("yamada-example-1.toml"))
        .unwrap()
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v[1]["name"], "yamada2015-example-1");
    graspstab()
        .args(["eval", "-", "-"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("only once"));
}

#[test]
fn pretty_is_the_same_json_indented() {
    let compact = json_of(&["eval", &ex1()]);
    let out = graspstab()
        .args(["eval", "--pretty", &ex1()])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.lines().count() > 50);
    assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), compact);
}

#[test]
fn sensitivity_adds_the_derivatives() {
    let v = json_of(&["eval", "--sensitivity", &ex1()]);
    let s = &v["sensitivity"];
    assert_eq!(s["fingers"].as_array().unwrap().len(), 2);
    for key in ["d_stiffness_d_object_mass", "d_stiffness_d_link_mass"] {
        assert_eq!(s[key].as_array().unwrap().len(), 3, "{key}");
    }
    // ∂H/∂κ ≤ 0 (Yamada 2015, eqs 28, 36): the diagonal is non-positive.
    let d = &s["fingers"][0]["d_stiffness_d_kappa_o"];
    for i in 0..3 {
        assert!(d[i][i].as_f64().unwrap() <= 1e-12);
    }
}

#[test]
fn structural_terms_drop_force_and_gravity_terms() {
    let full = json_of(&["eval", &ex1()]);
    let structural = json_of(&["eval", "--terms", "structural", &ex1()]);
    assert_eq!(structural["terms"], "structural");
    assert_ne!(full["stiffness"], structural["stiffness"]);
    // Springs in series only: no gravity stiffness, and the rotation is held.
    assert!(structural["eigenvalues"][0].as_f64().unwrap() > 0.0);
    graspstab()
        .args(["eval", "--terms", "structural", "--sensitivity", &ex1()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("full model only"));
}

#[test]
fn usage_errors_exit_2() {
    graspstab()
        .args(["eval"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("<FILE>..."));
    graspstab()
        .args(["eval", "--terms", "half", &ex1()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "invalid value 'half' for '--terms",
        ))
        .stderr(predicate::str::contains(
            "[possible values: full, structural]",
        ));
    graspstab()
        .args(["eval", "--bogus", &ex1()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("unexpected argument '--bogus'"));
    graspstab()
        .args(["frobnicate"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "unrecognized subcommand 'frobnicate'",
        ));
    graspstab()
        .assert()
        .code(2)
        .stderr(predicate::str::contains("Usage: graspstab <COMMAND>"));
}

#[test]
fn every_example_evaluates() {
    let dir = common::repo_root().join("examples");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        // constant-force-*.toml are inputs of `graspstab forces` (tests/forces.rs).
        if name.ends_with(".toml") && !name.starts_with("constant-force-") {
            let v = json_of(&["eval", "--sensitivity", path.to_str().unwrap()]);
            assert!(
                v["eigenvalues"].as_array().unwrap().len() == 3,
                "{}",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 8, "only {n} examples");
}
