//! Every error class of the grasp format (`tests/data/errors/*.toml`, one file per class,
//! each announcing `# expect.key/line/column/reason`) makes `eval`, `check`, `verify` and `sweep` exit
//! 1 with `file:line:column: key: reason` on stderr, nothing on stdout, and no panic.

mod common;

use std::path::{Path, PathBuf};

use common::{example, graspstab, repo_root};

fn error_files() -> Vec<PathBuf> {
    let dir = repo_root().join("tests/data/errors");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

/// `file:line:column: key: ` and the reason announced in the file's header.
fn expected_message(path: &Path, shown_as: &str) -> (String, String) {
    let text = std::fs::read_to_string(path).unwrap();
    let field = |name: &str| {
        let prefix = format!("# expect.{name} = ");
        text.lines()
            .find_map(|l| l.strip_prefix(&prefix))
            .unwrap_or_else(|| panic!("{}: no `{prefix}` line", path.display()))
            .trim()
            .to_owned()
    };
    let location = format!(
        "{shown_as}:{}:{}: {}: ",
        field("line"),
        field("column"),
        field("key")
    );
    (location, field("reason"))
}

fn assert_fails_naming_the_key(args: &[&str], path: &Path, shown_as: &str) {
    let out = graspstab().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let (location, reason) = expected_message(path, shown_as);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    // A sweep of a file that reads but cannot be analysed prints its (failed) rows, and
    // check prints what such a file describes before the error (tests/check_invalid.rs).
    if args[0] != "sweep" && args[0] != "check" {
        assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
    }
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert!(
        stderr.starts_with(&location),
        "{args:?}: expected `{location}...`, got: {stderr}"
    );
    assert!(
        stderr.contains(&reason),
        "{args:?}: expected the reason `{reason}`, got: {stderr}"
    );
}

#[test]
fn every_error_class_exits_1_with_file_line_column_key_and_reason() {
    let files = error_files();
    assert!(files.len() >= 10, "only {} error files", files.len());
    for path in &files {
        let p = path.to_str().unwrap();
        assert_fails_naming_the_key(&["eval", p], path, p);
        assert_fails_naming_the_key(&["check", p], path, p);
        assert_fails_naming_the_key(&["verify", p], path, p);
        assert_fails_naming_the_key(&["sweep", p, "--vary", "gravity[1]=-9.8:-9.8:1"], path, p);
    }
}

#[test]
fn errors_of_stdin_are_reported_as_stdin() {
    for path in error_files() {
        let out = graspstab()
            .args(["eval", "-"])
            .pipe_stdin(&path)
            .unwrap()
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        let (location, _) = expected_message(&path, "<stdin>");
        assert_eq!(out.status.code(), Some(1), "{}: {stderr}", path.display());
        assert!(
            stderr.starts_with(&location),
            "{}: {stderr}",
            path.display()
        );
    }
}

#[test]
fn several_files_report_every_error_in_place_and_exit_1() {
    let files = error_files();
    let good = example("yamada-example-1.toml");
    let mut args = vec!["eval".to_owned(), good.to_string_lossy().into_owned()];
    args.extend(files.iter().map(|p| p.to_string_lossy().into_owned()));
    let out = graspstab().args(&args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    // One line per error, then the summary.
    assert_eq!(stderr.lines().count(), files.len() + 1, "{stderr}");
    let items: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(items.len(), files.len() + 1);
    assert_eq!(items[0]["name"], "yamada2015-example-1");
    for (path, item) in files.iter().zip(&items[1..]) {
        let (location, reason) = expected_message(path, &path.to_string_lossy());
        let message = item["error"]["message"].as_str().unwrap();
        assert!(
            message.starts_with(&location) && message.contains(&reason),
            "{message}"
        );
        assert!(
            stderr.contains(message),
            "{} missing: {stderr}",
            path.display()
        );
    }
}

#[test]
fn a_missing_file_exits_1_naming_it() {
    let out = graspstab()
        .args(["eval", "no/such/grasp.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("no/such/grasp.toml: cannot read the file"),
        "{stderr}"
    );
}

#[test]
fn text_that_is_not_toml_exits_1_with_a_position() {
    let out = graspstab()
        .args(["eval", "-"])
        .write_stdin("format = 1\n[object\nmass = 1\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.starts_with("<stdin>:2:"), "{stderr}");
    assert!(!stderr.contains("panicked"));
}
