//! Verdicts a user can trust (issue 14, items 1-4 and the report's format tag): zero
//! normal forces and friction in `sweep`, `--length`, the scaled eigenvalues and the
//! why-breakdown in `eval` and `check`.

mod common;

use common::{example, graspstab, json_of, stdout_of};
use predicates::prelude::*;

fn path(name: &str) -> String {
    example(name).to_string_lossy().into_owned()
}

fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn eval_reports_its_format_units_length_scaled_eigenvalues_and_why() {
    let j = json_of(&["eval", &path("yamada-example-1.toml")]);
    assert_eq!(j["report_format"], 1);
    assert_eq!(
        j["units"]["scaled_eigenvalues"]
            .as_str()
            .unwrap()
            .split(' ')
            .next(),
        Some("N/m")
    );
    let l = j["length"].as_f64().unwrap();
    assert!((l - 0.02).abs() < 1e-12);
    let scaled: Vec<f64> = j["scaled_eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    // Independently: the eigenvalues of D H D from the reported H (closed form of a
    // symmetric 3x3 through its characteristic polynomial is overkill; the determinant
    // and trace suffice): det(D H D) = det(H) / L^2, tr(D H D) = H_xx + H_yy + H_zz / L^2.
    let h: Vec<Vec<f64>> = j["stiffness"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        })
        .collect();
    let trace = h[0][0] + h[1][1] + h[2][2] / (l * l);
    assert!((scaled.iter().sum::<f64>() - trace).abs() < 1e-9 * trace.abs());
    let det = h[0][0] * (h[1][1] * h[2][2] - h[1][2] * h[2][1])
        - h[0][1] * (h[1][0] * h[2][2] - h[1][2] * h[2][0])
        + h[0][2] * (h[1][0] * h[2][1] - h[1][1] * h[2][0]);
    let prod: f64 = scaled.iter().product();
    assert!((prod - det / (l * l)).abs() < 1e-9 * prod.abs());
    // The why-breakdown adds up to the margin.
    let why = &j["why"];
    let margin = why["margin"].as_f64().unwrap();
    assert_eq!(margin, scaled[0]);
    let mut sum = why["object_gravity"].as_f64().unwrap();
    for f in why["fingers"].as_array().unwrap() {
        let parts: f64 = [
            "joint_springs",
            "link_gravity",
            "contact_force",
            "contact_curvature",
        ]
        .iter()
        .map(|k| f[*k].as_f64().unwrap())
        .sum();
        assert!((parts - f["total"].as_f64().unwrap()).abs() < 1e-12 * scaled[2]);
        sum += parts;
    }
    assert!((sum - margin).abs() < 1e-9 * scaled[2], "{sum} vs {margin}");
}

#[test]
fn length_option_overrides_and_bad_lengths_are_usage_errors() {
    let j = json_of(&["eval", "--length", "1", &path("yamada-example-2.toml")]);
    assert_eq!(j["length"], 1.0);
    // At L = 1 m the scaled eigenvalues are those of H.
    for i in 0..3 {
        let (s, e) = (
            j["scaled_eigenvalues"][i].as_f64().unwrap(),
            j["eigenvalues"][i].as_f64().unwrap(),
        );
        assert!((s - e).abs() < 1e-12 * 3000.0, "{s} {e}");
    }
    for bad in ["0", "-0.1", "inf", "nan", "x"] {
        graspstab()
            .args([
                "eval",
                &format!("--length={bad}"),
                &path("yamada-example-2.toml"),
            ])
            .assert()
            .code(2);
    }
    for cmd in [
        vec!["check"],
        vec!["sweep", "--vary", "object.mass=0:1:2"],
        vec!["boundary", "--vary", "object.mass=0:1:3"],
    ] {
        let mut args: Vec<&str> = cmd.clone();
        let file = path("yamada-example-2.toml");
        args.extend(["--length", "0.05", &file]);
        let out = stdout_of(&args);
        assert!(!out.is_empty(), "{cmd:?}");
    }
}

#[test]
fn a_grip_sweep_from_zero_says_no_normal_force_and_appends_its_columns() {
    let text = stdout_of(&[
        "sweep",
        &path("yamada-example-2.toml"),
        "--vary",
        "forces.grip=0:10:3",
    ]);
    let (header, rows) = csv_rows(&text);
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    // The margin and the verdict come right after the varied key; the appended columns
    // after `error`.
    assert!(col("scaled_eigenvalue_3") < col("stable"));
    assert!(col("stable") < col("length"));
    assert!(col("length") < col("error"));
    assert!(col("error") < col("finger[1].presses"));
    assert_eq!(header.last().unwrap(), "finger[2].presses"); // no friction in the file
    assert_eq!(rows[0][col("reasons")], "no_normal_force;no_normal_force");
    assert_eq!(rows[0][col("stable")], "false");
    assert_eq!(rows[0][col("finger[1].presses")], "false");
    assert_eq!(rows[1][col("finger[1].presses")], "true");
    assert_eq!(rows[1][col("stable")], "true");
    // Agrees with `eval` of the same point.
    let at_zero = std::fs::read_to_string(example("yamada-example-2.toml"))
        .unwrap()
        .replace("grip = 10.0", "grip = 0.0");
    let out = graspstab()
        .args(["eval", "-"])
        .write_stdin(at_zero)
        .output()
        .unwrap();
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["stable"], false);
    assert_eq!(j["reasons"][0]["code"], "no_normal_force");
    assert_eq!(j["fingers"][0]["presses"], false);
}

#[test]
fn sweep_friction_columns_and_the_cone_in_the_verdict() {
    let text = std::fs::read_to_string(example("yamada-example-2.toml"))
        .unwrap()
        .replace("model = \"rolling\"", "model = \"rolling\"\nfriction = 0.2");
    let out = graspstab()
        .args([
            "sweep",
            "-",
            "--vary",
            "finger[*].contact.friction=0.2:0.3:2",
        ])
        .write_stdin(text)
        .output()
        .unwrap();
    let (header, rows) = csv_rows(&String::from_utf8(out.stdout).unwrap());
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    // |f_y|/(-f_x) = 2.45/10: outside a cone of 0.2, inside one of 0.3.
    assert_eq!(rows[0][col("finger[1].inside_friction_cone")], "false");
    let ratio: f64 = rows[0][col("finger[1].friction_ratio")].parse().unwrap();
    assert!((ratio - 0.245).abs() < 1e-12);
    assert!(rows[0][col("reasons")].contains("outside_friction_cone"));
    assert_eq!(rows[0][col("stable")], "false");
    assert_eq!(rows[1][col("finger[2].inside_friction_cone")], "true");
    assert_eq!(rows[1][col("stable")], "true");
}

#[test]
fn check_prints_the_scaled_eigenvalues_and_why() {
    graspstab()
        .args(["check", &path("yamada-example-1.toml")])
        .assert()
        .success()
        .stdout(predicate::str::contains("scaled eigenvalues (D H D"))
        .stdout(predicate::str::contains("L = 0.02 m"))
        .stdout(predicate::str::contains(
            "why: margin (smallest scaled eigenvalue) -67.58",
        ))
        .stdout(predicate::str::contains(
            "finger 'finger-1': joint springs 150.2",
        ));
}
