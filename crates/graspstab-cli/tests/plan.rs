//! `graspstab plan FILE`: the written best grasps are reproduced by `graspstab eval`
//! (their margin is the smallest scaled eigenvalue of the eval report, exactly), the
//! rejection counts add up to the candidates, the JSON does not depend on the thread
//! count, and `eval` refuses a file with ranges, saying to use `plan`. `--picture` writes
//! SVG, PNG or PDF by the extension and leaves the JSON byte for byte as it is; no
//! progress bar is drawn when stderr is not a terminal. The top grasps' warnings (at a
//! bound, not converged) are in the JSON and on stderr; `--distinct` keeps the top apart
//! and a bad value is a usage error.

mod common;

use common::{example, graspstab};
use serde_json::Value;

fn plan_json(threads: &str, out: &std::path::Path) -> (String, Value) {
    let file = example("plan/yamada-example-1-plan.toml");
    let output = graspstab()
        .env("RAYON_NUM_THREADS", threads)
        .args([
            "plan",
            &file.to_string_lossy(),
            "--samples",
            "16",
            "--top",
            "2",
        ])
        // Refined, every candidate may climb to the same corner (one grasp): the two
        // best grid points, not refined.
        .args(["--refine", "0", "--out", &out.to_string_lossy()])
        .output()
        .expect("graspstab runs");
    assert!(
        output.status.success(),
        "plan failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8(output.stdout).unwrap();
    let json = serde_json::from_str(&text).expect("plan prints JSON");
    (text, json)
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("graspstab-cli-plan-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_written_best_grasps_evaluate_to_their_margins_and_threads_do_not_matter() {
    let (one_dir, two_dir) = (temp_dir("one"), temp_dir("two"));
    let (one, json) = plan_json("1", &one_dir);
    let (two, _) = plan_json("2", &two_dir);
    assert_eq!(one, two, "the JSON depends on the thread count");

    let candidates = json["candidates"].as_u64().unwrap();
    let accepted = json["accepted"].as_u64().unwrap();
    let rejected: u64 = json["rejected"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(candidates, accepted + rejected);
    assert!(accepted >= 2, "{json}");

    let top = json["top"].as_array().unwrap();
    assert_eq!(top.len(), 2);
    let mut previous = f64::INFINITY;
    for entry in top {
        let margin = entry["metrics"]["margin"].as_f64().unwrap();
        assert!(
            margin > 0.0 && margin <= previous,
            "ranked by margin: {json}"
        );
        previous = margin;
        let name = entry["file"].as_str().unwrap();
        for dir in [&one_dir, &two_dir] {
            let path = dir.join(name);
            let output = graspstab()
                .args(["eval", &path.to_string_lossy()])
                .output()
                .unwrap();
            assert!(
                output.status.success(),
                "{}",
                String::from_utf8_lossy(&output.stderr)
            );
            let eval: Value = serde_json::from_slice(&output.stdout).unwrap();
            assert_eq!(eval["stable"], Value::Bool(true));
            assert_eq!(
                eval["scaled_eigenvalues"][0].as_f64().unwrap(),
                margin,
                "{name}"
            );
            assert_eq!(eval["length"], json["length"]);
        }
    }
    assert_eq!(
        std::fs::read(one_dir.join("rank-1.toml")).unwrap(),
        std::fs::read(two_dir.join("rank-1.toml")).unwrap()
    );
}

#[test]
fn eval_of_a_file_with_ranges_says_to_use_plan() {
    let file = example("plan/yamada-example-1-plan.toml");
    let output = graspstab()
        .args(["eval", &file.to_string_lossy()])
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("graspstab plan"), "{stderr}");
    assert!(stderr.contains("tip_angle"), "{stderr}");
}

/// `graspstab plan` of the planning example with `extra` arguments (16 candidates).
fn plan_with(extra: &[&str]) -> std::process::Output {
    let file = example("plan/yamada-example-1-plan.toml");
    graspstab()
        .args(["plan", &file.to_string_lossy()])
        .args(["--samples", "16", "--top", "2", "--refine", "5"])
        .args(extra)
        .output()
        .expect("graspstab runs")
}

#[test]
fn picture_writes_svg_png_and_pdf_by_the_extension_and_leaves_the_json_unchanged() {
    let dir = temp_dir("picture");
    let plain = plan_with(&[]);
    assert!(plain.status.success());
    let magics: [(&str, &[u8]); 3] = [
        ("svg", b"<svg"),
        ("png", b"\x89PNG\r\n\x1a\n"),
        ("pdf", b"%PDF-"),
    ];
    for (ext, magic) in magics {
        let path = dir.join(format!("plan.{ext}"));
        let _ = std::fs::remove_file(&path);
        let out = plan_with(&["--picture", &path.to_string_lossy(), "--font-size", "12"]);
        assert!(
            out.status.success(),
            "{ext}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(out.stdout, plain.stdout, "--picture {ext} changed the JSON");
        let bytes = std::fs::read(&path).unwrap();
        assert!(
            bytes.starts_with(magic),
            "{ext}: {:?}",
            &bytes[..8.min(bytes.len())]
        );
        if ext == "svg" {
            let svg = String::from_utf8(bytes).unwrap();
            // Two searched tip angles on a 4 × 4 grid: a map of 16 cells, the two top
            // grasps marked and drawn.
            assert!(svg.contains("data-layout=\"map\""));
            assert_eq!(svg.matches("class=\"map-cell\"").count(), 16);
            // The top grasps of the JSON (the refinements may meet at one corner, kept
            // once: --distinct), each marked and drawn.
            let plain: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
            let top = plain["top"].as_array().unwrap().len();
            assert!(top >= 1);
            assert_eq!(svg.matches("class=\"top-marker\"").count(), top);
            assert_eq!(svg.matches("class=\"top-grasp\"").count(), top);
            assert!(!svg.contains("NaN"));
        }
    }
}

#[test]
fn a_picture_on_stdout_or_of_an_unknown_format_is_a_usage_error_before_any_work() {
    for (path, says) in [("-", "stdout carries the JSON"), ("plan.gif", "--picture")] {
        let out = plan_with(&["--picture", path]);
        assert_eq!(out.status.code(), Some(2), "{path}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(says), "{path}: {stderr}");
        assert!(out.stdout.is_empty(), "{path}: nothing is planned");
    }
}

#[test]
fn no_progress_bar_when_stderr_is_not_a_terminal() {
    // The bar would appear at once (delay 0 ms) on a terminal; stderr is a pipe here.
    let file = example("plan/yamada-example-1-plan.toml");
    let out = graspstab()
        .env("GRASPSTAB_PROGRESS_AFTER_MS", "0")
        .args(["plan", &file.to_string_lossy()])
        .args(["--samples", "4096", "--top", "1", "--refine", "0"])
        .output()
        .expect("graspstab runs");
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    // Only the timing line and the warnings of the top grasp: no bar, no carriage
    // returns or escape sequences.
    let lines: Vec<&str> = stderr.lines().collect();
    assert!(
        lines[1..]
            .iter()
            .all(|l| l.starts_with("graspstab plan: rank 1: ")),
        "{stderr:?}"
    );
    assert!(
        lines[0].starts_with("graspstab plan: 4096 candidates in "),
        "{stderr:?}"
    );
    assert!(
        !stderr.contains('\r') && !stderr.contains('\u{1b}'),
        "{stderr:?}"
    );
}

#[test]
fn a_progress_bar_on_a_terminal() {
    // util-linux `script` runs the command on a pseudo-terminal (stdout to /dev/null, so
    // what the terminal shows is the bar on stderr). Debian and CI have it.
    if std::process::Command::new("script")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("skipped: no `script` (util-linux) to make a pseudo-terminal");
        return;
    }
    let bin = env!("CARGO_BIN_EXE_graspstab");
    let file = example("plan/yamada-example-1-plan.toml");
    let command = format!(
        "GRASPSTAB_PROGRESS_AFTER_MS=0 '{bin}' plan '{}' --samples 4096 --refine 0 > /dev/null",
        file.display()
    );
    let out = std::process::Command::new("script")
        .args(["-qec", &command, "/dev/null"])
        .output()
        .expect("script runs");
    assert!(out.status.success(), "{out:?}");
    let shown = String::from_utf8_lossy(&out.stdout);
    assert!(shown.contains("/4096 candidates"), "{shown:?}");
    assert!(
        shown.contains("graspstab plan: 4096 candidates in "),
        "{shown:?}"
    );
}

/// `graspstab plan` of the planning example with 16 candidates and `args`.
fn plan_args(args: &[&str]) -> std::process::Output {
    let file = example("plan/yamada-example-1-plan.toml");
    graspstab()
        .args(["plan", &file.to_string_lossy(), "--samples", "16"])
        .args(args)
        .output()
        .expect("graspstab runs")
}

#[test]
fn rolling_contacts_without_friction_are_held_to_the_cone_of_mu() {
    // The same candidates with the default mu (0.5) and with mu = 0: with no friction at
    // all every candidate whose balanced contacts carry a tangential force is rejected
    // for it, and the top grasps (if any) carry none beyond the verdict's tolerance.
    // The planning example with a 0.5 kg object, so that the balanced contacts carry
    // its weight tangentially (|f_y| = 2.45 N at grip 10 N: mu 0.245 is needed).
    let text = std::fs::read_to_string(example("plan/yamada-example-1-plan.toml")).unwrap();
    let heavy = text.replacen("mass = 0.0 ", "mass = 0.5 ", 1);
    assert_ne!(heavy, text);
    let file = temp_dir("heavy-plan").join("heavy.toml");
    std::fs::write(&file, heavy).unwrap();
    let counts = |extra: &[&str]| {
        let out = graspstab()
            .args(["plan", &file.to_string_lossy()])
            .args(["--samples", "16", "--top", "2", "--refine", "5"])
            .args(extra)
            .output()
            .expect("graspstab runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let cone = v["rejected"]["outside_friction_cone"].as_u64().unwrap_or(0);
        (
            v["mu"].as_f64().unwrap(),
            cone,
            v["accepted"].as_u64().unwrap(),
            v,
        )
    };
    let (mu, cone_default, accepted_default, _) = counts(&[]);
    assert_eq!(mu, 0.5);
    let (mu, cone_none, accepted_none, v) = counts(&["--mu", "0"]);
    assert_eq!(mu, 0.0);
    assert!(cone_none > cone_default, "{cone_none} vs {cone_default}");
    assert!(accepted_none < accepted_default);
    for top in v["top"].as_array().unwrap() {
        for f in top["analysis"]["fingers"].as_array().unwrap() {
            let force = &f["force"];
            let (fx, fy) = (force[0].as_f64().unwrap(), force[1].as_f64().unwrap());
            assert!(fy.abs() <= 1e-9 * 100.0, "{fx} {fy}");
        }
    }
}

#[test]
fn the_top_grasps_warnings_are_in_the_json_and_on_stderr() {
    // Example 1's best is the corner θ = ±90°: both tip angles at a bound.
    let out = plan_args(&["--top", "2", "--refine", "1000"]);
    assert!(out.status.success());
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(json["distinct"], 0.05);
    let best = &json["top"][0];
    assert_eq!(best["converged"], Value::Bool(true), "{best}");
    let bounds: Vec<(&str, &str)> = best["at_bounds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (b["key"].as_str().unwrap(), b["bound"].as_str().unwrap()))
        .collect();
    assert_eq!(
        bounds,
        [
            ("finger[1].place.tip_angle", "high"),
            ("finger[2].place.tip_angle", "low")
        ]
    );
    assert_eq!(best["fragile_contacts"], serde_json::json!([]));
    assert!(
        stderr.contains(
            "graspstab plan: rank 1: at a bound of its range: finger[1].place.tip_angle = 1.5708 (high), finger[2].place.tip_angle = -1.5708 (low)"
        ),
        "{stderr}"
    );
    // Five evaluations do not converge, and stderr says so.
    let out = plan_with(&[]);
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["top"][0]["converged"], Value::Bool(false));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("rank 1: the refinement did not converge in 5 evaluations"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn distinct_keeps_the_top_apart_and_a_bad_value_is_a_usage_error() {
    let out = plan_args(&["--refine", "0", "--top", "4", "--distinct", "0.5"]);
    assert!(out.status.success());
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let width: Vec<f64> = json["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["high"].as_f64().unwrap() - p["low"].as_f64().unwrap())
        .collect();
    let keys: Vec<&str> = json["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["key"].as_str().unwrap())
        .collect();
    let top = json["top"].as_array().unwrap();
    assert!(!top.is_empty());
    for (i, a) in top.iter().enumerate() {
        for b in &top[..i] {
            let gap = keys
                .iter()
                .zip(&width)
                .map(|(k, w)| {
                    (a["values"][k].as_f64().unwrap() - b["values"][k].as_f64().unwrap()).abs() / w
                })
                .fold(0.0, f64::max);
            assert!(gap >= 0.5, "{gap}: {a} {b}");
        }
    }
    for bad in ["-0.1", "1.5", "nan", "x"] {
        let out = plan_with(&[&format!("--distinct={bad}")]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("--distinct"),
            "{bad}"
        );
        assert!(out.stdout.is_empty());
    }
}
