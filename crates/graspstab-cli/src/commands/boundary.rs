//! `graspstab boundary FILE --vary KEY=FROM:TO:SAMPLES`: where the verdict changes as one
//! parameter varies (`graspstab_core::boundary`), as JSON.

use graspstab_core::boundary::{stability_boundaries, Boundaries, BoundaryOptions};
use graspstab_core::Options;
use serde::Serialize;

use crate::cli::BoundaryArgs;
use crate::error::CliError;
use crate::input::read_grasp_file;
use crate::output::write_json;

/// Runs `graspstab boundary`.
pub fn run(args: &BoundaryArgs) -> Result<(), CliError> {
    let vary = &args.vary;
    if vary.steps < 2 {
        return Err(CliError::Usage(format!(
            "--vary {vary}: SAMPLES must be at least 2 (both ends of the interval)"
        )));
    }
    if vary.from == vary.to {
        return Err(CliError::Usage(format!(
            "--vary {vary}: FROM and TO must differ"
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
