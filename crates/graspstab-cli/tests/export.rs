//! `graspstab export mjcf`: the MuJoCo model's springs hold the analysis's joint torques,
//! and what cannot be exported is an error naming the finger and its line.

mod common;

use common::{example, graspstab, json_of, numbers, stdout_of};
use predicates::prelude::*;

/// The value of attribute `attr` of the element whose `name` is `name`.
fn attribute(xml: &str, name: &str, attr: &str) -> f64 {
    let start = xml
        .find(&format!("name=\"{name}\""))
        .unwrap_or_else(|| panic!("{name} not in the model"));
    let element = &xml[start..start + xml[start..].find('>').unwrap()];
    let key = format!(" {attr}=\"");
    let at = element
        .find(&key)
        .unwrap_or_else(|| panic!("{name} has no {attr}"))
        + key.len();
    element[at..at + element[at..].find('"').unwrap()]
        .parse()
        .unwrap()
}

#[test]
fn springs_hold_the_spring_preload_of_the_analysis() {
    // springref = -q_c with q_c = S^-1 tau_s (eq 7) from `graspstab eval`: MuJoCo's spring
    // force -S (q_d - springref) at q_d = 0 is then -tau_s, which balances the torques of the
    // contact force and link gravity, tau_s = J^T w - tau_g (eq 41).
    let ex1 = example("yamada-example-1.toml");
    let path = ex1.to_str().unwrap();
    let xml = stdout_of(&["export", "mjcf", path, "-o", "-"]);
    let report = json_of(&["eval", path]);
    for (k, finger) in report["fingers"].as_array().unwrap().iter().enumerate() {
        let name = finger["name"].as_str().unwrap();
        let preload = numbers(&finger["spring_preload"]);
        let torques = numbers(&finger["joint_torques"]);
        for (l, (q_c, tau)) in preload.iter().zip(&torques).enumerate() {
            let joint = format!("{name}/joint{}", l + 1);
            let s = attribute(&xml, &joint, "stiffness");
            let rest = attribute(&xml, &joint, "springref");
            assert_eq!(rest, -q_c, "finger {k} joint {l}");
            assert!((-s * (0.0 - rest) + tau).abs() <= 1e-15 * tau.abs().max(1.0));
        }
    }
    // the object: three joints in the order x, y, zeta, the hinge about (0, -1, 0)
    let x = xml.find("name=\"object_x\"").unwrap();
    let y = xml.find("name=\"object_y\"").unwrap();
    let z = xml.find("name=\"object_zeta\"").unwrap();
    assert!(x < y && y < z);
    assert!(xml[z..].starts_with(r#"name="object_zeta" type="hinge" pos="0 0 0" axis="0 -1 0""#));
}

#[test]
fn a_full_stiffness_matrix_becomes_tendon_springs() {
    let three = example("three-finger-prismatic.toml");
    let xml = stdout_of(&["export", "mjcf", three.to_str().unwrap(), "-o", "-"]);
    // the thumb's S is full: three tendon springs whose stiffnesses sum to trace S = 6.6
    let trace: f64 = (1..=3)
        .map(|j| attribute(&xml, &format!("thumb/spring{j}"), "stiffness"))
        .sum();
    assert!((trace - 6.6).abs() < 1e-13, "{trace}");
    assert!(!xml.contains("name=\"right/spring1\""));
}

#[test]
fn a_concave_patch_is_an_error_naming_the_finger_and_line() {
    let text = std::fs::read_to_string(example("yamada-example-1.toml"))
        .unwrap()
        .replacen("object_curvature = 100.0", "object_curvature = -50.0", 1);
    graspstab()
        .args(["export", "mjcf", "-", "-o", "-"])
        .write_stdin(text)
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::contains("finger[1]"))
        .stderr(predicate::str::contains("concave"));
}

#[test]
fn forces_out_of_equilibrium_are_an_error() {
    let text = std::fs::read_to_string(example("yamada-example-1.toml"))
        .unwrap()
        .replace("mode = \"balance\"", "mode = \"explicit\"")
        .replace("grip = 10.0", "")
        .replace(
            "object_curvature = 100.0",
            "object_curvature = 100.0\n  force = [-10.0, 0.0]",
        );
    graspstab()
        .args(["export", "mjcf", "-", "-o", "-"])
        .write_stdin(text)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("not in equilibrium"));
}

#[test]
fn help_has_examples() {
    graspstab()
        .args(["export", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("graspstab export mjcf examples/"))
        .stdout(predicate::str::contains("mujoco.viewer"));
}

#[test]
fn bad_option_values_are_wrong_usage_exit_2() {
    // docs/mujoco.md and the README's exit codes: a malformed option is wrong usage (2)
    let ex1 = example("yamada-example-1.toml");
    let path = ex1.to_str().unwrap();
    for (option, value) in [
        ("--damping", "-1"),
        ("--contact-stiffness", "0"),
        ("--timestep", "nan"),
    ] {
        graspstab()
            .args([
                "export",
                "mjcf",
                path,
                "-o",
                "-",
                &format!("{option}={value}"),
            ])
            .assert()
            .code(2)
            .stdout("")
            .stderr(predicate::str::contains(option));
    }
}

#[test]
fn the_concave_spline_exports_with_its_outline() {
    // the dent's patch is its tangent plane, named in a comment; the outline is meshes
    let spline = example("shape-concave-spline.toml");
    let xml = stdout_of(&["export", "mjcf", spline.to_str().unwrap(), "-o", "-"]);
    assert!(xml.contains("finger 'finger-1': the outline is concave at the contact"));
    assert!(xml.contains(r#"<geom name="object/outline-2" type="mesh""#));
    // the pair (not the site of the same name) starts at its equilibrium depth
    let pair = &xml[xml.find("<pair ").expect("a contact pair")..];
    assert!(attribute(pair, "finger-1/contact", "margin") > 0.0);
}
