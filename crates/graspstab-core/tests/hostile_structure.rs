//! Hostile structure in every shipped file: each line of each example deleted, doubled,
//! or given a value of every other TOML type (string, boolean, date, empty and ragged
//! arrays, tables, extreme integers). Reading and analysing must never panic; an error
//! must name the file and say what is wrong, with a line or a key to look at; a result
//! that comes back `Ok` must be finite. (`hostile_input.rs` does the same for numbers.)

mod file_support;
mod support {
    pub mod hostile;
}

use file_support::{constant_force_example_files, example_files, file_name};
use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::constant_force::analyse_toml;
use graspstab_core::file::{parse_str, FileError};
use graspstab_core::report::GraspReport;
use graspstab_core::Options;
use support::hostile::{finite_report, Findings, Outcome};

/// Values of every TOML type put in place of each `key = value`.
const OTHER_VALUES: [&str; 12] = [
    "\"text\"",
    "true",
    "1979-05-27T07:32:00Z",
    "[]",
    "[1.0]",
    "[0.5, 1.0, 2.0, 3.0]",
    "[[1.0, 2.0], [3.0]]",
    "[\"a\", 1.0]",
    "{}",
    "{ x = 1.0 }",
    "9223372036854775807",
    "-9223372036854775808",
];

/// The variants of `text`: (what was changed, the changed text).
fn variants(text: &str) -> Vec<(String, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let rebuild = |i: usize, replacement: Option<String>| {
        let mut out = String::with_capacity(text.len() + 64);
        for (k, line) in lines.iter().enumerate() {
            if k == i {
                if let Some(r) = &replacement {
                    out.push_str(r);
                    out.push('\n');
                }
            } else {
                out.push_str(line);
                out.push('\n');
            }
        }
        out
    };
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let code = line.split('#').next().unwrap_or("").trim();
        if code.is_empty() {
            continue;
        }
        let at = format!("line {}", i + 1);
        out.push((format!("{at} deleted"), rebuild(i, None)));
        out.push((
            format!("{at} doubled"),
            rebuild(i, Some(format!("{line}\n{line}"))),
        ));
        // `key = value` complete on its line (not a table header, not part of a
        // multi-line array): every other type of value.
        if let Some((key, value)) = code.split_once('=') {
            let balanced = value.matches('[').count() == value.matches(']').count()
                && value.matches('{').count() == value.matches('}').count();
            if !code.starts_with('[') && balanced {
                for other in OTHER_VALUES {
                    out.push((
                        format!("{at}: {} = {other}", key.trim()),
                        rebuild(i, Some(format!("{} = {other}", key.trim_end()))),
                    ));
                }
            }
        }
    }
    out
}

/// An error a user can act on: it names the file, has a reason, and a line or a key.
fn check_error(e: &FileError, origin: &str) -> Result<(), String> {
    let shown = e.to_string();
    if e.file != origin || !shown.starts_with(origin) {
        return Err(format!("error does not name the file: {shown}"));
    }
    if e.reason.trim().is_empty() {
        return Err(format!("error without a reason: {shown}"));
    }
    if e.line.is_none() && e.key.is_empty() {
        return Err(format!("error with neither a line nor a key: {shown}"));
    }
    // Serde's and toml's private marker names (`$__toml_private_datetime`) are not for users.
    if shown.contains("$__") {
        return Err(format!("error shows a library's internal name: {shown}"));
    }
    Ok(())
}

/// Parse, analyse, sensitivities and report of a grasp file's text; `Err` for a finding.
fn exercise(text: &str, origin: &str) -> Result<Outcome, String> {
    let file = match parse_str(text, origin) {
        Ok(f) => f,
        Err(e) => return check_error(&e, origin).map(|()| "read error"),
    };
    let analysis = match file.analyse(&Options::default()) {
        Ok(a) => a,
        Err(e) => return check_error(&e, origin).map(|()| "analysis error"),
    };
    let sens = sensitivity(&file.grasp, &analysis).ok();
    finite_report(&GraspReport::new(&file.grasp, &analysis, sens.as_ref()))?;
    Ok("analysed")
}

/// The constant-force analysis of a file's text (reading and analysing are one step);
/// `Err` for a finding.
fn exercise_constant_force(text: &str, origin: &str) -> Result<Outcome, String> {
    match analyse_toml(text, origin) {
        Ok(report) => finite_report(&report).map(|()| "analysed"),
        Err(e) => check_error(&e, origin).map(|()| "error"),
    }
}

/// Runs `check` on every variant of every file of `paths`.
fn run(
    paths: &[std::path::PathBuf],
    check: impl Fn(&str, &str) -> Result<Outcome, String>,
) -> Findings {
    let mut findings = Findings::default();
    for path in paths {
        let text = std::fs::read_to_string(path).unwrap();
        let name = file_name(path);
        for (what, changed) in variants(&text) {
            findings.run(&format!("{name}: {what}"), || check(&changed, &name));
        }
    }
    findings
}

#[test]
fn every_line_of_every_example_deleted_doubled_or_retyped_is_an_error_or_a_finite_result() {
    let expected = [
        ("read error", 5000),
        ("analysis error", 50),
        ("analysed", 500),
    ];
    run(&example_files(), exercise).assert_none("structural", 5000, &expected);
}

#[test]
fn every_line_of_the_constant_force_examples_changed_likewise() {
    let paths = constant_force_example_files();
    assert_eq!(paths.len(), 4);
    let expected = [("error", 400), ("analysed", 10)];
    run(&paths, exercise_constant_force).assert_none("structural", 300, &expected);
}

#[test]
fn the_variants_cover_deletion_doubling_and_every_type() {
    let text = "format = 1 # a comment\n\n[object]\nmass = 0.5\nv = [1.0,\n  2.0]\n";
    let v = variants(text);
    let names: Vec<&str> = v.iter().map(|(w, _)| w.as_str()).collect();
    // Lines 1 and 4 get every value; the header and the lines of the split array
    // (5, 6) are only deleted and doubled; the empty line is left alone.
    assert_eq!(v.len(), 2 * 5 + 2 * OTHER_VALUES.len());
    assert!(names.contains(&"line 1: format = \"text\""));
    assert!(names.contains(&"line 3 doubled"));
    assert!(!names.iter().any(|n| n.starts_with("line 2")));
    assert!(!names.iter().any(|n| n.starts_with("line 5:")));
    let (_, retyped) = v.iter().find(|(w, _)| w == "line 4: mass = {}").unwrap();
    assert_eq!(
        retyped,
        "format = 1 # a comment\n\n[object]\nmass = {}\nv = [1.0,\n  2.0]\n"
    );
}
