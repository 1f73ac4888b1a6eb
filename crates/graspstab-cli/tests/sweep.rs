//! `graspstab sweep`: grids, CSV and JSON output, failed points.

mod common;

use common::{example, graspstab, stdout_of};
use predicates::prelude::*;
use serde_json::Value;

fn ex1() -> String {
    example("yamada-example-1.toml")
        .to_string_lossy()
        .into_owned()
}

fn sweep_stdout(args: &[&str]) -> String {
    stdout_of(&[&["sweep"], args].concat())
}

fn csv_rows(text: &str) -> (csv::StringRecord, Vec<csv::StringRecord>) {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let rows = reader.records().map(|r| r.unwrap()).collect();
    (header, rows)
}

#[test]
fn csv_has_one_row_per_value_and_the_documented_columns() {
    let text = sweep_stdout(&[&ex1(), "--vary", "object.mass=0:1:11"]);
    let (header, rows) = csv_rows(&text);
    assert_eq!(rows.len(), 11);
    let columns: Vec<&str> = header.iter().collect();
    for c in [
        "object.mass",
        "stable",
        "equilibrium",
        "reasons",
        "eigenvalue_1",
        "eigenvalue_3",
        "finger[1].force_x",
        "finger[2].force_y",
        "finger[1].joint_torque_3",
        "finger[2].condition_1",
        "finger[2].stable",
        "error",
    ] {
        assert!(columns.contains(&c), "no column {c} in {columns:?}");
    }
    // The varied key, then the margin and the verdict.
    assert_eq!(
        columns[..7],
        [
            "object.mass",
            "scaled_eigenvalue_1",
            "scaled_eigenvalue_2",
            "scaled_eigenvalue_3",
            "stable",
            "reasons",
            "equilibrium"
        ]
    );
    let col = |name: &str| columns.iter().position(|c| *c == name).unwrap();
    let mass: Vec<f64> = rows
        .iter()
        .map(|r| r[col("object.mass")].parse().unwrap())
        .collect();
    assert_eq!(mass[0], 0.0);
    assert_eq!(mass[10], 1.0);
    // Balance mode: f_y = m_o g / 2 at each point (Section 4.1).
    for (r, m) in rows.iter().zip(&mass) {
        let fy: f64 = r[col("finger[1].force_y")].parse().unwrap();
        assert!((fy - m * 9.8 / 2.0).abs() < 1e-12, "{fy} at {m}");
        assert_eq!(&r[col("equilibrium")], "true");
        assert_eq!(&r[col("error")], "");
    }
    // Section 4.1 / theory notes: the rotational eigenvalue is positive only at m_o = 0
    // in this range, and the eigenvalues decrease with m_o.
    let lambda1: Vec<f64> = rows
        .iter()
        .map(|r| r[col("eigenvalue_1")].parse().unwrap())
        .collect();
    assert!(lambda1[0] > 0.0 && lambda1[1] < 0.0);
    assert!(lambda1.windows(2).all(|w| w[1] < w[0]));
    assert_eq!(&rows[0][col("stable")], "true");
    assert_eq!(&rows[5][col("reasons")], "non_positive_eigenvalue");
}

#[test]
fn several_vary_make_the_cartesian_product_last_fastest() {
    let text = sweep_stdout(&[
        &ex1(),
        "--vary",
        "object.mass=0:1:3",
        "--vary",
        "finger[*].joint[*].mass=0:0.08:5",
        "--vary",
        "forces.grip=5:10:2",
    ]);
    let (header, rows) = csv_rows(&text);
    assert_eq!(rows.len(), 3 * 5 * 2);
    assert_eq!(&header[0], "object.mass");
    assert_eq!(&header[1], "finger[*].joint[*].mass");
    assert_eq!(&header[2], "forces.grip");
    assert_eq!((&rows[0][0], &rows[0][1], &rows[0][2]), ("0", "0", "5"));
    assert_eq!((&rows[1][0], &rows[1][1], &rows[1][2]), ("0", "0", "10"));
    assert_eq!((&rows[2][0], &rows[2][1], &rows[2][2]), ("0", "0.02", "5"));
    assert_eq!(
        (&rows[29][0], &rows[29][1], &rows[29][2]),
        ("1", "0.08", "10")
    );
}

#[test]
fn a_row_equals_eval_of_the_file_with_that_value() {
    // The sweep point m_o = 0.5 is the file itself.
    let text = sweep_stdout(&[&ex1(), "--vary", "object.mass=0:1:3", "--format", "json"]);
    let sweep: Value = serde_json::from_str(&text).unwrap();
    let row = &sweep["rows"][1];
    assert_eq!(row["parameters"]["object.mass"], 0.5);
    let eval = common::json_of(&["eval", &ex1()]);
    assert_eq!(row["eigenvalues"], eval["eigenvalues"]);
    assert_eq!(row["stable"], eval["stable"]);
    assert_eq!(
        row["fingers"][1]["joint_torques"],
        eval["fingers"][1]["joint_torques"]
    );
}

#[test]
fn json_is_one_object_with_one_row_per_point() {
    let text = sweep_stdout(&[
        &ex1(),
        "--vary",
        "object.mass=0:1:4",
        "--vary",
        "finger[1].joint[2].position=0.7:0.8:3",
        "--format",
        "json",
    ]);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["parameters"],
        serde_json::json!(["object.mass", "finger[1].joint[2].position"])
    );
    assert_eq!(v["fingers"], serde_json::json!(["finger-1", "finger-2"]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 12);
    for row in rows {
        assert_eq!(row["eigenvalues"].as_array().unwrap().len(), 3);
        assert_eq!(
            row["fingers"][0]["joint_torques"].as_array().unwrap().len(),
            3
        );
        assert!(row["error"].is_null());
    }
    // Parameters in --vary order.
    let first = rows[0]["parameters"].as_object().unwrap();
    assert_eq!(first.len(), 2);
}

#[test]
fn invalid_points_give_error_rows_and_the_sweep_goes_on() {
    // κ_o ≤ −κ_f = −200 1/m is invalid (κ_o + κ_f ≤ 0); the other points are analysed.
    let text = sweep_stdout(&[
        &ex1(),
        "--vary",
        "finger[1].contact.object_curvature=-300:100:5",
    ]);
    let (header, rows) = csv_rows(&text);
    let error = header.iter().position(|c| c == "error").unwrap();
    assert_eq!(rows.len(), 5);
    let failed: Vec<bool> = rows.iter().map(|r| !r[error].is_empty()).collect();
    assert_eq!(failed, [true, true, false, false, false]);
    assert!(rows[0][error].contains("finger[1]"), "{}", &rows[0][error]);
    assert!(
        rows[0][error].contains("must be > 0"),
        "{}",
        &rows[0][error]
    );
    assert_eq!(
        &rows[0][header.iter().position(|c| c == "eigenvalue_1").unwrap()],
        ""
    );
}

#[test]
fn a_sweep_where_every_point_fails_exits_1() {
    graspstab()
        .args([
            "sweep",
            &ex1(),
            "--vary",
            "finger[1].contact.object_curvature=-400:-300:3",
        ])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "at every one of the 3 grid points",
        ))
        .stderr(predicate::str::contains("finger[1]"));
}

#[test]
fn unknown_keys_exit_1_with_a_suggestion() {
    graspstab()
        .args(["sweep", &ex1(), "--vary", "object.mas=0:1:3"])
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::contains("object.mas"))
        .stderr(predicate::str::contains("did you mean"));
}

#[test]
fn malformed_vary_exits_2() {
    for (bad, reason) in [
        ("object.mass", "is not KEY=FROM:TO:STEPS (no '=')"),
        ("object.mass=0:1", "'0:1' is not FROM:TO:STEPS"),
        ("object.mass=0:1:0", "STEPS must be at least 1"),
        ("object.mass=a:1:2", "FROM 'a' is not a number"),
        ("object.mass=0:1:1", "one step cannot span 0..1"),
    ] {
        graspstab()
            .args(["sweep", &ex1(), "--vary", bad])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(format!("invalid value '{bad}'")))
            .stderr(predicate::str::contains(reason));
    }
    graspstab()
        .args(["sweep", &ex1()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--vary <KEY=FROM:TO:STEPS>"));
    graspstab()
        .args([
            "sweep",
            &ex1(),
            "--vary",
            "object.mass=0:1:2",
            "--vary",
            "object.mass=0:1:3",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("twice"));
}

#[test]
fn no_progress_bar_when_stderr_is_not_a_terminal() {
    let out = graspstab()
        .args(["sweep", &ex1(), "--vary", "object.mass=0:1:20000"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        csv_rows(&String::from_utf8(out.stdout).unwrap()).1.len(),
        20000
    );
}

#[test]
fn structural_terms_change_the_eigenvalues_not_the_forces() {
    let full = sweep_stdout(&[&ex1(), "--vary", "object.mass=0:1:3", "--format", "json"]);
    let structural = sweep_stdout(&[
        &ex1(),
        "--vary",
        "object.mass=0:1:3",
        "--format",
        "json",
        "--terms",
        "structural",
    ]);
    let (full, structural): (Value, Value) = (
        serde_json::from_str(&full).unwrap(),
        serde_json::from_str(&structural).unwrap(),
    );
    assert_eq!(structural["terms"], "structural");
    for i in 0..3 {
        let (f, s) = (&full["rows"][i], &structural["rows"][i]);
        assert_eq!(f["fingers"][0]["force"], s["fingers"][0]["force"]);
        assert_ne!(f["eigenvalues"], s["eigenvalues"]);
    }
    // Springs in series do not depend on the object mass.
    assert_eq!(
        structural["rows"][0]["eigenvalues"],
        structural["rows"][2]["eigenvalues"]
    );
}

#[test]
fn a_closed_pipe_ends_the_sweep_quietly() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("graspstab"))
        .args(["sweep", &ex1(), "--vary", "object.mass=0:1:200000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("object.mass,"));
    // The reader is gone (like `| head -1`): no panic, no error message, exit 0.
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn keys_of_a_grid_point_are_checked_together_not_one_by_one() {
    // κ_o = -300 1/m is invalid with the file's fingertip (κ_f = 200 1/m) but valid with a
    // 2 mm tip (κ_f = 500 1/m): the point is valid, its first key alone is not.
    let text = sweep_stdout(&[
        &ex1(),
        "--vary",
        "finger[*].contact.object_curvature=-300:-300:1",
        "--vary",
        "finger[*].tip.radius=0.002:0.002:1",
    ]);
    let (header, rows) = csv_rows(&text);
    assert_eq!(rows.len(), 1);
    let error = header
        .iter()
        .position(|c| c == "error")
        .expect("an error column");
    assert!(
        rows[0][error].is_empty(),
        "the point failed: {:?}",
        &rows[0]
    );
}

#[test]
fn rows_come_in_grid_order_whatever_the_thread_count() {
    // 75 × 70 = 5 250 points: more than one block of rows, many chunks, and failed points
    // (negative masses) among them.
    let args = [
        "sweep",
        &ex1(),
        "--vary",
        "object.mass=-0.02:0.05:75",
        "--vary",
        "finger[1].joint[1].position=1.0:1.2:70",
        "--format",
        "json",
    ];
    let run = |threads: &str| {
        let out = graspstab()
            .env("RAYON_NUM_THREADS", threads)
            .args(args)
            .output()
            .unwrap();
        assert!(out.status.success());
        out.stdout
    };
    let serial = run("1");
    assert_eq!(serial, run("3"), "the rows depend on the thread count");
    let json: Value = serde_json::from_slice(&serial).unwrap();
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 75 * 70);
    for (i, row) in rows.iter().enumerate() {
        let mass = -0.02 + 0.07 * (i / 70) as f64 / 74.0;
        let got = row["parameters"]["object.mass"].as_f64().unwrap();
        assert!(
            (got - mass).abs() < 1e-12,
            "row {i}: mass {got}, expected {mass}"
        );
        assert_eq!(row["error"].is_null(), got >= 0.0, "row {i}");
    }
}
