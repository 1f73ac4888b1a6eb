//! `graspstab forces FILE`: the constant-force rotational stability analysis (Svinin,
//! Kaneko, Tsuji) of a constant-force file (docs/constant-force.md), as JSON.

use graspstab_core::constant_force::analyse_toml;
use graspstab_core::file::FileError;

use crate::cli::ForcesArgs;
use crate::error::CliError;
use crate::input::read_text;
use crate::output::{non_finite_paths, write_json};

/// Runs `graspstab forces`.
pub fn run(args: &ForcesArgs) -> Result<(), CliError> {
    let (text, origin) = read_text(&args.file)?;
    let report = analyse_toml(&text, &origin)?;
    if let Some(bad) = non_finite_paths(&report).first() {
        return Err(CliError::Input(vec![FileError {
            file: origin,
            line: None,
            column: None,
            key: String::new(),
            reason: format!("the analysis gives a non-finite number at `{bad}` of the output; the contacts are degenerate"),
        }]));
    }
    write_json(&report, args.pretty)
}
