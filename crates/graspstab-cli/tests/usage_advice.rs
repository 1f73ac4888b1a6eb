//! Advice in a usage error is accepted by the command that gives it: `boundary` does not
//! advise a sweep's one-value form `FROM:FROM:1`, which it rejects.

mod common;

use common::{example, graspstab};

fn ex1() -> String {
    example("yamada-example-1.toml")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn boundary_advises_only_what_it_accepts() {
    for vary in ["object.mass=0:1:1", "object.mass=0:0:1"] {
        let out = graspstab()
            .args(["boundary", &ex1(), "--vary", vary])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(!stderr.contains("FROM:FROM:1"), "{stderr}");
        assert!(stderr.contains("SAMPLES must be at least 2"), "{stderr}");
        // The example it gives runs.
        let advice = stderr
            .split("e.g. ")
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .unwrap_or_else(|| panic!("no example in: {stderr}"));
        graspstab()
            .args(["boundary", &ex1(), "--vary", advice])
            .assert()
            .success();
    }
    let out = graspstab()
        .args(["boundary", &ex1(), "--vary", "object.mass=0.5:0.5:9"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("FROM and TO must differ"));
}

#[test]
fn sweep_accepts_the_one_value_form_it_advises() {
    let out = graspstab()
        .args(["sweep", &ex1(), "--vary", "object.mass=0:1:1"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains("FROM:FROM:1"), "{stderr}");
    let csv = String::from_utf8(
        graspstab()
            .args(["sweep", &ex1(), "--vary", "object.mass=0.5:0.5:1"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert_eq!(csv.lines().count(), 2, "{csv}"); // the header and one row
}
