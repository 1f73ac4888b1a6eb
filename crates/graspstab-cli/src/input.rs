//! Reading grasp files (from disk or stdin) and analysing them, with every error mapped
//! to the file, line and key it is about.

use std::path::{Path, PathBuf};

use graspstab_core::analysis::sensitivity::{sensitivity, Sensitivity};
use graspstab_core::file::spatial::{self, format_of};
use graspstab_core::file::{
    load, parse_str, read_file_capped, read_text_capped, FileError, GraspFile,
};
use graspstab_core::{analyse, GraspAnalysis, Options, Terms};

use crate::error::CliError;

/// The file argument that means "read standard input".
pub const STDIN_ARG: &str = "-";

/// The name standard input gets in error messages.
pub const STDIN_NAME: &str = "<stdin>";

/// Checks that `-` (stdin) appears at most once among `files`: it can be read only once.
pub fn check_stdin_once(files: &[PathBuf]) -> Result<(), CliError> {
    if files.iter().filter(|p| is_stdin(p)).count() > 1 {
        return Err(CliError::Usage(
            "'-' (standard input) can be given only once".into(),
        ));
    }
    Ok(())
}

fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == STDIN_ARG
}

/// True when `text` is a format 2 (spatial) grasp file: the one test of the format that
/// every command makes (a text that is not TOML, or has no integer `format`, is left to
/// the format 1 reader, whose errors say what is wrong).
pub fn is_format_2(text: &str) -> bool {
    format_of(text) == Some(2)
}

/// The text of `path` (as [`read_text`]) for `command`, which reads format 1 files only:
/// a format 2 file is the error "not yet for format 2" at its `format` key, naming the
/// file and `command` (e.g. `"place"`).
pub fn read_planar_text(path: &Path, command: &str) -> Result<(String, String), FileError> {
    let (text, origin) = read_text(path)?;
    if is_format_2(&text) {
        return Err(spatial::not_yet(
            &text,
            &origin,
            &format!("`graspstab {command}`"),
        ));
    }
    Ok((text, origin))
}

/// Reads and parses the format 1 grasp file `path` (`-`: standard input) for `command`;
/// a format 2 file is refused as [`read_planar_text`] refuses it.
pub fn read_planar_file(path: &Path, command: &str) -> Result<GraspFile, FileError> {
    let (text, origin) = read_planar_text(path, command)?;
    parse_str(&text, &origin)
}

/// Reads and parses the grasp file `path`; `-` reads standard input.
pub fn read_grasp_file(path: &Path) -> Result<GraspFile, FileError> {
    if !is_stdin(path) {
        return load(path);
    }
    let (text, origin) = read_text(path)?;
    parse_str(&text, &origin)
}

/// The text of `path` (`-`: standard input) and the name errors give it. At most
/// [`graspstab_core::file::MAX_FILE_BYTES`] are read: a larger input, or an endless one (`/dev/zero`), is an
/// error as soon as the cap is passed.
pub fn read_text(path: &Path) -> Result<(String, String), FileError> {
    if is_stdin(path) {
        let text = read_text_capped(std::io::stdin().lock(), STDIN_NAME)?;
        return Ok((text, STDIN_NAME.to_owned()));
    }
    Ok((read_file_capped(path)?, path.display().to_string()))
}

/// The analysis of the file's grasp; an invalid grasp (e.g. a singular finger) is reported
/// at the key of the file it is about.
pub fn analyse_file(file: &GraspFile, terms: Terms) -> Result<GraspAnalysis, FileError> {
    let options = Options {
        terms,
        ..Options::default()
    };
    analyse_file_with(file, &options)
}

/// [`analyse_file`] with all of the analysis options (e.g. `--length`).
pub fn analyse_file_with(file: &GraspFile, options: &Options) -> Result<GraspAnalysis, FileError> {
    analyse(&file.grasp, options).map_err(|e| file.locate(&e))
}

/// The why-breakdown of an analysis of `file` made with `options`.
pub fn why_of(
    file: &GraspFile,
    analysis: &GraspAnalysis,
    options: &Options,
) -> Result<graspstab_core::analysis::why::Why, FileError> {
    graspstab_core::analysis::why::why(&file.grasp, analysis, options).map_err(|e| file.locate(&e))
}

/// The sensitivities of an analysis made with [`Terms::Full`].
pub fn sensitivity_of(
    file: &GraspFile,
    analysis: &GraspAnalysis,
) -> Result<Sensitivity, FileError> {
    sensitivity(&file.grasp, analysis).map_err(|e| file.locate(&e))
}
