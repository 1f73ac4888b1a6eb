//! `graspstab boundary FILE --vary KEY=FROM:TO:SAMPLES`: where the verdict changes as one
//! parameter varies (`graspstab_core::boundary`), as JSON.

use graspstab_core::boundary::{stability_boundaries, Boundaries, BoundaryOptions, MAX_SAMPLES};
use graspstab_core::Options;
use serde::Serialize;

use crate::cli::BoundaryArgs;
use crate::error::CliError;
use crate::input::read_grasp_file;
use crate::output::write_json;

/// Runs `graspstab boundary`.
pub fn run(args: &BoundaryArgs) -> Result<(), CliError> {
    let vary = &args.vary;
    if !(2..=MAX_SAMPLES).contains(&vary.steps) {
        return Err(CliError::Usage(format!(
            "--vary {vary}: SAMPLES must be from 2 (both ends of the interval) to {MAX_SAMPLES}"
        )));
    }
    if vary.from == vary.to || !(vary.to - vary.from).is_finite() {
        return Err(CliError::Usage(format!(
            "--vary {vary}: FROM and TO must differ, by a finite number"
        )));
    }
    if !(args.tolerance > 0.0 && args.tolerance < 1.0) {
        return Err(CliError::Usage(format!(
            "--tolerance {}: must be in (0, 1)",
            args.tolerance
        )));
    }
    let file = read_grasp_file(&args.file)?;
    let options = BoundaryOptions {
        samples: vary.steps,
        tolerance: args.tolerance,
        analysis: Options {
            terms: args.terms.into(),
            ..Options::default()
        },
    };
    let found = stability_boundaries(&file, &vary.key, vary.from, vary.to, &options)?;
    let report = Report {
        file: &file.origin,
        result: &found,
    };
    write_json(&report, args.pretty)
}

/// The JSON of `graspstab boundary` (its `--help` documents it): the file, then the result.
#[derive(Serialize)]
struct Report<'a> {
    file: &'a str,
    #[serde(flatten)]
    result: &'a Boundaries,
}
