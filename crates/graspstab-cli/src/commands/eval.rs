//! `graspstab eval FILE...`: the JSON report of docs/grasp-files.md for each file, of
//! either format (a format 2 file gives the spatial report, `crate::spatial`).
//!
//! One file prints its report (or, when it is invalid, nothing on stdout and the error on
//! stderr). Several files print one JSON array in argument order, with an element for
//! every file: its report with a `file` key added, or `{"file", "error"}` when the file
//! cannot be analysed; every error is also printed on stderr, and the exit code is 1 when
//! any file failed. A constant-force file is refused as `check` refuses it (the error
//! names `graspstab forces`, exit code 1): its report has another schema.

use std::path::Path;

use graspstab_core::file::{parse_str, FileError, GraspFile};
use graspstab_core::report::GraspReport;
use graspstab_core::spatial::report::SpatialReport;
use graspstab_core::{Options, Terms};
use serde::Serialize;

use crate::cli::EvalArgs;
use crate::error::{file_error, CliError};
use crate::input::{
    analyse_file_with, check_stdin_once, is_format_2, read_text, sensitivity_of, why_of,
};
use crate::output::{refuse_non_finite, warn, write_json};

/// What `eval` prints for one file.
#[derive(Serialize)]
#[serde(untagged)]
enum Outcome {
    /// A grasp file's report; with several files, `file` (the name errors give it)
    /// comes first.
    Grasp {
        #[serde(skip_serializing_if = "Option::is_none")]
        file: Option<String>,
        #[serde(flatten)]
        report: Box<GraspReport>,
    },
    /// A format 2 (spatial) grasp file's report.
    Spatial {
        #[serde(skip_serializing_if = "Option::is_none")]
        file: Option<String>,
        #[serde(flatten)]
        report: Box<SpatialReport>,
    },
    /// With several files: a file that failed, in its place.
    Failed { file: String, error: ErrorObject },
}

/// A [`FileError`] as JSON: its parts and the one-line message printed on stderr.
#[derive(Serialize)]
struct ErrorObject {
    line: Option<usize>,
    column: Option<usize>,
    key: String,
    reason: String,
    message: String,
}

impl From<&FileError> for ErrorObject {
    fn from(e: &FileError) -> Self {
        ErrorObject {
            line: e.line,
            column: e.column,
            key: e.key.clone(),
            reason: e.reason.clone(),
            message: e.to_string(),
        }
    }
}

/// Runs `graspstab eval`: every file is analysed. One file: its report, or its error.
/// Several: an array with every report and an error object in place of each failure;
/// exit code 1 when any failed.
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
    if let [path] = args.files.as_slice() {
        let outcome = match outcome_of(path, &options, args.sensitivity)? {
            Outcome::Grasp { report, .. } => Outcome::Grasp { file: None, report },
            Outcome::Spatial { report, .. } => Outcome::Spatial { file: None, report },
            other => other,
        };
        return write_json(&outcome, args.pretty);
    }
    let mut outcomes = Vec::with_capacity(args.files.len());
    let mut failed = 0;
    for path in &args.files {
        outcomes.push(match outcome_of(path, &options, args.sensitivity) {
            Ok(outcome) => outcome,
            Err(e) => {
                warn(&e.to_string());
                failed += 1;
                Outcome::Failed {
                    file: e.file.clone(),
                    error: ErrorObject::from(&e),
                }
            }
        });
    }
    write_json(&outcomes, args.pretty)?;
    if failed > 0 {
        return Err(CliError::Reported(format!(
            "{failed} of {} files could not be analysed (their `error` objects are in the output)",
            args.files.len()
        )));
    }
    Ok(())
}

/// The report of one grasp file of either format. A constant-force file is a parse error
/// whose reason names `graspstab forces` (the same error as `check` gives).
fn outcome_of(
    path: &Path,
    options: &Options,
    with_sensitivity: bool,
) -> Result<Outcome, FileError> {
    let (text, origin) = read_text(path)?;
    if is_format_2(&text) {
        let file = graspstab_core::file::spatial::parse_str(&text, &origin)?;
        if with_sensitivity {
            return Err(file_error(
                &origin,
                "format",
                "not yet for format 2: `--sensitivity` is computed for format 1 (planar) \
                 grasp files only; drop it for this format 2 (spatial) one",
            ));
        }
        let (_, report) = crate::spatial::report_of(&file, options)?;
        return Ok(Outcome::Spatial {
            file: Some(origin),
            report: Box::new(report),
        });
    }
    let file = parse_str(&text, &origin)?;
    Ok(Outcome::Grasp {
        file: Some(origin),
        report: Box::new(report_of(&file, options, with_sensitivity)?),
    })
}

/// The report of one grasp file, refused when it would contain a NaN or an infinity.
fn report_of(
    file: &GraspFile,
    options: &Options,
    with_sensitivity: bool,
) -> Result<GraspReport, FileError> {
    let analysis = analyse_file_with(file, options)?;
    let why = why_of(file, &analysis, options)?;
    let sensitivity = if with_sensitivity {
        Some(sensitivity_of(file, &analysis)?)
    } else {
        None
    };
    let mut report = GraspReport::new(&file.grasp, &analysis, sensitivity.as_ref())
        .with_why(&file.grasp, &why)
        .with_placements(file.placements())
        .with_snaps(file.snaps());
    report.terms = options.terms.as_str();
    refuse_non_finite(&report, &file.origin)?;
    Ok(report)
}
