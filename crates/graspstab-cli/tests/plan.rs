//! `graspstab plan FILE`: the written best grasps are reproduced by `graspstab eval`
//! (their margin is the smallest scaled eigenvalue of the eval report, exactly), the
//! rejection counts add up to the candidates, the JSON does not depend on the thread
//! count, and `eval` refuses a file with ranges, saying to use `plan`.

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
        .args(["--refine", "10", "--out", &out.to_string_lossy()])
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
