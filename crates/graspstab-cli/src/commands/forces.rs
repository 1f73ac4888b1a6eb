//! `graspstab forces FILE`: the constant-force rotational stability analysis (Svinin,
//! Kaneko, Tsuji) of a constant-force file (docs/constant-force.md), as JSON.

use graspstab_core::constant_force::{analyse_toml, ConstantForceReport};
use graspstab_core::file::FileError;

use crate::cli::ForcesArgs;
use crate::error::{file_error, CliError};
use crate::input::read_text;
use crate::output::{non_finite_paths, write_json};

/// Runs `graspstab forces`.
pub fn run(args: &ForcesArgs) -> Result<(), CliError> {
    let (text, origin) = read_text(&args.file)?;
    write_json(&report_of(&text, &origin)?, args.pretty)
}

/// The report of the constant-force file `text`, refused when it would contain a NaN or
/// an infinity.
fn report_of(text: &str, origin: &str) -> Result<ConstantForceReport, FileError> {
    let report = analyse_toml(text, origin)?;
    if let Some(bad) = non_finite_paths(&report).first() {
        return Err(file_error(
            origin,
            "",
            format!(
                "the analysis gives a non-finite number at `{bad}` of the output; the \
                 contacts are degenerate"
            ),
        ));
    }
    Ok(report)
}
