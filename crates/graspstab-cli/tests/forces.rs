//! `graspstab forces`: the constant-force analysis (Svinin et al.) of the examples'
//! constant-force files, and its errors.

mod common;

use common::{example, graspstab, json_of, repo_root};
use predicates::prelude::*;

fn constant_force_examples() -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(repo_root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("constant-force-")
        })
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    files.sort();
    files
}

#[test]
fn every_constant_force_example_gives_the_documented_keys() {
    let files = constant_force_examples();
    assert!(files.len() >= 2, "{files:?}");
    for file in &files {
        let v = json_of(&["forces", file]);
        for key in [
            "K",
            "eigenvalues",
            "f_G",
            "f_I",
            "alpha",
            "K_G",
            "K_I",
            "gamma",
            "verdict",
        ] {
            assert!(v.get(key).is_some(), "{file}: no {key}");
        }
        assert!(v["verdict"]["stable"].is_boolean(), "{file}");
    }
}

#[test]
fn the_squeeze_of_example_1_matches_eq_6() {
    // K = Σ ρᵀf = 2 · 0.02 m · (−10 N) = −0.4 N m/rad (eq 6): unstable (the file's header).
    let file = example("constant-force-planar-squeeze.toml");
    let v = json_of(&["forces", "--pretty", file.to_str().unwrap()]);
    assert!((v["K"][0][0].as_f64().unwrap() + 0.4).abs() < 1e-12);
    assert_eq!(v["verdict"]["stable"], false);
    // And from standard input, named <stdin>.
    let out = graspstab()
        .args(["forces", "-"])
        .pipe_stdin(&file)
        .unwrap()
        .output()
        .unwrap();
    let from_stdin: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(from_stdin["file"], "<stdin>");
    assert_eq!(from_stdin["K"], v["K"]);
}

#[test]
fn a_bad_constant_force_file_exits_1_naming_the_key() {
    let text = "format = 1\nmass = -1.0\ngravity = [0.0, -9.8]\n[[contact]]\npoint = [0.02, 0.0]\n\
                [[contact]]\npoint = [-0.02, 0.0]\n[internal]\nalpha = [0.4]\n";
    graspstab()
        .args(["forces", "-"])
        .write_stdin(text)
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::starts_with("<stdin>:2:1: mass: "));
    let typo = "format = 1\n[[contact]]\npoint = [0.0, 0.0]\nforse = [1.0, 0.0]\n";
    graspstab()
        .args(["forces", "-"])
        .write_stdin(typo)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("contact[1].forse"))
        .stderr(predicate::str::contains("did you mean `force`"));
    graspstab()
        .args(["forces", "no/such.toml"])
        .assert()
        .code(1)
        .stderr(predicate::str::starts_with(
            "no/such.toml: cannot read the file",
        ));
}

#[test]
fn a_file_given_to_the_wrong_command_names_the_right_one() {
    // The grasp commands (`eval` as `check`) refuse a constant-force file with the same
    // error, naming `graspstab forces`; `forces` names `graspstab eval` for a grasp file.
    let constant_force = example("constant-force-planar-springs.toml");
    let path = constant_force.to_str().unwrap();
    let check = graspstab().args(["check", path]).output().unwrap();
    assert_eq!(check.status.code(), Some(1));
    assert!(check.stdout.is_empty());
    let stderr = String::from_utf8(check.stderr).unwrap();
    assert!(stderr.contains(":9:1: mass: unknown key"), "{stderr}");
    assert!(stderr.contains("use `graspstab forces`"), "{stderr}");
    for command in ["eval", "eval --pretty"] {
        let mut args: Vec<&str> = command.split(' ').collect();
        args.push(path);
        let eval = graspstab().args(&args).output().unwrap();
        assert_eq!(eval.status.code(), Some(1), "{command}");
        assert!(eval.stdout.is_empty(), "{command}: nothing on stdout");
        assert_eq!(String::from_utf8(eval.stderr).unwrap(), stderr, "{command}");
    }
    let grasp = example("yamada-example-1.toml");
    graspstab()
        .args(["forces", grasp.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("use `graspstab eval`"));
}
