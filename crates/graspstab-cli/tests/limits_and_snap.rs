//! Values set by a sweep or a boundary search are checked as the file reader checks them;
//! joint `limits` (`limits_deg`): read and refused as the format says, warned about by
//! `check`, honoured by the placement (`place`) and by `plan` (reasons `joint_limit` and
//! `torque`); measured postures on a shape snapped onto it with `snap = true`.

mod common;

use common::{example, graspstab};
use serde_json::Value;

/// A temporary file holding `text`, in a directory of its own for this test.
fn temp_file(test: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("graspstab-limits-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("grasp.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `text` with `lines` inserted after the `n`-th (1-based) line that starts with `marker`
/// (after indentation).
fn insert_after(text: &str, marker: &str, n: usize, lines: &str) -> String {
    let mut seen = 0;
    let mut out = String::new();
    for line in text.lines() {
        out.push_str(line);
        out.push('\n');
        if line.trim_start().starts_with(marker) {
            seen += 1;
            if seen == n {
                out.push_str(lines);
                out.push('\n');
            }
        }
    }
    assert!(seen >= n, "no {n}-th `{marker}`");
    out
}

/// `graspstab ARGS`, expected to fail: its stderr.
fn error_of(args: &[&str]) -> String {
    let out = graspstab().args(args).output().unwrap();
    assert!(!out.status.success(), "graspstab {args:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn read(name: &str) -> String {
    std::fs::read_to_string(example(name)).unwrap()
}

#[test]
fn a_sweep_refuses_a_negative_grip_at_its_row_as_the_file_does() {
    let out = graspstab()
        .args(["sweep", example("yamada-example-1.toml").to_str().unwrap()])
        .args(["--vary", "forces.grip=-5:5:3", "--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let json: Value = serde_json::from_str(&text).unwrap();
    let rows = json["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 3);
    let first = rows[0].to_string();
    assert!(
        first.contains("the grip must be >= 0 N (got -5)"),
        "{first}"
    );
    assert!(
        rows[1]["error"].is_null() && rows[2]["error"].is_null(),
        "{text}"
    );
    // The file says the same.
    let file = temp_file(
        "grip",
        &read("yamada-example-1.toml").replacen("grip = 10.0", "grip = -5.0", 1),
    );
    let err = error_of(&["eval", file.to_str().unwrap()]);
    assert!(
        err.contains("forces.grip: the grip must be >= 0 N (got -5)"),
        "{err}"
    );
}

#[test]
fn a_boundary_search_finds_the_edge_of_the_valid_grips() {
    let out = graspstab()
        .args([
            "boundary",
            example("yamada-example-1.toml").to_str().unwrap(),
        ])
        .args(["--vary", "forces.grip=-5:5:11"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("\"invalid\""), "{text}");
    assert!(text.contains("the grip must be >= 0 N"), "{text}");
}

#[test]
fn check_warns_about_a_joint_at_or_past_its_limits() {
    // Example 1's finger-1 has every joint at 45 degrees.
    let text = insert_after(
        &read("yamada-example-1.toml"),
        "position_deg = 45.0",
        1,
        "  limits_deg = [-30.0, 30.0]",
    );
    let text = insert_after(
        &text,
        "position_deg = 45.0",
        2,
        "  limits_deg = [0.0, 45.0]",
    );
    let file = temp_file("check", &text);
    let out = graspstab()
        .args(["check", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("'finger-1' joint[1]: position 0.785398 rad is above its upper limit 0.523599 rad (limits [-0.523599, 0.523599])"),
        "{text}"
    );
    assert!(
        text.contains(
            "'finger-1' joint[2]: position 0.785398 rad is at its upper limit 0.785398 rad"
        ),
        "{text}"
    );
    assert!(!text.contains("joint[3]: position"), "{text}");
    // eval analyses it all the same (a warning, not an error), and to_toml keeps them.
    let out = graspstab()
        .args(["eval", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success());
}

#[test]
fn limits_must_be_finite_and_increasing() {
    for (limits, reason) in [
        ("limits = [1.0, -1.0]", "finger[1].joint[1].limits: joint limits are [lower, upper] with lower < upper, got [1, -1] rad"),
        ("limits_deg = [10.0, 10.0]", "finger[1].joint[1].limits_deg: joint limits are [lower, upper] with lower < upper, got [10, 10] deg"),
        ("limits = [0.0]", "finger[1].joint[1].limits: expected 2 numbers"),
        ("limits = [0.0, inf]", "finger[1].joint[1].limits[1]: the value is not a finite number"),
    ] {
        let text = insert_after(&read("yamada-example-1.toml"), "position_deg = 45.0", 1, &format!("  {limits}"));
        let file = temp_file("bad", &text);
        let err = error_of(&["eval", file.to_str().unwrap()]);
        assert!(err.contains(reason), "{limits}: {err}");
    }
}

/// `graspstab place` of the stadium example with `lines` added to finger-2's `n`-th joint.
fn place_stadium(test: &str, joint: usize, lines: &str) -> std::process::Output {
    // finger-2's joints start at its `position_deg = 150.0`, `-60.0`, `-40.0`.
    let marker = [
        "position_deg = 150.0",
        "position_deg = -60.0",
        "position_deg = -40.0",
    ][joint - 1];
    let text = insert_after(&read("yamada-example-1-stadium.toml"), marker, 1, lines);
    let file = temp_file(test, &text);
    let out_file = file.with_file_name("placed.toml");
    graspstab()
        .args([
            "place",
            file.to_str().unwrap(),
            "-o",
            out_file.to_str().unwrap(),
        ])
        .output()
        .unwrap()
}

#[test]
fn placement_takes_the_nearest_posture_within_the_limits() {
    // Without limits finger-2 gets Table 2's (135, -45, -45) degrees; the limits on its
    // joint 2 leave only the other elbow branch.
    let out = place_stadium("branch", 2, "  limits_deg = [0.0, 180.0]");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir = std::env::temp_dir().join(format!("graspstab-limits-{}-branch", std::process::id()));
    let placed = std::fs::read_to_string(dir.join("placed.toml")).unwrap();
    let positions: Vec<f64> = placed
        .lines()
        .filter_map(|l| l.trim().strip_prefix("position = "))
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(positions.len(), 6);
    let q22 = positions[4];
    assert!((0.0..=std::f64::consts::PI).contains(&q22), "{placed}");
    assert!(
        placed.contains("limits = [0.0, 3.141592653589793]"),
        "{placed}"
    );
    // The written explicit file is within its limits: `check` has no limit warning.
    let check = graspstab()
        .args(["check", dir.join("placed.toml").to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&check.stdout);
    assert!(text.contains("warnings: none"), "{text}");
}

#[test]
fn placement_with_no_posture_within_the_limits_names_the_joint() {
    let out = place_stadium("none", 1, "  limits_deg = [-10.0, 10.0]");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("finger[2].joint[1].limits_deg: finger 'finger-2' cannot reach its placement within its joint limits"),
        "{err}"
    );
}

fn plan(test: &str, text: &str) -> Value {
    let file = temp_file(test, text);
    let out = graspstab()
        .args([
            "plan",
            file.to_str().unwrap(),
            "--samples",
            "16",
            "--top",
            "1",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_planner_rejects_candidates_outside_the_joint_and_torque_limits() {
    let base = std::fs::read_to_string(example("plan/yamada-example-1-plan.toml")).unwrap();
    let free = plan("free", &base);
    assert_eq!(free["rejected"]["joint_limit"], 0, "{free}");
    assert_eq!(free["rejected"]["torque"], 0, "{free}");
    // finger-1's joint 1 sweeps through 45 degrees as θ_1 runs over [0, 90] degrees.
    let limited = plan(
        "joint",
        &insert_after(
            &base,
            "position_deg = 30.0",
            1,
            "  limits_deg = [40.0, 50.0]",
        ),
    );
    let joint_limit = limited["rejected"]["joint_limit"].as_u64().unwrap();
    assert!(joint_limit > 0, "{limited}");
    let sum: u64 = limited["rejected"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(
        limited["candidates"].as_u64().unwrap(),
        limited["accepted"].as_u64().unwrap() + sum
    );
    // A torque limit no balanced candidate meets.
    let torque = plan(
        "torque",
        &insert_after(&base, "position_deg = 30.0", 1, "  torque_limit = 1e-6"),
    );
    assert!(
        torque["rejected"]["torque"].as_u64().unwrap() > 0,
        "{torque}"
    );
    assert_eq!(torque["accepted"], 0, "{torque}");
}

/// The stadium example's explicit file (`graspstab place`) with every joint position
/// rounded to `decimals` decimals, `snap = true` on every finger when `snap`, and finger
/// 1's first joint moved by `extra` rad.
fn measured_stadium(test: &str, decimals: usize, snap: bool, extra: f64) -> std::path::PathBuf {
    let placed = temp_file(test, &read("yamada-example-1-stadium.toml"));
    let explicit = placed.with_file_name("explicit.toml");
    let out = graspstab()
        .args([
            "place",
            placed.to_str().unwrap(),
            "-o",
            explicit.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut text = String::new();
    let mut first = true;
    for line in std::fs::read_to_string(&explicit).unwrap().lines() {
        if let Some(v) = line.trim().strip_prefix("position = ") {
            let mut q: f64 = v.parse().unwrap();
            if first {
                q += extra;
                first = false;
            }
            text.push_str(&format!("  position = {q:.decimals$}\n"));
            continue;
        }
        text.push_str(line);
        text.push('\n');
        if snap && line.starts_with("base = ") {
            text.push_str("snap = true\n");
        }
    }
    let path = placed.with_file_name("measured.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_measured_posture_is_refused_pointing_to_snap_and_snapped_with_it() {
    let refused = measured_stadium("measured", 4, false, 0.0);
    let err = error_of(&["eval", refused.to_str().unwrap()]);
    assert!(
        err.contains("off the object's outline") || err.contains("the object's outline"),
        "{err}"
    );
    assert!(err.contains("`snap = true`"), "{err}");

    let snapped = measured_stadium("snapped", 4, true, 0.0);
    let out = graspstab()
        .args(["eval", snapped.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    for finger in json["fingers"].as_array().unwrap() {
        let snap = &finger["snap"];
        let distance = snap["distance"].as_f64().unwrap();
        assert!(distance < 1e-5, "{snap}");
        let delta: Vec<f64> = snap["delta"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_f64().unwrap())
            .collect();
        assert_eq!(delta.len(), 3);
        // Four decimals: no joint moves by more than a few 1e-5 rad.
        assert!(delta.iter().all(|d| d.abs() < 1e-4), "{snap}");
    }
    let check = graspstab()
        .args(["check", snapped.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&check.stdout);
    assert!(
        text.contains("snapped               joint positions moved by dq = ["),
        "{text}"
    );

    // 0.05 rad off is a typo, not a measurement.
    let far = measured_stadium("far", 4, true, 0.05);
    let err = error_of(&["eval", far.to_str().unwrap()]);
    assert!(
        err.contains(
            "finger[1].snap: finger 'finger-1': `snap = true` moves a measured posture at most"
        ),
        "{err}"
    );
    assert!(err.contains("a typo or a wrong geometry"), "{err}");
}

#[test]
fn snap_needs_a_shape_and_an_unplaced_finger() {
    let text = insert_after(&read("yamada-example-1.toml"), "base = ", 1, "snap = true");
    let file = temp_file("snap-no-shape", &text);
    let err = error_of(&["eval", file.to_str().unwrap()]);
    assert!(err.contains("finger[1].snap: `snap = true` moves the finger's contact onto the object's outline: add `[object.shape]`"), "{err}");
    let text = insert_after(
        &read("yamada-example-1-stadium.toml"),
        "base = ",
        1,
        "snap = true",
    );
    let file = temp_file("snap-placed", &text);
    let out = graspstab()
        .args(["eval", file.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("finger[1].snap: this finger is placed"),
        "{err}"
    );
}
