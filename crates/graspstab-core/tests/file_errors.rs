//! One file per error class of the grasp format in `tests/data/errors/`: reading (and, for
//! errors only the analysis finds, analysing) each one fails with a [`FileError`] naming the
//! file, the line and column, the key path and the reason its header announces:
//!
//! ```text
//! # expect.key = finger[2].stiffness
//! # expect.line = 57
//! # expect.column = 1
//! # expect.reason = symmetric positive definite
//! ```
//!
//! The command-line tests read the same files (exit code 1, the same message).

mod file_support;

use std::path::Path;

use file_support::*;
use graspstab_core::file::{load, FileError};
use graspstab_core::Options;

/// The error classes of the format that must each have a file.
const CLASSES: &[&str] = &[
    "missing-key",
    "wrong-type",
    "unknown-key",
    "bad-angle-pair",
    "non-spd-stiffness",
    "curvature-sum",
    "singular-finger",
    "infeasible-balance",
    "non-finite",
    "wrong-format",
    "too-few-joints",
    "shape-unknown-type",
    "shape-missing-pose",
    "place-without-shape",
    "place-object-curvature",
    "place-on-sharp-corner",
    "place-ray-crosses-twice",
    "place-unreachable",
];

struct Expected {
    key: String,
    line: usize,
    column: usize,
    reason: String,
}

fn expected(path: &Path) -> Expected {
    let text = std::fs::read_to_string(path).unwrap();
    let field = |name: &str| {
        let prefix = format!("# expect.{name} = ");
        text.lines()
            .find_map(|l| l.strip_prefix(&prefix))
            .unwrap_or_else(|| panic!("{}: no `{prefix}` line", path.display()))
            .trim()
            .to_owned()
    };
    Expected {
        key: field("key"),
        line: field("line").parse().unwrap(),
        column: field("column").parse().unwrap(),
        reason: field("reason"),
    }
}

/// What `graspstab eval` reports: the parse error, or the analysis error located in the file.
fn first_error(path: &Path) -> FileError {
    match load(path) {
        Err(e) => e,
        Ok(file) => match file.analyse(&Options::default()) {
            Err(e) => e,
            Ok(_) => panic!("{}: read and analysed without an error", path.display()),
        },
    }
}

#[test]
fn every_error_class_has_a_file() {
    let names: Vec<String> = toml_files(&errors_dir())
        .iter()
        .map(|p| file_name(p).trim_end_matches(".toml").to_owned())
        .collect();
    for class in CLASSES {
        assert!(
            names.iter().any(|n| n == class),
            "tests/data/errors/{class}.toml is missing"
        );
    }
}

#[test]
fn every_error_file_fails_at_its_key_line_and_column_with_its_reason() {
    for path in toml_files(&errors_dir()) {
        let want = expected(&path);
        let err = first_error(&path);
        let what = format!("{}: {err}", file_name(&path));
        assert_eq!(err.file, path.display().to_string(), "{what}");
        assert_eq!(err.key, want.key, "{what}");
        assert_eq!(err.line, Some(want.line), "{what}");
        assert_eq!(err.column, Some(want.column), "{what}");
        assert!(
            err.reason.contains(&want.reason),
            "{what}: the reason lacks `{}`",
            want.reason
        );
        let shown = err.to_string();
        let location = format!("{}:{}:{}: {}: ", err.file, want.line, want.column, want.key);
        assert!(shown.starts_with(&location), "{shown}");
    }
}

#[test]
fn error_reasons_say_what_to_do() {
    let reason = |class: &str| first_error(&errors_dir().join(format!("{class}.toml"))).reason;
    assert!(reason("unknown-key").contains("known keys here:"));
    assert!(
        reason("missing-key").contains("1/m"),
        "a missing key says what it means"
    );
    let balance = reason("infeasible-balance");
    for finger in ["'right'", "'left'"] {
        assert!(balance.contains(finger), "{balance}");
    }
    assert!(
        balance.contains("0.490000 N"),
        "half the weight of 0.1 kg: {balance}"
    );
    assert!(reason("singular-finger").contains("'right'"));
    assert!(reason("too-few-joints").contains("'left' has 1 joints"));
    assert!(reason("curvature-sum").contains("-250"));
}
