//! `graspstab export mjcf FILE -o grasp.xml`: the grasp as a MuJoCo model
//! (`graspstab_core::export`).

use graspstab_core::export::{to_mjcf, MjcfOptions};

use crate::cli::{ExportArgs, ExportFormat};
use crate::error::CliError;
use crate::input::read_planar_file;
use crate::output::write_text_to;

/// Runs `graspstab export`.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    let file = read_planar_file(&args.file, "export")?;
    let defaults = MjcfOptions::default();
    let options = MjcfOptions {
        damping_ratio: args.damping.unwrap_or(defaults.damping_ratio),
        contact_stiffness: args.contact_stiffness.unwrap_or(defaults.contact_stiffness),
        timestep: args.timestep.or(defaults.timestep),
        friction: args.mu.unwrap_or(defaults.friction),
        ..defaults
    };
    let text = match args.format {
        ExportFormat::Mjcf => to_mjcf(&file.grasp, &options).map_err(|e| file.locate(&e))?,
    };
    write_text_to(&args.output, &text)
}
