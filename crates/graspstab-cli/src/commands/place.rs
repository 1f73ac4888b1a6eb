//! `graspstab place FILE -o OUT.toml`: the explicit file of a grasp file whose fingers
//! are placed on the object's outline (`GraspFile::to_explicit_toml`).

use crate::cli::PlaceArgs;
use crate::error::CliError;
use crate::input::read_planar_file;
use crate::output::{warn, write_text_to};

/// Runs `graspstab place`: reads (and so places) the file, writes its explicit form.
pub fn run(args: &PlaceArgs) -> Result<(), CliError> {
    let file = read_planar_file(&args.file, "place")?;
    if file.placements().iter().all(Option::is_none) {
        warn(&format!(
            "graspstab: {}: no finger is placed (none has `[finger.place]`); the file is written as it is",
            file.origin
        ));
    }
    write_text_to(&args.output, &file.to_explicit_toml())
}
