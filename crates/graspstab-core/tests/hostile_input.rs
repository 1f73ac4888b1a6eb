//! Hostile numbers in every shipped grasp file: each number of each example replaced in
//! turn by zero, a negative, tiny, huge, NaN or infinite value. Whatever the value, reading,
//! analysing, the sensitivities, the report, the drawing and the verifier must not panic,
//! and a result that comes back `Ok` must not hide a NaN or an infinity.

mod file_support;
mod support {
    pub mod hostile;
}

use file_support::{constant_force_example_files, example_files, file_name};
use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::constant_force::analyse_toml;
use graspstab_core::draw::{grasp_svg, DrawOptions};
use graspstab_core::file::parse_str;
use graspstab_core::report::GraspReport;
use graspstab_core::verify::{compare, VerifyOptions};
use graspstab_core::Options;
use support::hostile::{finite_report, Findings, Outcome};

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

/// Everything a user can do with one grasp file's text; `Err` for a finding.
fn exercise(text: &str, origin: &str, slow_checks: bool) -> Result<Outcome, String> {
    // An error is a fine answer to a hostile number.
    let Ok(file) = parse_str(text, origin) else {
        return Ok("read error");
    };
    let Ok(analysis) = file.analyse(&Options::default()) else {
        return Ok("analysis error");
    };
    let sens = sensitivity(&file.grasp, &analysis).ok();
    finite_report(&GraspReport::new(&file.grasp, &analysis, sens.as_ref()))?;
    if slow_checks {
        let _ = grasp_svg(&file.grasp, Some(&analysis), &DrawOptions::default());
        let quick = VerifyOptions {
            levels: 2,
            ..VerifyOptions::default()
        };
        let _ = compare(&file.grasp, &analysis, &quick);
    }
    Ok("analysed")
}

/// The constant-force analysis of one file's text; `Err` for a finding.
fn exercise_constant_force(text: &str, origin: &str) -> Result<Outcome, String> {
    match analyse_toml(text, origin) {
        Ok(report) => finite_report(&report).map(|()| "analysed"),
        Err(_) => Ok("error"),
    }
}

/// Runs `check` on every hostile variant of every file of `paths`.
fn hostile_variants(
    paths: &[std::path::PathBuf],
    check: impl Fn(&str, &str, bool) -> Result<Outcome, String>,
) -> Findings {
    let mut findings = Findings::default();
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
                findings.run(&what, || check(&changed, &name, slow));
            }
        }
    }
    findings
}

#[test]
fn hostile_numbers_in_every_example_are_errors_or_finite_results() {
    let expected = [
        ("read error", 100),
        ("analysis error", 100),
        ("analysed", 1000),
    ];
    hostile_variants(&example_files(), exercise).assert_none("hostile", 1000, &expected);
}

#[test]
fn hostile_numbers_in_the_constant_force_examples_are_errors_or_finite_results() {
    let paths = constant_force_example_files();
    assert_eq!(paths.len(), 4);
    let outcome = hostile_variants(&paths, |text, name, _| exercise_constant_force(text, name));
    outcome.assert_none("hostile", 200, &[("error", 50), ("analysed", 50)]);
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
