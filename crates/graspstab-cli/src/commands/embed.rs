//! `graspstab embed FILE [--kz K] [-o OUT]`: the format 2 file of a format 1 grasp file
//! (the planar embedding, `SpatialGraspFile::from_planar`).

use std::path::Path;

use graspstab_core::file::spatial::{format_of, SpatialGraspFile};

use crate::cli::EmbedArgs;
use crate::error::{file_error, CliError};
use crate::input::{read_text, STDIN_ARG};
use crate::output::write_text_to;

/// Runs `graspstab embed`: reads the format 1 file (placing and balancing it), writes its
/// embedding.
pub fn run(args: &EmbedArgs) -> Result<(), CliError> {
    if let Some(k) = args.kz {
        if !k.is_finite() {
            return Err(CliError::Usage(format!(
                "--kz must be a finite curvature in 1/m (got {k})"
            )));
        }
    }
    let (text, origin) = read_text(&args.file)?;
    if format_of(&text) == Some(2) {
        return Err(file_error(
            &origin,
            "format",
            "this is already a format 2 (spatial) file: `graspstab embed` reads format 1 files",
        )
        .into());
    }
    let file = graspstab_core::file::parse_str(&text, &origin)?;
    let spatial = SpatialGraspFile::from_planar(&file, args.kz)?;
    let out = args
        .output
        .as_deref()
        .unwrap_or_else(|| Path::new(STDIN_ARG));
    write_text_to(out, &spatial.to_toml())
}
