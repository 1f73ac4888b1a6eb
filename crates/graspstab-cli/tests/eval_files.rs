//! `graspstab eval` of several files (an element per file, an error object in place of
//! each failure, exit 1 when any failed; constant-force files read too) and the input
//! limits of every command (16 MiB read, whatever the source).

mod common;

use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

use common::{example, graspstab, json_of, repo_root};
use serde_json::Value;

fn arg(p: &std::path::Path) -> String {
    p.to_string_lossy().into_owned()
}

/// `examples/*.toml`, sorted as a shell expands the glob (the constant-force files
/// included).
fn every_example() -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(repo_root().join("examples"))
        .unwrap()
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| arg(&p))
        .collect();
    files.sort();
    files
}

/// A file in a fresh temporary directory of this test process.
fn temp_file(name: &str, text: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("graspstab-cli-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_help_example_eval_examples_glob_prints_every_result() {
    // `graspstab eval examples/yamada-example-*.toml`: every grasp file's report, exit 0.
    let files: Vec<String> = every_example()
        .into_iter()
        .filter(|f| f.contains("/yamada-example-"))
        .collect();
    assert!(files.len() >= 8, "{files:?}");
    let mut args = vec!["eval".to_owned()];
    args.extend(files.iter().cloned());
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let v = json_of(&args); // exit 0
    let items = v.as_array().expect("an array");
    assert_eq!(items.len(), files.len());
    for (file, item) in files.iter().zip(items) {
        assert_eq!(item["file"], file.as_str());
        assert!(item.get("error").is_none(), "{item}");
        // The single-file report, with the file's name added.
        let mut alone = json_of(&["eval", file]);
        assert!(alone.get("file").is_none(), "one file keeps its old output");
        alone["file"] = Value::from(file.as_str());
        assert_eq!(item, &alone);
    }
}

#[test]
fn every_example_with_the_constant_force_files_refused_in_their_place() {
    // `graspstab eval examples/*.toml`: the grasp files' reports, an error object for each
    // constant-force file (the error of `check`, naming `graspstab forces`), exit 1.
    let files = every_example();
    let mut args = vec!["eval".to_owned()];
    args.extend(files.iter().cloned());
    let out = graspstab().args(&args).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let items = v.as_array().expect("an array");
    assert_eq!(items.len(), files.len());
    let mut refused = 0;
    for (file, item) in files.iter().zip(items) {
        assert_eq!(item["file"], file.as_str());
        let constant_force = file.contains("/constant-force-");
        assert_eq!(item.get("error").is_some(), constant_force, "{item}");
        if constant_force {
            refused += 1;
            let message = item["error"]["message"].as_str().unwrap();
            assert!(message.contains("use `graspstab forces`"), "{message}");
        }
    }
    assert_eq!(refused, 4, "the four constant-force-*.toml examples");
}

#[test]
fn a_failed_file_gets_an_error_object_in_its_place_and_exit_1() {
    let good = arg(&example("yamada-example-2.toml"));
    let text = std::fs::read_to_string(example("yamada-example-1.toml")).unwrap();
    let typo = temp_file("typo.toml", text.replacen("grip", "gripp", 1).as_bytes());
    let typo = arg(&typo);
    let args = ["eval", &good, &typo, "no/such/file.toml", &good];
    let out = graspstab().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let items: Vec<Value> = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert_eq!(items.len(), 4);
    assert_eq!(items[0]["name"], "yamada2015-example-2");
    assert_eq!(items[0], items[3]);
    let error = &items[1]["error"];
    assert_eq!(items[1]["file"], typo.as_str());
    assert_eq!(error["key"], "forces.gripp");
    assert!(error["line"].as_u64().unwrap() > 1);
    assert!(error["reason"]
        .as_str()
        .unwrap()
        .contains("did you mean `grip`"));
    assert_eq!(items[2]["file"], "no/such/file.toml");
    assert!(items[2]["error"]["reason"]
        .as_str()
        .unwrap()
        .starts_with("cannot read the file"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 3, "{stderr}");
    assert_eq!(lines[0], items[1]["error"]["message"].as_str().unwrap());
    assert!(lines[2].contains("2 of 4 files"), "{stderr}");
}

#[test]
fn one_failed_file_alone_prints_nothing_on_stdout() {
    let out = graspstab()
        .args(["eval", "no/such/file.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
}

#[test]
fn dev_zero_is_refused_by_every_reader_in_bounded_time() {
    if !std::path::Path::new("/dev/zero").exists() {
        return;
    }
    for command in ["eval", "check", "forces", "draw"] {
        let mut cmd = graspstab();
        cmd.args([command, "/dev/zero"])
            .timeout(Duration::from_secs(60));
        if command == "draw" {
            cmd.args(["-o", "-"]);
        }
        let out = cmd.output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{command}: {stderr}");
        assert!(
            stderr.starts_with("/dev/zero: the input is larger than 16 MiB"),
            "{command}: {stderr}"
        );
    }
    // Standard input has no size either.
    // (assert_cmd's pipe_stdin would read /dev/zero into memory first: hand the file over.)
    let out = std::process::Command::new(assert_cmd::cargo::cargo_bin("graspstab"))
        .args(["eval", "-"])
        .stdin(std::fs::File::open("/dev/zero").unwrap())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.starts_with("<stdin>: the input is larger than 16 MiB"),
        "{stderr}"
    );
}

#[test]
fn a_large_junk_file_is_refused_before_it_is_parsed() {
    let path = temp_file("junk.toml", b"");
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    let mut written = 0;
    let mut i = 0_u64;
    while written <= 17 << 20 {
        let line = format!("junk_key_{i} = {i}\n");
        out.write_all(line.as_bytes()).unwrap();
        written += line.len();
        i += 1;
    }
    out.flush().unwrap();
    let path = arg(&path);
    let out = graspstab()
        .args(["eval", &path])
        .timeout(Duration::from_secs(60))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    // Not `junk_key_0: unknown key`: the text is never parsed.
    assert_eq!(
        stderr.trim_end(),
        format!(
            "{path}: the file is larger than 16 MiB, the largest file read (MAX_FILE_BYTES); \
             a grasp file is a few kilobytes"
        )
    );
    std::fs::remove_file(&path).unwrap();
}
