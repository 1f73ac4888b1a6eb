//! `graspstab draw FILE -o out.svg|png|pdf`: a picture of the grasp (`graspstab_core::draw`).

use graspstab_core::draw::{grasp_svg, DrawOptions};
use graspstab_core::Terms;

use crate::cli::DrawArgs;
use crate::error::CliError;
use crate::input::{analyse_file, read_planar_file};
use crate::output::{picture_format, warn, write_picture_to};

/// Runs `graspstab draw`.
pub fn run(args: &DrawArgs) -> Result<(), CliError> {
    let format = picture_format("--output", &args.output)?;
    let file = read_planar_file(&args.file, "draw")?;
    // The picture of a grasp that cannot be analysed (e.g. a singular finger) still helps
    // to see why; only the stiffness ellipse needs the analysis.
    let analysis = match analyse_file(&file, Terms::Full) {
        Ok(a) => Some(a),
        Err(e) if !args.stiffness => {
            warn(&format!("{e} (drawn without the analysis)"));
            None
        }
        Err(e) => return Err(e.into()),
    };
    let options = DrawOptions {
        width: args.width,
        height: args.height,
        stiffness: args.stiffness,
        force_scale: args.force_scale,
        title: args.title.clone(),
        labels: !args.no_labels,
        font_size: args.font_size,
        zoom: args.zoom,
        ..DrawOptions::default()
    };
    let svg = grasp_svg(&file.grasp, analysis.as_ref(), &options).map_err(|e| file.locate(&e))?;
    write_picture_to(&args.output, &svg, format)
}
