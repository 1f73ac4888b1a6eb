//! Hostile numbers in every shipped grasp file: each number of each example replaced in
//! turn by zero, a negative, tiny, huge, NaN or infinite value. Whatever the value, reading,
//! analysing, the sensitivities, the report, the drawing and the verifier must not panic,
//! and a result that comes back `Ok` must not hide a NaN or an infinity.

mod file_support;

use std::panic::{catch_unwind, AssertUnwindSafe};

use file_support::{example_files, file_name, repo_root};
use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::constant_force::analyse_toml;
use graspstab_core::draw::{grasp_svg, DrawOptions};
use graspstab_core::file::parse_str;
use graspstab_core::report::GraspReport;
use graspstab_core::verify::{compare, VerifyOptions};
use graspstab_core::Options;

/// The values put in place of each number.
const HOSTILE: [&str; 9] = [
    "0",
    "-0.0",
    "-1",
    "1e-300",
    "1e300",
    "-1e300",
    "nan",
    "inf",
    "123456789",
];

/// Byte ranges of the number literals of `text`, outside comments and strings.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let bytes = line.as_bytes();
        let mut i = 0;
        let mut in_string = false;
        while i < bytes.len() {
            let c = bytes[i];
            match c {
                b'"' => in_string = !in_string,
                b'#' if !in_string => break,
                // A number starts after `=`, `[`, `,`, `{` or a space, never inside a
                // name such as `joint[1]`.
                b'-' | b'0'..=b'9'
                    if !in_string && (i == 0 || b" =[,{".contains(&bytes[i - 1])) =>
                {
                    let start = i;
                    i += 1;
                    while i < bytes.len()
                        && (bytes[i].is_ascii_digit() || b".eE+-_".contains(&bytes[i]))
                    {
                        i += 1;
                    }
                    let token = &line[start..i];
                    let key_index =
                        start > 0 && bytes[start - 1] == b'[' && line[i..].starts_with(']');
                    if token.parse::<f64>().is_ok() && !key_index {
                        spans.push((offset + start, offset + i));
                    }
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
        offset += line.len();
    }
    spans
}

/// The names of the non-finite numbers of `value`.
fn non_finite(value: &toml::Value, path: &str, found: &mut Vec<String>) {
    match value {
        toml::Value::Float(x) if !x.is_finite() => found.push(format!("{path} = {x}")),
        toml::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                non_finite(v, &format!("{path}[{i}]"), found);
            }
        }
        toml::Value::Table(t) => {
            for (k, v) in t {
                non_finite(v, &format!("{path}.{k}"), found);
            }
        }
        _ => {}
    }
}

/// Everything a user can do with one grasp file's text; `Err` for a finding.
fn exercise(text: &str, origin: &str, slow_checks: bool) -> Result<(), String> {
    let Ok(file) = parse_str(text, origin) else {
        return Ok(()); // an error is a fine answer to a hostile number
    };
    let Ok(analysis) = file.analyse(&Options::default()) else {
        return Ok(());
    };
    let sens = sensitivity(&file.grasp, &analysis).ok();
    let report = GraspReport::new(&file.grasp, &analysis, sens.as_ref());
    let value = toml::Value::try_from(&report).map_err(|e| format!("report: {e}"))?;
    let mut found = Vec::new();
    non_finite(&value, "report", &mut found);
    if !found.is_empty() {
        return Err(format!("Ok with non-finite numbers: {}", found.join(", ")));
    }
    if slow_checks {
        let _ = grasp_svg(&file.grasp, Some(&analysis), &DrawOptions::default());
        let quick = VerifyOptions {
            levels: 2,
            ..VerifyOptions::default()
        };
        let _ = compare(&file.grasp, &analysis, &quick);
    }
    Ok(())
}

/// The constant-force analysis of one file's text; `Err` for a finding.
fn exercise_constant_force(text: &str, origin: &str) -> Result<(), String> {
    let Ok(report) = analyse_toml(text, origin) else {
        return Ok(());
    };
    let value = toml::Value::try_from(&report).map_err(|e| format!("report: {e}"))?;
    let mut found = Vec::new();
    non_finite(&value, "report", &mut found);
    if found.is_empty() {
        Ok(())
    } else {
        Err(format!("Ok with non-finite numbers: {}", found.join(", ")))
    }
}

/// Runs `check` on every hostile variant of every file of `paths`; the findings.
fn hostile_variants(
    paths: &[std::path::PathBuf],
    check: impl Fn(&str, &str, bool) -> Result<(), String>,
) -> (usize, Vec<String>) {
    let mut findings = Vec::new();
    let mut cases = 0;
    for path in paths {
        let text = std::fs::read_to_string(path).unwrap();
        let name = file_name(path);
        let spans = number_spans(&text);
        assert!(
            spans.len() > 10,
            "{name}: only {} numbers found",
            spans.len()
        );
        for (n, &(start, end)) in spans.iter().enumerate() {
            for (v, value) in HOSTILE.iter().enumerate() {
                let changed = format!("{}{value}{}", &text[..start], &text[end..]);
                let line = text[..start].matches('\n').count() + 1;
                let what = format!("{name}:{line}: `{}` -> {value}", &text[start..end]);
                // The drawing and the verifier are slower: every 17th case.
                let slow = (n * HOSTILE.len() + v) % 17 == 0;
                cases += 1;
                match catch_unwind(AssertUnwindSafe(|| check(&changed, &name, slow))) {
                    Ok(Ok(())) => {}
                    Ok(Err(finding)) => findings.push(format!("{what}: {finding}")),
                    Err(_) => findings.push(format!("{what}: PANIC")),
                }
            }
        }
    }
    (cases, findings)
}

/// At least `min_cases` cases ran and none gave a finding.
fn assert_no_findings((cases, findings): (usize, Vec<String>), min_cases: usize) {
    eprintln!("{cases} hostile cases, {} findings", findings.len());
    assert!(cases >= min_cases, "only {cases} cases");
    assert!(
        findings.is_empty(),
        "{} of {cases} cases:\n{}",
        findings.len(),
        findings.join("\n")
    );
}

#[test]
fn hostile_numbers_in_every_example_are_errors_or_finite_results() {
    assert_no_findings(hostile_variants(&example_files(), exercise), 1000);
}

#[test]
fn hostile_numbers_in_the_constant_force_examples_are_errors_or_finite_results() {
    let mut paths: Vec<_> = std::fs::read_dir(repo_root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| file_name(p).starts_with("constant-force-"))
        .collect();
    paths.sort();
    assert_eq!(paths.len(), 4);
    let outcome = hostile_variants(&paths, |text, name, _| exercise_constant_force(text, name));
    assert_no_findings(outcome, 200);
}

#[test]
fn the_number_scanner_finds_values_not_key_indices() {
    let text =
        "format = 1\n[[finger]]\nbase = { x = -0.5, y = 2e-3 } # 7\nname = \"a1\"\nv = [1.5, -2]\n";
    let found: Vec<&str> = number_spans(text)
        .iter()
        .map(|&(a, b)| &text[a..b])
        .collect();
    assert_eq!(found, ["1", "-0.5", "2e-3", "1.5", "-2"]);
}
