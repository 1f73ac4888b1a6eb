//! Writing results to stdout, and the guard against NaN in the output.

use std::io::{BufWriter, StdoutLock, Write};
use std::path::Path;

use graspstab_core::draw::{encode_picture, PictureFormat};
use graspstab_core::file::FileError;
use serde::Serialize;

use crate::error::{file_error, CliError};

/// Buffered standard output.
pub fn stdout() -> BufWriter<StdoutLock<'static>> {
    BufWriter::new(std::io::stdout().lock())
}

/// Writes `value` as JSON (indented when `pretty`) followed by a newline, and flushes.
pub fn write_json<T: Serialize>(value: &T, pretty: bool) -> Result<(), CliError> {
    let mut out = stdout();
    let written = if pretty {
        serde_json::to_writer_pretty(&mut out, value)
    } else {
        serde_json::to_writer(&mut out, value)
    };
    written.map_err(|e| CliError::Output(e.into()))?;
    writeln!(out)?;
    out.flush()?;
    Ok(())
}

/// Prints a line on stderr; a closed stderr is not worth a panic.
pub fn warn(message: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{message}");
}

/// The picture format of an output path (`.svg`, `.png`, `.pdf`; `-` is SVG), or the
/// usage error naming the option; checked before any work is done.
pub fn picture_format(option: &str, path: &Path) -> Result<PictureFormat, CliError> {
    PictureFormat::from_path(path).map_err(|e| CliError::Usage(format!("{option}: {e}")))
}

/// Writes the picture `svg` to `path` in the format of its extension (SVG to stdout for
/// `-`).
pub fn write_picture_to(path: &Path, svg: &str, format: PictureFormat) -> Result<(), CliError> {
    let bytes = encode_picture(svg, format).map_err(|e| {
        CliError::Input(vec![file_error(
            &path.display().to_string(),
            "",
            e.to_string(),
        )])
    })?;
    write_bytes_to(path, &bytes)
}

/// Writes `text` to the file `path`, or to stdout when `path` is `-`.
pub fn write_text_to(path: &Path, text: &str) -> Result<(), CliError> {
    write_bytes_to(path, text.as_bytes())
}

/// Writes `bytes` to the file `path`, or to stdout when `path` is `-`.
fn write_bytes_to(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    if path.as_os_str() == crate::input::STDIN_ARG {
        let mut out = stdout();
        out.write_all(bytes)?;
        out.flush()?;
        return Ok(());
    }
    std::fs::write(path, bytes).map_err(|e| {
        let name = path.display().to_string();
        CliError::Input(vec![file_error(
            &name,
            "",
            format!("cannot write the file: {e}"),
        )])
    })
}

/// The paths (`fingers[0].stiffness[1][2]`, 0-based) of every NaN or infinite number in
/// `value` ([`graspstab_core::report::non_finite`]). serde_json would silently print them
/// as `null`; the commands refuse instead.
pub fn non_finite_paths<T: Serialize>(value: &T) -> Vec<String> {
    match graspstab_core::report::non_finite(value, "") {
        Ok(found) => found.into_iter().map(|n| n.path).collect(),
        Err(e) => vec![format!("(the output cannot be checked: {e})")],
    }
}

/// An error about the file `origin` when `report` holds a NaN or an infinity (which JSON
/// cannot carry): the first one's path and their number.
pub fn refuse_non_finite<T: Serialize>(report: &T, origin: &str) -> Result<(), FileError> {
    let bad = non_finite_paths(report);
    match bad.first() {
        None => Ok(()),
        Some(first) => Err(file_error(
            origin,
            "",
            format!(
                "the analysis gives a non-finite number at `{first}` of the output ({} in all); \
                 the grasp is degenerate",
                bad.len()
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_paths_are_bare_paths_and_say_what_cannot_be_checked() {
        // The walker itself is tested in graspstab_core::report; here its use: paths
        // without a root or the value, and an output TOML cannot hold named as such.
        let rows = vec![vec![1.0, f64::NAN], vec![f64::NEG_INFINITY, 2.5e300]];
        assert_eq!(non_finite_paths(&rows), ["[0][1]", "[1][0]"]);
        assert!(non_finite_paths(&[[0.5, -1.0]]).is_empty());
        let holes = [Some(1.0), None];
        let found = non_finite_paths(&holes);
        assert_eq!(found.len(), 1);
        assert!(
            found[0].starts_with("(the output cannot be checked: "),
            "{found:?}"
        );
    }
}
