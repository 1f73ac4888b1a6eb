//! `graspstab boundary FILE --vary KEY=FROM:TO:SAMPLES`: where the verdict changes as one
//! parameter varies (`graspstab_core::boundary`), as JSON.

use graspstab_core::boundary::{
    check_arguments, stability_boundaries, Boundaries, BoundaryOptions,
};
use graspstab_core::Options;
use serde::Serialize;

use crate::cli::BoundaryArgs;
use crate::error::CliError;
use crate::input::read_planar_file;
use crate::output::write_json;

/// Runs `graspstab boundary`.
pub fn run(args: &BoundaryArgs) -> Result<(), CliError> {
    let vary = &args.vary;
    let options = BoundaryOptions {
        samples: vary.steps,
        tolerance: args.tolerance,
        analysis: Options {
            terms: args.terms.into(),
            length: args.length,
            ..Options::default()
        },
    };
    // Bad numbers on the command line are a usage error (exit 2), found before the file
    // is read; the core's own check would report them as an input error.
    check_arguments(vary.from, vary.to, &options).map_err(|reason| {
        CliError::Usage(format!(
            "--vary {vary} --tolerance {}: {reason}",
            super::sweep::short(args.tolerance)
        ))
    })?;
    let file = read_planar_file(&args.file, "boundary")?;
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
