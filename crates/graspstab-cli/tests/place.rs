//! Placed fingers on the command line: `graspstab place FILE -o OUT.toml` writes the explicit
//! file, which evaluates like FILE (also without its shape); `eval` reports each placed
//! finger's `placement`; `check` lists each contact's outline position; `sweep` of
//! `place.at.angle` equals evaluating each value alone, and of a placed finger's joint
//! position is refused naming what to vary; `place --help` has an example.

mod common;

use std::path::PathBuf;

use common::{example, graspstab, json_of, stdout_of};
use predicates::prelude::*;
use serde_json::Value;

fn arg(p: &std::path::Path) -> String {
    p.to_string_lossy().into_owned()
}

/// A file in a fresh temporary directory of this test process.
fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("graspstab-cli-place-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The eval report without the `placement` keys of its fingers.
fn without_placement(mut v: Value) -> Value {
    for f in v["fingers"].as_array_mut().unwrap() {
        f.as_object_mut().unwrap().remove("placement");
    }
    v
}

/// The text without its `[object.shape]` table (up to the next blank line).
fn without_shape(text: &str) -> String {
    let start = text.find("  [object.shape]").expect("a shape table");
    let end = start + text[start..].find("\n\n").expect("the end of the table");
    format!("{}{}", &text[..start], &text[end + 2..])
}

#[test]
fn place_writes_the_explicit_file_that_evaluates_like_the_file() {
    for name in [
        "yamada-example-1-stadium.toml",
        "yamada-example-2-stadium.toml",
        "three-finger-ellipse.toml",
        "shape-concave-spline.toml",
    ] {
        let file = arg(&example(name));
        let out = temp_path(name);
        graspstab()
            .args(["place", &file, "-o", &arg(&out)])
            .assert()
            .success()
            .stdout(predicate::str::is_empty());
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(!text.contains("[finger.place]"), "{name}");
        assert!(text.contains("object_curvature = "), "{name}");
        let original = json_of(&["eval", &file]);
        assert!(original["fingers"][0]["placement"].is_object(), "{name}");
        let explicit = json_of(&["eval", &arg(&out)]);
        assert!(explicit["fingers"][0].get("placement").is_none(), "{name}");
        assert_eq!(explicit, without_placement(original.clone()), "{name}");
        // Without the shape: the same numbers.
        let shapeless = temp_path(&format!("shapeless-{name}"));
        std::fs::write(&shapeless, without_shape(&text)).unwrap();
        let bare = json_of(&["eval", &arg(&shapeless)]);
        assert_eq!(
            bare,
            without_placement(original),
            "{name} without its shape"
        );
    }
    // To standard output with `-o -`.
    let text = stdout_of(&[
        "place",
        &arg(&example("yamada-example-1-stadium.toml")),
        "-o",
        "-",
    ]);
    assert!(
        text.starts_with("# grasp file written by graspstab"),
        "{text}"
    );
}

#[test]
fn eval_reports_each_placed_fingers_placement() {
    let v = json_of(&["eval", &arg(&example("yamada-example-1-stadium.toml"))]);
    for (k, (q, theta, x)) in [
        ([45.0, 45.0, 45.0], 45.0, 0.02),
        ([135.0, -45.0, -45.0], -45.0, -0.02),
    ]
    .into_iter()
    .enumerate()
    {
        let p = &v["fingers"][k]["placement"];
        let got: Vec<f64> = p["joint_positions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap().to_degrees())
            .collect();
        for (g, w) in got.iter().zip(q) {
            assert!((g - w).abs() < 1e-10, "finger {k}: {got:?}");
        }
        assert!((p["tip_angle"].as_f64().unwrap().to_degrees() - theta).abs() < 1e-10);
        assert!((p["contact_point"][0].as_f64().unwrap() - x).abs() < 1e-15);
        assert!((p["object_curvature"].as_f64().unwrap() - 100.0).abs() < 1e-9);
        assert!(p["residual"].as_f64().unwrap() <= 1e-12);
        let s = p["s"].as_f64().unwrap();
        assert!((s - 0.5 * k as f64).abs() < 1e-12, "{s}");
    }
    // A file without placements has no such key.
    let plain = json_of(&["eval", &arg(&example("yamada-example-1.toml"))]);
    assert!(plain["fingers"][0].get("placement").is_none());
}

#[test]
fn check_lists_each_contacts_outline_position_and_curvature() {
    let text = stdout_of(&["check", &arg(&example("yamada-example-1-stadium.toml"))]);
    assert!(
        text.contains("on the outline        s = 0, angle 0 deg, point [0.02, 0] m (object frame), kappa_o = 100 1/m"),
        "{text}"
    );
    assert!(
        text.contains("s = 0.5, angle 180 deg, point [-0.02, 0] m"),
        "{text}"
    );
    assert!(
        text.contains("placed                at angle 0 deg, tip angle 45 deg (given)"),
        "{text}"
    );
    // A finger touching the outline without placement is listed too.
    let text = stdout_of(&["check", &arg(&example("shape-rounded-polygon.toml"))]);
    assert!(text.contains("kappa_o = 0 1/m"), "{text}");
}

#[test]
fn sweep_of_place_at_angle_equals_evaluating_each_value_alone() {
    let file = arg(&example("yamada-example-1-stadium.toml"));
    let sweep = json_of(&[
        "sweep",
        &file,
        "--vary",
        "finger[1].place.at.angle_deg=-20:0:3",
        "--format",
        "json",
    ]);
    let rows = sweep["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let text = std::fs::read_to_string(example("yamada-example-1-stadium.toml")).unwrap();
    for (row, deg) in rows.iter().zip([-20.0, -10.0, 0.0]) {
        let alone = temp_path(&format!("at-{deg}.toml"));
        std::fs::write(
            &alone,
            text.replacen(
                "at = { angle_deg = 0.0 }",
                &format!("at = {{ angle_deg = {deg:?} }}"),
                1,
            ),
        )
        .unwrap();
        let v = json_of(&["eval", &arg(&alone)]);
        assert_eq!(row["eigenvalues"], v["eigenvalues"], "{deg}");
        assert_eq!(row["scaled_eigenvalues"], v["scaled_eigenvalues"], "{deg}");
        assert_eq!(row["stable"], v["stable"], "{deg}");
    }
}

#[test]
fn sweeping_a_placed_fingers_joint_position_is_refused_naming_what_to_vary() {
    let file = arg(&example("yamada-example-1-stadium.toml"));
    for command in ["sweep", "boundary"] {
        graspstab()
            .args([
                command,
                &file,
                "--vary",
                "finger[1].joint[1].position=0:1:5",
            ])
            .assert()
            .code(1)
            .stderr(predicate::str::contains("finger[1].joint[1].position"))
            .stderr(predicate::str::contains("results of the placement"))
            .stderr(predicate::str::contains("finger[1].place.at.angle"));
    }
}

#[test]
fn place_has_help_with_an_example_and_reports_bad_placements() {
    graspstab()
        .args(["place", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("Examples:"))
        .stdout(predicate::str::contains("graspstab place "))
        .stdout(predicate::str::contains("Usage: graspstab place"));
    graspstab()
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("place"))
        .stdout(predicate::str::contains("Solve the placed fingers"));
    let text = std::fs::read_to_string(example("yamada-example-1-stadium.toml")).unwrap();
    let far = temp_path("far.toml");
    std::fs::write(
        &far,
        text.replacen("y = 0.07242640687119285", "y = 0.17242640687119285", 1),
    )
    .unwrap();
    let out = temp_path("never.toml");
    graspstab()
        .args(["place", &arg(&far), "-o", &arg(&out)])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "finger[1].place: finger 'finger-1' cannot reach its placement",
        ));
    assert!(!out.exists());
}
