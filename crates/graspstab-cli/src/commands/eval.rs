//! `graspstab eval FILE...`: the JSON report of docs/grasp-files.md for each file.

use std::path::Path;

use graspstab_core::file::FileError;
use graspstab_core::report::GraspReport;
use graspstab_core::{Options, Terms};

use crate::cli::EvalArgs;
use crate::error::{file_error, CliError};
use crate::input::{analyse_file_with, check_stdin_once, read_grasp_file, sensitivity_of, why_of};
use crate::output::{non_finite_paths, write_json};

/// Runs `graspstab eval`: every file is analysed; if all succeed their reports are printed
/// (an object for one file, an array for several), otherwise every error is returned.
pub fn run(args: &EvalArgs) -> Result<(), CliError> {
    check_stdin_once(&args.files)?;
    let terms = Terms::from(args.terms);
    if args.sensitivity && terms == Terms::Structural {
        return Err(CliError::Usage(
            "--sensitivity is defined for the full model only; drop --terms structural".into(),
        ));
    }
    let options = Options {
        terms,
        length: args.length,
        ..Options::default()
    };
    let mut reports = Vec::with_capacity(args.files.len());
    let mut errors = Vec::new();
    for path in &args.files {
        match report_of(path, &options, args.sensitivity) {
            Ok(report) => reports.push(report),
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(CliError::Input(errors));
    }
    if reports.len() == 1 {
        write_json(&reports[0], args.pretty)
    } else {
        write_json(&reports, args.pretty)
    }
}

/// The report of one file, refused when it would contain a NaN or an infinity.
fn report_of(
    path: &Path,
    options: &Options,
    with_sensitivity: bool,
) -> Result<GraspReport, FileError> {
    let file = read_grasp_file(path)?;
    let analysis = analyse_file_with(&file, options)?;
    let why = why_of(&file, &analysis, options)?;
    let sensitivity = if with_sensitivity {
        Some(sensitivity_of(&file, &analysis)?)
    } else {
        None
    };
    let mut report =
        GraspReport::new(&file.grasp, &analysis, sensitivity.as_ref()).with_why(&file.grasp, &why);
    report.terms = options.terms.as_str();
    let bad = non_finite_paths(&report);
    if let Some(first) = bad.first() {
        return Err(file_error(
            &file.origin,
            "",
            format!(
                "the analysis gives a non-finite number at `{first}` of the output ({} in all); \
                 the grasp is degenerate",
                bad.len()
            ),
        ));
    }
    Ok(report)
}
